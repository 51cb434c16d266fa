/* idxquery - rank the entries of a motion index against query vectors.
 *
 * Reads an index and a stream of query matrices (.npy), scans the index's
 * vector block once per query and prints the matches, best first, as TSV:
 * query rank name label cos angle_deg.  The algorithm is in lib/index/query.c.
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

enum { OPT_SUPPRESS = 256, OPT_MERGE_KEY };

/* Everything the command line says. */
struct options {
    const char *in_path, *out_path;     /* INDEX, -o */
    char **queries;                     /* the QUERY operands */
    int nqueries;                       /* 0: standard input */
    struct query_opts qo;
    size_t keep;                        /* --suppress: -k, counted after suppression */
    int header, suppress, have_eps, sim;  /* sim -1: the one the index records */
    int merge_key;                      /* --merge-key */
};

/* Print the help text (status 0) or the short hint (otherwise), then exit. */
static void usage(int status)
{
    cli_usage(status,
        "Usage: %s [OPTION]... INDEX [QUERY]...\n"
        "Rank the entries of INDEX ('-': standard input) against the query vectors\n"
        "in each QUERY file (.npy, plain or gzip; standard input when there is none\n"
        "or for '-').\n"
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
        "      --merge-key     start each line with three columns for merging the\n"
        "                      answers of shards (mocapidx-shards): the query's\n"
        "                      number, the similarity to 17 digits and the entry's\n"
        "                      number in the whole index (idxsplit), after a line\n"
        "                      '#shard K N TOTAL' (0 0 for an index that is no shard)\n"
        "  -o, --output=FILE   write to FILE instead of standard output\n"
        CLI_COMMON_HELP("       ")
        "\n"
        "Output, tab-separated, best first: query rank name label cos angle_deg.\n"
        "A query is named by its file as idxbuild names entries (walk02.vec: walk02),\n"
        "with ':N' after it when the file holds several queries (walk02:2); queries\n"
        "from standard input are numbered 1, 2, ...  With an index of one axis per\n"
        "entry every row of a query's (orthogonal) axes is a query; otherwise each\n"
        "matrix (optionally followed by its 1 x k variance shares) is one query.\n"
        "A query must come from the same pipeline and skeleton as the index: its\n"
        "shape and kind are checked.  See idxquery(1).\n"
        "\n"
        CLI_EXIT_STATUS_HELP,
        cli_program, DEFAULT_EPS, DEFAULT_EPS_ZCOS);
}

/* Fill o from the command line; usage errors exit 2. */
static void parse_command_line(int argc, char **argv, struct options *o)
{
    static const struct option longopts[] = {
        {"epsilon", required_argument, NULL, 'e'},
        {"angle", required_argument, NULL, 'a'},
        {"top", required_argument, NULL, 'k'},
        {"header", no_argument, NULL, 'H'},
        {"suppress", no_argument, NULL, OPT_SUPPRESS},
        CLI_SIM_LONGOPT,
        {"merge-key", no_argument, NULL, OPT_MERGE_KEY},
        CLI_FILTER_LONGOPTS,
        {NULL, 0, NULL, 0},
    };
    int have_angle = 0, c;
    *o = (struct options){ .qo = {1, 0, DEFAULT_EPS, 0, 0}, .sim = -1 };
    while ((c = getopt_long(argc, argv, "e:a:k:Ho:h", longopts, NULL)) != -1) {
        switch (c) {
        case 'e':
            o->qo.eps = cli_parse_double("-e", optarg, 0.0, 1.0);
            o->have_eps = 1;
            break;
        case 'a':
            o->qo.angle_deg = cli_parse_double("-a", optarg, 0.0, 90.0);
            have_angle = 1;
            break;
        case 'k':
            o->qo.top_k = (uint64_t)cli_parse_long("-k", optarg, 1, 2147483647L);
            break;
        case 'H':
            o->header = 1;
            break;
        case OPT_SUPPRESS:
            o->suppress = 1;
            break;
        CLI_SIM_CASE(o->sim);
        case OPT_MERGE_KEY:
            o->merge_key = 1;
            break;
        CLI_FILTER_CASES(usage, o->out_path);
        }
    }
    if (o->have_eps && have_angle)
        cli_usage_error("-e and -a both set a match limit; give one of them.");
    o->qo.by_angle = have_angle;
    o->qo.threshold = o->have_eps || have_angle || !o->qo.top_k;
    /* Suppression needs the whole ranking before the K best are taken. */
    o->keep = (size_t)o->qo.top_k;
    if (o->suppress)
        o->qo.top_k = 0;
    if (optind >= argc)
        cli_usage_error("No INDEX given; name the index to search (or '-').");
    o->in_path = argv[optind];
    o->queries = argv + optind + 1;
    o->nqueries = argc - optind - 1;
    cli_check_query_operands(o->in_path, o->queries, o->nqueries);
}

