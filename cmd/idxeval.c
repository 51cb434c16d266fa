/* idxeval - precision, recall, F1, precision at K, mAP and hubness of a
 * labelled index: leave-one-out, or with held-out queries (--queries).
 *
 * Prints a summary (per class the best-F1 epsilon, then the hubness line)
 * or, with --sweep, the whole epsilon sweep as TSV sections.  The
 * algorithm is in lib/eval.c.
 */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include "cli.h"
#include "eval.h"
#include "index.h"
#include "io.h"
#include "query.h"

#define DEFAULT_SWEEP "0:1:0.005"

#define DEFAULT_AT_K 5

enum { OPT_SIM = 256, OPT_MIN_CLASS, OPT_SWEEP, OPT_VERSION };

/* Print the help text (status 0) or the short hint (otherwise), then exit. */
static void usage(int status)
{
    if (status != 0) {
        cli_try_help();
        exit(status);
    }
    printf("Usage: %s [OPTION]... [INDEX]\n"
           "Retrieval quality of a labelled index (standard input when INDEX is absent\n"
           "or '-').  Leave-one-out: every entry queries all the others.  With\n"
           "--queries, the entries of a second labelled index query INDEX instead.\n"
           "Relevant answers are the entries with the query's label.\n"
           "\n"
           "  -q, --queries=QIDX    held out: the entries of the index QIDX (built by\n"
           "                        idxbuild from the same pipeline) are the queries\n"
           "  -e, --epsilon=SWEEP   FROM:TO:STEP or a comma list of epsilons in [0, 1]\n"
           "                        (default %s); an entry is retrieved when\n"
           "                        1 - similarity <= epsilon\n"
           "  -k, --at=K            precision at rank K (default %d)\n"
           "      --sweep           print the whole epsilon sweep, not the summary\n"
           "      --sim=NAME        similarity: first, kwas, eros or zcos (default:\n"
           "                        the one the index records)\n"
           "      --min-class=N     evaluate only labels with at least N entries in\n"
           "                        INDEX (default 2; the others still compete as answers)\n"
           "  -o, --output=FILE     write to FILE instead of standard output\n"
           "  -h, --help            display this help and exit\n"
           "      --version         output version information and exit\n"
           "\n"
           "Output (TSV): per class its best-F1 epsilon with precision, recall and F1,\n"
           "precision at K and mAP; 'macro' and 'all' rows; then the hubness line: the\n"
           "entry that is the top hit of the most queries and their share.  With\n"
           "--sweep: 'sweep', 'best' and 'map' sections, then the hubness line.\n"
           "Entries labelled '-' never query.  A progress line goes to a terminal's\n"
           "standard error when the work takes long.  See idxeval(1).\n",
           cli_program, DEFAULT_SWEEP, DEFAULT_AT_K);
    exit(0);
}

/* The progress line: shown on a terminal's standard error once the work
 * has run for a second, redrawn at most four times a second, erased at
 * the end (done == total). */
struct progress {
    struct timespec start, last;
    int shown;
};

/* Seconds from a to b. */
static double seconds(const struct timespec *a, const struct timespec *b)
{
    return (double)(b->tv_sec - a->tv_sec) + (double)(b->tv_nsec - a->tv_nsec) * 1e-9;
}

/* eval_opts.progress for a terminal. */
static void show_progress(void *arg, uint64_t done, uint64_t total)
{
    struct progress *p = arg;
    struct timespec now;
    clock_gettime(CLOCK_MONOTONIC, &now);
    if (done >= total) {
        if (p->shown)
            fprintf(stderr, "\r%*s\r", 60, "");
        p->shown = 0;
        return;
    }
    if (seconds(&p->start, &now) < 1.0 || (p->shown && seconds(&p->last, &now) < 0.25))
        return;
    p->last = now;
    p->shown = 1;
    fprintf(stderr, "\r%s: %3.0f%% done", cli_program, 100.0 * (double)done / (double)total);
}

