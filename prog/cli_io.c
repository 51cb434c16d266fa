/* cli_io.c - the programs' side of input and output: open the input, open
 * the output, commit it or fail, read a .npy matrix or a stream of them,
 * allocate or fail.  Every failure exits through cli_fail / cli_die (so:
 * programs only; the library returns a struct diag instead). */
#include <stdlib.h>
#include <string.h>
#include "bvh.h"
#include "cli.h"
#include "npy.h"
#include "skeleton.h"

/* --map: read the file at path into map, or fail naming it. */
void cli_skel_map_read(const char *path, const struct bvh *b, long *map)
{
    struct input in;
    struct diag d = {0, ""};
    cli_input_open(&in, path);
    if (skel_map_read(&in, b, map, &d) < 0)
        cli_fail(cli_input_name(path), &d);
    input_close(&in);
}

/* A failed canonical body: the mapping's message, or d's. */
noreturn void cli_fail_skeleton(const char *name, const struct bvh *b, unsigned missing,
                                const struct diag *d)
{
    char *msg = missing ? skel_missing_message(b, missing) : NULL;
    if (msg)
        cli_die(name, 0, "%s", msg);
    cli_fail(name, d);
}

/* --channels: no operand, the column names on standard output. */
noreturn void cli_print_columns(int argc, char **argv, int first, int n,
                                void (*name)(int c, char *buf, size_t size))
{
    char buf[64];
    cli_channels_operand(argc, argv, first, 1);
    for (int c = 0; c < n; c++) {
        name(c, buf, sizeof buf);
        puts(buf);
    }
    if (fflush(stdout) != 0 || ferror(stdout))
        cli_die(NULL, 0, "Cannot write the column names to standard output.");
    exit(0);
}

/* Open an input operand or fail with its name and the reason. */
void cli_input_open(struct input *in, const char *path)
{
    struct diag d = {0, ""};
    if (input_open(in, path, &d) < 0)
        cli_fail(cli_input_name(path), &d);
}

/* Open -o FILE (or standard output) or fail. */
void cli_output_open(struct output *out, const char *path)
{
    struct diag d = {0, ""};
    if (output_open(out, path, &d) < 0)
        cli_fail(path, &d);
}

/* Commit -o FILE (or flush standard output) or fail. */
void cli_output_commit(struct output *out, const char *path)
{
    struct diag d = {0, ""};
    if (output_commit(out, &d) < 0)
        cli_fail(path, &d);
}

/* The name an output goes by in messages. */
const char *cli_output_name(const char *path)
{
    return !path || strcmp(path, "-") == 0 ? "(standard output)" : path;
}

/* Allocate or exit: the one out-of-memory message of the programs. */
void *cli_malloc(const char *file, size_t n)
{
    void *p = malloc(n ? n : 1);
    if (!p)
        cli_die(file, 0, "Out of memory.");
    return p;
}

/* A bad array of a stream, named by its position after the first. */
void cli_fail_array(const char *name, long index, const struct diag *d)
{
    if (index > 1)
        cli_die(name, 0, "Array %ld of the stream: %s", index, d->msg);
    cli_fail(name, d);
}

/* For programs that handle a stream of matrices, one result per array:
 * the next array of in (named name in messages) into m.  *count is the
 * number of arrays read so far (start it at 0).  Returns 1 for an array,
 * 0 at the end of the stream.  A stream without any array, or a bad array,
 * fails (exit 1); a bad array after the first is named by its position:
 * "Array 2 of the stream: ...". */
static int cli_npy_next(struct input *in, const char *name, long *count, struct matrix *m)
{
    struct diag d = {0, ""};
    int rc = npy_read(in, m, &d);
    if (rc < 0)
        cli_fail_array(name, *count + 1, &d);
    if (rc == 0 && *count == 0)
        cli_die(name, 0, "The input is empty; a .npy matrix was expected.");
    *count += rc;
    return rc;
}

