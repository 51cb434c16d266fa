/* bvh2pos - the joint positions of a BVH motion by forward kinematics, on
 * the canonical 16-joint body or every joint, as a frames x (3 x joints)
 * .npy matrix (or the canonical bones' directions), or its column names. */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "bodyframe.h"
#include "bvh.h"
#include "bvhpos.h"
#include "cli.h"
#include "io.h"
#include "npy.h"
#include "skeleton.h"

/* Full help on stdout for --help (status 0), the hint otherwise. */
static void usage(int status)
{
    cli_usage(status,
        "Usage: %s [OPTION]... [FILE]\n"
        "Write the joint positions of the BVH motion FILE (standard input when FILE\n"
        "is absent or '-'; gzip is read transparently), computed by forward\n"
        "kinematics, as a .npy matrix: one row per frame, x y z per joint, y up.\n"
        "\n"
        "      --joints=SET        canonical (default: hips chest neck head lshoulder\n"
        "                          lelbow lwrist rshoulder relbow rwrist lhip lknee\n"
        "                          lankle rhip rknee rankle) or all (every joint in\n"
        "                          file order)\n"
        "  -m, --map=FILE          CANONICAL<TAB>JOINT lines that override the\n"
        "                          built-in rules finding the canonical joints\n"
        "      --frame=FRAME       body (default: origin at the hips and the floor,\n"
        "                          heading removed) or world (the file's place)\n"
        "      --up=AXIS           the file's up axis, y or z (default: detected)\n"
        "      --scale=SCALE       body (default: divide by the body size, legs plus\n"
        "                          spine along the bones) or none (the file's units)\n"
        "      --fps=N             resample to N frames per second, by linear\n"
        "                          interpolation of positions (default: the file's)\n"
        "      --bones             write the 15 canonical bones' unit directions\n"
        "                          (frames x 45, as pos2dir makes them) instead of\n"
        "                          the positions; not with --joints all\n"
        "      --local             with --bones, append pos2dir --local's 27 columns:\n"
        "                          the arms' bones and neck-head in the chest's frame,\n"
        "                          the legs' in the pelvis' (frames x 72)\n"
        "      --channels          print the column names (JOINT.x ..., or BONE.x ...\n"
        "                          with --bones, then FRAME:BONE.x ... with --local),\n"
        "                          one per line, instead of the matrix\n"
        CLI_FILTER_HELP("       ")
        "\n"
        CLI_EXIT_STATUS_HELP,
        cli_program);
}

/* Everything the command line says. */
struct options {
    struct bvhpos_opts pos;
    const char *map_path, *out_path, *in_path;
    int channels;
};

enum { OPT_JOINTS = 256, OPT_FRAME, OPT_UP, OPT_SCALE, OPT_BONES, OPT_LOCAL };

/* Fill o from the command line; usage errors exit 2. */
static void parse_command_line(int argc, char **argv, struct options *o)
{
    static const struct option longopts[] = {
        {"joints", required_argument, NULL, OPT_JOINTS},
        {"map", required_argument, NULL, 'm'},
        {"frame", required_argument, NULL, OPT_FRAME},
        {"up", required_argument, NULL, OPT_UP},
        {"scale", required_argument, NULL, OPT_SCALE},
        CLI_FPS_LONGOPT,
        {"bones", no_argument, NULL, OPT_BONES},
        {"local", no_argument, NULL, OPT_LOCAL},
        CLI_CHANNELS_LONGOPT,
        CLI_FILTER_LONGOPTS,
        {NULL, 0, NULL, 0},
    };
    int c;
    memset(o, 0, sizeof *o);
    bvhpos_defaults(&o->pos);
    while ((c = getopt_long(argc, argv, "m:o:h", longopts, NULL)) != -1) {
        switch (c) {
        case OPT_JOINTS:
            if (strcmp(optarg, "canonical") && strcmp(optarg, "all"))
                cli_usage_error("--joints takes canonical or all, not '%s'.", optarg);
            o->pos.all_joints = strcmp(optarg, "all") == 0;
            break;
        case 'm':
            o->map_path = optarg;
            break;
        case OPT_FRAME:
            if (strcmp(optarg, "body") && strcmp(optarg, "world"))
                cli_usage_error("--frame takes body or world, not '%s'.", optarg);
            o->pos.frame = strcmp(optarg, "world") == 0 ? BVHPOS_WORLD : BVHPOS_BODY;
            break;
        case OPT_UP:
            if (strcmp(optarg, "y") && strcmp(optarg, "z"))
                cli_usage_error("--up takes y or z, not '%s'.", optarg);
            o->pos.up = optarg[0] == 'z' ? BODY_UP_Z : BODY_UP_Y;
            break;
        case OPT_SCALE:
            if (strcmp(optarg, "body") && strcmp(optarg, "none"))
                cli_usage_error("--scale takes body or none, not '%s'.", optarg);
            o->pos.scale_body = strcmp(optarg, "body") == 0;
            break;
        CLI_FPS_CASE(o->pos.fps);
        case OPT_BONES:
            o->pos.bones = 1;
            break;
        case OPT_LOCAL:
            o->pos.local = 1;
            break;
        CLI_CHANNELS_CASE(o->channels);
        CLI_FILTER_CASES(usage, o->out_path);
        }
    }
    if (o->pos.bones && o->pos.all_joints)
        cli_usage_error("--bones gives the canonical bones' directions, so it cannot be "
                        "used with --joints all.");
    if (o->pos.local && !o->pos.bones)
        cli_usage_error("--local adds columns to the bones' directions, so it needs --bones.");
    o->in_path = cli_single_operand(argc, argv, optind);
}

/* Read the frames, compute the positions or the bones' directions, or fail
 * with the mapping's message; warn about frame lines after the Frames:
 * count. */
static void compute(struct input *in, struct bvh *b, const struct options *o, skel_map map,
                    const char *name, struct matrix *out)
{
    struct diag d = {0, ""};
    unsigned missing;
    if (bvhpos_read(in, b, &o->pos, map, &missing, out, &d) < 0)
        cli_fail_skeleton(name, b, missing, &d);
    cli_bvh_warn_extra(name, b);
}

/* bvh2pos's main: options, header, map, then the names or the positions. */
int main(int argc, char **argv)
{
    struct options o;
    struct input in;
    struct output out;
    struct diag d = {0, ""};
    struct bvh b;
    skel_map map;

    cli_init(argc, argv);
    parse_command_line(argc, argv, &o);
    const char *name = cli_input_name(o.in_path);
    skel_map_clear(map);
    cli_bvh_open(&in, &b, o.in_path);
    if (o.map_path)
        cli_skel_map_read(o.map_path, &b, map);
    struct matrix m = {0, 0, NULL};
    char **names = NULL;
    size_t nnames = 0;
    if (o.channels && bvhpos_column_names(&b, &o.pos, &names, &nnames, &d) < 0)
        cli_fail(name, &d);
    if (!o.channels)
        compute(&in, &b, &o, map, name, &m);
    input_close(&in);
    cli_output_open(&out, o.out_path);
    for (size_t i = 0; i < nnames; i++)
        fprintf(out.fp, "%s\n", names[i]);
    if (!o.channels)
        npy_write(out.fp, &m);
    cli_output_commit(&out, o.out_path);
    bvh_free_names(names, nnames);
    matrix_free(&m);
    bvh_free(&b);
    return 0;
}