/* The similarity of the scan: --sim or the index's; zcos's default
 * epsilon when -e was not given.  Statistics computed from the entries
 * (the index opened unchecked) want them checked first. */
static void init_sim(struct query_sim *qs, struct options *o, struct index *ix)
{
    struct diag d = {0, ""};
    enum index_sim s = o->sim >= 0 ? (enum index_sim)o->sim : ix->sim;
    int learned = ix->learned && o->sim < 0;    /* unless --sim says */
    if (!o->have_eps && s == INDEX_SIM_ZCOS)
        o->qo.eps = DEFAULT_EPS_ZCOS;
    if (!learned && query_sim_init_reads_vectors(ix, s) && index_check_vectors(ix, &d) < 0)
        cli_fail(cli_input_name(o->in_path), &d);
    if ((learned ? query_sim_init_learned(qs, ix, &d) : query_sim_init(qs, ix, s, &d)) < 0)
        cli_fail(cli_input_name(o->in_path), &d);
}

/* The queries of one QUERY operand, and the name its queries print as. */
struct qfile {
    struct query_list ql;
    char *stem;                 /* NULL for standard input */
};

/* Read the queries of one file (NULL or "-": standard input); every file
 * is read before anything is printed, so a bad file leaves no output. */
static void read_queries(struct qfile *f, const struct index *ix, const struct query_sim *qs,
                         const char *qpath)
{
    cli_queries_read(&f->ql, ix, qs->k, qpath);
    f->stem = cli_query_stem(qpath);
}

/* With the learned similarity, a warning for a query unlike every label
 * the index learned (idxquery(1), "Learned similarity").  A shard names
 * the nearest label only when it holds that class's entry (its record
 * keeps the whole index's numbers); with qnum (--merge-key) only that
 * shard warns, on a "#warning" line of the answer, so that the merge
 * prints each warning once, in query order, as the whole index does. */
static void warn_outlier(const struct index *ix, const struct query_sim *qs,
                         const struct query *q, const char *stem, const char *num, FILE *fp,
                         const size_t *qnum)
{
    double dist;
    uint64_t near, first = ix->is_shard ? ix->shard.first : 0;
    char label[64 + INDEX_MAX_STRING], msg[256 + 2 * INDEX_MAX_STRING];
    if (!qs->learn || !query_learned_outlier(qs, q, &dist, &near))
        return;
    int here = near >= first && near - first < ix->count;
    if (!here && qnum)
        return;
    if (here)
        snprintf(label, sizeof label, "%s", index_label(ix, near - first));
    else
        snprintf(label, sizeof label, "the label of entry %llu of the whole index (in another "
                 "shard)", (unsigned long long)near + 1);
    snprintf(msg, sizeof msg, "Query %s%s is unlike every label the index learned: 1 - cos to "
             "the nearest, %s, is %.3f, beyond the index's limit %.3f; its ranking may mean "
             "little.", stem ? stem : "", num, label, dist, ix->learn.outlier_limit);
    if (qnum)
        fprintf(fp, "#warning\t%zu\t%s: warning: %s\n", *qnum, cli_program, msg);
    else
        cli_warn(NULL, 0, "%s", msg);
}

/* Scan the index for each query of f and print its matches; a query is
 * named by the file's stem, with ":N" when the file holds several, or by
 * its number on standard input.  With wt (--suppress), overlapping windows
 * of a take are suppressed and at most keep (0: all) are printed.  With
 * qnum (--merge-key), the lines start with the merge's keys, the query
 * numbered by *qnum over every file. */
