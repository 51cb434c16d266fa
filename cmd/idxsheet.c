/* idxsheet - the contact sheet of query results: idxquery's TSV in, one
 * self-contained HTML page with stick-figure strips of the query and its
 * matches out.  The page is lib/draw/sheet.c; the joint positions of a motion
 * come from bvh2pos's library (lib/body/bvhpos.c). */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "bvh.h"
#include "bvhpos.h"
#include "cli.h"
#include "io.h"
#include "sheet.h"
#include "skeleton.h"
#include "stickfig.h"

#define MAX_DIRS 64

/* Everything the command line says. */
struct options {
    const char *dirs[MAX_DIRS];
    size_t ndirs;
    const char *list_path, *in_path, *out_path;
    struct svg_opts svg;
};

/* Full help on stdout for --help (status 0), the hint otherwise. */
static void usage(int status)
{
    cli_usage(status,
        "Usage: %s [OPTION]... -d DIR [FILE]\n"
        "Write the contact sheet of idxquery's output FILE (TSV, with or without -H;\n"
        "standard input when FILE is absent or '-'): one self-contained HTML page with,\n"
        "for each query, the query's stick-figure strip, then a row per match with its\n"
        "rank, name, label, similarity, strip and a figure that plays the motion.\n"
        "Motion NAME is the file NAME.bvh or NAME.bvh.gz in a directory given by -d.\n"
        "\n"
        "  -d, --dir=DIR           look for motion files in DIR (repeatable, searched\n"
        "                          in order; at most %d)\n"
        "  -l, --list=FILE         motion files listed in FILE, one path a line (a\n"
        "                          motion's name is its file name without .bvh or\n"
        "                          .bvh.gz); looked up before the directories\n"
        "  -n, --poses=N           poses per strip (default 8)\n"
        "  -v, --view=VIEW         side (the default), front or top\n"
        "  -s, --size=WxH          pixels of one figure (default 90x150)\n"
        CLI_FILTER_HELP("       ")
        "\n"
        "A match whose file is missing or cannot be drawn is a row with a note.\n"
        "See idxsheet(1).\n"
        CLI_EXIT_STATUS_HELP,
        cli_program, MAX_DIRS);
}

/* Fill o from the command line; usage errors exit 2. */
static void parse_command_line(int argc, char **argv, struct options *o)
{
    static const struct option longopts[] = {
        {"dir", required_argument, NULL, 'd'},
        {"list", required_argument, NULL, 'l'},
        CLI_PICTURE_LONGOPTS,
        CLI_FILTER_LONGOPTS,
        {NULL, 0, NULL, 0},
    };
    int c;
    memset(o, 0, sizeof *o);
    o->svg = (struct svg_opts){STICKFIG_SIDE, 8, 90, 150, 1 / 120.0, 0, 0, NULL, 0, 0};
    while ((c = getopt_long(argc, argv, "d:l:n:v:s:o:h", longopts, NULL)) != -1) {
        switch (c) {
        case 'd':
            if (o->ndirs == MAX_DIRS)
                cli_usage_error("At most %d directories (-d) are searched.", MAX_DIRS);
            o->dirs[o->ndirs++] = optarg;
            break;
        case 'l':
            o->list_path = optarg;
            break;
        CLI_PICTURE_CASES(o->svg, 1000, "90x150");
        CLI_FILTER_CASES(usage, o->out_path);
        }
    }
    if (o->ndirs == 0 && !o->list_path)
        cli_usage_error("Give the motions' directory with -d DIR (or a list file with -l).");
    o->in_path = cli_single_operand(argc, argv, optind);
}

/* sheet_positions_fn: the canonical-body positions of a BVH file, as
 * bvh2pos writes them by default (body frame, body scale, file rate). */
static int positions(void *ctx, const char *path, struct matrix *pos, double *frame_time,
                     struct diag *d)
{
    struct input in;
    struct bvh b;
    struct bvhpos_opts o;
    skel_map map;
    unsigned missing = 0;      /* d names the missing joints */
    int rc = -1;
    (void)ctx;
    bvh_init(&b);
    bvhpos_defaults(&o);
    skel_map_clear(map);
    if (input_open(&in, path, d) < 0)
        return -1;
    if (bvh_read_header(&in, &b, d) == 0 &&
        bvhpos_read(&in, &b, &o, map, &missing, pos, d) == 0) {
        *frame_time = b.frame_time;
        rc = 0;
    }
    bvh_free(&b);
    input_close(&in);
    return rc;
}

/* idxsheet's main: options, the list and the results, the page. */
int main(int argc, char **argv)
{
    struct options o;
    struct sheet_entry *list = NULL;
    struct sheet_match *rows = NULL;
    size_t nlist = 0, nrows = 0;
    struct input in;
    struct output out;
    struct diag d = {0, ""};

    cli_init(argc, argv);
    parse_command_line(argc, argv, &o);
    if (o.list_path) {
        cli_input_open(&in, o.list_path);
        if (sheet_read_list(&in, &list, &nlist, &d) < 0)
            cli_fail(cli_input_name(o.list_path), &d);
        input_close(&in);
    }
    cli_input_open(&in, o.in_path);
    if (sheet_read_tsv(&in, &rows, &nrows, &d) < 0)
        cli_fail(cli_input_name(o.in_path), &d);
    input_close(&in);
    struct sheet_opts so = {o.dirs, o.ndirs, list, nlist, o.svg, positions, NULL};
    cli_output_open(&out, o.out_path);
    if (sheet_write(out.fp, rows, nrows, &so, &d) < 0)
        cli_fail(o.out_path, &d);
    cli_output_commit(&out, o.out_path);
    sheet_free_matches(rows, nrows);
    sheet_free_list(list, nlist);
    return 0;
}
