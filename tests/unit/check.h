/* check.h - what the unit drivers under tests/unit (and the fuzz replay
 * driver) share: CHECK (and CHECK_EXPR), which reports a failed condition with its place on
 * standard error and counts it in `failures`, and slurp, which reads a
 * whole file into memory.  Tests only. */
#ifndef MOCAPIDX_CHECK_H
#define MOCAPIDX_CHECK_H

#include <stdio.h>
#include <stdlib.h>

/* Failed checks so far; a driver exits non-zero when it is not 0.  All
 * checks made so far, for a driver that reports the count. */
static int failures __attribute__((unused));
static int checks __attribute__((unused));

/* Check cond; when false, print "FAIL: FILE:LINE: " and the printf-style
 * message on stderr and count it. */
#define CHECK(cond, ...)                                                   \
    do {                                                                   \
        checks++;                                                          \
        if (!(cond)) {                                                     \
            fprintf(stderr, "FAIL: %s:%d: ", __FILE__, __LINE__);          \
            fprintf(stderr, __VA_ARGS__);                                  \
            fputc('\n', stderr);                                           \
            failures++;                                                    \
        }                                                                  \
    } while (0)

/* CHECK with the condition's own text as the message. */
#define CHECK_EXPR(cond) CHECK(cond, "check failed: %s", #cond)

/* Read the whole file path into a malloc'ed buffer (free it), its size in
 * *len; NULL when it cannot be opened or read.  Out of memory exits 2. */
static inline unsigned char *slurp(const char *path, size_t *len)
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return NULL;
    unsigned char *buf = NULL;
    size_t cap = 0, n = 0, got;
    do {
        if (n == cap) {
            cap = cap ? 2 * cap : 1 << 16;
            unsigned char *nb = realloc(buf, cap);
            if (!nb) {
                fprintf(stderr, "%s: out of memory\n", path);
                exit(2);
            }
            buf = nb;
        }
        got = fread(buf + n, 1, cap - n, fp);
        n += got;
    } while (got > 0);
    int bad = ferror(fp);
    fclose(fp);
    if (bad) {
        free(buf);
        return NULL;
    }
    *len = n;
    return buf;
}

#endif
