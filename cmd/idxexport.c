/* idxexport - an index's entries (or queries) as float32 rows whose plain
 * inner product is the index's similarity, for a vector search engine.
 *
 * Writes a .npy '<f4' matrix (or JSON lines) of one row per entry, in
 * entry order, or with --query one row per query; --names writes the
 * rows' names (and labels) as TSV.  The space is lib/index/export.c's.
 */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"
#include "export.h"
#include "index.h"
#include "npy.h"
#include "query.h"

enum { OPT_NAMES = 256, OPT_JSONL, OPT_QUERY };

/* Everything the command line says. */
struct options {
    const char *in_path, *out_path, *names_path;   /* INDEX, -o, --names */
    char **queries;                     /* --query's QUERY operands */
    int nqueries;                       /* 0: standard input */
    int jsonl, query, sim;              /* sim -1: as idxquery without --sim */
};

/* Print the help text (status 0) or the short hint (otherwise), then exit. */
static void usage(int status)
{
    cli_usage(status,
        "Usage: %s [OPTION]... INDEX\n"
        "  or:  %s --query [OPTION]... INDEX [QUERY]...\n"
        "Write the entries of INDEX ('-': standard input) as float32 rows, one per\n"
        "entry in entry order, whose plain inner product is the similarity idxquery\n"
        "ranks by: a .npy matrix (entries x D) for FAISS IndexFlatIP or any engine\n"
        "that ranks by dot product.  With --query, write one row of the same space\n"
        "per query of each QUERY file (.npy, plain or gzip; standard input when\n"
        "there is none or for '-'), checked as idxquery checks them.\n"
        "\n"
        "      --query         the operands after INDEX are query files\n"
        "      --names=FILE    write the rows' names and labels, tab-separated, one\n"
        "                      line per row (with --query: the query names)\n"
        "      --jsonl         write one JSON object a line instead of .npy:\n"
        "                      {\"name\":..., \"label\":..., \"vector\":[...]}\n"
        "      --sim=NAME      the similarity: zcos, or first, kwas or eros, which\n"
        "                      are refused (default: the learned similarity when\n"
        "                      the index has one, else the one it records)\n"
        CLI_FILTER_HELP("   ")
        "\n"
        "Only zcos and the learned similarity are inner products of fixed vectors;\n"
        "first, kwas and eros add |cos| of principal axes and are refused.  See\n"
        "idxexport(1).\n"
        "\n"
        CLI_EXIT_STATUS_HELP,
        cli_program, cli_program);
}

/* Fill o from the command line; usage errors exit 2. */
static void parse_command_line(int argc, char **argv, struct options *o)
{
    static const struct option longopts[] = {
        {"names", required_argument, NULL, OPT_NAMES},
        {"jsonl", no_argument, NULL, OPT_JSONL},
        {"query", no_argument, NULL, OPT_QUERY},
        CLI_SIM_LONGOPT,
        CLI_FILTER_LONGOPTS,
        {NULL, 0, NULL, 0},
    };
    int c;
    *o = (struct options){ .sim = -1 };
    while ((c = getopt_long(argc, argv, "o:h", longopts, NULL)) != -1) {
        switch (c) {
        case OPT_NAMES:
            o->names_path = optarg;
            break;
        case OPT_JSONL:
            o->jsonl = 1;
            break;
        case OPT_QUERY:
            o->query = 1;
            break;
        CLI_SIM_CASE(o->sim);
        CLI_FILTER_CASES(usage, o->out_path);
        }
    }
    if (optind >= argc)
        cli_usage_error("No INDEX given; name the index to export (or '-').");
    o->in_path = argv[optind];
    o->queries = argv + optind + 1;
    o->nqueries = argc - optind - 1;
    if (!o->query && o->nqueries > 0)
        cli_usage_error("Operands after INDEX ('%s') are query files; give --query to export "
                        "queries.", o->queries[0]);
    if (o->names_path && strcmp(o->names_path, "-") == 0)
        cli_usage_error("--names needs a file, not standard output.");
    if (!o->query)
        return;
    cli_check_query_operands(o->in_path, o->queries, o->nqueries);
}

/* The rows to write: the index's entries, or the queries of every file
 * with the names idxquery gives them. */
struct rows {
    const struct export_space *x;
    uint64_t count;
    const struct query **q;     /* NULL: the entries */
    char **qname;               /* with q: each query's name */
};

/* Row r's name and label (NULL for a query). */
static const char *row_name(const struct rows *rs, uint64_t r, const char **label)
{
    *label = rs->q ? NULL : index_label(rs->x->ix, r);
    return rs->q ? rs->qname[r] : index_name(rs->x->ix, r);
}

