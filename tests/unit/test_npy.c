/* test_npy.c - library-level checks of lib/base/npy.c and lib/base/text.c, run by
 * tests/npy.bats, tests/mat2txt.bats and tests/txt2mat.bats.
 *
 *   test_npy header TEXT      parse a header dict: "ROWS COLS f8|f4"
 *   test_npy read FILE        read a stream through input_open: a line per
 *                             array "ROWS x COLS: v v v ..." then "end"
 *   test_npy mem FILE         the same through input_open_memory
 *   test_npy roundtrip        write and read back many shapes bit for bit,
 *                             checking the header layout of each
 *   test_npy bigclaim         headers that claim huge arrays with few bytes
 *   test_npy text             text_read / text_write checks
 *
 * Errors print "error: LINE: MESSAGE" and exit 1; failed checks print
 * "FAIL: ..." and exit 1; success exits 0.
 */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <unistd.h>
#include "io.h"
#include "npy.h"
#include "check.h"
#include "text.h"

#if defined(__SANITIZE_ADDRESS__)
#define UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define UNDER_ASAN 1
#endif
#endif

/* Print a diag the way the bats files expect, and exit 1. */
static int report(const struct diag *d)
{
    printf("error: %ld: %s\n", d->line, d->msg);
    return 1;
}

/* Read every array of an opened input and print it; for "read" and "mem". */
static int dump_stream(struct input *in)
{
    struct diag d = {0, ""};
    struct matrix m;
    int rc;
    while ((rc = npy_read(in, &m, &d)) == 1) {
        printf("%zu x %zu:", m.rows, m.cols);
        for (size_t i = 0; i < m.rows * m.cols && i < 64; i++)
            printf(" %.17g", m.data[i]);
        putchar('\n');
        matrix_free(&m);
    }
    CHECK(m.data == NULL && m.rows == 0 && m.cols == 0, "a failed or final read left data behind");
    if (rc < 0)
        return report(&d);
    printf("end\n");
    return 0;
}

/* A deterministic stream of awkward doubles: signs, zeros, denormals,
 * extremes and ordinary values, for the round trip. */
static double awkward(uint64_t *state)
{
    static const double special[] = {0.0, -0.0, DBL_MIN, -DBL_MIN, DBL_MAX, -DBL_MAX,
                                     DBL_TRUE_MIN, 1.0 / 3, 0.1, -1e300, 1e-300, 1.0};
    *state = *state * 6364136223846793005u + 1442695040888963407u;
    uint64_t u = *state >> 11;
    if (u % 5 == 0)
        return special[(u / 5) % (sizeof special / sizeof special[0])];
    double x = (double)u / (double)(1ull << 53);
    return (x - 0.5) * pow(10.0, (double)((int)(u % 41) - 20));
}