/* A filter's frame (txt2mat, cli_each_array): see cli.h. */
void cli_filter(const char *in_path, const char *out_path, cli_filter_fn *fn, void *ctx)
{
    struct input in;
    struct output out;
    cli_input_open(&in, in_path);
    cli_output_open(&out, out_path);
    fn(ctx, &in, cli_input_name(in_path), out.fp);
    input_close(&in);
    cli_output_commit(&out, out_path);
}

/* What cli_each_array hands cli_filter: the program's fn and its ctx. */
struct each_array {
    cli_array_fn *fn;
    void *ctx;
};

/* cli_filter_fn of cli_each_array: every array of in to e->fn, in order. */
static void each_array(void *ctx, struct input *in, const char *name, FILE *fp)
{
    const struct each_array *e = ctx;
    struct matrix m;
    long count = 0;
    while (cli_npy_next(in, name, &count, &m) == 1) {
        int rc = e->fn(e->ctx, &m, name, count, fp);
        matrix_free(&m);
        if (rc < 0)
            break;
    }
}

/* One result per array of the input stream, in order. */
void cli_each_array(const char *in_path, const char *out_path, cli_array_fn *fn, void *ctx)
{
    struct each_array e = {fn, ctx};
    cli_filter(in_path, out_path, each_array, &e);
}

/* cli_matrix_filter's output: m to the named output (NULL or "-": stdout),
 * committed, or fail. */
static void npy_write_single(const char *path, const struct matrix *m)
{
    struct output out;
    cli_output_open(&out, path);
    npy_write(out.fp, m);   /* a write error surfaces at the commit */
    cli_output_commit(&out, path);
}

/* Programs that handle one matrix: read the first, warn about the rest. */
void npy_read_single(const char *path, struct matrix *m)
{
    struct input in;
    struct diag d = {0, ""};
    const char *name = cli_input_name(path);
    cli_input_open(&in, path);
    int rc = npy_read(&in, m, &d);
    if (rc < 0)
        cli_fail(name, &d);
    if (rc == 0)
        cli_die(name, 0, "The input is empty; a .npy matrix was expected.");
    int at_end = input_at_eof(&in, &d);
    if (at_end < 0)
        cli_fail(name, &d);
    if (!at_end)
        cli_warn(name, 0, "more data follows the first array; only the first is used.");
    input_close(&in);
}

/* One matrix in, one out (pos2dir, pos2limb): see cli.h. */
void cli_matrix_filter(const char *in_path, const char *out_path, cli_matrix_fn *fn,
                       const void *ctx)
{
    struct matrix in, out;
    struct diag d = {0, ""};
    npy_read_single(in_path, &in);
    if (fn(ctx, &in, &out, &d) < 0)
        cli_fail(cli_input_name(in_path), &d);
    matrix_free(&in);
    npy_write_single(out_path, &out);
    matrix_free(&out);
}

/* Read the header of the BVH file path (NULL or "-": standard input) into
 * b, leaving in at the first frame line; fail naming it (bvh2ang, bvh2pos). */
void cli_bvh_open(struct input *in, struct bvh *b, const char *path)
{
    struct diag d = {0, ""};
    bvh_init(b);
    cli_input_open(in, path);
    if (bvh_read_header(in, b, &d) < 0)
        cli_fail(cli_input_name(path), &d);
}

/* The frame lines after a BVH file's Frames: count, read but ignored. */
void cli_bvh_warn_extra(const char *name, const struct bvh *b)
{
    if (b->extra_lines == 1)
        cli_warn(name, b->extra_first, "Frames: says %llu but 1 more frame line follows; "
                 "it is ignored.", b->frames_declared);
    else if (b->extra_lines > 1)
        cli_warn(name, b->extra_first, "Frames: says %llu but %llu more frame lines follow "
                 "(lines %ld-%ld); they are ignored.", b->frames_declared, b->extra_lines,
                 b->extra_first, b->extra_last);
}
