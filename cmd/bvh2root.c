/* bvh2root - the body root's motion in a BVH take as a frames x 4 .npy
 * matrix: the canonical hips' velocity in the body's heading frame
 * (forward, lateral, vertical, body sizes per second) and the heading rate
 * (radians per second), or its column names. */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "bodyframe.h"
#include "bvh.h"
#include "cli.h"
#include "io.h"
#include "npy.h"
#include "rootmotion.h"
#include "skeleton.h"

/* Full help on stdout for --help (status 0), the hint otherwise. */
static void usage(int status)
{
    cli_usage(status,
        "Usage: %s [OPTION]... [FILE]\n"
        "Write the motion of the body root (the canonical hips) of the BVH take FILE\n"
        "(standard input when FILE is absent or '-'; gzip is read transparently) as a\n"
        "frames x 4 .npy matrix: its velocity forward, to the actor's left and up, in\n"
        "body sizes per second, in the body's heading frame, and the heading rate in\n"
        "radians per second (positive: a left turn).\n"
        "\n"
        "  -m, --map=FILE          CANONICAL<TAB>JOINT lines that override the\n"
        "                          built-in rules finding the canonical joints\n"
        "      --up=AXIS           the file's up axis, y or z (default: detected)\n"
        "      --fps=N             resample to N frames per second first, by linear\n"
        "                          interpolation of positions (default: the file's)\n"
        "      --channels          print the 4 column names, one per line, instead\n"
        "                          of the matrix; reads no FILE\n"
        CLI_FILTER_HELP("       ")
        "\n"
        CLI_EXIT_STATUS_HELP,
        cli_program);
}

/* Everything the command line says. */
struct options {
    struct rootmotion_opts root;
    const char *map_path, *out_path, *in_path;
    int channels;
};

enum { OPT_UP = 256 };

/* Fill o from the command line; usage errors exit 2. */
static void parse_command_line(int argc, char **argv, struct options *o)
{
    static const struct option longopts[] = {
        {"map", required_argument, NULL, 'm'},
        {"up", required_argument, NULL, OPT_UP},
        CLI_FPS_LONGOPT,
        CLI_CHANNELS_LONGOPT,
        CLI_FILTER_LONGOPTS,
        {NULL, 0, NULL, 0},
    };
    int c;
    memset(o, 0, sizeof *o);
    rootmotion_defaults(&o->root);
    while ((c = getopt_long(argc, argv, "m:o:h", longopts, NULL)) != -1) {
        switch (c) {
        case 'm':
            o->map_path = optarg;
            break;
        case OPT_UP:
            if (strcmp(optarg, "y") && strcmp(optarg, "z"))
                cli_usage_error("--up takes y or z, not '%s'.", optarg);
            o->root.up = optarg[0] == 'z' ? BODY_UP_Z : BODY_UP_Y;
            break;
        CLI_FPS_CASE(o->root.fps);
        CLI_CHANNELS_CASE(o->channels);
        CLI_FILTER_CASES(usage, o->out_path);
        }
    }
    o->in_path = cli_channels_operand(argc, argv, optind, o->channels);
}

/* Read the header, the --map file and the frames of o's input into the
 * root motion m, or fail: the mapping's message for missing canonical
 * joints, and a warning about frame lines after the Frames: count. */
static void compute(const struct options *o, struct matrix *m)
{
    const char *name = cli_input_name(o->in_path);
    struct input in;
    struct diag d = {0, ""};
    struct bvh b;
    skel_map map;
    unsigned missing;
    skel_map_clear(map);
    cli_bvh_open(&in, &b, o->in_path);
    if (o->map_path)
        cli_skel_map_read(o->map_path, &b, map);
    if (rootmotion_read(&in, &b, &o->root, map, &missing, m, &d) < 0)
        cli_fail_skeleton(name, &b, missing, &d);
    cli_bvh_warn_extra(name, &b);
    input_close(&in);
    bvh_free(&b);
}

/* bvh2root's main: options, then the column names or the root motion. */
int main(int argc, char **argv)
{
    struct options o;
    struct output out;
    struct matrix m = {0, 0, NULL};

    cli_init(argc, argv);
    parse_command_line(argc, argv, &o);
    if (!o.channels)
        compute(&o, &m);
    cli_output_open(&out, o.out_path);
    for (int c = 0; o.channels && c < ROOTMOTION_COLUMNS; c++)
        fprintf(out.fp, "%s\n", rootmotion_names[c]);
    if (!o.channels)
        npy_write(out.fp, &m);   /* a write error surfaces at the commit */
    cli_output_commit(&out, o.out_path);
    matrix_free(&m);
    return 0;
}