static void print_matches(const struct index *ix, const struct query_sim *qs,
                          const struct query_opts *qo, const struct qfile *f, FILE *fp,
                          const struct window_table *wt, size_t keep, size_t *qnum,
                          struct query_result *r, int first_scanned)
{
    struct diag d = {0, ""};
    for (size_t i = 0; i < f->ql.count; i++) {
        char num[CLI_QUERY_SUFFIX_MAX];
        cli_query_suffix(num, f->stem, f->ql.count, i);
        if (!(i == 0 && first_scanned) && query_scan(qs, ix, &f->ql.q[i], qo, r, &d) < 0)
            cli_fail(NULL, &d);
        if (qnum)
            ++*qnum;
        warn_outlier(ix, qs, &f->ql.q[i], f->stem, num, fp, qnum);
        if (wt && window_suppress(wt, r->m, &r->count, keep, &d) < 0)
            cli_fail(NULL, &d);
        for (size_t j = 0; j < r->count; j++) {
            if (qnum)
                fprintf(fp, "%zu\t%.17g\t%llu\t", *qnum, r->m[j].sim,
                        (unsigned long long)(r->m[j].entry + (ix->is_shard ? ix->shard.first : 0)));
            fprintf(fp, "%s%s\t%zu\t%s\t%s\t%.6f\t%.3f\n", f->stem ? f->stem : "", num, j + 1,
                    index_name(ix, r->m[j].entry), index_label(ix, r->m[j].entry), r->m[j].sim,
                    query_angle_deg(r->m[j].sim));
        }
    }
}

/* The index's vectors checked (it was opened unchecked) in the first
 * query's scan, which reads them anyway, into r; or on their own when
 * there is no query.  Done before anything is printed, so that a corrupt
 * index leaves no output.  Returns the file whose first query r holds,
 * or -1. */
static int scan_first(struct index *ix, const struct query_sim *qs, const struct query_opts *qo,
                      const struct qfile *files, int nfiles, struct query_result *r,
                      const char *in_path)
{
    struct diag d = {0, ""};
    for (int i = 0; i < nfiles; i++)
        if (files[i].ql.count) {
            if (query_scan_checking(qs, ix, &files[i].ql.q[0], qo, r, &d) < 0)
                cli_fail(cli_input_name(in_path), &d);
            return i;
        }
    if (index_check_vectors(ix, &d) < 0)
        cli_fail(cli_input_name(in_path), &d);
    return -1;
}

/* With --merge-key --suppress, "#takes FIRST LAST": the takes of the
 * index's first and last entries ("" for an entry without a span), so
 * that the merge can check that no take spans two shards. */
static void print_take_ends(FILE *fp, const struct index *ix)
{
    const char *name[2] = {index_name(ix, 0), index_name(ix, ix->count - 1)};
    size_t len[2];
    uint64_t a, b;
    for (int i = 0; i < 2; i++)
        if (!window_parse_name(name[i], &len[i], &a, &b))
            len[i] = 0;
    fprintf(fp, "#takes\t%.*s\t%.*s\n", (int)len[0], name[0], (int)len[1], name[1]);
}

/* Options, index, queries, scan, output. */
int main(int argc, char **argv)
{
    struct options o;
    struct index ix;
    struct query_sim qs;
    struct output out;

    cli_init(argc, argv);
    parse_command_line(argc, argv, &o);
    cli_index_open(&ix, o.in_path, CLI_INDEX_UNCHECKED);
    init_sim(&qs, &o, &ix);
    int nfiles = o.nqueries ? o.nqueries : 1;
    struct qfile *files = cli_malloc(NULL, (size_t)nfiles * sizeof *files);
    for (int i = 0; i < nfiles; i++)
        read_queries(&files[i], &ix, &qs, o.nqueries ? o.queries[i] : NULL);
    struct query_result r = {NULL, 0, 0};
    int first = scan_first(&ix, &qs, &o.qo, files, nfiles, &r, o.in_path);
    cli_output_open(&out, o.out_path);
    if (o.merge_key)
        fprintf(out.fp, "#shard\t%u\t%u\t%llu\n", ix.is_shard ? ix.shard.shard : 0,
                ix.is_shard ? ix.shard.shards : 0,
                (unsigned long long)(ix.is_shard ? ix.shard.total : ix.count));
    if (o.merge_key && o.suppress)
        print_take_ends(out.fp, &ix);
    if (o.header)
        fputs("query\trank\tname\tlabel\tcos\tangle_deg\n", out.fp);
    struct window_table wt = {0, NULL, NULL, NULL, 0};
    if (o.suppress)
        cli_index_windows(&wt, &ix, NULL);
    size_t qnum = 0;
    for (int i = 0; i < nfiles; i++)
        print_matches(&ix, &qs, &o.qo, &files[i], out.fp, o.suppress ? &wt : NULL, o.keep,
                      o.merge_key ? &qnum : NULL, &r, i == first);
    query_result_free(&r);
    window_table_free(&wt);
    cli_output_commit(&out, cli_output_name(o.out_path));
    for (int i = 0; i < nfiles; i++) {
        query_list_free(&files[i].ql);
        free(files[i].stem);
    }
    free(files);
    query_sim_free(&qs);
    index_close(&ix);
    return 0;
}
