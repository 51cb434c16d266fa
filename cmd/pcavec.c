/* pcavec - the first principal axes of a matrix's rows: one index vector
 * per .npy matrix of the input stream (one motion each), in order. */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <stdint.h>
#include "cli.h"
#include "npy.h"
#include "pca.h"
#include "summary.h"

#define MAX_AXES 100000

/* Everything the command line says. */
struct options {
    const char *in_path, *out_path;
    size_t k;
    struct summary_spec rows;   /* --summary's rows other than the axes */
    size_t axes_at;             /* how many of them come before the axes; SIZE_MAX: none */
    int shares, verbose;
};

/* Full help on stdout for --help (status 0), the hint otherwise. */
static void usage(int status)
{
    cli_usage(status,
        "Usage: %s [OPTION]... [FILE]\n"
        "Centre the rows of the r x n .npy matrix FILE (standard input when FILE\n"
        "is absent or '-'; gzip read transparently), and write its first K\n"
        "principal axes (right singular vectors, unit length, largest variance\n"
        "first, largest-magnitude component positive) as a K x n .npy matrix.\n"
        "A stream of several matrices is a stream of motions: one result each,\n"
        "written in order.\n"
        "\n"
        "  -k, --axes=K        write K axes (default 1); K may not exceed the\n"
        "                      number of directions the input varies along\n"
        "  -s, --shares        append a second array to the output: the 1 x K\n"
        "                      matrix of the axes' shares of the variance (only\n"
        "                      with the default --summary=axes)\n"
        "      --summary=LIST  deprecated: matstat(1) writes summary rows; a\n"
        "                      comma list in output order of axes (the K\n"
        "                      principal axes; the default) and matstat\n"
        "                      --rows's mean, std, drms, or dirhist alone\n"
        "  -t, --frame-time=S, --bins=N, --kappa=K\n"
        "                      deprecated, with --summary: as matstat's\n"
        "  -v, --verbose       print each axis' share of the variance on stderr\n"
        CLI_FILTER_HELP("   ")
        "\n"
        CLI_EXIT_STATUS_HELP,
        cli_program);
}

enum { OPT_SUMMARY = 256 };

/* Fill o from the command line; usage errors exit 2. */
static void parse_command_line(int argc, char **argv, struct options *o)
{
    static const struct option longopts[] = {
        {"axes", required_argument, NULL, 'k'},
        {"shares", no_argument, NULL, 's'},
        {"summary", required_argument, NULL, OPT_SUMMARY},
        CLI_FRAME_TIME_LONGOPT,
        CLI_SUMMARY_LONGOPTS,
        {"verbose", no_argument, NULL, 'v'},
        CLI_FILTER_LONGOPTS,
        {NULL, 0, NULL, 0},
    };
    *o = (struct options){ .k = 1, .axes_at = 0 };
    struct diag d = {0, ""};
    int c, deprecated = 0;
    while ((c = getopt_long(argc, argv, "k:st:vo:h", longopts, NULL)) != -1) {
        switch (c) {
        case 'k':
            o->k = (size_t)cli_parse_long("-k", optarg, 1, MAX_AXES);
            break;
        case 's':
            o->shares = 1;
            break;
        CLI_FRAME_TIME_CASE(o->rows.frame_time);
        CLI_SUMMARY_CASES(o->rows);
        case OPT_SUMMARY:
            if (summary_parse(optarg, "axes", &o->axes_at, &o->rows, &d) < 0)
                cli_usage_error("--summary%s", d.msg);
            deprecated = 1;
            break;
        case 'v':
            o->verbose = 1;
            break;
        CLI_FILTER_CASES(usage, o->out_path);
        }
    }
    o->in_path = cli_single_operand(argc, argv, optind);
    if (summary_check(&o->rows, "--summary", "--frame-time", &d) < 0)
        cli_usage_error("%s", d.msg);
    if (o->shares && (o->rows.nrows || o->axes_at == SIZE_MAX))
        cli_usage_error("-s writes the axes' variance shares; it needs --summary=axes alone.");
    if (deprecated)
        cli_warn(NULL, 0, "--summary is deprecated: matstat --rows writes the summary rows "
                 "(matstat(1)); pcavec will write principal axes only.");
}

/* cli_array_fn: the result for one matrix x (array number index of the
 * stream name): the axes and --summary's rows in its order, then -s's
 * shares, written to fp. */
static int summarise(void *ctx, struct matrix *x, const char *name, long index, FILE *fp)
{
    const struct options *o = ctx;
    int want_axes = o->axes_at != SIZE_MAX;
    struct matrix axes = {0, 0, NULL}, rows = {0, 0, NULL}, out_m;
    struct diag d = {0, ""};
    size_t k = want_axes ? o->k : 0;
    double *share = cli_malloc(name, o->k * sizeof *share);
    if (want_axes && pca_axes(x, k, &axes, share, NULL, &d) < 0)
        cli_fail_array(name, index, &d);
    if (o->rows.nrows && summary_rows(x, &o->rows, &rows, &d) < 0)
        cli_fail_array(name, index, &d);
    if (!want_axes) {
        out_m = rows;
    } else if (matrix_alloc(&out_m, k + o->rows.nrows, x->cols, &d) < 0) {
        cli_fail_array(name, index, &d);
    } else {
        /* The rows listed before the axes, the axes, the rest. */
        size_t before = o->axes_at * x->cols, n_axes = k * x->cols;
        if (before)
            memcpy(out_m.data, rows.data, before * sizeof *out_m.data);
        memcpy(out_m.data + before, axes.data, n_axes * sizeof *out_m.data);
        if (o->rows.nrows > o->axes_at)
            memcpy(out_m.data + before + n_axes, rows.data + before,
                   (o->rows.nrows - o->axes_at) * x->cols * sizeof *out_m.data);
        matrix_free(&rows);
    }
    matrix_free(&axes);
    if (o->verbose && want_axes)
        for (size_t i = 0; i < k; i++)
            fprintf(stderr, "%s: axis %zu: %.1f%% of the variance\n", cli_program, i + 1,
                    100 * share[i]);
    if (npy_write(fp, &out_m) == 0 && o->shares)
        npy_write_data(fp, 1, k, share);   /* write errors surface at the commit */
    matrix_free(&out_m);
    free(share);
    return 0;
}

/* pcavec's main: options, then one result per array of the input stream. */
CLI_RUN_MAIN(cli_each_array, summarise)
