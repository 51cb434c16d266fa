/* pcavec - the first principal axes of a matrix's rows: one index vector
 * per .npy matrix of the input stream (one motion each), in order. */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"
#include "dirhist.h"
#include "io.h"
#include "npy.h"
#include "pca.h"
#include "stats.h"

#define MAX_AXES 100000
#define MAX_BINS 4096
#define DEFAULT_BINS 64
#define DEFAULT_KAPPA 25.0

/* What --summary can list; each block is written in the order given. */
enum block { B_AXES, B_MEAN, B_STD, B_DRMS, B_DIRHIST, NBLOCKS };
static const char *const block_names[NBLOCKS] = {"axes", "mean", "std", "drms", "dirhist"};

/* Everything the command line says. */
struct options {
    const char *in_path, *out_path;
    size_t k, nblocks;
    enum block order[NBLOCKS];  /* --summary, nblocks of them */
    double frame_time;          /* --frame-time: drms is per second, not per row */
    size_t bins;                /* --bins: dirhist's lattice points (0: not given) */
    double kappa;               /* --kappa: dirhist's concentration (0: not given) */
    int want_axes, want_drms, want_dirhist, shares, verbose;
};

/* Parse --summary's comma list of block names into order[] (returns the
 * count); an unknown name, an empty item or a repeat is a usage error. */
static size_t parse_summary(const char *arg, enum block *order)
{
    size_t n = 0;
    int seen[NBLOCKS] = {0};
    const char *p = arg;
    for (;;) {
        size_t len = strcspn(p, ",");
        int b = -1;
        for (int i = 0; i < NBLOCKS; i++)
            if (strlen(block_names[i]) == len && strncmp(p, block_names[i], len) == 0)
                b = i;
        if (b < 0)
            cli_usage_error("--summary takes a comma list of axes, mean, std and drms, or "
                            "dirhist alone, not '%s'.", arg);
        if (seen[b])
            cli_usage_error("--summary lists '%s' twice in '%s'.", block_names[b], arg);
        seen[b] = 1;
        order[n++] = (enum block)b;
        if (!p[len])
            return n;
        p += len + 1;
    }
}

/* Full help on stdout for --help (status 0), the hint otherwise. */
static void usage(int status)
{
    cli_usage(status,
        "Usage: %s [OPTION]... [FILE]\n"
        "Centre the rows of the r x n .npy matrix FILE (standard input when FILE\n"
        "is absent or '-'; gzip read transparently), and write its first K\n"
        "principal axes (right singular vectors, unit length, largest variance\n"
        "first, largest-magnitude component positive) as a K x n .npy matrix;\n"
        "with --summary, other summaries of the rows instead of or beside them.\n"
        "A stream of several matrices is a stream of motions: one result each,\n"
        "written in order.\n"
        "\n"
        "  -k, --axes=K        write K axes (default 1); K may not exceed the\n"
        "                      number of directions the input varies along\n"
        "  -s, --shares        append a second array to the output: the 1 x K\n"
        "                      matrix of the axes' shares of the variance (only\n"
        "                      with the default --summary=axes)\n"
        "      --summary=LIST  rows to write, a comma list in output order of:\n"
        "                      axes (the K principal axes; the default), mean\n"
        "                      (the 1 x n column means), std (the 1 x n\n"
        "                      column standard deviations, divisor r) and drms\n"
        "                      (the root mean squares of the differences\n"
        "                      between successive rows: how fast each column\n"
        "                      changes); or dirhist alone (the 1 x n/3*N soft\n"
        "                      histogram of each x y z triple of unit\n"
        "                      directions over N points of the sphere)\n"
        "  -t, --frame-time=S  seconds between rows: drms is divided by S, so it\n"
        "                      is per second (default: per row); only with drms\n"
        "      --bins=N        dirhist's points on the sphere (default 64)\n"
        "      --kappa=K       dirhist's kernel concentration: a direction's\n"
        "                      weight at a point is exp(K (cos - 1)) (default 25)\n"
        "  -v, --verbose       print each axis' share of the variance on stderr\n"
        CLI_FILTER_HELP("   ")
        "\n"
        CLI_EXIT_STATUS_HELP,
        cli_program);
}

enum { OPT_SUMMARY = 256, OPT_BINS, OPT_KAPPA };

