/* idxbuild - vector files and indexes in, one index file out.
 *
 * Collects the inputs (operands, directories, -f lists), reads each into
 * the build (lib/index/index_inputs.c: a vector file or an index, told apart by
 * content) and writes the index atomically; or, with --list or --info,
 * shows what an index holds.
 */
#include <errno.h>
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"
#include "index.h"
#include "index_inputs.h"
#include "index_learn.h"
#include "io.h"
#include "window.h"

#define DEFAULT_LABEL "-"

enum { OPT_REPLACE = 256, OPT_LIST, OPT_INFO, OPT_LEARN, OPT_LEARN_DIMS, OPT_LEARN_SHRINK,
       OPT_PIPELINE, OPT_FLOAT32 };

/* Everything the command line says. */
struct options {
    const char *out_path;
    const char *sim_arg;        /* -s's argument, for messages */
    const char *pipeline;       /* --pipeline: the name recorded, or NULL */
    struct index_inputs inputs; /* in command-line order */
    int gzip, append, replace, windows, sim, kind;
    int show;                   /* 0, OPT_LIST or OPT_INFO */
    int float32;                /* --float32 */
    int learn;                  /* --learn, its settings (0: the defaults) */
    struct learn_opts lo;
    uint32_t nblocks;           /* --blocks: arrays per vector file, their weights */
    double weights[INDEX_MAX_BLOCKS];
};

/* Full help on stdout for --help (status 0), the hint otherwise. */
static void usage(int status)
{
    cli_usage(status,
        "Usage: %s -o INDEX [OPTION]... [-l LABEL] FILE|DIR... [-l LABEL FILE...]\n"
        "   or: %s --list INDEX\n"
        "   or: %s --info INDEX\n"
        "Build one index from vector files (a k x n .npy matrix of unit axes, such\n"
        "as pcavec writes, optionally followed by its 1 x k variance shares; gzip\n"
        "read transparently) and from other indexes (merged entry by entry, with\n"
        "their own names and labels; '-': an index on standard input).  A file is\n"
        "recognised as an index by its content, not its name.  A directory stands\n"
        "for its vector files: the names ending in .vec, .npy, .vec.gz or .npy.gz,\n"
        "not starting with '.', in byte order.  Entries keep the order of the\n"
        "command line.\n"
        "\n"
        "  -o, --output=INDEX  the index to write (required), atomically: a\n"
        "                      failed or killed build leaves any old INDEX as it was\n"
        "  -l, --label=LABEL   label the vector files that follow (default '-')\n"
        "  -f, --files=LIST    read 'FILE<TAB>LABEL' lines from LIST ('-': standard\n"
        "                      input), or 'FILE<TAB>LABEL<TAB>NAME' to name the entry;\n"
        "                      blank lines and lines starting with # are skipped\n"
        "  -a, --append        start from the entries of INDEX (if it exists)\n"
        "      --replace       a name already present is replaced in place instead\n"
        "                      of being an error\n"
        "  -s, --sim=SIM       record the similarity queries default to: first\n"
        "                      (default), kwas, eros or zcos; without -s, the similarity\n"
        "                      recorded in the first index read is kept\n"
        "  -k, --kind=KIND     what the vectors are: axes (principal axes, pcavec) or\n"
        "                      summary (matstat); default summary with -s\n"
        "                      zcos, axes otherwise, or the first index read's kind\n"
        "  -b, --blocks=W,...  every vector file holds one array per weight, the\n"
        "                      blocks of one entry (summary rows of their own widths,\n"
        "                      from several pipes); zcos averages the rows' cosines,\n"
        "                      block b weighing W_b in all (implies -s zcos)\n"
        "      --learn         learn a similarity from the entries' labels (a linear\n"
        "                      discriminant of their zcos embeddings), which idxquery\n"
        "                      and idxeval then use by default (implies -s zcos)\n"
        "      --learn-dims=P  principal axes kept before the discriminant (default 60)\n"
        "      --learn-shrink=S  within-class scatter shrunk by S in (0, 1] (default 0.2)\n"
        "      --pipeline=NAME  record NAME (1 to 256 bytes of printable ASCII) as the\n"
        "                      pipeline that made the vectors, which mocapidx-search\n"
        "                      runs on its queries; without it, the first index read\n"
        "                      that records one decides\n"
        "  -W, --windows       the vector files are window files (scripts/windows):\n"
        "                      N window vectors (with -b, each block's N in turn),\n"
        "                      then their N x 2 [start, end) frames; window i\n"
        "                      becomes the entry NAME@START-END\n"
        "      --float32       store the entries as floats (half the size; queries\n"
        "                      still compute in doubles); an index read that stores\n"
        "                      floats makes the build float32 too\n"
        "  -z, --gzip          write the index gzip-compressed\n"
        "      --list          print each entry of INDEX: name, label, shares (TSV)\n"
        "      --info          print INDEX's entry count, sizes, similarity, kind and,\n"
        "                      if any, its pipeline, window entries (NAME@START-END)\n"
        "                      and takes\n"
        CLI_COMMON_HELP("       ")
        "\n"
        "An entry is named after its file, without directory and without .gz, .vec\n"
        "and .npy suffixes (walk01.vec.gz: walk01).\n"
        "\n"
        CLI_EXIT_STATUS_HELP,
        cli_program, cli_program, cli_program);
}

