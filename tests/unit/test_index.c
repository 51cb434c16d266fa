/* test_index.c - drives the index library (lib/index*.c) for tests/idxbuild.bats.
 *
 *   test_index selftest            build, write, reopen, compare (plain, gzip, memory)
 *   test_index vec OUT ROWS [SHARES]   write a .npy vector file: ROWS like
 *                                  "1,2,3/4,5,6" (k rows of n), SHARES "0.6,0.3"
 *                                  as a second 1 x k array
 *   test_index random OUT K N COUNT [SEED]  write an index of random unit vectors
 *   test_index open FILE           validate and print a summary, or the error
 *   test_index memory FILE         same through index_open_memory
 *   test_index dump FILE           every entry: name label shares and vectors
 *   test_index flip FILE SECTION   flip one byte inside header|entries|shares|
 *                                  vectors|strings (CRC left stale)
 *   test_index set FILE FIELD VALUE    set a header field (major, minor, dim,
 *                                  axes, count, sim, flags, SECTION.off|size)
 *                                  and recompute the header CRC, so the
 *                                  deeper checks are reached
 *   test_index reseal FILE SECTION  recompute SECTION's CRC (and the header's)
 *   test_index poke FILE SECTION OFFSET BYTE  set one byte of a section and
 *                                  reseal it, so the content checks are reached
 *   test_index builder             builder error paths (zero vector, size
 *                                  mismatch, duplicates, shares mixing ...)
 *   test_index pieces FILE         the vectors' check of an index opened
 *                                  unchecked, in parts of every size, and
 *                                  parts that miss entries (the verdict's
 *                                  own error)
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>
#include "index.h"
#include "npy.h"
#include "check.h"


/* The whole file path (check.h's slurp), or exit 2 naming it. */
static unsigned char *read_whole(const char *path, size_t *len)
{
    unsigned char *p = slurp(path, len);
    if (!p) {
        perror(path);
        exit(2);
    }
    return p;
}

/* Write len bytes to path. */
static void spit(const char *path, const void *data, size_t len)
{
    FILE *fp = fopen(path, "wb");
    if (!fp || fwrite(data, 1, len, fp) != len || fclose(fp) != 0) {
        perror(path);
        exit(2);
    }
}

/* Print an index's header summary. */
static void summary(const struct index *ix)
{
    printf("count %llu\ndim %u\naxes %u\nsim %s\nshares %s\n", (unsigned long long)ix->count,
           ix->dim, ix->axes, index_sim_name(ix->sim), ix->has_shares ? "yes" : "no");
}

/* Parse "a,b,c/d,e,f" into a k x n row-major array. */
static double *parse_rows(const char *text, uint32_t *k, uint32_t *n)
{
    double *v = malloc(strlen(text) * sizeof *v + sizeof *v);
    uint32_t rows = 1, cols = 0, total = 0;
    const char *p = text;
    char *end;
    for (;;) {
        v[total++] = strtod(p, &end);
        p = end;
        if (rows == 1)
            cols++;
        if (*p == ',') {
            p++;
        } else if (*p == '/') {
            rows++;
            p++;
        } else {
            break;
        }
    }
    *k = rows;
    *n = cols;
    if (total != rows * cols) {
        fprintf(stderr, "ragged rows: %s\n", text);
        exit(2);
    }
    return v;
}

/* A tiny deterministic generator (xorshift64*). */
static double rnd(uint64_t *s)
{
    *s ^= *s >> 12;
    *s ^= *s << 25;
    *s ^= *s >> 27;
    return (double)((*s * 2685821657736338717ull) >> 11) / 9007199254740992.0 * 2.0 - 1.0;
}

/* Header byte offset of a section's descriptor. */
static size_t section_field(const char *name)
{
    static const char *const names[] = {"entries", "shares", "vectors", "strings"};
    for (size_t i = 0; i < 4; i++)
        if (strcmp(name, names[i]) == 0)
            return 40 + 24 * i;
    fprintf(stderr, "unknown section %s\n", name);
    exit(2);
}

static uint64_t le64(const unsigned char *p)
{
    uint64_t v = 0;
    for (int i = 7; i >= 0; i--)
        v = v << 8 | p[i];
    return v;
}

