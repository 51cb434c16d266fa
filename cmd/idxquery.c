/* idxquery - rank the entries of a motion index against query vectors.
 *
 * Reads an index and a stream of query matrices (.npy), scans the index's
 * vector block once per query and prints the matches, best first, as TSV:
 * query rank name label cos angle_deg.  The algorithm is in lib/query.c.
 */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"
#include "index.h"
#include "io.h"
#include "query.h"
#include "window.h"

#define DEFAULT_EPS 0.05
/* zcos values are correlations: its default is the best-F1 epsilon of the
 * recommended pipeline on the CMU development set (idxquery(1), NOTES). */
#define DEFAULT_EPS_ZCOS 0.7

enum { OPT_SIM = 256, OPT_SUPPRESS, OPT_VERSION };

/* Print the help text (status 0) or the short hint (otherwise), then exit. */
static void usage(int status)
{
    if (status != 0) {
        cli_try_help();
        exit(status);
    }
    printf("Usage: %s [OPTION]... INDEX [QUERY]\n"
           "Rank the entries of INDEX against the query vectors in QUERY (.npy, plain\n"
           "or gzip; standard input when QUERY is absent or '-').\n"
           "\n"
           "  -e, --epsilon=EPS   match when 1 - similarity <= EPS (default %g; %g\n"
           "                      with zcos)\n"
           "  -a, --angle=DEG     match when the angle acos(similarity) <= DEG degrees\n"
           "  -k, --top=K         keep the K best: alone, whatever epsilon; with -e or -a,\n"
           "                      the K best of the matches\n"
           "      --suppress      keep only the best window of each run of overlapping\n"
           "                      window entries (NAME@START-END) of the same take;\n"
           "                      -k then counts the windows kept\n"
           "  -H, --header        print a header line first\n"
           "      --sim=NAME      similarity: first, kwas, eros or zcos (default: the\n"
           "                      one the index records)\n"
           "  -o, --output=FILE   write to FILE instead of standard output\n"
           "  -h, --help          display this help and exit\n"
           "      --version       output version information and exit\n"
           "\n"
           "Output, tab-separated, best first: query rank name label cos angle_deg.\n"
           "With an index of one axis per entry every row of a query matrix is a query;\n"
           "otherwise each matrix (optionally followed by its 1 x k variance shares) is\n"
           "one query.  See idxquery(1).\n",
           cli_program, DEFAULT_EPS, DEFAULT_EPS_ZCOS);
    exit(0);
}

/* 1 when an operand names standard input (absent or "-"). */
static int is_stdin(const char *operand)
{
    return !operand || strcmp(operand, "-") == 0;
}

/* The name of entry i of the index ctx, for window_table_init. */
static const char *ix_name(const void *ctx, uint64_t i)
{
    return index_name(ctx, i);
}

