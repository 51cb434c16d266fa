/* cli_index.c - what the index programs (idxbuild, idxquery, idxeval)
 * share: the --sim argument and opening an index (cli.h). */
#include "cli.h"
#include "index.h"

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