/* An operand: a file, or a directory standing for its vector files. */
static void add_operand(struct index_inputs *s, const char *path, const char *label)
{
    struct diag d = {0, ""};
    if (index_inputs_add_operand(s, path, label, &d) < 0)
        cli_fail(path, &d);
}

/* -f LIST: its FILE<TAB>LABEL lines. */
static void add_list(struct index_inputs *s, const char *list)
{
    struct diag d = {0, ""};
    struct input in;
    cli_input_open(&in, list);
    if (index_inputs_read_list(s, &in, &d) < 0)
        cli_fail(cli_input_name(list), &d);
    input_close(&in);
}

/* The checks of a whole command line (o->show: one INDEX, nothing else;
 * standard input read at most once). */
static void check_options(const struct options *o, int list_stdin)
{
    const struct index_inputs *s = &o->inputs;
    const char *mode = o->show == OPT_LIST ? "list" : "info";
    if (o->show && (o->out_path || o->append || o->replace || o->gzip || o->windows ||
                    o->sim >= 0 || o->kind >= 0 || s->nlabels || o->nblocks || o->learn ||
                    o->pipeline || o->float32))
        cli_usage_error("--%s takes one INDEX and no other option.", mode);
    if (o->show && s->n != 1)
        cli_usage_error("--%s takes exactly one INDEX.", mode);
    if (o->show)
        return;
    if (!o->out_path)
        cli_usage_error("No output given; name the index to write with -o INDEX.");
    if (strcmp(o->out_path, "-") == 0)
        cli_usage_error("The index must be a file (-o INDEX), not standard output.");
    if (s->n == 0)
        cli_usage_error("No input files; give vector files or indexes to build from.");
    int n = list_stdin;
    for (size_t i = 0; i < s->n; i++)
        n += strcmp(s->v[i].path, "-") == 0;
    if (n > 1)
        cli_usage_error("Standard input can be read only once; give '-' once, as an index or "
                        "as the list of -f.");
    if (o->nblocks && ((o->sim >= 0 && o->sim != INDEX_SIM_ZCOS) || o->kind == INDEX_KIND_AXES))
        cli_usage_error("--blocks takes summary rows compared by zcos: not %s.",
                        o->sim >= 0 && o->sim != INDEX_SIM_ZCOS ? "another similarity"
                                                                 : "--kind axes");
    if (o->learn && ((o->sim >= 0 && o->sim != INDEX_SIM_ZCOS) || o->kind == INDEX_KIND_AXES))
        cli_usage_error("--learn learns from zcos's embedding of summary rows: not %s%s.",
                        o->kind == INDEX_KIND_AXES ? "--kind axes" : "-s ",
                        o->kind == INDEX_KIND_AXES ? "" : index_sim_name(o->sim));
    if ((o->lo.pca_dims || o->lo.shrink > 0) && !o->learn)
        cli_usage_error("--learn-dims and --learn-shrink set how --learn learns; give --learn.");
    if (o->sim == INDEX_SIM_ZCOS && o->kind == INDEX_KIND_AXES)
        cli_usage_error("-s zcos compares summary rows by their signed, standardised values; "
                        "principal axes have no meaningful sign, so --kind axes takes first, "
                        "kwas or eros.");
}