/* Options, index, queries, scan, output. */
int main(int argc, char **argv)
{
    static const struct option longopts[] = {
        {"epsilon", required_argument, NULL, 'e'},
        {"angle", required_argument, NULL, 'a'},
        {"top", required_argument, NULL, 'k'},
        {"header", no_argument, NULL, 'H'},
        {"suppress", no_argument, NULL, OPT_SUPPRESS},
        {"sim", required_argument, NULL, OPT_SIM},
        {"output", required_argument, NULL, 'o'},
        {"help", no_argument, NULL, 'h'},
        {"version", no_argument, NULL, OPT_VERSION},
        {NULL, 0, NULL, 0},
    };
    struct query_opts qo = {1, 0, DEFAULT_EPS, 0, 0};
    const char *outpath = NULL;
    int header = 0, suppress = 0, have_eps = 0, have_angle = 0, sim = -1, c;

    cli_init(argc, argv);
    while ((c = getopt_long(argc, argv, "e:a:k:Ho:h", longopts, NULL)) != -1) {
        switch (c) {
        case 'e':
            qo.eps = cli_parse_double("-e", optarg, 0.0, 1.0);
            have_eps = 1;
            break;
        case 'a':
            qo.angle_deg = cli_parse_double("-a", optarg, 0.0, 90.0);
            have_angle = 1;
            break;
        case 'k':
            qo.top_k = (uint64_t)cli_parse_long("-k", optarg, 1, 2147483647L);
            break;
        case 'H':
            header = 1;
            break;
        case OPT_SUPPRESS:
            suppress = 1;
            break;
        case OPT_SIM:
            sim = index_sim_parse(optarg);
            if (sim < 0)
                cli_usage_error("--sim takes first, kwas, eros or zcos, not '%s'.", optarg);
            break;
        case 'o':
            outpath = optarg;
            break;
        case 'h':
            usage(0);
            break;
        case OPT_VERSION:
            cli_version();
        default:
            usage(EXIT_USAGE);
        }
    }
    if (have_eps && have_angle)
        cli_usage_error("-e and -a both set a match limit; give one of them.");
    qo.by_angle = have_angle;
    qo.threshold = have_eps || have_angle || !qo.top_k;
    /* Suppression needs the whole ranking before the K best are taken. */
    uint64_t keep = qo.top_k;
    if (suppress)
        qo.top_k = 0;
    if (optind >= argc)
        cli_usage_error("missing INDEX operand.");
    if (argc - optind > 2)
        cli_usage_error("extra operand '%s'.", argv[optind + 2]);
    const char *ixpath = argv[optind];
    const char *qpath = argc - optind == 2 ? argv[optind + 1] : NULL;
    if (is_stdin(ixpath) && is_stdin(qpath))
        cli_usage_error("INDEX and QUERY cannot both be standard input.");

    struct diag d = {0, ""};
    struct index ix;
    void *ixbuf;
    if (query_open_index(&ix, ixpath, &ixbuf, &d) < 0)
        cli_fail(cli_input_name(ixpath), &d);
    enum index_sim s = sim >= 0 ? (enum index_sim)sim : ix.sim;
    if (!have_eps && s == INDEX_SIM_ZCOS)
        qo.eps = DEFAULT_EPS_ZCOS;
    struct query_sim qs;
    if (query_sim_init(&qs, &ix, s, &d) < 0)
        cli_fail(cli_input_name(ixpath), &d);

    struct input in;
    struct query_list ql;
    const char *qname = cli_input_name(qpath);
    if (input_open(&in, qpath, &d) < 0)
        cli_fail(qname, &d);
    if (query_list_read(&ql, &in, ix.dim, ix.axes, qs.k, &d) < 0)
        cli_fail(qname, &d);
    input_close(&in);

    struct output out;
    if (output_open(&out, outpath, &d) < 0)
        cli_fail(outpath, &d);
    if (header)
        fputs("query\trank\tname\tlabel\tcos\tangle_deg\n", out.fp);
    struct query_result r = {NULL, 0, 0};
    struct window_table wt = {0, NULL, NULL, NULL, 0};
    if (suppress && window_table_init(&wt, ix.count, ix_name, &ix, &d) < 0)
        cli_fail(NULL, &d);
    for (size_t i = 0; i < ql.count; i++) {
        if (query_scan(&qs, &ix, &ql.q[i], &qo, &r, &d) < 0)
            cli_fail(NULL, &d);
        if (suppress && window_suppress(&wt, r.m, &r.count, (size_t)keep, &d) < 0)
            cli_fail(NULL, &d);
        for (size_t j = 0; j < r.count; j++)
            fprintf(out.fp, "%zu\t%zu\t%s\t%s\t%.6f\t%.3f\n", i + 1, j + 1,
                    index_name(&ix, r.m[j].entry), index_label(&ix, r.m[j].entry), r.m[j].sim,
                    query_angle_deg(r.m[j].sim));
    }
    if (output_commit(&out, &d) < 0)
        cli_fail(outpath ? outpath : "(standard output)", &d);
    query_result_free(&r);
    window_table_free(&wt);
    query_list_free(&ql);
    query_sim_free(&qs);
    index_close(&ix);
    free(ixbuf);
    return 0;
}
