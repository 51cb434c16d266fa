/* pos2svg - draw canonical-body joint positions (bvh2pos output) as a strip
 * of stick figures, or one animated figure, in SVG.  The layout is in
 * lib/stickfig.c, the drawing in lib/svg.c. */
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

struct options {
    struct svg_opts svg;
    const char *in_path, *out_path;
    int n_given;
};

/* Full help on stdout for --help (status 0), the hint otherwise. */
static void usage(int status)
{
    if (status != 0) {
        cli_try_help();
        exit(status);
    }
    printf("Usage: %s [OPTION]... [FILE]\n"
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
           "  -o, --output=FILE       write FILE (atomically) instead of standard output\n"
           "  -h, --help              show this help and exit\n"
           "      --version           show the version and exit\n"
           "\n"
           "Left limbs red, right limbs blue.  See pos2svg(1).\n"
           "Exit status: 0 success, 1 bad input or failed write, 2 usage error.\n",
           cli_program, SVG_ANIMATE_KEYS_PER_SECOND, SVG_ANIMATE_MAX_KEYS, DEFAULT_FPS);
    exit(0);
}

/* Parse --size's WxH, each 16..8192 pixels. */
static void parse_size(const char *arg, struct svg_opts *o)
{
    const char *x = strchr(arg, 'x');
    char w[32];
    if (!x || (size_t)(x - arg) >= sizeof w)
        cli_usage_error("--size takes WIDTHxHEIGHT in pixels, such as 120x200, not '%s'.", arg);
    memcpy(w, arg, (size_t)(x - arg));
    w[x - arg] = '\0';
    o->cell_w = (double)cli_parse_long("--size's width", w, 16, 8192);
    o->cell_h = (double)cli_parse_long("--size's height", x + 1, 16, 8192);
}

/* Fill the options from the command line. */
static void parse_options(int argc, char **argv, struct options *op)
{
    enum { OPT_TITLE = 256 };
    static const struct option longopts[] = {
        {"poses", required_argument, NULL, 'n'},
        {"view", required_argument, NULL, 'v'},
        {"size", required_argument, NULL, 's'},
        {"animate", no_argument, NULL, 'a'},
        {"fps", required_argument, NULL, 'f'},
        {"frame-time", required_argument, NULL, 't'},
        {"title", required_argument, NULL, OPT_TITLE},
        {"output", required_argument, NULL, 'o'},
        {"help", no_argument, NULL, 'h'},
        {"version", no_argument, NULL, 'V'},
        {NULL, 0, NULL, 0},
    };
    int c, view;
    memset(op, 0, sizeof *op);
    op->svg = (struct svg_opts){STICKFIG_SIDE, 0, 120, 200, 1 / DEFAULT_FPS, 0, 1, NULL, 0, 0};
    while ((c = getopt_long(argc, argv, "n:v:s:af:t:o:h", longopts, NULL)) != -1) {
        switch (c) {
        case 'n':
            op->svg.n = (size_t)cli_parse_long("-n", optarg, 1, 10000);
            break;
        case 'v':
            if ((view = stickfig_view_parse(optarg)) < 0)
                cli_usage_error("--view takes side, front or top, not '%s'.", optarg);
            op->svg.view = view;
            break;
        case 's':
            parse_size(optarg, &op->svg);
            break;
        case 'a':
            op->svg.animate = 1;
            break;
        case 'f':
            op->svg.frame_time = 1 / cli_parse_double("--fps", optarg, 1e-3, 1e6);
            break;
        case 't':
            op->svg.frame_time = cli_parse_double("--frame-time", optarg, 1e-6, 1e3);
            break;
        case OPT_TITLE:
            op->svg.title = optarg;
            break;
        case 'o':
            op->out_path = optarg;
            break;
        case 'h':
            usage(0);
            break;
        case 'V':
            cli_version();
        default:
            usage(EXIT_USAGE);
        }
    }
    op->in_path = cli_single_operand(argc, argv, optind);
    if (!op->svg.title)
        op->svg.title = cli_input_name(op->in_path);
}

int main(int argc, char **argv)
{
    struct options op;
    struct matrix m;
    struct output out;
    struct diag d = {0, ""};

    cli_init(argc, argv);
    parse_options(argc, argv, &op);
    const char *name = cli_input_name(op.in_path);
    npy_read_single(op.in_path, &m);
    if (stickfig_check(&m, &d) < 0)
        cli_fail(name, &d);
    if (output_open(&out, op.out_path, &d) < 0)
        cli_fail(op.out_path, &d);
    if (svg_write(out.fp, &m, &op.svg, &d) < 0 || output_commit(&out, &d) < 0)
        cli_fail(op.out_path, &d);
    matrix_free(&m);
    return 0;
}
