/* bvh2ang - the rotation channels of a BVH motion as a frames x channels
 * .npy matrix (position channels dropped), or their column names. */
#include <getopt.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include "bodyroot.h"
#include "bvh.h"
#include "cli.h"
#include "io.h"
#include "npy.h"
#include "resample.h"

/* Everything the command line says. */
struct options {
    const char *in_path, *out_path;
    const char **exclude;       /* -x JOINT, nexclude of them */
    size_t nexclude, stride;
    double fps;                 /* --fps; 0: not given */
    int channels, radians, no_root, strict, repr;
};

/* Full help on stdout for --help (status 0), the hint otherwise. */
static void usage(int status)
{
    cli_usage(status,
        "Usage: %s [OPTION]... [FILE]\n"
        "Write the rotation channels of the BVH motion FILE (standard input when\n"
        "FILE is absent or '-'; gzip is read transparently) as a .npy matrix: one\n"
        "row per frame, one column per rotation channel in file order, each\n"
        "joint's channels in its own order; every position channel is dropped.\n"
        "\n"
        "      --channels          print the column names (JOINT.Xrotation ...), one\n"
        "                          per line, instead of the matrix\n"
        "      --radians           angles in radians (default: degrees, as in BVH)\n"
        "      --no-root-rotation  drop the rotation channels of the body root (the\n"
        "                          first joint whose positions change) and above\n"
        "  -x, --exclude=JOINT     drop JOINT's rotation channels (repeatable)\n"
        "      --stride=N          keep every Nth frame, starting at the first\n"
        "                          (default 1: every frame)\n"
        "      --fps=N             N frames a second: every Mth frame when the file's\n"
        "                          rate is M times N, else each joint's rotation\n"
        "                          interpolated between the frames around each time\n"
        "                          k/N (Euler angles angle by angle); not with\n"
        "                          --stride\n"
        "      --repr=REPR         rotation representation: euler (default: the\n"
        "                          file's angles), unwrap (euler without 360-degree\n"
        "                          jumps over time), expmap (3 per joint, radians),\n"
        "                          quat (4 per joint: w x y z), 6d (6 per joint: the\n"
        "                          first two columns of the rotation matrix)\n"
        "      --strict            frame lines after the Frames: count are an error\n"
        "                          (default: a warning; the first Frames: are read)\n"
        CLI_FILTER_HELP("       ")
        "\n"
        CLI_EXIT_STATUS_HELP,
        cli_program);
}

enum { OPT_STRIDE = 256, OPT_REPR };

/* Fill o from the command line; usage errors exit 2. */
static void parse_command_line(int argc, char **argv, struct options *o)
{
    const struct option longopts[] = {      /* the flags set o's ints themselves */
        {"channels", no_argument, &o->channels, 1},
        {"radians", no_argument, &o->radians, 1},
        {"no-root-rotation", no_argument, &o->no_root, 1},
        {"exclude", required_argument, NULL, 'x'},
        {"stride", required_argument, NULL, OPT_STRIDE},
        CLI_FPS_LONGOPT,
        {"strict", no_argument, &o->strict, 1},
        {"repr", required_argument, NULL, OPT_REPR},
        CLI_FILTER_LONGOPTS,
        {NULL, 0, NULL, 0},
    };
    *o = (struct options){ .stride = 1, .repr = BVH_REPR_EULER };
    o->exclude = cli_malloc(NULL, ((size_t)argc + 1) * sizeof *o->exclude);
    int c, strided = 0;
    while ((c = getopt_long(argc, argv, "x:o:h", longopts, NULL)) != -1) {
        switch (c) {
        case 'x':
            o->exclude[o->nexclude++] = optarg;
            break;
        case OPT_STRIDE:
            o->stride = (size_t)cli_parse_long("--stride", optarg, 1, 1000000000L);
            strided = 1;
            break;
        CLI_FPS_CASE(o->fps);
        case OPT_REPR:
            if ((o->repr = bvh_repr_parse(optarg)) < 0)
                cli_usage_error("--repr takes euler, unwrap, expmap, quat or 6d, not '%s'.", optarg);
            break;
        CLI_FILTER_CASES(usage, o->out_path);
        }
    }
    o->in_path = cli_single_operand(argc, argv, optind);
    if (strided && o->fps > 0)
        cli_usage_error("--fps and --stride both choose the frames; give one.");
}

