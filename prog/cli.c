/* cli.c - command-line conventions every mocapidx program shares: its
 * name, messages, exit codes, option parsing, signal handlers. */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "config.h"
#include "cli.h"
#include "io.h"
#include "stickfig.h"

const char *cli_program = "mocapidx";

/* Remove temporary files left by outputs still open, then die of the
 * signal as the default action would. */
static void on_fatal_signal(int sig)
{
    output_abort_all();
    signal(sig, SIG_DFL);
    raise(sig);
}

/* Remember the program's base name for every message it prints, and make
 * an interrupted program remove its half-written -o file. */
void cli_init(int argc, char **argv)
{
    if (argc > 0 && argv[0] && argv[0][0]) {
        const char *slash = strrchr(argv[0], '/');
        cli_program = slash ? slash + 1 : argv[0];
    }
    static const int sigs[] = {SIGINT, SIGTERM, SIGHUP};
    for (size_t i = 0; i < sizeof sigs / sizeof sigs[0]; i++) {
        struct sigaction sa;
        if (sigaction(sigs[i], NULL, &sa) == 0 && sa.sa_handler == SIG_IGN)
            continue;   /* keep an inherited "ignore" */
        memset(&sa, 0, sizeof sa);
        sa.sa_handler = on_fatal_signal;
        sigaction(sigs[i], &sa, NULL);
    }
}

/* The name an input goes by in messages. */
const char *cli_input_name(const char *operand)
{
    if (!operand || strcmp(operand, "-") == 0)
        return "(standard input)";
    return operand;
}

/* Print "PROGRAM: FILE:LINE: " to stderr, omitting what is absent. */
static void print_prefix(const char *file, long line)
{
    if (file && line > 0)
        fprintf(stderr, "%s: %s:%ld: ", cli_program, file, line);
    else if (file)
        fprintf(stderr, "%s: %s: ", cli_program, file);
    else
        fprintf(stderr, "%s: ", cli_program);
}

/* The one input operand of a filter, or NULL for standard input. */
const char *cli_single_operand(int argc, char **argv, int first)
{
    if (argc - first > 1)
        cli_usage_error("Too many operands: '%s'; give at most one FILE.", argv[first + 1]);
    return first < argc ? argv[first] : NULL;
}

/* A filter's operand, none with --channels. */
const char *cli_channels_operand(int argc, char **argv, int first, int channels)
{
    const char *path = cli_single_operand(argc, argv, first);
    if (channels && path)
        cli_usage_error("--channels prints the fixed column names; it reads no FILE.");
    return path;
}

/* Report a library failure and exit 1, removing partial outputs. */
void cli_fail(const char *file, const struct diag *d)
{
    output_abort_all();
    print_prefix(file, d->line);
    fprintf(stderr, "%s\n", d->msg);
    exit(EXIT_BAD_INPUT);
}

/* Report a failure described in place and exit 1. */
void cli_die(const char *file, long line, const char *fmt, ...)
{
    va_list ap;
    output_abort_all();
    print_prefix(file, line);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    exit(EXIT_BAD_INPUT);
}

/* Print a warning and go on. */
void cli_warn(const char *file, long line, const char *fmt, ...)
{
    va_list ap;
    print_prefix(file, line);
    fputs("warning: ", stderr);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
}

/* Print "Try 'PROGRAM --help' for more information." to stderr. */
static void cli_try_help(void)
{
    fprintf(stderr, "Try '%s --help' for more information.\n", cli_program);
}

/* Every program's usage(status): for 0 (--help) the help, a printf format
 * and its arguments, on stdout and exit 0; otherwise the hint on stderr and
 * exit with status. */
void cli_usage(int status, const char *help, ...)
{
    if (status != 0) {
        cli_try_help();
        exit(status);
    }
    va_list ap;
    va_start(ap, help);
    vprintf(help, ap);
    va_end(ap);
    exit(0);
}

/* Report a usage error with the hint and exit 2. */
void cli_usage_error(const char *fmt, ...)
{
    va_list ap;
    output_abort_all();
    fprintf(stderr, "%s: ", cli_program);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    cli_try_help();
    exit(EXIT_USAGE);
}

/* --version for every program. */
void cli_version(void)
{
    printf("%s (%s) %s\n", cli_program, PACKAGE_NAME, PACKAGE_VERSION);
    printf("License: MIT. This is free software: you are free to change and redistribute it.\n");
    if (fflush(stdout) != 0 || ferror(stdout)) {
        fprintf(stderr, "%s: write error: %s\n", cli_program, strerror(errno));
        exit(EXIT_BAD_INPUT);
    }
    exit(EXIT_SUCCESS);
}

/* Parse a whole number option argument within [min, max]. */
long cli_parse_long(const char *option, const char *arg, long min, long max)
{
    char *end;
    errno = 0;
    long v = strtol(arg, &end, 10);
    if (end == arg || *end != '\0' || errno == ERANGE)
        cli_usage_error("%s takes a whole number, not '%s'.", option, arg);
    if (v < min || v > max)
        cli_usage_error("%s must be between %ld and %ld, not %ld.", option, min, max, v);
    return v;
}

/* Parse a real-number option argument within [min, max]. */
double cli_parse_double(const char *option, const char *arg, double min, double max)
{
    char *end;
    errno = 0;
    double v = strtod(arg, &end);
    if (end == arg || *end != '\0' || errno == ERANGE || !isfinite(v))
        cli_usage_error("%s takes a number, not '%s'.", option, arg);
    if (v < min || v > max)
        cli_usage_error("%s must be between %g and %g, not '%s'.", option, min, max, arg);
    return v;
}

/* --size WxH of the programs that draw figures. */
void cli_parse_size(const char *arg, const char *example, double *w, double *h)
{
    const char *x = strchr(arg, 'x');
    char width[32];
    if (!x || (size_t)(x - arg) >= sizeof width)
        cli_usage_error("--size takes WIDTHxHEIGHT in pixels, such as %s, not '%s'.", example, arg);
    memcpy(width, arg, (size_t)(x - arg));
    width[x - arg] = '\0';
    *w = (double)cli_parse_long("--size's width", width, 16, 8192);
    *h = (double)cli_parse_long("--size's height", x + 1, 16, 8192);
}

/* --view of the programs that draw figures. */
int cli_parse_view(const char *arg)
{
    int view = stickfig_view_parse(arg);
    if (view < 0)
        cli_usage_error("--view takes side, front or top, not '%s'.", arg);
    return view;
}
