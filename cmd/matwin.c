/* matwin - cut a frames matrix into overlapping windows: a .npy stream. */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"
#include "io.h"
#include "npy.h"
#include "window.h"

/* A length or hop as given: a number of rows, or seconds ("2s", "0.5s"). */
struct duration {
    const char *option, *arg;   /* arg NULL: not given */
};

/* Everything the command line says. */
struct options {
    struct duration length, hop;
    double frame_time;          /* 0: not given */
    size_t stride;
    enum window_last last;
    const char *spans_path, *out_path, *in_path;
};

/* Full help on stdout for --help (status 0), the hint otherwise. */
static void usage(int status)
{
    cli_usage(status,
        "Usage: %s [OPTION]... [FILE]\n"
        "Cut the frames x n .npy matrix FILE (standard input when FILE is absent\n"
        "or '-'; gzip read transparently) into overlapping windows of its rows and\n"
        "write them as a .npy stream: one array per window, in order.\n"
        "\n"
        "  -l, --length=LEN    window length: N rows, or Ts seconds (e.g. 2s);\n"
        "                      default 60 rows\n"
        "  -p, --hop=LEN       distance between window starts, N rows or Ts\n"
        "                      seconds; default a quarter of the length (at least 1)\n"
        "  -t, --frame-time=S  seconds between source frames (the BVH Frame Time);\n"
        "                      needed for lengths in seconds\n"
        "      --stride=K      each row is every Kth source frame (bvh2ang\n"
        "                      --stride K): spans are in source frames, and a row\n"
        "                      lasts K frame times (default 1)\n"
        "      --last=RULE     the frames after the last whole window: end (one\n"
        "                      more whole window ending at the last frame; the\n"
        "                      default), drop (left out) or short (one shorter window)\n"
        "  -s, --spans=FILE    write the windows' spans to FILE (atomically): an\n"
        "                      N x 2 .npy matrix of [start, end) source frames\n"
        CLI_FILTER_HELP("   ")
        "\n"
        "A motion no longer than one window gives one window: the whole motion.\n"
        CLI_EXIT_STATUS_HELP,
        cli_program);
}

enum { OPT_STRIDE = 256, OPT_LAST };

/* Fill o from the command line; every bad option is a usage error. */
static void parse_command_line(int argc, char **argv, struct options *o)
{
    static const struct option longopts[] = {
        {"length", required_argument, NULL, 'l'},
        {"hop", required_argument, NULL, 'p'},
        CLI_FRAME_TIME_LONGOPT,
        {"stride", required_argument, NULL, OPT_STRIDE},
        {"last", required_argument, NULL, OPT_LAST},
        {"spans", required_argument, NULL, 's'},
        CLI_FILTER_LONGOPTS,
        {NULL, 0, NULL, 0},
    };
    static const char *const rules[] = {"end", "drop", "short"};
    int c;
    memset(o, 0, sizeof *o);
    o->length.option = "--length";
    o->hop.option = "--hop";
    o->stride = 1;
    while ((c = getopt_long(argc, argv, "l:p:t:s:o:h", longopts, NULL)) != -1) {
        switch (c) {
        case 'l':
            o->length.arg = optarg;
            break;
        case 'p':
            o->hop.arg = optarg;
            break;
        CLI_FRAME_TIME_CASE(o->frame_time);
        case OPT_STRIDE:
            o->stride = (size_t)cli_parse_long("--stride", optarg, 1, 1000000);
            break;
        case OPT_LAST:
            for (c = 0; c < 3 && strcmp(optarg, rules[c]) != 0; c++)
                ;
            if (c == 3)
                cli_usage_error("--last takes end, drop or short, not '%s'.", optarg);
            o->last = (enum window_last)c;
            break;
        case 's':
            o->spans_path = optarg;
            break;
        CLI_FILTER_CASES(usage, o->out_path);
        }
    }
    o->in_path = cli_single_operand(argc, argv, optind);
    if (o->spans_path && o->out_path && strcmp(o->spans_path, o->out_path) == 0)
        cli_usage_error("--spans and -o name the same file '%s'.", o->out_path);
}

/* A duration option as rows (dflt when not given): a whole number of
 * rows, or seconds with an 's' suffix, which need --frame-time. */
static size_t duration_rows(const struct duration *du, const struct options *o, size_t dflt)
{
    if (!du->arg)
        return dflt;
    size_t len = strlen(du->arg), rows;
    if (len == 0 || du->arg[len - 1] != 's')
        return (size_t)cli_parse_long(du->option, du->arg, 1, (long)(MATRIX_MAX_ELEMENTS));
    if (o->frame_time == 0)
        cli_usage_error("%s '%s' is in seconds; give the frame time with --frame-time.",
                        du->option, du->arg);
    char *num = cli_malloc(NULL, len);
    memcpy(num, du->arg, len - 1);
    num[len - 1] = '\0';
    double sec = cli_parse_double(du->option, num, 1e-9, 1e9);
    struct diag d = {0, ""};
    if (window_seconds_to_rows(sec, o->frame_time, o->stride, MATRIX_MAX_ELEMENTS, &rows, &d) < 0)
        cli_usage_error("%s '%s': %s", du->option, du->arg, d.msg);
    free(num);
    return rows;
}

/* Write the N x 2 span matrix (source frames) of the windows to sp. */
static void write_spans(struct output *sp, const char *path, const struct window_span *w,
                        size_t n, size_t stride)
{
    struct matrix m;
    struct diag d = {0, ""};
    if (matrix_alloc(&m, n, 2, &d) < 0)
        cli_fail(path, &d);
    for (size_t i = 0; i < n; i++)
        if (window_source_span(w[i].start, w[i].end, stride, &MATRIX_AT(&m, i, 0),
                               &MATRIX_AT(&m, i, 1), &d) < 0)
            cli_fail(path, &d);
    npy_write(sp->fp, &m);      /* output_commit reports a write error */
    matrix_free(&m);
}

/* matwin's main: options, the matrix, its windows (and their spans). */
int main(int argc, char **argv)
{
    struct options o;
    struct matrix x;
    struct window_span *w;
    struct output out, sp;
    struct diag d = {0, ""};
    size_t n;

    cli_init(argc, argv);
    parse_command_line(argc, argv, &o);
    size_t length = duration_rows(&o.length, &o, 60);
    size_t hop = duration_rows(&o.hop, &o, length / 4 > 0 ? length / 4 : 1);
    const char *name = cli_input_name(o.in_path);
    npy_read_single(o.in_path, &x);
    if (window_spans(x.rows, length, hop, o.last, &w, &n, &d) < 0)
        cli_fail(name, &d);
    if (o.spans_path)
        cli_output_open(&sp, o.spans_path);
    cli_output_open(&out, o.out_path);
    for (size_t i = 0; i < n; i++)
        if (npy_write_data(out.fp, w[i].end - w[i].start, x.cols, MATRIX_ROW(&x, w[i].start)) < 0)
            break;          /* output_commit reports the write error */
    if (o.spans_path)
        write_spans(&sp, o.spans_path, w, n, o.stride);
    cli_output_commit(&out, o.out_path);
    if (o.spans_path)
        cli_output_commit(&sp, o.spans_path);
    free(w);
    matrix_free(&x);
    return 0;
}