/* Output rows buffered before each fwrite: 32 KiB (few pages to fault in). */
#define SINK_BYTES ((size_t)1 << 15)

/* What bvh_read_frames hands each row to: the converter and the writer. */
struct sink {
    struct bvh_converter conv;
    struct npy_writer w;
};

/* bvh_row_fn: convert one row into the writer's buffer. */
static int sink_row(void *ctx, const double *row, struct diag *d)
{
    struct sink *s = ctx;
    (void)d;
    double *dst = npy_writer_reserve(&s->w, s->conv.out_cols);
    if (!dst)
        return -1;
    bvh_convert_row(&s->conv, row, dst);
    return 0;
}

/* Convert the motion to the output, row by row: the header first, from
 * Frames: (ceil(frames / stride) rows), then each row as its line is
 * parsed.  A failure exits through cli_fail, which removes a -o temporary
 * file; on standard output the rows before the bad line are written and
 * the reader then sees an array shorter than its header says. */
static void stream_motion(struct input *in, struct bvh *b, const struct matrix *all,
                          const struct bvh_column *cols, size_t ncols,
                          const struct options *o, struct output *out, const char *name)
{
    struct diag d = {0, ""};
    struct sink s;
    if (bvh_converter_init(&s.conv, cols, ncols, o->repr, o->radians, &d) < 0)
        cli_fail(name, &d);
    unsigned long long rows = b->frames_declared ? (b->frames_declared - 1) / o->stride + 1 : 0;
    /* A shape over the limit cannot be written; the input is still read so
     * it fails as it would otherwise (truncated, or too many rows). */
    int fits = rows <= SIZE_MAX && matrix_check_shape((size_t)rows, s.conv.out_cols, NULL) == 0;
    if (npy_writer_open(&s.w, fits ? out->fp : NULL, rows, s.conv.out_cols, SINK_BYTES, &d) < 0)
        cli_fail(name, &d);
    int rc = all->data ? bvh_replay_rows(all, cols, ncols, o->stride, sink_row, &s, &d)
        : bvh_read_frames(in, b, cols, ncols, o->stride, o->strict, sink_row, &s, &d);
    if (rc == 0)
        rc = npy_writer_flush(&s.w);
    if (rc < 0 && s.w.failed) {
        cli_output_commit(out, o->out_path);
        cli_die(o->out_path, 0, "Cannot write the output.");
    }
    if (rc < 0) {
        npy_writer_flush(&s.w);     /* the rows before the bad line, then the error */
        cli_fail(name, &d);
    }
    if (!fits) {
        matrix_check_shape((size_t)rows, s.conv.out_cols, &d);
        cli_fail(name, &d);
    }
    bvh_converter_free(&s.conv);
    npy_writer_free(&s.w);
}

/* The chosen columns of every frame into m: from the frames already read
 * into all, or from the input. */
static void read_columns(struct input *in, struct bvh *b, const struct matrix *all,
                         const struct bvh_column *cols, size_t ncols, const struct options *o,
                         struct matrix *m, const char *name)
{
    struct diag d = {0, ""};
    if (!all->data) {
        if (bvh_read_motion(in, b, cols, ncols, 1, o->strict, m, &d) < 0)
            cli_fail(name, &d);
        return;
    }
    if (matrix_alloc(m, all->rows, ncols, &d) < 0)
        cli_fail(name, &d);
    for (size_t i = 0; i < all->rows; i++)
        for (size_t j = 0; j < ncols; j++)
            MATRIX_ROW(m, i)[j] = MATRIX_ROW(all, i)[cols[j].source];
}

/* --fps at a rate that is not a whole fraction of the file's: the frames
 * at times k / fps, each joint's rotation interpolated between the two
 * frames around (bvh_convert_between), written as one matrix. */
