/* idxsplit - split an index into N shards that rank as the whole does.
 *
 * Writes PREFIX.1.idx ... PREFIX.N.idx: contiguous runs of the entries,
 * each recording its place in the whole and the whole's statistics
 * (lib/index/split.c), so that idxquery on every shard, merged
 * (mocapidx-shards), prints what idxquery on the whole index prints.
 */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <stdnoreturn.h>
#include "cli.h"
#include "index.h"
#include "io.h"
#include "split.h"

/* A shard a host, or a few: far more would be a mistake. */
#define MAX_SHARDS 4096

/* Everything the command line says. */
struct options {
    const char *in_path, *prefix;       /* INDEX, -o */
    uint32_t shards;                    /* -n */
    int gzip;
    int cut_takes;                      /* --cut-takes: even cuts, through takes */
};

enum { OPT_CUT_TAKES = 256 };

/* Print the help text (status 0) or the short hint (otherwise), then exit. */
static void usage(int status)
{
    cli_usage(status,
        "Usage: %s -n N -o PREFIX [-z] [--cut-takes] INDEX\n"
        "Split INDEX ('-': standard input) into N shards, PREFIX.1.idx to\n"
        "PREFIX.N.idx: contiguous runs of its entries, in order, as even as they\n"
        "divide with every take's windows (NAME@START-END) in one shard.  Each\n"
        "shard records its place in INDEX and the statistics that zcos and eros\n"
        "compute over all of INDEX's entries (and a learned index's model), so a\n"
        "query ranks a shard's entries as it ranks them in INDEX, and\n"
        "mocapidx-shards merges the shards' answers into INDEX's own.\n"
        "\n"
        "  -n, --shards=N      the number of shards, 2 to 4096 and at most the entries\n"
        "  -o, --output=PREFIX write PREFIX.K.idx for K = 1 .. N (atomically)\n"
        "  -z, --gzip          write the shards gzip-compressed\n"
        "      --cut-takes     cut evenly, also between windows of one take (then\n"
        "                      mocapidx-shards --suppress refuses the shards)\n"
        CLI_COMMON_HELP("       ")
        "\n"
        "See idxsplit(1).\n"
        "\n"
        CLI_EXIT_STATUS_HELP,
        cli_program);
}

/* Fill o from the command line; usage errors exit 2. */
static void parse_command_line(int argc, char **argv, struct options *o)
{
    static const struct option longopts[] = {
        {"shards", required_argument, NULL, 'n'},
        {"output", required_argument, NULL, 'o'},
        {"gzip", no_argument, NULL, 'z'},
        {"cut-takes", no_argument, NULL, OPT_CUT_TAKES},
        CLI_COMMON_LONGOPTS,
        {NULL, 0, NULL, 0},
    };
    int c;
    *o = (struct options){ NULL, NULL, 0, 0, 0 };
    while ((c = getopt_long(argc, argv, "n:o:zh", longopts, NULL)) != -1) {
        switch (c) {
        case 'n':
            o->shards = (uint32_t)cli_parse_long("-n", optarg, 2, MAX_SHARDS);
            break;
        case 'o':
            o->prefix = optarg;
            break;
        case 'z':
            o->gzip = 1;
            break;
        case OPT_CUT_TAKES:
            o->cut_takes = 1;
            break;
        CLI_COMMON_CASES(usage);
        }
    }
    if (!o->shards)
        cli_usage_error("No shard count given; say how many shards with -n N.");
    if (!o->prefix || !*o->prefix || strcmp(o->prefix, "-") == 0)
        cli_usage_error("No output prefix given; the shards are files PREFIX.K.idx (-o PREFIX).");
    if (optind >= argc)
        cli_usage_error("No INDEX given; name the index to split (or '-').");
    if (argc - optind > 1)
        cli_usage_error("One INDEX only, not also '%s'.", argv[optind + 1]);
    o->in_path = argv[optind];
}

/* Remove the shards 1 .. k - 1 already written, then fail about file. */
static noreturn void fail_shards(const struct options *o, uint32_t k, const char *file,
                                 const struct diag *d)
{
    size_t len = strlen(o->prefix) + 16;
    char *path = cli_malloc(NULL, len);
    for (uint32_t j = 1; j < k; j++) {
        snprintf(path, len, "%s.%u.idx", o->prefix, j);
        remove(path);
    }
    free(path);
    cli_fail(file, d);
}

/* Write the shards one by one to PREFIX.K.idx; when one fails, those
 * already written are removed, so that a failure leaves none. */
static void write_shards(const struct index_split *sp, const struct options *o)
{
    struct diag d = {0, ""};
    size_t len = strlen(o->prefix) + 16;
    char *path = cli_malloc(NULL, len);
    for (uint32_t k = 1; k <= o->shards; k++) {
        struct output out;
        snprintf(path, len, "%s.%u.idx", o->prefix, k);
        struct index_builder *b = index_split_shard(sp, k, &d);
        if (!b)
            fail_shards(o, k, cli_input_name(o->in_path), &d);
        if (output_open(&out, path, &d) < 0)
            fail_shards(o, k, path, &d);
        if (index_builder_write(b, out.fp, o->gzip, &d) < 0) {
            output_abort(&out);
            fail_shards(o, k, path, &d);
        }
        if (output_commit(&out, &d) < 0)
            fail_shards(o, k, path, &d);
        index_builder_free(b);
    }
    free(path);
}

/* Options, index, statistics, shards. */
int main(int argc, char **argv)
{
    struct options o;
    struct index ix;
    struct index_split sp;
    struct diag d = {0, ""};

    cli_init(argc, argv);
    parse_command_line(argc, argv, &o);
    cli_index_open(&ix, o.in_path, CLI_INDEX_WIDE);
    if (index_split_init(&sp, &ix, o.shards, &d) < 0)
        cli_fail(cli_input_name(o.in_path), &d);
    /* Every take's windows in one shard, so that --suppress is exact. */
    uint64_t *cut = NULL;
    if (!o.cut_takes) {
        cut = cli_malloc(NULL, ((size_t)o.shards + 1) * sizeof *cut);
        cli_index_take_cuts(&ix, o.shards, cut, cli_input_name(o.in_path));
        sp.cut = cut;
    }
    write_shards(&sp, &o);
    index_split_free(&sp);
    free(cut);
    index_close(&ix);
    return 0;
}
