/* somtrain - train a self-organizing map on the rows of a matrix and write
 * its weights (the paper's "main surface"): parse options, then for every
 * .npy matrix of the input stream (one motion each) normalise, train
 * (lib/feature/som.c) and write the (a*b) x n weights, one array per input array. */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include "cli.h"
#include "io.h"
#include "matrix.h"
#include "npy.h"
#include "som.h"

/* Everything the command line says. */
struct options {
    struct som_options som;
    enum som_norm norm;
    const char *in_path, *out_path;
    int verbose;
};

/* Full help on stdout (exit 0) or the hint on stderr. */
static void usage(int status)
{
    cli_usage(status,
        "Usage: %s [OPTION]... [FILE]\n"
        "Train a self-organizing map on the rows of the .npy matrix FILE (standard\n"
        "input when FILE is absent or -) and write its weights as an (A*B) x n .npy\n"
        "matrix: row y*A+x is node (x, y).  A stream of several matrices is a\n"
        "stream of motions: one map each, written in order.\n\n"
        "  -x, --width=A          map columns (default %d)\n"
        "  -y, --height=B         map rows (default %d); A*B at most %u nodes\n"
        "  -e, --epochs=E         train for E passes over the rows: t_m = E * rows\n"
        "                         (default: %d epochs but at least %d presentations;\n"
        "                         batch: E epochs, default %d)\n"
        "  -t, --steps=T          train for T presentations instead (batch: T/rows\n"
        "                         epochs, rounded up)\n"
        "      --order=ORDER      shuffled (default): a fresh random permutation of\n"
        "                         the rows each epoch, or sequential: rows in order\n"
        "      --seed=N           seed of the random numbers (default %lu)\n"
        "      --init=INIT        midpoint ((min+max)/2 of each column; the default),\n"
        "                         random (uniform within each column's range) or\n"
        "                         linear (spanned by the first two principal axes;\n"
        "                         the default with --batch)\n"
        "      --normalize=NORM   zscore, range, unit or none (default %s);\n"
        "                         the weights are written in the normalised space\n"
        "      --batch            the batch SOM instead of the online one\n"
        "  -v, --verbose          quantization and topographic error on stderr,\n"
        "                         before and after training\n"
        "  -o, --output=FILE      write to FILE (atomically) instead of stdout\n"
        CLI_COMMON_HELP("          "),
        cli_program, SOM_DEFAULT_A, SOM_DEFAULT_B, SOM_MAX_NODES, SOM_DEFAULT_EPOCHS,
        SOM_DEFAULT_MIN_STEPS, SOM_DEFAULT_EPOCHS, SOM_DEFAULT_SEED, som_norm_name(SOM_DEFAULT_NORM));
}

enum { OPT_ORDER = 256, OPT_SEED, OPT_INIT, OPT_NORMALIZE };

/* Parse a name-valued option through its table lookup; usage error if unknown. */
static int parse_name(const char *option, const char *arg, int (*parse)(const char *),
                      const char *choices)
{
    int v = parse(arg);
    if (v < 0)
        cli_usage_error("%s must be %s, not '%s'.", option, choices, arg);
    return v;
}

/* Fill o from the command line; usage errors exit 2. */
static void parse_command_line(int argc, char **argv, struct options *o)
{
    const struct option longopts[] = {      /* --batch sets o->som.batch itself */
        {"width", required_argument, NULL, 'x'},
        {"height", required_argument, NULL, 'y'},
        {"epochs", required_argument, NULL, 'e'},
        {"steps", required_argument, NULL, 't'},
        {"order", required_argument, NULL, OPT_ORDER},
        {"seed", required_argument, NULL, OPT_SEED},
        {"init", required_argument, NULL, OPT_INIT},
        {"normalize", required_argument, NULL, OPT_NORMALIZE},
        {"batch", no_argument, &o->som.batch, 1},
        {"verbose", no_argument, NULL, 'v'},
        CLI_FILTER_LONGOPTS,
        {NULL, 0, NULL, 0},
    };
    struct som_options *so = &o->som;
    int have_e = 0, have_init = 0, c;
    *o = (struct options){ .norm = SOM_DEFAULT_NORM };
    som_options_default(so);
    while ((c = getopt_long(argc, argv, "x:y:e:t:vo:h", longopts, NULL)) != -1) {
        switch (c) {
        case 'x':
            so->a = (unsigned)cli_parse_long("-x", optarg, 1, SOM_MAX_NODES);
            break;
        case 'y':
            so->b = (unsigned)cli_parse_long("-y", optarg, 1, SOM_MAX_NODES);
            break;
        case 'e':
            so->epochs = (uint64_t)cli_parse_long("-e", optarg, 0, SOM_MAX_EPOCHS);
            so->min_steps = 0;
            have_e = 1;
            break;
        case 't':
            so->steps = (uint64_t)cli_parse_long("-t", optarg, 0, (long)SOM_MAX_STEPS);
            so->use_steps = 1;
            break;
        case OPT_ORDER:
            so->order = parse_name("--order", optarg, som_order_parse, "sequential or shuffled");
            break;
        case OPT_SEED:
            so->seed = (unsigned long)cli_parse_long("--seed", optarg, 0, 4294967295L);
            break;
        case OPT_INIT:
            so->init = parse_name("--init", optarg, som_init_parse, "midpoint, random or linear");
            have_init = 1;
            break;
        case OPT_NORMALIZE:
            o->norm = parse_name("--normalize", optarg, som_norm_parse,
                                 "none, zscore, range or unit");
            break;
        case 'v':
            o->verbose = 1;
            break;
        CLI_FILTER_CASES(usage, o->out_path);
        }
    }
    if (have_e && so->use_steps)
        cli_usage_error("-e and -t both set the training length; give one of them.");
    if (so->batch && !have_init)
        so->init = SOM_INIT_LINEAR;
    if (so->batch && so->init == SOM_INIT_MIDPOINT)
        cli_warn(NULL, 0, "--batch from --init midpoint starts with every node equal; "
                 "the map may stay collapsed (--init linear is the batch default).");
    o->in_path = cli_single_operand(argc, argv, optind);
    if ((uint64_t)so->a * so->b > SOM_MAX_NODES)
        cli_usage_error("a %u x %u map has %llu nodes; at most %u are allowed.", so->a, so->b,
                        (unsigned long long)so->a * so->b, SOM_MAX_NODES);
}

/* cli_array_fn: train one map on the rows of x (array number index of the
 * stream name; x is normalised in place) and write its weights to fp. */
static int train_one(void *ctx, struct matrix *x, const char *name, long index, FILE *fp)
{
    const struct options *o = ctx;
    struct matrix w;
    struct som_report rep;
    struct diag d = {0, ""};
    som_normalize(x, o->norm);
    if (som_train(x, &o->som, &w, o->verbose ? &rep : NULL, &d) < 0)
        cli_fail_array(name, index, &d);
    if (o->verbose) {
        fprintf(stderr, "%s: before training: quantization error %.6g, topographic error %.6g\n",
                cli_program, rep.qe0, rep.te0);
        fprintf(stderr, "%s: after %llu %s: quantization error %.6g, topographic error %.6g\n",
                cli_program, (unsigned long long)rep.tm,
                o->som.batch ? "epochs" : "presentations", rep.qe, rep.te);
    }
    int wrc = npy_write(fp, &w);
    matrix_free(&w);
    if (wrc < 0)
        cli_die(cli_output_name(o->out_path), 0, "Writing the weights failed.");
    return 0;
}

/* somtrain's main: options, then one map per array of the input stream. */
CLI_RUN_MAIN(cli_each_array, train_one)
