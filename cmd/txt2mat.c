/* txt2mat - turn whitespace-separated text into a .npy matrix (or stream). */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include "cli.h"
#include "io.h"
#include "npy.h"
#include "text.h"

/* Everything the command line says. */
struct options {
    const char *in_path, *out_path;
    int split;                  /* -s: one array per block of rows */
};

/* Full help on stdout for --help (status 0), the hint otherwise. */
static void usage(int status)
{
    cli_usage(status,
        "Usage: %s [OPTION]... [FILE]\n"
        "Read a matrix written as text (one row per line, numbers separated by\n"
        "spaces or tabs, '#' starting a comment, blank lines skipped) from FILE or\n"
        "standard input (gzip read transparently) and write it as one .npy array.\n"
        "\n"
        "  -s, --split         a blank line ends a matrix: write one array per block\n"
        "                      of rows, as a .npy stream (what mat2txt prints)\n"
        CLI_FILTER_HELP("   ")
        "\n"
        "Every row must hold as many numbers as the first; NaN, infinities and\n"
        "input without any number are errors.\n"
        CLI_EXIT_STATUS_HELP,
        cli_program);
}

/* Fill o from the command line; usage errors exit 2. */
static void parse_command_line(int argc, char **argv, struct options *o)
{
    static const struct option longopts[] = {
        {"split", no_argument, NULL, 's'},
        CLI_FILTER_LONGOPTS,
        {NULL, 0, NULL, 0},
    };
    *o = (struct options){ .split = 0 };
    int c;
    while ((c = getopt_long(argc, argv, "so:h", longopts, NULL)) != -1) {
        switch (c) {
        case 's':
            o->split = 1;
            break;
        CLI_FILTER_CASES(usage, o->out_path);
        }
    }
    o->in_path = cli_single_operand(argc, argv, optind);
}

/* cli_filter_fn: read the text's matrix (with -s, each block of rows)
 * from in, the input named name, and write each as a .npy array to fp;
 * fail (exit 1) on bad text or when there is no number at all. */
static void convert(void *ctx, struct input *in, const char *name, FILE *fp)
{
    int split = ((const struct options *)ctx)->split;
    struct diag d = {0, ""};
    struct matrix m;
    long count = 0;
    int rc;
    while ((rc = text_read(in, &m, split, &d)) == 1) {
        int wrc = npy_write(fp, &m);
        matrix_free(&m);
        count++;
        if (wrc < 0 || !split)
            break;      /* output_commit reports a write error */
    }
    if (rc < 0)
        cli_fail(name, &d);
    if (count == 0)
        cli_die(name, 0, "The input holds no numbers; there is no matrix to write.");
}

/* txt2mat's main: the text's matrix (or, with -s, each block) as .npy. */
CLI_RUN_MAIN(cli_filter, convert)