static void set_le(unsigned char *p, uint64_t v, int bytes)
{
    for (int i = 0; i < bytes; i++)
        p[i] = (unsigned char)(v >> (8 * i));
}

/* Recompute the header CRC after a deliberate edit. */
static void fix_header_crc(unsigned char *p)
{
    set_le(p + 140, crc32(0L, p, 140), 4);
}

/* Build, write and reopen; compare everything. */
static void selftest(const char *dir)
{
    struct diag d;
    char path[4096];
    struct index_builder *b = index_builder_new();
    double a1[6] = {3, 0, 4, 0, 1, 0}, a2[6] = {0, 2, 0, 1, 1, 1}, a3[6] = {1, 1, 1, 1, 1, -1};
    double s1[2] = {0.7, 0.2}, s2[2] = {0.5, 0.5}, s3[2] = {1, 0};
    index_builder_set_source(b, "one.vec");
    CHECK_EXPR(index_builder_add(b, "walk01", "walk", a1, s1, 2, 3, 0, &d) == 0);
    CHECK_EXPR(index_builder_add(b, "run01", "run", a2, s2, 2, 3, 0, &d) == 0);
    CHECK_EXPR(index_builder_add(b, "walk02", "walk", a3, s3, 2, 3, 0, &d) == 0);
    /* replace keeps the position, takes the new label and vectors */
    CHECK_EXPR(index_builder_add(b, "run01", "jog", a3, s3, 2, 3, 1, &d) == 0);
    CHECK_EXPR(index_builder_count(b) == 3);
    index_builder_set_sim(b, INDEX_SIM_EROS);
    for (int gz = 0; gz < 2; gz++) {
        snprintf(path, sizeof path, "%s/self%d.idx", dir, gz);
        FILE *fp = fopen(path, "wb");
        CHECK_EXPR(fp && index_builder_write(b, fp, gz, &d) == 0);
        fclose(fp);
        struct index ix;
        int rc = index_open(&ix, path, &d);
        if (rc < 0)
            fprintf(stderr, "open: %s\n", d.msg);
        CHECK_EXPR(rc == 0);
        if (rc < 0)
            continue;
        CHECK_EXPR(ix.count == 3 && ix.dim == 3 && ix.axes == 2 && ix.sim == INDEX_SIM_EROS);
        CHECK_EXPR(ix.has_shares && ix.shares[0] == 0.7 && ix.shares[1] == 0.2);
        CHECK_EXPR(ix.shares[2] == 1 && ix.shares[3] == 0);   /* replaced */
        CHECK_EXPR(strcmp(index_name(&ix, 0), "walk01") == 0 && strcmp(index_label(&ix, 0), "walk") == 0);
        CHECK_EXPR(strcmp(index_name(&ix, 1), "run01") == 0 && strcmp(index_label(&ix, 1), "jog") == 0);
        CHECK_EXPR(strcmp(index_name(&ix, 2), "walk02") == 0 && strcmp(index_label(&ix, 2), "walk") == 0);
        /* labels are stored once: walk01 and walk02 share the string */
        CHECK_EXPR(index_label(&ix, 0) == index_label(&ix, 2));
        const double *v = index_vector(&ix, 0);
        CHECK_EXPR(fabs(v[0] - 0.6) < 1e-15 && v[1] == 0 && fabs(v[2] - 0.8) < 1e-15);
        CHECK_EXPR(v[3] == 0 && v[4] == 1 && v[5] == 0);
        CHECK_EXPR(fabs(index_vector(&ix, 1)[0] - 1 / sqrt(3)) < 1e-15);
        CHECK_EXPR(fabs(index_vector(&ix, 1)[5] + 1 / sqrt(3)) < 1e-15);
        CHECK_EXPR(((uintptr_t)ix.vectors % 64) == 0);
        CHECK_EXPR(ix.mapped == !gz);
        /* a merge of the index into a new builder reproduces the same bytes */
        struct index_builder *c = index_builder_new();
        CHECK_EXPR(index_builder_add_index(c, &ix, 0, &d) == 0);
        index_builder_set_sim(c, INDEX_SIM_EROS);
        char again[4200];
        snprintf(again, sizeof again, "%s.again", path);
        fp = fopen(again, "wb");
        CHECK_EXPR(fp && index_builder_write(c, fp, gz, &d) == 0);
        fclose(fp);
        size_t l1, l2;
        unsigned char *b1 = read_whole(path, &l1), *b2 = read_whole(again, &l2);
        CHECK_EXPR(l1 == l2 && memcmp(b1, b2, l1) == 0);
        if (!gz) {
            struct index mx;
            CHECK_EXPR(index_open_memory(&mx, b1, l1, &d) == 0 && mx.count == 3);
            index_close(&mx);   /* does not free b1 */
            CHECK_EXPR(b1[0] == 'M');
        }
        free(b1);
        free(b2);
        index_builder_free(c);
        index_close(&ix);
    }
    index_builder_free(b);
    CHECK_EXPR(index_sim_parse("first") == INDEX_SIM_FIRST && index_sim_parse("kwas") == INDEX_SIM_KWAS &&
          index_sim_parse("eros") == INDEX_SIM_EROS && index_sim_parse("cos") == -1);
    CHECK_EXPR(strcmp(index_sim_name(INDEX_SIM_KWAS), "kwas") == 0);
    CHECK_EXPR(index_is_magic("MOCAPIDX", 8) && !index_is_magic("MOCAPID", 7) &&
          !index_is_magic("\x93NUMPY\1\0", 8));
}

