/* cli.h - the program-support layer (prog/): what every mocapidx program
 * shares and no library function may do, because it prints or exits.  Its
 * name in messages, error and warning formats, exit codes, the common
 * options (--help, --version), number parsing for options, the name
 * standard input goes by, the signal handlers that remove a half-written
 * -o file, and the "open the input, open the output, commit or fail"
 * sequence (cli_io.c) with out-of-memory handling.
 *
 * Exit codes: 0 success, 1 bad input or failed operation, 2 usage error.
 */
#ifndef MOCAPIDX_CLI_H
#define MOCAPIDX_CLI_H

#include <stddef.h>
#include <stdint.h>
#include <stdnoreturn.h>
#include "diag.h"
#include "io.h"
#include "matrix.h"

#define EXIT_BAD_INPUT 1
#define EXIT_USAGE 2

extern const char *cli_program;   /* base name of argv[0] */

/* The common options, GNU datamash style: one macro each for the option
 * table entries, the switch cases and the help text.  CLI_OPT_VERSION is
 * above any program's own option numbers (which start at 256).
 *
 *     static const struct option longopts[] = { ..., CLI_COMMON_LONGOPTS, {0} };
 *     switch (c) { ... CLI_COMMON_CASES(usage); }
 *     printf(... CLI_COMMON_HELP("   ") ...);
 *
 * A long option that only sets an int may name it in its flag field,
 * {"batch", no_argument, &o->batch, 1}: it needs no case of its own (the
 * table is then not static, since it points into the options).
 *
 * CLI_COMMON_HELP(PAD): the -h and --version lines, their descriptions at
 * column 15 + strlen(PAD), so each program keeps its own alignment. */
#define CLI_OPT_VERSION 0x7000
#define CLI_COMMON_LONGOPTS \
    {"help", no_argument, NULL, 'h'}, \
    {"version", no_argument, NULL, CLI_OPT_VERSION}
#define CLI_COMMON_CASES(usage_fn) \
    case 0:     /* a long option whose flag field getopt_long has set */ \
        break; \
    case 'h': \
        usage_fn(EXIT_SUCCESS); \
        break; \
    case CLI_OPT_VERSION: \
        cli_version(); \
    default: \
        usage_fn(EXIT_USAGE)
/* The same for a filter's -o FILE as well (every program but idxbuild,
 * whose -o is required): the table entries, and the cases, which store
 * the -o argument in OUT_PATH. */
#define CLI_FILTER_LONGOPTS \
    {"output", required_argument, NULL, 'o'}, \
    CLI_COMMON_LONGOPTS
#define CLI_FILTER_CASES(usage_fn, OUT_PATH) \
    case 'o': \
        (OUT_PATH) = optarg; \
        break; \
    CLI_COMMON_CASES(usage_fn)
/* Options several programs share, parsed the same way in each: the table
 * entry and the switch case of each (long options only for --sim, --fps
 * and --channels, numbered above CLI_OPT_VERSION).
 *   --sim=NAME into SIM, an enum index_sim (idxquery, idxeval, idxexport)
 *   --fps=N, frames a second, into FPS (bvh2ang, bvh2pos, bvh2root, pos2limb)
 *   --channels sets CHANNELS to 1 (bvh2pos, bvh2root, pos2dir, pos2limb)
 *   -t/--frame-time=SECONDS into FT (matwin, pcavec; matstat has its own case)
 *   --bins=N and --kappa=K into SPEC, a struct summary_spec (matstat, pcavec)
 *   -n/--poses=N (1 to MAX_POSES), -v/--view and -s/--size (SIZE: the
 *   default, as "120x200") into SVG, a struct svg_opts (pos2svg, idxsheet) */
#define CLI_OPT_SIM (CLI_OPT_VERSION + 1)
#define CLI_OPT_FPS (CLI_OPT_VERSION + 2)
#define CLI_OPT_CHANNELS (CLI_OPT_VERSION + 3)
#define CLI_OPT_BINS (CLI_OPT_VERSION + 4)
#define CLI_OPT_KAPPA (CLI_OPT_VERSION + 5)
#define CLI_SIM_LONGOPT {"sim", required_argument, NULL, CLI_OPT_SIM}
#define CLI_SIM_CASE(SIM) \
    case CLI_OPT_SIM: \
        (SIM) = cli_parse_sim(optarg); \
        break
