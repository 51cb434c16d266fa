/* idxeval - precision, recall, F1, precision at K, mAP and hubness of a
 * labelled index: leave-one-out, or with held-out queries (--queries).
 *
 * Prints a summary (per class the best-F1 epsilon, then the hubness line)
 * or, with --sweep, the whole epsilon sweep as TSV sections.  The
 * algorithm is in lib/index/eval.c.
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

#define DEFAULT_SWEEP "0:1:0.005"

#define DEFAULT_AT_K 5

enum { OPT_MIN_CLASS = 256 };

/* Everything the command line says. */
struct options {
    const char *in_path, *out_path, *queries_path;
    double *eps;                /* the epsilons of --epsilon (malloc'ed) */
    size_t neps;
    long min_class, at_k;
    int sim;                    /* -1: the one the index records */
    int sweep;                  /* --sweep: the whole sweep, not the summary */
};

/* Print the help text (status 0) or the short hint (otherwise), then exit. */
static void usage(int status)
{
    cli_usage(status,
        "Usage: %s [OPTION]... [INDEX]\n"
        "Retrieval quality of a labelled index (standard input when INDEX is absent\n"
        "or '-').  Leave-one-out: every entry queries all the others.  With\n"
        "--queries, the entries of a second labelled index query INDEX instead.\n"
        "Relevant answers are the entries with the query's label.\n"
        "\n"
        "  -q, --queries=QIDX    held out: the entries of the index QIDX (built by\n"
        "                        idxbuild from the same pipeline; '-': standard\n"
        "                        input) are the queries\n"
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
        CLI_COMMON_HELP("         ")
        "\n"
        "Output (TSV): per class its best-F1 epsilon with precision, recall and F1,\n"
        "precision at K and mAP; 'macro' and 'all' rows; then the hubness line: the\n"
        "entry that is the top hit of the most queries and their share.  With\n"
        "--sweep: 'sweep', 'best' and 'map' sections, then the hubness line.\n"
        "Entries labelled '-' never query.  A progress line goes to a terminal's\n"
        "standard error when the work takes long.  See idxeval(1).\n"
        "\n"
        CLI_EXIT_STATUS_HELP,
        cli_program, DEFAULT_SWEEP, DEFAULT_AT_K);
}

/* Fill o from the command line; usage errors exit 2. */
static void parse_command_line(int argc, char **argv, struct options *o)
{
    const struct option longopts[] = {      /* --sweep sets o->sweep itself */
        {"epsilon", required_argument, NULL, 'e'},
        {"queries", required_argument, NULL, 'q'},
        {"at", required_argument, NULL, 'k'},
        {"sweep", no_argument, &o->sweep, 1},
        CLI_SIM_LONGOPT,
        {"min-class", required_argument, NULL, OPT_MIN_CLASS},
        CLI_FILTER_LONGOPTS,
        {NULL, 0, NULL, 0},
    };
    const char *sweep = DEFAULT_SWEEP;
    struct diag d = {0, ""};
    int c;
    *o = (struct options){ .min_class = 2, .at_k = DEFAULT_AT_K, .sim = -1 };
    while ((c = getopt_long(argc, argv, "e:q:k:o:h", longopts, NULL)) != -1) {
        switch (c) {
        case 'e':
            sweep = optarg;
            break;
        CLI_SIM_CASE(o->sim);
        case 'q':
            o->queries_path = optarg;
            break;
        case 'k':
            o->at_k = cli_parse_long("-k", optarg, 1, 2147483647L);
            break;
        case OPT_MIN_CLASS:
            o->min_class = cli_parse_long("--min-class", optarg, 2, 2147483647L);
            break;
        CLI_FILTER_CASES(usage, o->out_path);
        }
    }
    if (argc - optind > 1)
        cli_usage_error("Too many operands: '%s'; give at most one INDEX.", argv[optind + 1]);
    o->in_path = optind < argc ? argv[optind] : NULL;
    if (eval_parse_eps(sweep, &o->eps, &o->neps, &d) < 0)
        cli_usage_error("%s", d.msg);
    if (o->queries_path && strcmp(o->queries_path, "-") == 0 &&
        (!o->in_path || strcmp(o->in_path, "-") == 0))
        cli_usage_error("INDEX and QUERIES cannot both be standard input.");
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

/* Evaluate ix (leave-one-out, or against the queries qix when not NULL)
 * into r, with the progress line on a terminal; exit with the error. */
static void evaluate(const struct options *o, const struct index *ix, const struct index *qix,
                     struct eval_result *r)
{
    struct diag d = {0, ""};
    struct progress prog = {{0, 0}, {0, 0}, 0};
    clock_gettime(CLOCK_MONOTONIC, &prog.start);
    struct eval_opts eo = {o->sim >= 0 ? (enum index_sim)o->sim : ix->sim,
                           ix->learned && o->sim < 0, o->eps, o->neps,
                           (uint64_t)o->min_class, (uint64_t)o->at_k,
                           isatty(STDERR_FILENO) ? show_progress : NULL, &prog};
    int rc = qix ? eval_run_held_out(ix, qix, &eo, r, &d) : eval_run(ix, NULL, &eo, r, &d);
    show_progress(&prog, 1, 1);
    if (rc < 0)
        cli_fail(cli_input_name(o->in_path), &d);
}

/* Options, index, evaluation, output. */
int main(int argc, char **argv)
{
    struct options o;
    struct index ix, qix;
    struct eval_result r;
    struct output out;

    cli_init(argc, argv);
    parse_command_line(argc, argv, &o);
    cli_index_open(&ix, o.in_path, CLI_INDEX_WIDE);
    if (o.queries_path)
        cli_index_open(&qix, o.queries_path, CLI_INDEX_WIDE);
    evaluate(&o, &ix, o.queries_path ? &qix : NULL, &r);
    cli_output_open(&out, o.out_path);
    (o.sweep ? eval_write_sweep : eval_write_summary)(out.fp, &r, &ix);
    cli_output_commit(&out, cli_output_name(o.out_path));
    eval_result_free(&r);
    if (o.queries_path)
        index_close(&qix);
    index_close(&ix);
    free(o.eps);
    return 0;
}