/* Write many shapes with npy_write to one stream and read them back. */
static int roundtrip(void)
{
    static const size_t shapes[][2] = {{1, 1}, {2, 3}, {3, 2}, {1, 93}, {100, 93}, {0, 0},
                                       {0, 5}, {5, 0}, {17, 1}, {1, 100000}, {300, 300}};
    size_t count = sizeof shapes / sizeof shapes[0];
    struct matrix in[sizeof shapes / sizeof shapes[0]];
    struct diag d = {0, ""};
    uint64_t state = 42;
    FILE *fp = tmpfile();
    if (!fp)
        return 2;
    for (size_t s = 0; s < count; s++) {
        if (matrix_alloc(&in[s], shapes[s][0], shapes[s][1], &d) < 0)
            return report(&d);
        for (size_t i = 0; i < in[s].rows * in[s].cols; i++)
            in[s].data[i] = awkward(&state);
        long start = ftell(fp);
        CHECK(npy_write(fp, &in[s]) == 0, "npy_write failed");
        fflush(fp);
        long end = ftell(fp);
        /* The header: magic, version 1.0, HLEN, dict, padding, '\n'. */
        unsigned char pre[10];
        fseek(fp, start, SEEK_SET);
        CHECK(fread(pre, 1, 10, fp) == 10, "short preamble");
        size_t hlen = (size_t)pre[8] | (size_t)pre[9] << 8;
        char hdr[256] = "";
        CHECK(hlen < sizeof hdr && fread(hdr, 1, hlen, fp) == hlen, "bad HLEN %zu", hlen);
        char want[256];
        int wn = snprintf(want, sizeof want,
                          "{'descr': '<f8', 'fortran_order': False, 'shape': (%zu, %zu), }",
                          shapes[s][0], shapes[s][1]);
        CHECK(memcmp(pre, "\x93NUMPY\x01\x00", 8) == 0, "bad magic or version");
        CHECK((10 + hlen) % 64 == 0, "10 + HLEN = %zu is not a multiple of 64", 10 + hlen);
        CHECK(hlen > 0 && hdr[hlen - 1] == '\n', "header does not end with a newline");
        CHECK(strncmp(hdr, want, (size_t)wn) == 0, "header %.*s, expected %s", (int)hlen, hdr, want);
        for (size_t i = (size_t)wn; i + 1 < hlen; i++)
            CHECK(hdr[i] == ' ', "padding byte %zu is %d, not a space", i, hdr[i]);
        CHECK((size_t)(end - start) == 10 + hlen + 8 * in[s].rows * in[s].cols,
              "array %zu takes %ld bytes", s, end - start);
        fseek(fp, end, SEEK_SET);
    }
    rewind(fp);
    /* Read the stream back through a memory input and through a file. */
    struct input input;
    fseek(fp, 0, SEEK_END);
    long total = ftell(fp);
    rewind(fp);
    unsigned char *buf = malloc((size_t)total);
    size_t len = buf ? fread(buf, 1, (size_t)total, fp) : 0;
    CHECK(len == (size_t)total, "could not re-read the stream");
    for (int pass = 0; pass < 2; pass++) {
        if (pass == 0)
            input_open_memory(&input, buf, len, "memory");
        else {
            char path[] = "/tmp/test_npy.XXXXXX";
            int tfd = mkstemp(path);
            if (tfd < 0 || write(tfd, buf, len) != (ssize_t)len)
                return 2;
            close(tfd);
            if (input_open(&input, path, &d) < 0)
                return report(&d);
            unlink(path);
        }
        for (size_t s = 0; s < count; s++) {
            struct matrix out;
            int rc = npy_read(&input, &out, &d);
            CHECK(rc == 1, "pass %d: array %zu not read: %s", pass, s, d.msg);
            if (rc != 1)
                break;
            CHECK(out.rows == in[s].rows && out.cols == in[s].cols, "pass %d: shape %zu x %zu",
                  pass, out.rows, out.cols);
            CHECK(memcmp(out.data, in[s].data, 8 * out.rows * out.cols) == 0,
                  "pass %d: array %zu differs", pass, s);
            matrix_free(&out);
        }
        struct matrix none;
        CHECK(npy_read(&input, &none, &d) == 0, "pass %d: no clean end of stream", pass);
        CHECK(input_at_eof(&input, &d) == 1, "pass %d: not at end", pass);
        input_close(&input);
    }
    for (size_t s = 0; s < count; s++)
        matrix_free(&in[s]);
    free(buf);
    fclose(fp);
    if (!failures)
        printf("ok: %zu arrays round-tripped\n", count);
    return failures ? 1 : 0;
}

/* Build a header-only .npy in memory claiming shape (rows, cols). */
static size_t claim(unsigned char *buf, const char *shape, size_t body_bytes)
{
    char dict[128];
    int n = snprintf(dict, sizeof dict, "{'descr': '<f8', 'fortran_order': False, 'shape': %s, }",
                     shape);
    size_t total = ((size_t)n + 11 + 63) / 64 * 64;
    memcpy(buf, "\x93NUMPY\x01\x00", 8);
    buf[8] = (unsigned char)((total - 10) & 0xff);
    buf[9] = (unsigned char)((total - 10) >> 8);
    memcpy(buf + 10, dict, (size_t)n);
    memset(buf + 10 + n, ' ', total - 10 - (size_t)n - 1);
    buf[total - 1] = '\n';
    memset(buf + total, 0, body_bytes);
    return total + body_bytes;
}