/* Fill o from the command line; usage errors exit 2. */
static void parse_command_line(int argc, char **argv, struct options *o)
{
    static const struct option longopts[] = {
        {"output", required_argument, NULL, 'o'},
        {"label", required_argument, NULL, 'l'},
        {"files", required_argument, NULL, 'f'},
        {"append", no_argument, NULL, 'a'},
        {"replace", no_argument, NULL, OPT_REPLACE},
        {"sim", required_argument, NULL, 's'},
        {"kind", required_argument, NULL, 'k'},
        {"gzip", no_argument, NULL, 'z'},
        {"windows", no_argument, NULL, 'W'},
        {"blocks", required_argument, NULL, 'b'},
        {"learn", no_argument, NULL, OPT_LEARN},
        {"learn-dims", required_argument, NULL, OPT_LEARN_DIMS},
        {"learn-shrink", required_argument, NULL, OPT_LEARN_SHRINK},
        {"pipeline", required_argument, NULL, OPT_PIPELINE},
        {"float32", no_argument, NULL, OPT_FLOAT32},
        {"list", no_argument, NULL, OPT_LIST},
        {"info", no_argument, NULL, OPT_INFO},
        CLI_COMMON_LONGOPTS,
        {NULL, 0, NULL, 0},
    };
    const char *label = DEFAULT_LABEL;
    struct diag d = {0, ""};
    int list_stdin = 0, c;
    *o = (struct options){ .sim = -1, .kind = -1 };
    /* A leading '-' keeps operands in place among the options, so that
     * -l applies to the files after it. */
    while ((c = getopt_long(argc, argv, "-o:l:f:as:k:b:zWh", longopts, NULL)) != -1) {
        switch (c) {
        case 1:
            add_operand(&o->inputs, optarg, label);
            break;
        case 'o':
            o->out_path = optarg;
            break;
        case 'l':
            if (!*optarg)
                cli_usage_error("The label given to -l is empty.");
            label = optarg;
            break;
        case 'f':
            list_stdin += strcmp(optarg, "-") == 0;
            add_list(&o->inputs, optarg);
            break;
        case 'a':
            o->append = 1;
            break;
        case OPT_REPLACE:
            o->replace = 1;
            break;
        case 's':
            o->sim_arg = optarg;
            o->sim = cli_parse_sim(optarg);
            break;
        case 'k':
            if ((o->kind = index_kind_parse(optarg)) < 0)
                cli_usage_error("Unknown kind '%s' for --kind; use axes or summary.", optarg);
            break;
        case 'z':
            o->gzip = 1;
            break;
        case 'b':
            if (index_parse_weights(optarg, o->weights, &o->nblocks, &d) < 0)
                cli_usage_error("%s", d.msg);
            break;
        case OPT_LEARN:
            o->learn = 1;
            break;
        case OPT_LEARN_DIMS:
            o->lo.pca_dims = (uint32_t)cli_parse_long("--learn-dims", optarg, 1, 65536);
            break;
        case OPT_LEARN_SHRINK:
            o->lo.shrink = cli_parse_double("--learn-shrink", optarg, 0, 1);
            if (o->lo.shrink == 0)
                cli_usage_error("--learn-shrink must be above 0, not '%s'.", optarg);
            break;
        case 'W':
            o->windows = 1;
            break;
        case OPT_PIPELINE:
            if (index_check_pipeline(optarg, strlen(optarg), &d) < 0)
                cli_usage_error("--pipeline: %s", d.msg);
            o->pipeline = optarg;
            break;
        case OPT_FLOAT32:
            o->float32 = 1;
            break;
        case OPT_LIST:
        case OPT_INFO:
            if (o->show && o->show != c)
                cli_usage_error("Give --list or --info, not both.");
            o->show = c;
            break;
        CLI_COMMON_CASES(usage);
        }
    }
    /* --learn learns from zcos's embedding of summary rows: like --blocks,
     * it implies -s zcos. */
    if (o->learn && !o->show && o->sim < 0 && o->kind != INDEX_KIND_AXES)
        o->sim = INDEX_SIM_ZCOS;
    check_options(o, list_stdin);
}

/* --list: name, label and shares (or '-') of every entry, as TSV. */
static void print_list(FILE *fp, const struct index *ix)
{
    for (uint64_t i = 0; i < ix->count; i++) {
        fprintf(fp, "%s\t%s\t", index_name(ix, i), index_label(ix, i));
        if (!ix->has_shares)
            fputs("-", fp);
        for (uint32_t j = 0; ix->has_shares && j < ix->axes; j++)
            fprintf(fp, "%s%.6g", j ? "," : "", ix->shares[i * ix->axes + j]);
        fputc('\n', fp);
    }
}