/* A call that must fail: print its message for the bats file to check. */
#define FAILS(call)                                                         \
    do {                                                                    \
        CHECK_EXPR((call) < 0);                                                  \
        printf("%s\n", d.msg);                                              \
    } while (0)

/* Every builder error path, with its message. */
static void builder_errors(void)
{
    struct diag d;
    struct index_builder *b = index_builder_new();
    double zero[3] = {0, 0, 0}, ok[3] = {1, 2, 2}, ok4[4] = {1, 0, 0, 0}, nan3[3] = {1, NAN, 0};
    double sh[1] = {0.5}, badsh[1] = {1.5};
    struct diag empty;
    CHECK_EXPR(index_builder_write(b, stdout, 0, &empty) < 0);
    printf("%s\n", empty.msg);
    FAILS(index_builder_add(b, "z", "l", zero, NULL, 1, 3, 0, &d));
    FAILS(index_builder_add(b, "n", "l", nan3, NULL, 1, 3, 0, &d));
    FAILS(index_builder_add(b, "", "l", ok, NULL, 1, 3, 0, &d));
    FAILS(index_builder_add(b, "a\tb", "l", ok, NULL, 1, 3, 0, &d));
    FAILS(index_builder_add(b, "a", "", ok, NULL, 1, 3, 0, &d));
    FAILS(index_builder_add(b, "a", "l", ok, badsh, 1, 3, 0, &d));
    FAILS(index_builder_add(b, "a", "l", ok, NULL, 0, 3, 0, &d));
    FAILS(index_builder_add(b, "a", "l", ok, NULL, 1, 0, 0, &d));
    CHECK_EXPR(index_builder_count(b) == 0);
    index_builder_set_source(b, "a.vec");
    CHECK_EXPR(index_builder_add(b, "a", "l", ok, sh, 1, 3, 0, &d) == 0);
    index_builder_set_source(b, "b.vec");
    FAILS(index_builder_add(b, "b", "l", ok4, sh, 1, 4, 0, &d));
    FAILS(index_builder_add(b, "b", "l", ok, NULL, 1, 3, 0, &d));
    FAILS(index_builder_add(b, "a", "l", ok, sh, 1, 3, 0, &d));
    CHECK_EXPR(index_builder_count(b) == 1);
    index_builder_free(b);
}

/* The verdict over parts of ix cut at cuts[0 .. n-2], every part after
 * the first starting gap entries late, the last stop_short entries early,
 * printed. */