#define CLI_FPS_LONGOPT {"fps", required_argument, NULL, CLI_OPT_FPS}
#define CLI_FPS_CASE(FPS) \
    case CLI_OPT_FPS: \
        (FPS) = cli_parse_double("--fps", optarg, 1e-3, 1e6); \
        break
#define CLI_CHANNELS_LONGOPT {"channels", no_argument, NULL, CLI_OPT_CHANNELS}
#define CLI_CHANNELS_CASE(CHANNELS) \
    case CLI_OPT_CHANNELS: \
        (CHANNELS) = 1; \
        break
#define CLI_FRAME_TIME_LONGOPT {"frame-time", required_argument, NULL, 't'}
#define CLI_FRAME_TIME_CASE(FT) \
    case 't': \
        (FT) = cli_parse_double("--frame-time", optarg, 1e-9, 3600); \
        break
#define CLI_SUMMARY_LONGOPTS \
    {"bins", required_argument, NULL, CLI_OPT_BINS}, \
    {"kappa", required_argument, NULL, CLI_OPT_KAPPA}
#define CLI_SUMMARY_CASES(SPEC) \
    case CLI_OPT_BINS: \
        (SPEC).bins = (size_t)cli_parse_long("--bins", optarg, 2, SUMMARY_MAX_BINS); \
        break; \
    case CLI_OPT_KAPPA: \
        (SPEC).kappa = cli_parse_double("--kappa", optarg, 1e-3, 1e4); \
        break
#define CLI_PICTURE_LONGOPTS \
    {"poses", required_argument, NULL, 'n'}, \
    {"view", required_argument, NULL, 'v'}, \
    {"size", required_argument, NULL, 's'}
#define CLI_PICTURE_CASES(SVG, MAX_POSES, SIZE) \
    case 'n': \
        (SVG).n = (size_t)cli_parse_long("-n", optarg, 1, MAX_POSES); \
        break; \
    case 'v': \
        (SVG).view = (enum stickfig_view)cli_parse_view(optarg); \
        break; \
    case 's': \
        cli_parse_size(optarg, SIZE, &(SVG).cell_w, &(SVG).cell_h); \
        break

/* The whole main of a program that is its options and then one call,
 * RUN(in_path, out_path, FN, &options): cli_filter (a filter's frame),
 * cli_each_array (one result per array of a stream) or cli_matrix_filter
 * (one matrix in, one out). */
#define CLI_RUN_MAIN(RUN, FN) \
    int main(int argc, char **argv) \
    { \
        struct options o; \
        cli_init(argc, argv); \
        parse_command_line(argc, argv, &o); \
        RUN(o.in_path, o.out_path, FN, &o); \
        return 0; \
    }

#define CLI_COMMON_HELP(PAD) \
    "  -h, --help   " PAD "show this help and exit\n" \
    "      --version" PAD "show the version and exit\n"
/* CLI_FILTER_HELP(PAD): a filter's -o line, then CLI_COMMON_HELP's lines,
 * every description at column 19 + strlen(PAD). */
#define CLI_FILTER_HELP(PAD) \
    "  -o, --output=FILE" PAD "write FILE (atomically) instead of standard output\n" \
    CLI_COMMON_HELP(PAD "    ")
#define CLI_EXIT_STATUS_HELP \
    "Exit status: 0 success, 1 bad input or failed write, 2 usage error.\n"

/* Set cli_program from argv[0] and install the signal handlers (SIGINT,
 * SIGTERM, SIGHUP; an inherited "ignore" is kept) that remove any -o
 * temporary file before the program dies; call first thing in main. */
void cli_init(int argc, char **argv);

/* The name an input operand goes by in messages: "(standard input)" for
 * NULL or "-", else the operand itself. */
const char *cli_input_name(const char *operand);

/* For programs that read one FILE operand: argv[first] (getopt's optind),
 * or NULL when there is none (standard input); more than one is a usage
 * error. */
const char *cli_single_operand(int argc, char **argv, int first);

/* The same for a filter whose --channels (channels set) prints its fixed
 * column names: an operand with it is a usage error. */
const char *cli_channels_operand(int argc, char **argv, int first, int channels);

/* --channels of a filter whose n column names are fixed, once the options
 * are parsed: an operand (from argv[first]) is a usage error; else the
 * names, name(c, buf, size) giving column c's, one per line on standard
 * output, and exit 0 (1 when they cannot be written). */
noreturn void cli_print_columns(int argc, char **argv, int first, int n,
                                void (*name)(int c, char *buf, size_t size));