/* Huge claims are refused before allocation or cost only what is present.
 * Outside AddressSanitizer the address space is capped at 1 GiB, so a
 * reader that allocated what the header promises would fail with "Out of
 * memory" instead of reporting the truncation. */
static int bigclaim(void)
{
#ifndef UNDER_ASAN
    struct rlimit rl = {(rlim_t)1 << 30, (rlim_t)1 << 30};
    setrlimit(RLIMIT_AS, &rl);
#endif
    static const struct {
        const char *shape;
        const char *expect;
    } cases[] = {
        {"(1000000000, 1000000000)", "exceeds the limit"},
        {"(18446744073709551615, 2)", "too large"},
        {"(4294967296, 4294967296)", "exceeds the limit"},
        {"(99999999999999999999999, 2)", "too large"},
        {"(32768, 32769)", "exceeds the limit"},
        {"(32768, 32768)", "truncated"},
        {"(1073741824,)", "truncated"},
    };
    unsigned char buf[4096];
    struct diag d = {0, ""};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        size_t len = claim(buf, cases[i].shape, 24);
        struct input in;
        struct matrix m;
        input_open_memory(&in, buf, len, "claim");
        int rc = npy_read(&in, &m, &d);
        CHECK(rc == -1 && strstr(d.msg, cases[i].expect), "shape %s: rc %d, message '%s'",
              cases[i].shape, rc, d.msg);
        CHECK(m.data == NULL, "shape %s: data left allocated", cases[i].shape);
        input_close(&in);
    }
    if (!failures)
        printf("ok: huge claims refused\n");
    return failures ? 1 : 0;
}

/* Read text through text_read from a string; returns text_read's result. */
static int text_from(const char *s, int split, struct matrix *m, struct diag *d,
                     struct input *in)
{
    input_open_memory(in, s, strlen(s), "text");
    return text_read(in, m, split, d);
}

