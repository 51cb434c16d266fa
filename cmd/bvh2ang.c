/* bvh2ang - the rotation channels of a BVH motion as a frames x channels
 * .npy matrix (position channels dropped), or their column names. */
#include <getopt.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "bodyroot.h"
#include "bvh.h"
#include "cli.h"
#include "io.h"
#include "npy.h"

/* Full help on stdout for --help (status 0), the hint otherwise. */
static void usage(int status)
{
    if (status != 0) {
        cli_try_help();
        exit(status);
    }
    printf("Usage: %s [OPTION]... [FILE]\n"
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
           "      --repr=REPR         rotation representation: euler (default: the\n"
           "                          file's angles), unwrap (euler without 360-degree\n"
           "                          jumps over time), expmap (3 per joint, radians),\n"
           "                          quat (4 per joint: w x y z), 6d (6 per joint: the\n"
           "                          first two columns of the rotation matrix)\n"
           "      --strict            frame lines after the Frames: count are an error\n"
           "                          (default: a warning; the first Frames: are read)\n"
           "  -o, --output=FILE       write FILE (atomically) instead of standard output\n"
           "  -h, --help              show this help and exit\n"
           "      --version           show the version and exit\n"
           "\n"
           "Exit status: 0 success, 1 bad input or failed write, 2 usage error.\n",
           cli_program);
    exit(0);
}

/* Output rows buffered before each fwrite: 32 KiB (few pages to fault in). */
#define SINK_BYTES ((size_t)1 << 15)

/* The streaming writer: converts each row bvh_read_frames hands over and
 * writes it through a fixed buffer, so memory stays O(row + buffer). */
struct sink {
    struct bvh_converter conv;
    FILE *fp;                   /* NULL: check the input, write nothing */
    double *buf;
    size_t used, cap;           /* doubles */
    int write_failed;           /* an fwrite failed: output_commit says why */
};

/* Write the buffered values (little-endian doubles, as .npy '<f8'). */
static int sink_flush(struct sink *s)
{
    if (!s->fp || s->used == 0) {
        s->used = 0;
        return 0;
    }
    const uint16_t one = 1;
    if (!*(const unsigned char *)&one)
        for (size_t i = 0; i < s->used; i++) {
            uint64_t u;
            memcpy(&u, s->buf + i, 8);
            u = __builtin_bswap64(u);
            memcpy(s->buf + i, &u, 8);
        }
    size_t n = s->used;
    s->used = 0;
    if (fwrite(s->buf, sizeof *s->buf, n, s->fp) != n) {
        s->write_failed = 1;
        return -1;
    }
    return 0;
}

/* bvh_row_fn: convert one row into the buffer, flushing it when full. */
static int sink_row(void *ctx, const double *row, struct diag *d)
{
    struct sink *s = ctx;
    (void)d;
    if (s->cap - s->used < s->conv.out_cols && sink_flush(s) < 0)
        return -1;
    bvh_convert_row(&s->conv, row, s->buf + s->used);
    s->used += s->conv.out_cols;
    return 0;
}

/* Convert the motion to the output, row by row: the header first, from
 * Frames: (ceil(frames / stride) rows), then each row as its line is
 * parsed.  A failure exits through cli_fail, which removes a -o temporary
 * file; on standard output the rows before the bad line are written and
 * the reader then sees an array shorter than its header says. */
static void stream_motion(struct input *in, struct bvh *b, const struct matrix *all,
                          const struct bvh_column *cols, size_t ncols, size_t stride, int strict,
                          int repr, int radians, struct output *out, const char *name,
                          const char *out_path)
{
    struct diag d = {0, ""};
    struct sink s = {0};
    if (bvh_converter_init(&s.conv, cols, ncols, repr, radians, &d) < 0)
        cli_fail(name, &d);
    unsigned long long rows = b->frames_declared ? (b->frames_declared - 1) / stride + 1 : 0;
    s.cap = SINK_BYTES / sizeof *s.buf;
    if (s.cap < s.conv.out_cols)
        s.cap = s.conv.out_cols;
    if (!(s.buf = malloc((s.cap ? s.cap : 1) * sizeof *s.buf)))
        cli_die(name, 0, "Out of memory.");
    /* A shape over the limit cannot be written; the input is still read so
     * it fails as it would otherwise (truncated, or too many rows). */
    int fits = rows <= SIZE_MAX && matrix_check_shape((size_t)rows, s.conv.out_cols, NULL) == 0;
    if (fits) {
        s.fp = out->fp;
        npy_write_header(out->fp, rows, s.conv.out_cols);   /* errors surface in output_commit */
    }
    int rc = all->data ? bvh_replay_rows(all, cols, ncols, stride, sink_row, &s, &d)
        : bvh_read_frames(in, b, cols, ncols, stride, strict, sink_row, &s, &d);
    if (rc == 0)
        rc = sink_flush(&s);
    if (rc < 0 && s.write_failed) {
        if (output_commit(out, &d) < 0)
            cli_fail(out_path, &d);
        cli_die(out_path, 0, "Cannot write the output.");
    }
    if (rc < 0) {
        sink_flush(&s);         /* the rows before the bad line, then the error */
        cli_fail(name, &d);
    }
    if (!fits) {
        matrix_check_shape((size_t)rows, s.conv.out_cols, &d);
        cli_fail(name, &d);
    }
    bvh_converter_free(&s.conv);
    free(s.buf);
}

