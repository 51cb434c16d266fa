/* cli_index.c - what the index programs (idxbuild, idxquery, idxeval)
 * share: the --sim argument, opening an index and its window table
 * (cli.h). */
#include "cli.h"
#include "index.h"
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

/* Open the index at path (NULL or "-": standard input) or fail naming it;
 * index_close releases it, however it was opened. */
void cli_index_open(struct index *ix, const char *path)
{
    struct diag d = {0, ""};
    if (index_open(ix, path, &d) < 0)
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