/* "PROGRAM: FILE:LINE: message" (or "PROGRAM: FILE: message" when d->line is
 * 0, or "PROGRAM: message" when file is NULL) on stderr; removes any
 * temporary output file not yet committed; exit 1. */
noreturn void cli_fail(const char *file, const struct diag *d);

/* Same, with a printf-style message instead of a diag. */
noreturn void cli_die(const char *file, long line, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* "PROGRAM: FILE:LINE: warning: message" on stderr (file may be NULL,
 * line 0 to omit). */
void cli_warn(const char *file, long line, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* "PROGRAM: message" then "Try 'PROGRAM --help' for more information." on
 * stderr; exit 2. */
noreturn void cli_usage_error(const char *fmt, ...)
    __attribute__((format(printf, 1, 2)));

/* What every program's usage(status) does: for status 0 (--help), print
 * help, a printf format (its first argument normally cli_program), on
 * stdout and exit 0; for any other status, print the hint below on stderr
 * and exit with that status:
 *
 *     static void usage(int status)
 *     {
 *         cli_usage(status, "Usage: %s [OPTION]... [FILE]\n" ...
 *                   CLI_FILTER_HELP("   ") "\n" CLI_EXIT_STATUS_HELP, cli_program);
 *     }
 */
noreturn void cli_usage(int status, const char *help, ...)
    __attribute__((format(printf, 2, 3)));

/* Print "PROGRAM (mocapidx) VERSION" and the licence line to stdout, exit 0. */
noreturn void cli_version(void);

/* Parse an option's argument as a whole number / real number within
 * [min, max]; anything else (junk, empty, out of range, NaN) is a usage
 * error that quotes the option and the value. */
long cli_parse_long(const char *option, const char *arg, long min, long max);
double cli_parse_double(const char *option, const char *arg, double min, double max);

/* Parse --size's WIDTHxHEIGHT, whole pixels from 16 to 8192 each, into *w
 * and *h (pos2svg, idxsheet); a bad one is a usage error quoting it, with
 * example (the program's default, such as "120x200") as the right form. */
void cli_parse_size(const char *arg, const char *example, double *w, double *h);

/* Parse --view's side, front or top (an enum stickfig_view) for the same
 * programs; anything else is a usage error quoting it. */
int cli_parse_view(const char *arg);

/* ---------------------------------------------------------- cli_io.c */

struct bvh;

/* For bvh2ang and bvh2pos: bvh_init b, open the BVH file path (NULL or
 * "-": standard input) and read its header into b, leaving in at the first
 * frame line; fail naming it (exit 1).  Close in with input_close and free
 * b with bvh_free. */
void cli_bvh_open(struct input *in, struct bvh *b, const char *path);

/* Warn (for bvh2ang and bvh2pos) about the frame lines of b after its
 * Frames: count, which were read but ignored; nothing when there are none. */
void cli_bvh_warn_extra(const char *name, const struct bvh *b);

/* For the programs with --map: read the CANONICAL<TAB>JOINT lines of the
 * file at path into map (a skel_map: the entries it gives; the rest stay
 * as they were), or fail naming it (exit 1). */
void cli_skel_map_read(const char *path, const struct bvh *b, long *map);

/* Fail (exit 1) about name after the canonical body of b could not be
 * computed: the mapping's whole message when canonical joints are missing
 * (bits of missing, skel_missing_message), else d's. */
noreturn void cli_fail_skeleton(const char *name, const struct bvh *b, unsigned missing,
                                const struct diag *d);

/* Open the named input (NULL or "-": standard input) or fail naming it. */
void cli_input_open(struct input *in, const char *path);

/* Open the output (NULL or "-": standard output) or fail naming it. */
void cli_output_open(struct output *out, const char *path);

/* Commit the output (flush, check, rename into place) or fail naming it;
 * path is the one given to cli_output_open. */
void cli_output_commit(struct output *out, const char *path);

/* The name an output goes by in messages: "(standard output)" for NULL
 * or "-", else the path itself. */
const char *cli_output_name(const char *path);

/* malloc(n), or exit through cli_die with "Out of memory." (file may be
 * NULL); n == 0 allocates one byte, so the result is never NULL. */
void *cli_malloc(const char *file, size_t n);

/* For programs that handle one matrix: read the first array of the named
 * input (NULL or "-": stdin); a missing array is an error; when more arrays
 * follow, warn that only the first is used.  Exits through cli_fail on
 * error. */
void npy_read_single(const char *path, struct matrix *m);

/* What a one-matrix program does (pos2dir, pos2limb): out from in, or -1
 * with d set; out is malloc'ed. */
typedef int cli_matrix_fn(const void *ctx, const struct matrix *in, struct matrix *out,
                          struct diag *d);

/* The work of such a program: read the first array of in_path
 * (npy_read_single), make fn's result of it, and write that to out_path
 * (NULL or "-": stdout), committed; fn's error fails naming the input
 * (exit 1). */
void cli_matrix_filter(const char *in_path, const char *out_path, cli_matrix_fn *fn,
                       const void *ctx);

/* What a filter does with its input in (named name in messages), its
 * result written to fp: it fails (exit 1) on bad input itself; a write
 * error surfaces at the commit. */
typedef void cli_filter_fn(void *ctx, struct input *in, const char *name, FILE *fp);

/* netpbm's frame of a filter (txt2mat, and cli_each_array's): open in_path
 * (NULL or "-": stdin) and out_path (NULL or "-": stdout), run fn, close
 * the input and commit the output. */
void cli_filter(const char *in_path, const char *out_path, cli_filter_fn *fn, void *ctx);

/* What a stream program does with one array m (number index, from 1, of
 * the stream name): write its result to fp.  0 goes on; -1 stops reading
 * (a write error, which cli_output_commit then reports). */
typedef int cli_array_fn(void *ctx, struct matrix *m, const char *name, long index, FILE *fp);

/* The main loop of a program that makes one result per .npy array of its
 * input (netpbm's "for every image in the stream"): open in_path and
 * out_path, hand every array to fn in order (cli_npy_next's errors), free
 * it, and commit the output. */
void cli_each_array(const char *in_path, const char *out_path, cli_array_fn *fn, void *ctx);

/* Fail (exit 1) about array number index (from 1) of the stream name: its
 * position is given when the stream has had an array before it. */
noreturn void cli_fail_array(const char *name, long index, const struct diag *d);

/* ---------------------------------------------------------- cli_index.c */

struct index;
struct query_list;

/* The --sim (-s) argument of idxbuild, idxquery and idxeval: an enum
 * index_sim, or a usage error quoting it (exit 2). */
int cli_parse_sim(const char *arg);

/* Open an index file, or standard input for NULL or "-", or fail naming
 * it (exit 1); close it with index_close.  How: index_open, or
 * index_open_narrow, or index_open_unchecked. */
enum cli_index_how { CLI_INDEX_WIDE, CLI_INDEX_NARROW, CLI_INDEX_UNCHECKED };
void cli_index_open(struct index *ix, const char *path, enum cli_index_how how);

struct window_table;
/* The window table of ix's entries (window.h: which are windows
 * NAME@START-END of which take), or fail (exit 1) naming where (NULL:
 * no file); release it with window_table_free. */
void cli_index_windows(struct window_table *t, const struct index *ix, const char *where);
/* idxsplit's cuts of ix into shards runs (shards + 1 in cut) that keep
 * every take's windows in one shard (window_split_cuts), or fail naming
 * where. */
void cli_index_take_cuts(const struct index *ix, uint32_t shards, uint64_t *cut,
                         const char *where);
/* Read the queries of the file at path (NULL or "-": standard input) for
 * ix as idxquery reads them (query_list_read, or query_list_read_blocks
 * for an index of blocks), need_axes axes each; fail naming the file
 * (exit 1).  Free ql with query_list_free. */
void cli_queries_read(struct query_list *ql, const struct index *ix, uint32_t need_axes,
                      const char *path);

/* For idxquery and idxexport --query: standard input ("-", or no QUERY
 * at all, n 0) may be one operand only, INDEX or one QUERY; a usage error
 * (exit 2) otherwise. */
void cli_check_query_operands(const char *index_path, char *const *queries, int n);

/* The stem a QUERY operand's queries are named by (index_stem: walk02.vec
 * is walk02), malloc'ed; NULL for standard input (NULL or "-"). */
char *cli_query_stem(const char *path);

/* What follows a query's stem in its name (stem NULL: standard input),
 * as idxquery prints it: "" when the file holds one query (count 1),
 * ":N" when it holds several, "N" (from 1) on standard input; into buf,
 * which holds CLI_QUERY_SUFFIX_MAX bytes. */
#define CLI_QUERY_SUFFIX_MAX 32
const char *cli_query_suffix(char *buf, const char *stem, size_t count, size_t i);

#endif
