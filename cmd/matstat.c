/* matstat - summary rows of a matrix's rows (means, spreads, rates of
 * change, direction histograms): one index vector per .npy matrix of the
 * input stream (one motion each), in order. */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include "cli.h"
#include "npy.h"
#include "summary.h"

/* Everything the command line says. */
struct options {
    const char *in_path, *out_path;
    const char *time_option;    /* the option that set spec.frame_time, or NULL */
    struct summary_spec spec;
};

/* Full help on stdout for --help (status 0), the hint otherwise. */
static void usage(int status)
{
    cli_usage(status,
        "Usage: %s [OPTION]... [FILE]\n"
        "Write summary rows of the r x n .npy matrix FILE (standard input when\n"
        "FILE is absent or '-'; gzip read transparently) as one .npy matrix, a\n"
        "row per name of --rows in its order.  A stream of several matrices is a\n"
        "stream of motions: one result each, written in order.\n"
        "\n"
        "  -r, --rows=LIST        a comma list of mean (the 1 x n column means),\n"
        "                         std (the column standard deviations, divisor\n"
        "                         r) and drms (the root mean square of each\n"
        "                         column's change from one row to the next); or\n"
        "                         dirhist alone (the 1 x n/3*N soft histogram of\n"
        "                         each x y z triple of unit directions over N\n"
        "                         points of the sphere); default mean,std\n"
        "  -t, --frame-time=S     seconds between rows: drms is divided by S, so\n"
        "                         it is per second (default: per row); only with\n"
        "                         drms\n"
        "      --fps=N            N rows a second: the same as --frame-time=1/N\n"
        "      --bins=N           dirhist's points on the sphere (default 64)\n"
        "      --kappa=K          dirhist's kernel concentration: a direction's\n"
        "                         weight at a point is exp(K (cos - 1)) (default 25)\n"
        "      --anchor=C         one more column of value C in every mean, std\n"
        "                         or drms row: a row much smaller than C (a take\n"
        "                         standing still) points along it, and a row's\n"
        "                         cosine sees its size against C (not with dirhist)\n"
        CLI_FILTER_HELP("      ")
        "\n"
        CLI_EXIT_STATUS_HELP,
        cli_program);
}

enum { OPT_FPS = 256, OPT_ANCHOR };

/* Set the time between rows from option (-t's seconds or --fps's rate). */
static void set_time(struct options *o, const char *option, double frame_time)
{
    if (o->time_option)
        cli_usage_error("%s and %s both set the time between rows; give one.",
                        o->time_option, option);
    o->time_option = option;
    o->spec.frame_time = frame_time;
}

/* Fill o from the command line; usage errors exit 2. */
static void parse_command_line(int argc, char **argv, struct options *o)
{
    static const struct option longopts[] = {
        {"rows", required_argument, NULL, 'r'},
        CLI_FRAME_TIME_LONGOPT,
        {"fps", required_argument, NULL, OPT_FPS},
        {"anchor", required_argument, NULL, OPT_ANCHOR},
        CLI_SUMMARY_LONGOPTS,
        CLI_FILTER_LONGOPTS,
        {NULL, 0, NULL, 0},
    };
    *o = (struct options){ .spec = { .nrows = 2, .row = {SUMMARY_MEAN, SUMMARY_STD} } };
    struct diag d = {0, ""};
    int c;
    while ((c = getopt_long(argc, argv, "r:t:o:h", longopts, NULL)) != -1) {
        switch (c) {
        case 'r':
            if (summary_parse(optarg, NULL, NULL, &o->spec, &d) < 0)
                cli_usage_error("--rows%s", d.msg);
            break;
        case 't':
            set_time(o, "--frame-time", cli_parse_double("--frame-time", optarg, 1e-9, 3600));
            break;
        case OPT_FPS:
            set_time(o, "--fps", 1.0 / cli_parse_double("--fps", optarg, 1.0 / 3600, 1e9));
            break;
        case OPT_ANCHOR:
            o->spec.anchor = cli_parse_double("--anchor", optarg, 1e-9, 1e9);
            break;
        CLI_SUMMARY_CASES(o->spec);
        CLI_FILTER_CASES(usage, o->out_path);
        }
    }
    o->in_path = cli_single_operand(argc, argv, optind);
    if (summary_check(&o->spec, "--rows", o->time_option, &d) < 0)
        cli_usage_error("%s", d.msg);
}

/* cli_array_fn: the summary rows of one matrix x (array number index of
 * the stream name), written to fp. */
static int summarise(void *ctx, struct matrix *x, const char *name, long index, FILE *fp)
{
    const struct options *o = ctx;
    struct matrix rows;
    struct diag d = {0, ""};
    if (summary_rows(x, &o->spec, &rows, &d) < 0)
        cli_fail_array(name, index, &d);
    npy_write(fp, &rows);       /* write errors surface at the commit */
    matrix_free(&rows);
    return 0;
}

/* matstat's main: options, then one result per array of the input stream. */
CLI_RUN_MAIN(cli_each_array, summarise)
