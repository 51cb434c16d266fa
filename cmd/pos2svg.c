/* pos2svg - draw canonical-body joint positions (bvh2pos output) as a strip
 * of stick figures, or one animated figure, in SVG.  The layout is in
 * lib/draw/stickfig.c, the drawing in lib/draw/svg.c. */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"
#include "io.h"
#include "npy.h"
#include "stickfig.h"
#include "svg.h"

#define DEFAULT_FPS 120.0

/* Everything the command line says. */
struct options {
    struct svg_opts svg;
    const char *in_path, *out_path;
    int n_given;
};

/* Full help on stdout for --help (status 0), the hint otherwise. */
static void usage(int status)
{
    cli_usage(status,
        "Usage: %s [OPTION]... [FILE]\n"
        "Draw the canonical-body joint positions in FILE (.npy, frames x 48, as\n"
        "bvh2pos writes them; standard input when FILE is absent or '-') as one SVG:\n"
        "a strip of evenly spaced poses, all in one camera and scale, facing one\n"
        "way, with the ground line and each pose's time under it.\n"
        "\n"
        "  -n, --poses=N           draw N poses (default 8); with --animate, N\n"
        "                          keyframes (default %d per second, at most %d)\n"
        "  -v, --view=VIEW         side (from the actor's right, the default), front\n"
        "                          or top\n"
        "  -s, --size=WxH          pixels of one figure (default 120x200)\n"
        "  -a, --animate           one figure that plays the motion (SMIL, no script)\n"
        "  -f, --fps=RATE          frames per second of FILE (default %g)\n"
        "  -t, --frame-time=SEC    seconds per frame of FILE (instead of --fps)\n"
        "      --title=TEXT        the SVG's title (default: FILE's name)\n"
        CLI_FILTER_HELP("       ")
        "\n"
        "Left limbs red, right limbs blue.  See pos2svg(1).\n"
        CLI_EXIT_STATUS_HELP,
        cli_program, SVG_ANIMATE_KEYS_PER_SECOND, SVG_ANIMATE_MAX_KEYS, DEFAULT_FPS);
}

/* Fill o from the command line; usage errors exit 2. */
static void parse_command_line(int argc, char **argv, struct options *o)
{
    enum { OPT_TITLE = 256 };
    static const struct option longopts[] = {
        CLI_PICTURE_LONGOPTS,
        {"animate", no_argument, NULL, 'a'},
        {"fps", required_argument, NULL, 'f'},
        {"frame-time", required_argument, NULL, 't'},
        {"title", required_argument, NULL, OPT_TITLE},
        CLI_FILTER_LONGOPTS,
        {NULL, 0, NULL, 0},
    };
    *o = (struct options){ .svg = {STICKFIG_SIDE, 0, 120, 200, 1 / DEFAULT_FPS, 0, 1, NULL, 0, 0} };
    int c;
    while ((c = getopt_long(argc, argv, "n:v:s:af:t:o:h", longopts, NULL)) != -1) {
        switch (c) {
        CLI_PICTURE_CASES(o->svg, 10000, "120x200");
        case 'a':
            o->svg.animate = 1;
            break;
        case 'f':
            o->svg.frame_time = 1 / cli_parse_double("--fps", optarg, 1e-3, 1e6);
            break;
        case 't':
            o->svg.frame_time = cli_parse_double("--frame-time", optarg, 1e-6, 1e3);
            break;
        case OPT_TITLE:
            o->svg.title = optarg;
            break;
        CLI_FILTER_CASES(usage, o->out_path);
        }
    }
    o->in_path = cli_single_operand(argc, argv, optind);
    if (!o->svg.title)
        o->svg.title = cli_input_name(o->in_path);
}

/* pos2svg's main: options, the positions, the SVG. */
int main(int argc, char **argv)
{
    struct options o;
    cli_init(argc, argv);
    parse_command_line(argc, argv, &o);

    struct matrix m;            /* frames x 48: the positions */
    struct diag d = {0, ""};
    npy_read_single(o.in_path, &m);
    if (stickfig_check(&m, &d) < 0)
        cli_fail(cli_input_name(o.in_path), &d);
    struct output out;
    cli_output_open(&out, o.out_path);
    if (svg_write(out.fp, &m, &o.svg, &d) < 0)
        cli_fail(o.out_path, &d);
    cli_output_commit(&out, o.out_path);
    matrix_free(&m);
    return 0;
}