/* text_read and text_write at the library level. */
static int text(void)
{
    struct diag d = {0, ""};
    struct matrix m;
    struct input in;

    /* Whitespace variants, comments, CRLF, no final newline. */
    CHECK(text_from("# head\r\n 1\t2  3 \r\n\n4 5 6# tail\n  # only a comment\n7 8 9", 0, &m, &d,
                    &in) == 1, "mixed text not read: %s", d.msg);
    CHECK(m.rows == 3 && m.cols == 3 && m.data[0] == 1 && m.data[5] == 6 && m.data[8] == 9,
          "mixed text read as %zu x %zu", m.rows, m.cols);
    matrix_free(&m);
    CHECK(text_read(&in, &m, 0, &d) == 0, "a second read after the end found data");
    input_close(&in);

    /* Split mode: blank lines end matrices; comments do not. */
    CHECK(text_from("\n\n1 2\n# c\n3 4\n \t\n\n5\n6\n\n", 1, &m, &d, &in) == 1, "split 1");
    CHECK(m.rows == 2 && m.cols == 2 && m.data[3] == 4, "split 1 is %zu x %zu", m.rows, m.cols);
    matrix_free(&m);
    CHECK(text_read(&in, &m, 1, &d) == 1 && m.rows == 2 && m.cols == 1 && m.data[1] == 6,
          "split 2");
    matrix_free(&m);
    CHECK(text_read(&in, &m, 1, &d) == 0 && m.data == NULL, "split: no third matrix");
    input_close(&in);

    /* Empty input and comment-only input: no matrix. */
    CHECK(text_from("", 0, &m, &d, &in) == 0, "empty text");
    input_close(&in);
    CHECK(text_from("# nothing\n\n   \n", 0, &m, &d, &in) == 0, "comment-only text");
    input_close(&in);

    /* Errors carry the line number and quote the token. */
    static const struct {
        const char *text;
        long line;
        const char *msg;
    } bad[] = {
        {"1 2\n3 x4\n", 2, "Field 2, 'x4', is not a number."},
        {"1 2\n3 4 5\n", 2, "This row has 3 numbers, but the first row (line 1) has 2."},
        {"\n1 2\n3\n", 3, "This row has 1 number, but the first row (line 2) has 2."},
        {"1 nan\n", 1, "Field 2, 'nan', is not a finite number"},
        {"-inf\n", 1, "Field 1, '-inf', is not a finite number"},
        {"Infinity\n", 1, "not a finite number"},
        {"1e999\n", 1, "Field 1, '1e999', is out of the range"},
        {"-1e400\n", 1, "out of the range"},
        {"0x10\n", 1, "Field 1, '0x10', is not a number."},
        {"1,2\n", 1, "Field 1, '1,2', is not a number."},
        {"1 2\n3 4\n5 6 ;\n", 3, "Field 3, ';', is not a number."},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        int rc = text_from(bad[i].text, 0, &m, &d, &in);
        CHECK(rc == -1 && d.line == bad[i].line && strstr(d.msg, bad[i].msg),
              "bad text %zu: rc %d, line %ld, '%s'", i, rc, d.line, d.msg);
        CHECK(m.data == NULL, "bad text %zu left data", i);
        input_close(&in);
    }
    /* Underflow to a denormal or zero is accepted. */
    CHECK(text_from("1e-310 1e-400 -0\n", 0, &m, &d, &in) == 1 && m.data[0] > 0 &&
              m.data[0] < DBL_MIN && m.data[1] == 0 && signbit(m.data[2]),
          "underflow: %s", d.msg);
    matrix_free(&m);
    input_close(&in);

    /* text_write at 17 digits reads back bit for bit; fewer digits round. */
    uint64_t state = 7;
    struct matrix a;
    matrix_alloc(&a, 50, 7, &d);
    for (size_t i = 0; i < 350; i++)
        a.data[i] = awkward(&state);
    char *buf = NULL;
    size_t blen = 0;
    FILE *fp = open_memstream(&buf, &blen);
    CHECK(text_write(fp, &a, TEXT_DIGITS_DEFAULT, "\t") == 0, "text_write failed");
    fclose(fp);
    CHECK(text_from(buf, 0, &m, &d, &in) == 1, "re-read: %s", d.msg);
    CHECK(m.rows == 50 && m.cols == 7 && memcmp(m.data, a.data, 350 * 8) == 0,
          "17 digits did not round-trip");
    matrix_free(&m);
    input_close(&in);
    free(buf);
    fp = open_memstream(&buf, &blen);
    struct matrix one = {1, 3, (double[]){1.0 / 3, -2.5, 1e-20}};
    text_write(fp, &one, 3, ", ");
    struct matrix none = {5, 0, NULL};
    text_write(fp, &none, 3, " ");
    fclose(fp);
    CHECK(strcmp(buf, "0.333, -2.5, 1e-20\n") == 0, "3 digits gave '%s'", buf);
    free(buf);
    matrix_free(&a);
    if (!failures)
        printf("ok: text\n");
    return failures ? 1 : 0;
}

int main(int argc, char **argv)
{
    struct diag d = {0, ""};
    if (argc == 3 && strcmp(argv[1], "header") == 0) {
        size_t rows, cols;
        int f4;
        if (npy_parse_header(argv[2], strlen(argv[2]), &rows, &cols, &f4, &d) < 0)
            return report(&d);
        printf("%zu %zu %s\n", rows, cols, f4 ? "f4" : "f8");
        return 0;
    }
    if (argc == 3 && strcmp(argv[1], "read") == 0) {
        struct input in;
        if (input_open(&in, argv[2], &d) < 0)
            return report(&d);
        int rc = dump_stream(&in);
        input_close(&in);
        return rc || failures;
    }
    if (argc == 3 && strcmp(argv[1], "mem") == 0) {
        size_t len;
        unsigned char *buf = slurp(argv[2], &len);
        if (!buf)
            return 2;
        struct input in;
        input_open_memory(&in, buf, len, argv[2]);
        int rc = dump_stream(&in);
        input_close(&in);
        free(buf);
        return rc || failures;
    }
    if (argc == 2 && strcmp(argv[1], "roundtrip") == 0)
        return roundtrip();
    if (argc == 2 && strcmp(argv[1], "bigclaim") == 0)
        return bigclaim();
    if (argc == 2 && strcmp(argv[1], "text") == 0)
        return text();
    fprintf(stderr, "usage: test_npy header TEXT | read FILE | mem FILE | roundtrip | "
                    "bigclaim | text\n");
    return 2;
}
