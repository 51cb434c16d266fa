/* pos2dir - canonical joint positions -> canonical bone directions. */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include "bonedir.h"
#include "cli.h"
#include "io.h"
#include "npy.h"

/* What the command line asks for. */
struct options {
    const char *in_path, *out_path;
    int channels, local;
};

/* Full help on stdout for --help (status 0), the hint otherwise. */
static void usage(int status)
{
    cli_usage(status,
        "Usage: %s [OPTION]... [FILE]\n"
        "Read the canonical joint positions of a motion (the frames x 48 .npy\n"
        "matrix bvh2pos writes by default) from FILE (standard input when FILE\n"
        "is absent or '-'; gzip read transparently) and write the direction of\n"
        "each of the 15 canonical bones as a unit vector: frames x 45, x y z\n"
        "per bone, in the frame of the positions.\n"
        "\n"
        "      --local             append 27 columns: the arms' bones and neck-head\n"
        "                          in the chest's frame, the legs' bones in the\n"
        "                          pelvis' (so a lean of the torso does not move\n"
        "                          them): frames x 72\n"
        "      --channels          print the column names (BONE.x ..., then\n"
        "                          FRAME:BONE.x ... with --local), one per line,\n"
        "                          instead of the matrix\n"
        CLI_FILTER_HELP("       ")
        "\n"
        CLI_EXIT_STATUS_HELP,
        cli_program);
}

/* Fill o from the command line; usage errors exit 2. */
static void parse_command_line(int argc, char **argv, struct options *o)
{
    static const struct option longopts[] = {
        CLI_CHANNELS_LONGOPT,
        {"local", no_argument, NULL, 'l'},
        CLI_FILTER_LONGOPTS,
        {NULL, 0, NULL, 0},
    };
    int c;
    *o = (struct options){0};
    while ((c = getopt_long(argc, argv, "o:h", longopts, NULL)) != -1) {
        switch (c) {
        CLI_CHANNELS_CASE(o->channels);
        case 'l':
            o->local = 1;
            break;
        CLI_FILTER_CASES(usage, o->out_path);
        }
    }
    if (o->channels)
        cli_print_columns(argc, argv, optind, o->local ? BONEDIR_ALL_COLS : BONEDIR_OUT_COLS,
                          bonedir_column_name);
    o->in_path = cli_single_operand(argc, argv, optind);
}

/* cli_matrix_fn: the bone directions dir of the positions pos. */
static int directions(const void *ctx, const struct matrix *pos, struct matrix *dir,
                      struct diag *d)
{
    const struct options *o = ctx;
    return bonedir_features(pos, o->local, dir, d);
}

/* pos2dir's main: options (--channels prints the names and exits), then the directions. */
CLI_RUN_MAIN(cli_matrix_filter, directions)
