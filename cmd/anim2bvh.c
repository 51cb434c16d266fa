/* anim2bvh - one animation of an FBX, glTF, Collada ... file (read with
 * libassimp) as BVH text, for the rest of the toolkit. */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "anim.h"
#include "cli.h"
#include "io.h"

/* Everything the command line says. */
struct options {
    const char *animation;      /* -a: name or index, NULL for the first */
    int list;                   /* --list */
    double fps;                 /* --fps, 0 for the keys' own rate */
    const char *out_path;       /* -o */
    const char *in_path;        /* FILE, NULL or "-" for standard input */
};

/* Full help on stdout for --help (status 0), the hint otherwise. */
static void usage(int status)
{
    cli_usage(status,
        "Usage: %s [OPTION]... [FILE]\n"
        "Write one animation of FILE (FBX, glTF/GLB, Collada, BVH and the other\n"
        "formats libassimp reads; standard input when FILE is absent or '-') as BVH\n"
        "text: the animated nodes and mesh bones with their ancestors as the\n"
        "skeleton, rotations as Zrotation Yrotation Xrotation in degrees, position\n"
        "channels on the root and on joints whose translation moves.\n"
        "\n"
        "  -a, --animation=NAME|INDEX  convert the animation of that name, else that\n"
        "                          0-based index (default: the first)\n"
        "  -l, --list              list the animations instead: index, duration in\n"
        "                          seconds, frames and frame rate anim2bvh would\n"
        "                          write, 'keys' or 'resampled', name (tab-separated)\n"
        "      --fps=N             sample the animation at N frames per second\n"
        "                          (0.001 to %g; default: the keys' own rate when they\n"
        "                          lie on a uniform grid, else %g)\n"
        CLI_FILTER_HELP("       ")
        "\n"
        CLI_EXIT_STATUS_HELP,
        cli_program, ANIM_MAX_FPS, ANIM_DEFAULT_FPS);
}

/* Fill o from the command line; usage errors exit 2. */
static void parse_command_line(int argc, char **argv, struct options *o)
{
    enum { OPT_FPS = 256 };
    int c;
    static const struct option longopts[] = {
        {"animation", required_argument, NULL, 'a'},
        {"list", no_argument, NULL, 'l'},
        {"fps", required_argument, NULL, OPT_FPS},
        CLI_FILTER_LONGOPTS,
        {NULL, 0, NULL, 0},
    };
    memset(o, 0, sizeof *o);
    while ((c = getopt_long(argc, argv, "a:lo:h", longopts, NULL)) != -1) {
        switch (c) {
        case 'a':
            o->animation = optarg;
            break;
        case 'l':
            o->list = 1;
            break;
        case OPT_FPS:
            o->fps = cli_parse_double("--fps", optarg, 1e-3, ANIM_MAX_FPS);
            break;
        CLI_FILTER_CASES(usage, o->out_path);
        }
    }
    o->in_path = cli_single_operand(argc, argv, optind);
    if (o->list && o->animation)
        cli_usage_error("--list lists every animation; it takes no -a.");
}

/* Print a name with control characters shown as '?'. */
static void put_name(FILE *fp, const char *s)
{
    for (; *s; s++)
        putc((unsigned char)*s < 0x20 || *s == 0x7f ? '?' : *s, fp);
}

/* --list: one line per animation. */
static int list(FILE *fp, const struct anim_file *f, double fps, struct diag *d)
{
    for (size_t i = 0; i < anim_count(f); i++) {
        struct anim_info in;
        if (anim_describe(f, i, fps, &in, d) < 0)
            return (int)i;
        fprintf(fp, "%zu\t%.6g\t%zu\t%.6g\t%s\t", i, in.seconds, in.frames, in.fps,
                in.on_grid > 0 ? "keys" : in.on_grid == 0 ? "resampled" : "none");
        put_name(fp, in.name);
        putc('\n', fp);
    }
    return -1;
}

/* Warn about what the BVH cannot hold. */
static void warn(const char *name, unsigned w)
{
    if (w & ANIM_WARN_UNKNOWN_NODE)
        cli_warn(name, 0, "A channel of the animation names no node of the scene; it is ignored.");
    if (w & ANIM_WARN_SCALE_NONUNIFORM)
        cli_warn(name, 0, "A node has a non-uniform scale; BVH offsets take its mean.");
    if (w & ANIM_WARN_SCALE_ANIMATED)
        cli_warn(name, 0, "A scale changes during the animation; BVH offsets keep the first frame's.");
}

/* Convert the chosen animation of f to BVH text on out (exit 1 on failure). */
static void convert(const struct options *o, const char *name, const struct anim_file *f,
                    struct output *out)
{
    struct anim_bvh b;
    struct diag d = {0, ""};
    size_t index;
    if (anim_select(f, o->animation, &index, &d) < 0 || anim_convert(f, index, o->fps, &b, &d) < 0)
        cli_fail(name, &d);
    warn(name, b.warnings);
    if (anim_write_bvh(out->fp, &b, &d) < 0)
        cli_fail(o->out_path, &d);
    anim_bvh_free(&b);
}

/* anim2bvh: parse, import, list or convert, commit the output. */
int main(int argc, char **argv)
{
    struct options o;
    cli_init(argc, argv);
    parse_command_line(argc, argv, &o);

    const char *name = cli_input_name(o.in_path);
    struct anim_file f;
    struct diag d = {0, ""};
    if (anim_load(&f, o.in_path, &d) < 0)
        cli_fail(name, &d);
    struct output out;
    cli_output_open(&out, o.out_path);
    int bad = o.list ? list(out.fp, &f, o.fps, &d) : (convert(&o, name, &f, &out), -1);
    if (bad >= 0)
        cli_die(name, 0, "Animation %d: %s", bad, d.msg);
    anim_close(&f);
    cli_output_commit(&out, o.out_path);
    return 0;
}