/* Fill o from the command line; usage errors exit 2. */
static void parse_command_line(int argc, char **argv, struct options *o)
{
    static const struct option longopts[] = {
        {"axes", required_argument, NULL, 'k'},
        {"shares", no_argument, NULL, 's'},
        {"summary", required_argument, NULL, OPT_SUMMARY},
        {"frame-time", required_argument, NULL, 't'},
        {"bins", required_argument, NULL, OPT_BINS},
        {"kappa", required_argument, NULL, OPT_KAPPA},
        {"verbose", no_argument, NULL, 'v'},
        CLI_FILTER_LONGOPTS,
        {NULL, 0, NULL, 0},
    };
    *o = (struct options){ .k = 1, .nblocks = 1, .order = {B_AXES} };
    int c;
    while ((c = getopt_long(argc, argv, "k:st:vo:h", longopts, NULL)) != -1) {
        switch (c) {
        case 'k':
            o->k = (size_t)cli_parse_long("-k", optarg, 1, MAX_AXES);
            break;
        case 's':
            o->shares = 1;
            break;
        case 't':
            o->frame_time = cli_parse_double("--frame-time", optarg, 1e-9, 3600);
            break;
        case OPT_BINS:
            o->bins = (size_t)cli_parse_long("--bins", optarg, 2, MAX_BINS);
            break;
        case OPT_KAPPA:
            o->kappa = cli_parse_double("--kappa", optarg, 1e-3, 1e4);
            break;
        case OPT_SUMMARY:
            o->nblocks = parse_summary(optarg, o->order);
            break;
        case 'v':
            o->verbose = 1;
            break;
        CLI_FILTER_CASES(usage, o->out_path);
        }
    }
    o->in_path = cli_single_operand(argc, argv, optind);
    for (size_t b = 0; b < o->nblocks; b++) {
        o->want_axes |= o->order[b] == B_AXES;
        o->want_drms |= o->order[b] == B_DRMS;
        o->want_dirhist |= o->order[b] == B_DIRHIST;
    }
    if (o->want_dirhist && o->nblocks != 1)
        cli_usage_error("--summary=dirhist writes a row of another width than the other "
                        "summaries; it must be alone.");
    if ((o->bins || o->kappa > 0) && !o->want_dirhist)
        cli_usage_error("--%s sets dirhist's histogram; it needs --summary=dirhist.",
                        o->bins ? "bins" : "kappa");
    if (!o->bins)
        o->bins = DEFAULT_BINS;
    if (!(o->kappa > 0))
        o->kappa = DEFAULT_KAPPA;
    if (o->frame_time > 0 && !o->want_drms)
        cli_usage_error("--frame-time scales the drms row; it needs drms in --summary.");
    if (o->shares && (o->nblocks != 1 || !o->want_axes))
        cli_usage_error("-s writes the axes' variance shares; it needs --summary=axes alone.");
}

/* Fail unless the summary row src (mean, std or drms of x's columns) has
 * a direction to index: a zero row cannot be normalised.  Only a single
 * row or equal rows give a zero std or drms row. */
static void check_row(const double *src, size_t n, enum block b, const struct matrix *x,
                      const char *name, long index)
{
    int nonzero = 0;
    for (size_t j = 0; j < n; j++)
        nonzero |= src[j] != 0;
    if (nonzero)
        return;
    if (b == B_MEAN)
        cli_die_array(name, index, "Every column mean of the %zu x %zu input is 0; a zero mean "
                      "row has no direction to index.", x->rows, n);
    if (x->rows == 1)
        cli_die_array(name, index, "The input has a single row, so its spread is a zero row, "
                      "which has no direction to index.");
    cli_die_array(name, index, "All %zu rows of the input are equal; their %s is a zero "
                  "row, which has no direction to index.", x->rows,
                  b == B_DRMS ? "change from row to row" : "spread");
}

/* The 1 x n/3*bins direction histogram of x (--summary=dirhist), written
 * to fp. */
static void write_dirhist(const struct options *o, const struct matrix *x, const char *name,
                          long index, FILE *fp)
{
    struct matrix out_m;
    struct diag d = {0, ""};
    if (dirhist_summary(x, o->bins, o->kappa, &out_m, &d) < 0)
        cli_fail_array(name, index, &d);
    npy_write(fp, &out_m);      /* write errors surface at the commit */
    matrix_free(&out_m);
}

/* cli_array_fn: the result for one matrix x (array number index of the
 * stream name): its summary rows in --summary's order, then -s's shares,
 * written to fp. */
static int summarise(void *ctx, struct matrix *x, const char *name, long index, FILE *fp)
{
    const struct options *o = ctx;
    if (o->want_dirhist) {
        write_dirhist(o, x, name, index, fp);
        return 0;
    }
    struct matrix axes = {0, 0, NULL}, out_m;
    struct diag d = {0, ""};
    size_t k = o->k, n = x->cols, rows = 0;
    double *share = cli_malloc(name, k * sizeof *share);
    if (o->want_axes && pca_axes(x, k, &axes, share, NULL, &d) < 0)
        cli_fail_array(name, index, &d);
    for (size_t b = 0; b < o->nblocks; b++)
        rows += o->order[b] == B_AXES ? k : 1;
    if (x->rows == 0 || n == 0)
        cli_die_array(name, index, "The input is a %zu x %zu matrix; a summary needs rows and "
                      "columns.", x->rows, n);
    if (o->want_drms && x->rows < 2)
        cli_die_array(name, index, "The input has a single row; drms, the size of the "
                      "differences between successive rows, needs two or more.");
    if (matrix_alloc(&out_m, rows, n, &d) < 0)
        cli_fail_array(name, index, &d);
    double *mean = cli_malloc(name, n * sizeof *mean), *sd = cli_malloc(name, n * sizeof *sd);
    double *drms = NULL;
    pca_column_stats(x, mean, sd);
    if (o->want_drms) {
        drms = cli_malloc(name, n * sizeof *drms);
        stats_columns_diff_rms(x, drms);
        if (o->frame_time > 0)
            for (size_t j = 0; j < n; j++)
                drms[j] /= o->frame_time;
    }
    size_t row = 0;
    for (size_t b = 0; b < o->nblocks; b++) {
        if (o->order[b] == B_AXES) {
            memcpy(MATRIX_ROW(&out_m, row), axes.data, k * n * sizeof *axes.data);
            row += k;
            continue;
        }
        const double *src = o->order[b] == B_MEAN ? mean : o->order[b] == B_STD ? sd : drms;
        check_row(src, n, o->order[b], x, name, index);
        memcpy(MATRIX_ROW(&out_m, row++), src, n * sizeof *src);
    }
    matrix_free(&axes);
    free(mean);
    free(sd);
    free(drms);
    if (o->verbose && o->want_axes)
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
int main(int argc, char **argv)
{
    struct options o;
    cli_init(argc, argv);
    parse_command_line(argc, argv, &o);
    cli_each_array(o.in_path, o.out_path, summarise, &o);
    return 0;
}