static int verdict_of(struct index *ix, const uint64_t *cuts, size_t n, uint64_t gap,
                      uint64_t stop_short)
{
    struct index_check_part parts[8];
    struct diag d = {0, ""};
    double *buf = malloc((size_t)ix->rows.values * sizeof *buf);
    for (size_t k = 0; k < n; k++) {
        uint64_t first = k ? cuts[k - 1] : 0, end = k + 1 < n ? cuts[k] : ix->count - stop_short;
        parts[k] = index_check_part_at(first + (k ? gap : 0));
        while (parts[k].next < end)
            index_check_piece(ix, &parts[k], end, buf);
    }
    free(buf);
    ix->unchecked = 1;
    int rc = index_check_verdict(ix, parts, n, &d);
    printf("%s\n", rc < 0 ? d.msg : ix->unchecked ? "still unchecked" : "ok");
    return rc;
}

/* test_index pieces FILE: the check in 1, 2 and 3 parts, then wrong parts. */
static int pieces(const char *path)
{
    struct index ix;
    struct diag d = {0, ""};
    if (index_open_unchecked(&ix, path, &d) < 0) {
        fprintf(stderr, "test_index: %s: %s\n", path, d.msg);
        return 1;
    }
    uint64_t c = ix.count, cuts[2] = {c / 3, c - 1};
    printf("%s\n", ix.unchecked ? "unchecked" : "checked");
    verdict_of(&ix, cuts, 1, 0, 0);
    verdict_of(&ix, cuts, 2, 0, 0);
    verdict_of(&ix, cuts, 3, 0, 0);
    verdict_of(&ix, cuts, 3, 1, 0);     /* an entry between two parts is missed */
    verdict_of(&ix, cuts, 2, 0, 1);     /* the last entry is never checked */
    index_close(&ix);
    return 0;
}