enum { OPT_CHANNELS = 256, OPT_RADIANS, OPT_NO_ROOT, OPT_STRIDE, OPT_STRICT,
       OPT_REPR, OPT_VERSION };

int main(int argc, char **argv)
{
    static const struct option longopts[] = {
        {"channels", no_argument, NULL, OPT_CHANNELS},
        {"radians", no_argument, NULL, OPT_RADIANS},
        {"no-root-rotation", no_argument, NULL, OPT_NO_ROOT},
        {"exclude", required_argument, NULL, 'x'},
        {"stride", required_argument, NULL, OPT_STRIDE},
        {"strict", no_argument, NULL, OPT_STRICT},
        {"repr", required_argument, NULL, OPT_REPR},
        {"output", required_argument, NULL, 'o'},
        {"help", no_argument, NULL, 'h'},
        {"version", no_argument, NULL, OPT_VERSION},
        {NULL, 0, NULL, 0},
    };
    int channels = 0, radians = 0, no_root = 0, strict = 0, repr = BVH_REPR_EULER, c;
    long stride = 1;
    const char *out_path = NULL;
    const char **exclude = calloc((size_t)argc + 1, sizeof *exclude);
    size_t nexclude = 0;

    cli_init(argc, argv);
    if (!exclude)
        cli_die(NULL, 0, "Out of memory.");
    while ((c = getopt_long(argc, argv, "x:o:h", longopts, NULL)) != -1) {
        switch (c) {
        case OPT_CHANNELS:
            channels = 1;
            break;
        case OPT_RADIANS:
            radians = 1;
            break;
        case OPT_NO_ROOT:
            no_root = 1;
            break;
        case 'x':
            exclude[nexclude++] = optarg;
            break;
        case OPT_STRIDE:
            stride = cli_parse_long("--stride", optarg, 1, 1000000000L);
            break;
        case OPT_STRICT:
            strict = 1;
            break;
        case OPT_REPR:
            if ((repr = bvh_repr_parse(optarg)) < 0)
                cli_usage_error("--repr takes euler, unwrap, expmap, quat or 6d, not '%s'.", optarg);
            break;
        case 'o':
            out_path = optarg;
            break;
        case 'h':
            usage(0);
            break;
        case OPT_VERSION:
            cli_version();
        default:
            usage(EXIT_USAGE);
        }
    }
    const char *in_path = cli_single_operand(argc, argv, optind);
    const char *name = cli_input_name(in_path);

    struct input in;
    struct output out;
    struct diag d = {0, ""};
    struct bvh b;
    struct bvh_column *cols;
    size_t ncols;

    bvh_init(&b);
    if (input_open(&in, in_path, &d) < 0)
        cli_fail(name, &d);
    if (bvh_read_header(&in, &b, &d) < 0)
        cli_fail(name, &d);
    struct matrix all = {0, 0, NULL};   /* the frames, when the body root needs them */
    if (no_root && bvh_body_root_needs_motion(&b)) {
        if (bvh_all_columns(&b, &cols, &ncols, &d) < 0 ||
            bvh_read_motion(&in, &b, cols, ncols, 1, strict, &all, &d) < 0)
            cli_fail(name, &d);
        free(cols);
        if (bvh_body_root_columns(&b, bvh_body_root(&b, &all), exclude, nexclude, &cols, &ncols, &d) < 0)
            cli_fail(name, &d);
    } else if (bvh_rotation_columns(&b, no_root, exclude, nexclude, &cols, &ncols, &d) < 0)
        cli_fail(name, &d);
    if (output_open(&out, out_path, &d) < 0)
        cli_fail(out_path, &d);
    if (channels) {
        char **names;
        size_t nnames;
        if (bvh_column_names(&b, cols, ncols, repr, &names, &nnames, &d) < 0)
            cli_fail(name, &d);
        for (size_t i = 0; i < nnames; i++)
            fprintf(out.fp, "%s\n", names[i]);
        bvh_free_names(names, nnames);
    } else {
        stream_motion(&in, &b, &all, cols, ncols, (size_t)stride, strict, repr, radians,
                      &out, name, out_path);
        if (b.extra_lines == 1)
            cli_warn(name, b.extra_first, "Frames: says %llu but 1 more frame line follows; "
                     "it is ignored.", b.frames_declared);
        else if (b.extra_lines > 1)
            cli_warn(name, b.extra_first, "Frames: says %llu but %llu more frame lines follow "
                     "(lines %ld-%ld); they are ignored.", b.frames_declared, b.extra_lines,
                     b.extra_first, b.extra_last);
    }
    input_close(&in);
    if (output_commit(&out, &d) < 0)
        cli_fail(out_path, &d);
    free(cols);
    matrix_free(&all);
    free(exclude);
    bvh_free(&b);
    return 0;
}