/* Open the index at path (NULL: standard input) or exit with its error. */
static void open_index(struct index *ix, void **buf, const char *path)
{
    struct diag d = {0, ""};
    if (query_open_index(ix, path, buf, &d) < 0)
        cli_fail(cli_input_name(path), &d);
}

/* Options, index, evaluation, output. */
int main(int argc, char **argv)
{
    static const struct option longopts[] = {
        {"epsilon", required_argument, NULL, 'e'},
        {"queries", required_argument, NULL, 'q'},
        {"at", required_argument, NULL, 'k'},
        {"sweep", no_argument, NULL, OPT_SWEEP},
        {"sim", required_argument, NULL, OPT_SIM},
        {"min-class", required_argument, NULL, OPT_MIN_CLASS},
        {"output", required_argument, NULL, 'o'},
        {"help", no_argument, NULL, 'h'},
        {"version", no_argument, NULL, OPT_VERSION},
        {NULL, 0, NULL, 0},
    };
    const char *sweep = DEFAULT_SWEEP, *outpath = NULL, *qpath = NULL;
    long min_class = 2, at_k = DEFAULT_AT_K;
    int sim = -1, full = 0, c;
    struct diag d = {0, ""};

    cli_init(argc, argv);
    while ((c = getopt_long(argc, argv, "e:q:k:o:h", longopts, NULL)) != -1) {
        switch (c) {
        case 'e':
            sweep = optarg;
            break;
        case OPT_SIM:
            sim = index_sim_parse(optarg);
            if (sim < 0)
                cli_usage_error("--sim takes first, kwas, eros or zcos, not '%s'.", optarg);
            break;
        case 'q':
            qpath = optarg;
            break;
        case 'k':
            at_k = cli_parse_long("-k", optarg, 1, 2147483647L);
            break;
        case OPT_SWEEP:
            full = 1;
            break;
        case OPT_MIN_CLASS:
            min_class = cli_parse_long("--min-class", optarg, 2, 2147483647L);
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
    if (argc - optind > 1)
        cli_usage_error("extra operand '%s'.", argv[optind + 1]);
    double *eps;
    size_t neps;
    if (eval_parse_eps(sweep, &eps, &neps, &d) < 0)
        cli_usage_error("%s", d.msg);

    const char *ixpath = optind < argc ? argv[optind] : NULL;
    if (qpath && strcmp(qpath, "-") == 0 && (!ixpath || strcmp(ixpath, "-") == 0))
        cli_usage_error("INDEX and QUERIES cannot both be standard input.");
    struct index ix, qix;
    void *ixbuf, *qbuf = NULL;
    open_index(&ix, &ixbuf, ixpath);
    if (qpath)
        open_index(&qix, &qbuf, qpath);
    struct progress prog = {{0, 0}, {0, 0}, 0};
    clock_gettime(CLOCK_MONOTONIC, &prog.start);
    struct eval_opts o = {sim >= 0 ? (enum index_sim)sim : ix.sim, eps, neps,
                          (uint64_t)min_class, (uint64_t)at_k,
                          isatty(STDERR_FILENO) ? show_progress : NULL, &prog};
    struct eval_result r;
    int rc = qpath ? eval_run_held_out(&ix, &qix, &o, &r, &d) : eval_run(&ix, NULL, &o, &r, &d);
    show_progress(&prog, 1, 1);
    if (rc < 0)
        cli_fail(cli_input_name(ixpath), &d);

    struct output out;
    if (output_open(&out, outpath, &d) < 0)
        cli_fail(outpath, &d);
    if (full)
        eval_write_sweep(out.fp, &r, &ix);
    else
        eval_write_summary(out.fp, &r, &ix);
    if (output_commit(&out, &d) < 0)
        cli_fail(outpath ? outpath : "(standard output)", &d);
    eval_result_free(&r);
    if (qpath) {
        index_close(&qix);
        free(qbuf);
    }
    index_close(&ix);
    free(ixbuf);
    free(eps);
    return 0;
}