int main(int argc, char **argv)
{
    struct diag d;
    if (argc == 3 && strcmp(argv[1], "pieces") == 0)
        return pieces(argv[2]);
    if (argc >= 3 && strcmp(argv[1], "selftest") == 0) {
        selftest(argv[2]);
        if (!failures)
            printf("selftest ok\n");
        return failures ? 1 : 0;
    }
    if (argc == 2 && strcmp(argv[1], "builder") == 0) {
        builder_errors();
        return failures ? 1 : 0;
    }
    if ((argc == 4 || argc == 5) && strcmp(argv[1], "vec") == 0) {
        uint32_t k, n, sk, sn;
        double *v = parse_rows(argv[3], &k, &n);
        FILE *fp = fopen(argv[2], "wb");
        if (!fp || npy_write_data(fp, k, n, v) < 0)
            return 2;
        if (argc == 5) {
            double *s = parse_rows(argv[4], &sk, &sn);
            if (npy_write_data(fp, sk, sn, s) < 0)
                return 2;
            free(s);
        }
        free(v);
        return fclose(fp) == 0 ? 0 : 2;
    }
    if ((argc == 6 || argc == 7) && strcmp(argv[1], "random") == 0) {
        uint32_t k = (uint32_t)atol(argv[3]), n = (uint32_t)atol(argv[4]);
        uint64_t count = strtoull(argv[5], NULL, 10), seed = argc == 7 ? strtoull(argv[6], NULL, 10) : 1;
        seed = seed * 0x9e3779b97f4a7c15ull + 1;
        struct index_builder *b = index_builder_new();
        double *v = malloc((size_t)k * n * sizeof *v);
        char name[32];
        for (uint64_t i = 0; i < count; i++) {
            for (size_t j = 0; j < (size_t)k * n; j++)
                v[j] = rnd(&seed);
            snprintf(name, sizeof name, "e%llu", (unsigned long long)i);
            if (index_builder_add(b, name, i % 2 ? "odd" : "even", v, NULL, k, n, 0, &d) < 0) {
                fprintf(stderr, "%s\n", d.msg);
                return 1;
            }
        }
        FILE *fp = fopen(argv[2], "wb");
        if (!fp || index_builder_write(b, fp, 0, &d) < 0 || fclose(fp) != 0)
            return 1;
        free(v);
        index_builder_free(b);
        return 0;
    }
    if (argc == 3 && (strcmp(argv[1], "open") == 0 || strcmp(argv[1], "memory") == 0 ||
                      strcmp(argv[1], "dump") == 0)) {
        struct index ix;
        size_t len = 0;
        unsigned char *buf = NULL;
        int rc;
        if (strcmp(argv[1], "memory") == 0) {
            buf = read_whole(argv[2], &len);
            rc = index_open_memory(&ix, buf, len, &d);
        } else {
            rc = index_open(&ix, argv[2], &d);
        }
        if (rc < 0) {
            fprintf(stderr, "test_index: %s: %s\n", argv[2], d.msg);
            free(buf);
            return 1;
        }
        summary(&ix);
        if (strcmp(argv[1], "dump") == 0)
            for (uint64_t i = 0; i < ix.count; i++) {
                printf("%s\t%s", index_name(&ix, i), index_label(&ix, i));
                for (uint32_t j = 0; ix.has_shares && j < ix.axes; j++)
                    printf("%c%.17g", j ? ',' : '\t', ix.shares[i * ix.axes + j]);
                for (size_t j = 0; j < (size_t)ix.axes * ix.dim; j++)
                    printf("%c%.17g", j ? ',' : '\t', index_vector(&ix, i)[j]);
                printf("\n");
            }
        index_close(&ix);
        free(buf);
        return 0;
    }
    if (argc == 4 && strcmp(argv[1], "flip") == 0) {
        size_t len;
        unsigned char *p = read_whole(argv[2], &len);
        size_t at;
        if (strcmp(argv[3], "header") == 0) {
            at = 17;    /* inside the dimension */
        } else {
            size_t f = section_field(argv[3]);
            uint64_t off = le64(p + f), size = le64(p + f + 8);
            if (size == 0) {
                fprintf(stderr, "section %s is empty\n", argv[3]);
                return 2;
            }
            at = (size_t)(off + size / 2);
        }
        p[at] ^= 0x10;
        spit(argv[2], p, len);
        free(p);
        return 0;
    }
    if (argc == 5 && strcmp(argv[1], "set") == 0) {
        size_t len;
        unsigned char *p = read_whole(argv[2], &len);
        const char *field = argv[3];
        uint64_t value = strtoull(argv[4], NULL, 0);
        const char *dot = strchr(field, '.');
        if (dot) {
            char sec[32];
            snprintf(sec, sizeof sec, "%.*s", (int)(dot - field), field);
            size_t f = section_field(sec);
            set_le(p + f + (strcmp(dot + 1, "size") == 0 ? 8 : 0), value, 8);
        } else {
            static const struct { const char *name; size_t at; int bytes; } fields[] = {
                {"major", 8, 2}, {"minor", 10, 2}, {"hsize", 12, 4}, {"dim", 16, 4},
                {"axes", 20, 4}, {"count", 24, 8}, {"sim", 32, 4}, {"flags", 36, 4},
                {"reserved", 136, 4},
            };
            size_t i = 0, nf = sizeof fields / sizeof fields[0];
            while (i < nf && strcmp(fields[i].name, field) != 0)
                i++;
            if (i == nf) {
                fprintf(stderr, "unknown field %s\n", field);
                return 2;
            }
            set_le(p + fields[i].at, value, fields[i].bytes);
        }
        fix_header_crc(p);
        spit(argv[2], p, len);
        free(p);
        return 0;
    }
    if ((argc == 4 || argc == 6) && (strcmp(argv[1], "reseal") == 0 || strcmp(argv[1], "poke") == 0)) {
        size_t len;
        unsigned char *p = read_whole(argv[2], &len);
        size_t f = section_field(argv[3]);
        uint64_t off = le64(p + f), size = le64(p + f + 8);
        if (argc == 6) {
            uint64_t at = strtoull(argv[4], NULL, 0);
            if (at >= size) {
                fprintf(stderr, "offset %llu is outside the section\n", (unsigned long long)at);
                return 2;
            }
            p[off + at] = (unsigned char)strtoul(argv[5], NULL, 0);
        }
        set_le(p + f + 16, crc32(0L, p + off, (uInt)size), 4);
        fix_header_crc(p);
        spit(argv[2], p, len);
        free(p);
        return 0;
    }
    fprintf(stderr, "usage: see the comment at the top of test_index.c\n");
    return 2;
}