/* Before anything is written: JSON needs every name and label in UTF-8. */
static void check_json_text(const struct rows *rs, const char *in_name)
{
    struct diag d = {0, ""};
    for (uint64_t r = 0; r < rs->count; r++) {
        const char *label, *name = row_name(rs, r, &label);
        if (export_check_utf8(name, rs->q ? "query name" : "name", &d) < 0 ||
            (label && export_check_utf8(label, "label", &d) < 0))
            cli_fail(rs->q ? NULL : in_name, &d);
    }
}

/* Write every row, .npy or JSON lines, to fp, and its name (and label)
 * to names unless NULL. */
static void write_rows(const struct rows *rs, FILE *fp, FILE *names, int jsonl)
{
    float *v = cli_malloc(NULL, (size_t)rs->x->dim * sizeof *v);
    if (!jsonl)
        npy_write_header_f4(fp, rs->count, rs->x->dim);   /* errors surface at commit */
    for (uint64_t r = 0; r < rs->count; r++) {
        const char *label, *name = row_name(rs, r, &label);
        if (rs->q)
            export_query(rs->x, rs->q[r], v);
        else
            export_entry(rs->x, r, v);
        if (names && label)
            fprintf(names, "%s\t%s\n", name, label);
        else if (names)
            fprintf(names, "%s\n", name);
        if (!jsonl) {
            if (npy_write_floats(fp, v, rs->x->dim) < 0)
                break;      /* cli_output_commit reports the write error */
            continue;
        }
        fputs("{\"name\":", fp);
        export_json_string(fp, name);
        if (label) {
            fputs(",\"label\":", fp);
            export_json_string(fp, label);
        }
        /* %.9g: nine significant digits give back the same float. */
        fputs(",\"vector\":[", fp);
        for (uint32_t j = 0; j < rs->x->dim; j++)
            fprintf(fp, "%s%.9g", j ? "," : "", (double)v[j]);
        fputs("]}\n", fp);
    }
    free(v);
}

/* Read the queries of every QUERY operand (standard input when there is
 * none) into lists[nfiles], and list the rows: each query and its name. */
static void read_query_rows(struct rows *rs, const struct options *o, const struct index *ix,
                            struct query_list *lists, int nfiles)
{
    rs->count = 0;
    for (int i = 0; i < nfiles; i++) {
        cli_queries_read(&lists[i], ix, rs->x->qs.k, o->nqueries ? o->queries[i] : NULL);
        rs->count += lists[i].count;
    }
    rs->q = cli_malloc(NULL, (size_t)rs->count * sizeof *rs->q);
    rs->qname = cli_malloc(NULL, (size_t)rs->count * sizeof *rs->qname);
    uint64_t r = 0;
    for (int i = 0; i < nfiles; i++) {
        const char *path = o->nqueries ? o->queries[i] : NULL;
        char *stem = cli_query_stem(path), num[CLI_QUERY_SUFFIX_MAX];
        for (size_t j = 0; j < lists[i].count; j++, r++) {
            cli_query_suffix(num, stem, lists[i].count, j);
            size_t len = (stem ? strlen(stem) : 0) + strlen(num) + 1;
            rs->qname[r] = cli_malloc(NULL, len);
            snprintf(rs->qname[r], len, "%s%s", stem ? stem : "", num);
            rs->q[r] = &lists[i].q[j];
        }
        free(stem);
    }
}

/* Options, index, space, queries, rows. */
int main(int argc, char **argv)
{
    struct options o;
    struct index ix;
    struct export_space x;
    struct output out, names;
    struct diag d = {0, ""};

    cli_init(argc, argv);
    parse_command_line(argc, argv, &o);
    cli_index_open(&ix, o.in_path, CLI_INDEX_WIDE);
    if (export_init(&x, &ix, o.sim, &d) < 0)
        cli_fail(cli_input_name(o.in_path), &d);
    struct rows rs = {&x, ix.count, NULL, NULL};
    int nfiles = o.query ? (o.nqueries ? o.nqueries : 1) : 0;
    struct query_list *lists = cli_malloc(NULL, (size_t)nfiles * sizeof *lists);
    if (o.query)
        read_query_rows(&rs, &o, &ix, lists, nfiles);
    if (o.jsonl)
        check_json_text(&rs, cli_input_name(o.in_path));
    cli_output_open(&out, o.out_path);
    if (o.names_path)
        cli_output_open(&names, o.names_path);
    write_rows(&rs, out.fp, o.names_path ? names.fp : NULL, o.jsonl);
    cli_output_commit(&out, cli_output_name(o.out_path));
    if (o.names_path)
        cli_output_commit(&names, o.names_path);
    for (uint64_t r = 0; rs.q && r < rs.count; r++)
        free(rs.qname[r]);
    free(rs.q);
    free(rs.qname);
    for (int i = 0; i < nfiles; i++)
        query_list_free(&lists[i]);
    free(lists);
    export_free(&x);
    index_close(&ix);
    return 0;
}