/* --info: counts, sizes, similarity, kind and, when some entries are
 * windows (NAME@START-END), how many and of how many takes; where names
 * the index in messages. */
static void print_info(FILE *fp, const struct index *ix, const char *where)
{
    struct window_table t;
    uint64_t windows = 0;
    fprintf(fp, "entries\t%llu\naxes\t%u\ndim\t%u\nsim\t%s\nshares\t%s\ncompressed\t%s\n"
            "kind\t%s%s\nstorage\t%s\n",
            (unsigned long long)ix->count, ix->axes, ix->dim, index_sim_name(ix->sim),
            ix->has_shares ? "yes" : "no", ix->compressed ? "yes" : "no",
            index_kind_name(ix->kind), ix->kind_recorded ? "" : " (not recorded: format 1)",
            ix->float32 ? "float32" : "float64");
    if (ix->pipeline[0])
        fprintf(fp, "pipeline\t%s\n", ix->pipeline);
    if (ix->learned)
        fprintf(fp, "learned\t%u axes from %u labels (outlier limit %.6g)\n", ix->learn.out_dim,
                ix->learn.classes, ix->learn.outlier_limit);
    if (ix->is_shard)
        fprintf(fp, "shard\t%u of %u: entries %llu to %llu of %llu\n", ix->shard.shard,
                ix->shard.shards, (unsigned long long)ix->shard.first + 1,
                (unsigned long long)(ix->shard.first + ix->count),
                (unsigned long long)ix->shard.total);
    if (ix->layout.nblocks > 1) {
        char lay[512];
        fprintf(fp, "blocks\t%s\n", index_layout_format(&ix->layout, 1, lay, sizeof lay));
    }
    cli_index_windows(&t, ix, where);
    for (uint64_t i = 0; i < ix->count; i++)
        windows += t.take[i] >= 0;
    if (windows)
        fprintf(fp, "windows\t%llu\ntakes\t%zu\n", (unsigned long long)windows, t.ntakes);
    window_table_free(&t);
}

/* --list and --info: print what the index at path holds. */
static void show(const char *path, int list)
{
    struct index ix;
    cli_index_open(&ix, path, CLI_INDEX_NARROW);
    if (list)
        print_list(stdout, &ix);
    else
        print_info(stdout, &ix, cli_input_name(path));
    index_close(&ix);
    if (fflush(stdout) != 0 || ferror(stdout))
        cli_die(NULL, 0, "Cannot write to standard output: %s.", strerror(errno));
}

/* Read every input into a build and write the index to o->out_path. */
static void build(const struct options *o)
{
    struct index_build bd;
    struct diag d = {0, ""};
    struct output out;
    if (index_build_init(&bd, o->sim, o->kind, o->sim_arg, o->replace, o->windows, &d) < 0 ||
        (o->nblocks && index_build_set_blocks(&bd, o->weights, o->nblocks, &d) < 0) ||
        (o->pipeline && index_build_set_pipeline(&bd, o->pipeline, &d) < 0))
        cli_fail(NULL, &d);
    if (o->float32)
        index_builder_set_float32(bd.b);
    /* The temporary file exists from here on; any failure removes it. */
    cli_output_open(&out, o->out_path);
    if (o->append && index_build_append(&bd, o->out_path, &d) < 0)
        cli_fail(bd.where, &d);
    for (size_t i = 0; i < o->inputs.n; i++)
        if (index_build_add(&bd, &o->inputs.v[i], &d) < 0)
            cli_fail(bd.where, &d);
    if (index_build_finish(&bd, &d) < 0)
        cli_fail(bd.where, &d);
    if (o->learn && index_learn(bd.b, &o->lo, &d) < 0)
        cli_fail(o->out_path, &d);
    if (index_builder_write(bd.b, out.fp, o->gzip, &d) < 0)
        cli_fail(o->out_path, &d);
    cli_output_commit(&out, o->out_path);
    index_build_free(&bd);
}

/* Options, then a build or a look at one index. */
int main(int argc, char **argv)
{
    struct options o;
    cli_init(argc, argv);
    parse_command_line(argc, argv, &o);
    if (o.show)
        show(o.inputs.v[0].path, o.show == OPT_LIST);
    else
        build(&o);
    index_inputs_free(&o.inputs);
    return 0;
}
