/* cli_index.c - what the index programs (idxbuild, idxquery, idxeval,
 * idxexport) share: the --sim argument, opening an index and its window
 * table, reading and naming queries (cli.h). */
#include <stdio.h>
#include <string.h>
#include "cli.h"
#include "index.h"
#include "query.h"
#include "window.h"

/* The --sim (-s) argument as an enum index_sim, or a usage error (exit 2)
 * that quotes it and lists the names; the names are index_sim_parse's. */
int cli_parse_sim(const char *arg)
{
    int sim = index_sim_parse(arg);
    if (sim < 0)
        cli_usage_error("Unknown similarity '%s' for --sim; use first, kwas, eros or zcos.", arg);
    return sim;
}

/* Open the index at path (NULL or "-": standard input) or fail naming it,
 * as how says (cli.h).  index_close releases it, however it was opened. */
void cli_index_open(struct index *ix, const char *path, enum cli_index_how how)
{
    struct diag d = {0, ""};
    int rc = how == CLI_INDEX_UNCHECKED ? index_open_unchecked(ix, path, &d)
             : how == CLI_INDEX_NARROW  ? index_open_narrow(ix, path, &d)
                                        : index_open(ix, path, &d);
    if (rc < 0)
        cli_fail(cli_input_name(path), &d);
}

/* The name of entry i of the index ctx, for window_table_init. */
static const char *entry_name(const void *ctx, uint64_t i)
{
    return index_name(ctx, i);
}

/* Which entries of ix are windows of which take, or fail naming where. */
void cli_index_windows(struct window_table *t, const struct index *ix, const char *where)
{
    struct diag d = {0, ""};
    if (window_table_init(t, ix->count, entry_name, ix, &d) < 0)
        cli_fail(where, &d);
}

/* The cuts that keep takes whole (cli.h). */
void cli_index_take_cuts(const struct index *ix, uint32_t shards, uint64_t *cut,
                         const char *where)
{
    struct diag d = {0, ""};
    struct window_table t;
    cli_index_windows(&t, ix, where);
    int rc = window_split_cuts(&t, shards, cut, entry_name, ix, &d);
    window_table_free(&t);
    if (rc < 0)
        cli_fail(where, &d);
}

/* 1 when an operand names standard input (absent or "-"). */
static int is_stdin(const char *operand)
{
    return !operand || strcmp(operand, "-") == 0;
}

/* At most one operand on standard input (cli.h). */
void cli_check_query_operands(const char *index_path, char *const *queries, int n)
{
    int nstdin = n == 0;
    for (int i = 0; i < n; i++)
        nstdin += is_stdin(queries[i]);
    if (nstdin > 1 || (nstdin && is_stdin(index_path)))
        cli_usage_error(is_stdin(index_path) ? "INDEX and QUERY cannot both be standard input."
                                             : "Standard input can be only one of the QUERY files.");
}

/* The queries of one file, checked as idxquery checks them (cli.h). */
void cli_queries_read(struct query_list *ql, const struct index *ix, uint32_t need_axes,
                      const char *path)
{
    struct diag d = {0, ""};
    struct input in;
    const char *name = cli_input_name(path);
    if (input_open(&in, path, &d) < 0)
        cli_fail(name, &d);
    if ((ix->layout.nblocks > 1 ? query_list_read_blocks(ql, &in, &ix->layout, &d)
                                : query_list_read(ql, &in, ix->dim, ix->axes, need_axes, ix->kind,
                                                  &d)) < 0)
        cli_fail(name, &d);
    input_close(&in);
}

/* A query file's stem (cli.h). */
char *cli_query_stem(const char *path)
{
    char *stem = NULL;
    if (!is_stdin(path) && !(stem = index_stem(path)))
        cli_die(NULL, 0, "Out of memory.");
    return stem;
}

/* What follows a query's stem (cli.h). */
const char *cli_query_suffix(char *buf, const char *stem, size_t count, size_t i)
{
    buf[0] = '\0';
    if (!stem || count > 1)
        snprintf(buf, CLI_QUERY_SUFFIX_MAX, "%s%zu", stem ? ":" : "", i + 1);
    return buf;
}
