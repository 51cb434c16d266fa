/* pos2limb - canonical joint positions -> one row saying which arm moves
 * and how (its height, speed and raised-arm velocity). */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include "cli.h"
#include "io.h"
#include "limb.h"
#include "npy.h"

#define DEFAULT_FPS 30

/* What the command line asks for. */
struct options {
    const char *in_path, *out_path;
    double fps;
    int channels;
    int ends;                   /* --ends: the limb ends' row instead */
};

/* Full help on stdout for --help (status 0), the hint otherwise. */
static void usage(int status)
{
    cli_usage(status,
        "Usage: %s [OPTION]... [FILE]\n"
        "Read the canonical joint positions of a motion (the frames x 48 .npy\n"
        "matrix bvh2pos writes by default, body frame: x left, y up, z forward)\n"
        "from FILE (standard input when FILE is absent or '-'; gzip read\n"
        "transparently) and write one 1 x 20 row for the whole take: for each\n"
        "wrist relative to its shoulder, the mean, std and 90th percentile of its\n"
        "height and of its speed, then the rms of its velocity's x, y and z over\n"
        "the frames where it is above the shoulder, and the share of those frames.\n"
        "A .npy stream (matwin's windows) gives one row per array, in order.\n"
        "\n"
        "      --ends              write the 1 x 12 row of the limbs' ends instead:\n"
        "                          for each wrist relative to its shoulder and each\n"
        "                          ankle relative to its hip, the mean absolute x, y\n"
        "                          and z of its velocity (which limb moves, and along\n"
        "                          which axis)\n"
        "      --fps=N             the input's frame rate, frames a second\n"
        "                          (default %d, as from bvh2pos --fps %d)\n"
        "      --channels          print the column names (20, or 12 with --ends),\n"
        "                          one per line, instead of the row\n"
        CLI_FILTER_HELP("       ")
        "\n"
        CLI_EXIT_STATUS_HELP,
        cli_program, DEFAULT_FPS, DEFAULT_FPS);
}

enum { OPT_ENDS = 256 };

/* Fill o from the command line; usage errors exit 2. */
static void parse_command_line(int argc, char **argv, struct options *o)
{
    static const struct option longopts[] = {
        CLI_FPS_LONGOPT,
        CLI_CHANNELS_LONGOPT,
        {"ends", no_argument, NULL, OPT_ENDS},
        CLI_FILTER_LONGOPTS,
        {NULL, 0, NULL, 0},
    };
    int c;
    *o = (struct options){.fps = DEFAULT_FPS};
    while ((c = getopt_long(argc, argv, "o:h", longopts, NULL)) != -1) {
        switch (c) {
        CLI_FPS_CASE(o->fps);
        CLI_CHANNELS_CASE(o->channels);
        case OPT_ENDS:
            o->ends = 1;
            break;
        CLI_FILTER_CASES(usage, o->out_path);
        }
    }
    if (o->channels)
        cli_print_columns(argc, argv, optind, o->ends ? LIMB_END_COLS : LIMB_COLS,
                          o->ends ? limb_end_column_name : limb_column_name);
    o->in_path = cli_single_operand(argc, argv, optind);
}

/* cli_array_fn: the 1 x LIMB_COLS row (or 1 x LIMB_END_COLS, --ends) of
 * the positions pos (array number index of the stream name), written to fp. */
static int limb_row(void *ctx, struct matrix *pos, const char *name, long index, FILE *fp)
{
    const struct options *o = ctx;
    struct diag d = {0, ""};
    double v[LIMB_COLS > LIMB_END_COLS ? LIMB_COLS : LIMB_END_COLS];
    struct matrix row = {1, o->ends ? LIMB_END_COLS : LIMB_COLS, v};
    if ((o->ends ? limb_end_features(pos, o->fps, v, &d) : limb_features(pos, o->fps, v, &d)) < 0)
        cli_fail_array(name, index, &d);
    npy_write(fp, &row);        /* write errors surface at the commit */
    return 0;
}

/* pos2limb's main: options (--channels prints the names and exits), then
 * one row per array of the input stream (a take, or matwin's windows). */
CLI_RUN_MAIN(cli_each_array, limb_row)
