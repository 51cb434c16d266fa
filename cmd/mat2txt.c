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
    if (status != 0) {
        cli_try_help();
        exit(status);
    }
    printf("Usage: %s [OPTION]... [FILE]\n"
           "Print the matrices of the .npy stream FILE (standard input when FILE is\n"
           "absent or '-'; gzip is read transparently) as text: one row per line,\n"
           "numbers separated by one space, a blank line between matrices.\n"
           "\n"
           "  -p, --precision=DIGITS  significant digits, 1..%d (default %d: every\n"
           "                          number reads back exactly)\n"
           "  -d, --delimiter=SEP     put SEP between numbers (default ' '; '\\t' is a tab)\n"
           "  -o, --output=FILE       write FILE (atomically) instead of standard output\n"
           CLI_COMMON_HELP("           ")
           "\n"
           CLI_EXIT_STATUS_HELP,
           cli_program, TEXT_DIGITS_MAX, TEXT_DIGITS_DEFAULT);
    exit(0);
}

/* Fill o from the command line; usage errors exit 2. */
static void parse_command_line(int argc, char **argv, struct options *o)
{
    static const struct option longopts[] = {
        {"precision", required_argument, NULL, 'p'},
        {"delimiter", required_argument, NULL, 'd'},
        {"output", required_argument, NULL, 'o'},
        CLI_COMMON_LONGOPTS,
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
        case 'o':
            o->out_path = optarg;
            break;
        CLI_COMMON_CASES(usage);
        }
    }
    o->in_path = cli_single_operand(argc, argv, optind);
}

/* mat2txt's main: every array of the stream as text, a blank line between. */
int main(int argc, char **argv)
{
    struct options o;
    struct input in;
    struct output out;
    struct matrix m;
    long count = 0;

    cli_init(argc, argv);
    parse_command_line(argc, argv, &o);
    const char *name = cli_input_name(o.in_path);
    cli_input_open(&in, o.in_path);
    cli_output_open(&out, o.out_path);
    while (cli_npy_next(&in, name, &count, &m) == 1) {
        int wrc = count > 1 && putc('\n', out.fp) == EOF
                      ? -1 : text_write(out.fp, &m, o.digits, o.sep);
        matrix_free(&m);
        if (wrc < 0)
            break;      /* output_commit reports the write error */
    }
    input_close(&in);
    cli_output_commit(&out, o.out_path);
    return 0;
}
