/* mat2txt - print the .npy matrices of a stream as whitespace-separated text. */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"
#include "io.h"
#include "npy.h"
#include "text.h"

/* Everything the command line says. */
struct options {
    const char *in_path, *out_path;
    const char *sep;            /* between numbers */
    int digits;
};

/* Full help on stdout for --help (status 0), the hint otherwise. */
static void usage(int status)
{
    cli_usage(status,
        "Usage: %s [OPTION]... [FILE]\n"
        "Print the matrices of the .npy stream FILE (standard input when FILE is\n"
        "absent or '-'; gzip is read transparently) as text: one row per line,\n"
        "numbers separated by one space, a blank line between matrices.\n"
        "\n"
        "  -p, --precision=DIGITS  significant digits, 1..%d (default %d: every\n"
        "                          number reads back exactly)\n"
        "  -d, --delimiter=SEP     put SEP between numbers (default ' '; '\\t' is a tab)\n"
        CLI_FILTER_HELP("       ")
        "\n"
        CLI_EXIT_STATUS_HELP,
        cli_program, TEXT_DIGITS_MAX, TEXT_DIGITS_DEFAULT);
}

/* Fill o from the command line; usage errors exit 2. */
static void parse_command_line(int argc, char **argv, struct options *o)
{
    static const struct option longopts[] = {
        {"precision", required_argument, NULL, 'p'},
        {"delimiter", required_argument, NULL, 'd'},
        CLI_FILTER_LONGOPTS,
        {NULL, 0, NULL, 0},
    };
    *o = (struct options){ .sep = " ", .digits = TEXT_DIGITS_DEFAULT };
    int c;
    while ((c = getopt_long(argc, argv, "p:d:o:h", longopts, NULL)) != -1) {
        switch (c) {
        case 'p':
            o->digits = (int)cli_parse_long("-p", optarg, 1, TEXT_DIGITS_MAX);
            break;
        case 'd':
            o->sep = strcmp(optarg, "\\t") == 0 ? "\t" : optarg;
            if (*o->sep == '\0' || strpbrk(o->sep, "\n\r"))
                cli_usage_error("-d takes a non-empty delimiter without line breaks.");
            break;
        CLI_FILTER_CASES(usage, o->out_path);
        }
    }
    o->in_path = cli_single_operand(argc, argv, optind);
}

/* cli_array_fn: one array as text, after a blank line unless it is the
 * first; -1 on a write error (output_commit reports it). */
static int print_one(void *ctx, struct matrix *m, const char *name, long index, FILE *fp)
{
    const struct options *o = ctx;
    (void)name;
    if (index > 1 && putc('\n', fp) == EOF)
        return -1;
    return text_write(fp, m, o->digits, o->sep);
}

/* mat2txt's main: every array of the stream as text, a blank line between. */
CLI_RUN_MAIN(cli_each_array, print_one)