static void write_resampled(struct input *in, struct bvh *b, const struct matrix *all,
                            const struct bvh_column *cols, size_t ncols, double step,
                            const struct options *o, struct output *out, const char *name)
{
    struct diag d = {0, ""};
    struct matrix m, res;
    struct bvh_converter conv;
    size_t rows;
    read_columns(in, b, all, cols, ncols, o, &m, name);
    if (bvh_converter_init(&conv, cols, ncols, o->repr, o->radians, &d) < 0 ||
        resample_rows(m.rows, step, &rows, &d) < 0 ||
        matrix_alloc(&res, rows, conv.out_cols, &d) < 0)
        cli_fail(name, &d);
    for (size_t k = 0; k < rows; k++) {
        size_t i;
        double w;
        resample_at(step, k, m.rows, &i, &w);
        if (w == 0)
            bvh_convert_row(&conv, MATRIX_ROW(&m, i), MATRIX_ROW(&res, k));
        else
            bvh_convert_between(&conv, MATRIX_ROW(&m, i), MATRIX_ROW(&m, i + 1), w,
                                MATRIX_ROW(&res, k));
    }
    npy_write(out->fp, &res);   /* write errors surface at the commit */
    bvh_converter_free(&conv);
    matrix_free(&res);
    matrix_free(&m);
}

/* The input rows per output row of --fps, from the Frame Time; a whole
 * number becomes o->stride (and 0 is returned: stream as --stride does). */
static double fps_step(const struct bvh *b, struct options *o, const char *name)
{
    struct diag d = {0, ""};
    double step;
    if (!(b->frame_time > 0))
        cli_die(name, b->frame_time_line, "The Frame Time is %g, so --fps cannot resample "
                "the take (it must be above 0).", b->frame_time);
    if (resample_step(b->frame_time, o->fps, &step, &d) < 0)
        cli_fail(name, &d);
    if (step >= 1 && step == floor(step) && step <= 1e9) {
        o->stride = (size_t)step;
        return 0;
    }
    return step;
}

/* Print the output's column names, one per line (--channels). */
static void print_names(const struct bvh *b, const struct bvh_column *cols, size_t ncols,
                        int repr, FILE *fp, const char *name)
{
    char **names;
    size_t nnames;
    struct diag d = {0, ""};
    if (bvh_column_names(b, cols, ncols, repr, &names, &nnames, &d) < 0)
        cli_fail(name, &d);
    for (size_t i = 0; i < nnames; i++)
        fprintf(fp, "%s\n", names[i]);
    bvh_free_names(names, nnames);
}

/* The columns bvh2ang writes, chosen by o from the header in b; when the
 * body root can only be found from the motion, its frames are read into
 * *all first (else *all stays empty). */
static void choose_columns(struct input *in, struct bvh *b, const struct options *o,
                           const char *name, struct matrix *all, struct bvh_column **cols,
                           size_t *ncols)
{
    struct diag d = {0, ""};
    *all = (struct matrix){0, 0, NULL};
    if (o->no_root && bvh_body_root_needs_motion(b)) {
        if (bvh_all_columns(b, cols, ncols, &d) < 0 ||
            bvh_read_motion(in, b, *cols, *ncols, 1, o->strict, all, &d) < 0)
            cli_fail(name, &d);
        free(*cols);
        if (bvh_body_root_columns(b, bvh_body_root(b, all), o->exclude, o->nexclude,
                                  cols, ncols, &d) < 0)
            cli_fail(name, &d);
    } else if (bvh_rotation_columns(b, o->no_root, o->exclude, o->nexclude, cols, ncols, &d) < 0)
        cli_fail(name, &d);
}

/* bvh2ang's main: options, header, columns, then names or the streamed rows. */
int main(int argc, char **argv)
{
    struct options o;
    struct input in;
    struct output out;
    struct bvh b;
    struct matrix all;          /* the frames, when the body root needs them */
    struct bvh_column *cols;
    size_t ncols;

    cli_init(argc, argv);
    parse_command_line(argc, argv, &o);
    const char *name = cli_input_name(o.in_path);
    cli_bvh_open(&in, &b, o.in_path);
    choose_columns(&in, &b, &o, name, &all, &cols, &ncols);
    double step = o.fps > 0 && !o.channels ? fps_step(&b, &o, name) : 0;
    cli_output_open(&out, o.out_path);
    if (o.channels) {
        print_names(&b, cols, ncols, o.repr, out.fp, name);
    } else if (step > 0) {
        write_resampled(&in, &b, &all, cols, ncols, step, &o, &out, name);
        cli_bvh_warn_extra(name, &b);
    } else {
        stream_motion(&in, &b, &all, cols, ncols, &o, &out, name);
        cli_bvh_warn_extra(name, &b);
    }
    input_close(&in);
    cli_output_commit(&out, o.out_path);
    free(cols);
    matrix_free(&all);
    free(o.exclude);
    bvh_free(&b);
    return 0;
}
