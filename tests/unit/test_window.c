/* test_window - drive lib/feature/window.c from tests/matwin.bats.
 *
 *   test_window parse NAME...            "BASELEN START END" or "no" per name
 *   test_window spans ROWS LEN HOP RULE  "START END" per window (RULE end,
 *                                        drop or short), or the error
 *   test_window source START END STRIDE  the source span, or the error
 *   test_window seconds SEC FT STRIDE MAX  the rows, or the error
 *   test_window suppress NAME:SIM...     the entries kept by non-maximum
 *                                        suppression of that ranked list
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "window.h"

static char **names;

/* The name of entry i, for window_table_init. */
static const char *name_of(const void *ctx, uint64_t i)
{
    (void)ctx;
    return names[i];
}

/* Run the command named by argv[1]; see the comment above. */
int main(int argc, char **argv)
{
    struct diag d = {0, ""};
    if (argc >= 2 && strcmp(argv[1], "parse") == 0) {
        for (int i = 2; i < argc; i++) {
            size_t len;
            uint64_t a, b;
            if (window_parse_name(argv[i], &len, &a, &b))
                printf("%zu %llu %llu\n", len, (unsigned long long)a, (unsigned long long)b);
            else
                puts("no");
        }
        return 0;
    }
    if (argc == 6 && strcmp(argv[1], "spans") == 0) {
        struct window_span *w;
        size_t n;
        enum window_last last = strcmp(argv[5], "drop") == 0    ? WINDOW_LAST_DROP
                                : strcmp(argv[5], "short") == 0 ? WINDOW_LAST_SHORT
                                                                : WINDOW_LAST_END;
        if (window_spans(strtoul(argv[2], NULL, 10), strtoul(argv[3], NULL, 10),
                         strtoul(argv[4], NULL, 10), last, &w, &n, &d) < 0) {
            printf("error: %s\n", d.msg);
            return 1;
        }
        for (size_t i = 0; i < n; i++)
            printf("%zu %zu\n", w[i].start, w[i].end);
        free(w);
        return 0;
    }
    if (argc == 5 && strcmp(argv[1], "source") == 0) {
        double a, b;
        if (window_source_span(strtoull(argv[2], NULL, 10), strtoull(argv[3], NULL, 10),
                               strtoull(argv[4], NULL, 10), &a, &b, &d) < 0) {
            printf("error: %s\n", d.msg);
            return 1;
        }
        printf("%.17g %.17g\n", a, b);
        return 0;
    }
    if (argc == 6 && strcmp(argv[1], "seconds") == 0) {
        size_t rows;
        if (window_seconds_to_rows(strtod(argv[2], NULL), strtod(argv[3], NULL),
                                   strtoul(argv[4], NULL, 10), strtoul(argv[5], NULL, 10),
                                   &rows, &d) < 0) {
            printf("error: %s\n", d.msg);
            return 1;
        }
        printf("%zu\n", rows);
        return 0;
    }
    if (argc >= 2 && strcmp(argv[1], "suppress") == 0) {
        size_t n = (size_t)(argc - 2);
        names = calloc(n + 1, sizeof *names);
        struct query_match *m = calloc(n + 1, sizeof *m);
        struct window_table t;
        if (!names || !m)
            return 1;
        for (size_t i = 0; i < n; i++) {
            names[i] = argv[i + 2];
            m[i].entry = i;
        }
        if (window_table_init(&t, n, name_of, NULL, &d) < 0 ||
            window_suppress(&t, m, &n, 0, &d) < 0) {
            printf("error: %s\n", d.msg);
            return 1;
        }
        for (size_t i = 0; i < n; i++)
            puts(names[m[i].entry]);
        window_table_free(&t);
        free(m);
        free(names);
        return 0;
    }
    fprintf(stderr, "usage: test_window parse|spans|source|seconds|suppress ...\n");
    return 2;
}
