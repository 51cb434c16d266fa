/* genwindows - the scale benchmark's synthetic entries, no motion needed:
 * one window file (idxbuild(1) -W) of COUNT random unit vectors of N
 * values, each a 1 x N .npy array, then the COUNT x 2 array of their
 * spans, so that idxbuild -W makes COUNT entries synth@START-END, and a
 * 1 x N query.  Deterministic for a SEED (xorshift64*).
 *
 *   genwindows COUNT N SEED FILE QUERY
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include "npy.h"

/* xorshift64*: fast, and good enough for benchmark data. */
static uint64_t next(uint64_t *s)
{
    *s ^= *s >> 12;
    *s ^= *s << 25;
    *s ^= *s >> 27;
    return *s * 2685821657736338717ull;
}

/* A random unit vector of n values: uniform in [-1, 1) per value, scaled. */
static void unit_vector(uint64_t *s, double *v, size_t n)
{
    double ss = 0;
    for (size_t i = 0; i < n; i++) {
        v[i] = (double)(next(s) >> 11) * (2.0 / 9007199254740992.0) - 1.0;
        ss += v[i] * v[i];
    }
    for (size_t i = 0; i < n; i++)
        v[i] /= sqrt(ss);
}

int main(int argc, char **argv)
{
    if (argc != 6) {
        fprintf(stderr, "Usage: genwindows COUNT N SEED FILE QUERY\n");
        return 2;
    }
    unsigned long long count = strtoull(argv[1], NULL, 10);
    size_t n = (size_t)strtoul(argv[2], NULL, 10);
    uint64_t seed = strtoull(argv[3], NULL, 10) * 0x9e3779b97f4a7c15ull + 1;
    double *v = malloc(n * sizeof *v), span[2];
    FILE *fp = fopen(argv[4], "wb"), *qf = fopen(argv[5], "wb");
    if (!v || !fp || !qf || count == 0 || n == 0) {
        perror("genwindows");
        return 1;
    }
    setvbuf(fp, NULL, _IOFBF, 1 << 20);
    for (unsigned long long i = 0; i < count; i++) {
        unit_vector(&seed, v, n);
        if (npy_write_data(fp, 1, n, v) < 0)
            break;
    }
    /* The spans: window i covers frames [4i, 4i + 8) of one long take. */
    double *spans = malloc(count * sizeof span);
    if (!spans) {
        perror("genwindows");
        return 1;
    }
    for (unsigned long long i = 0; i < count; i++) {
        spans[2 * i] = 4.0 * (double)i;
        spans[2 * i + 1] = spans[2 * i] + 8;
    }
    npy_write_data(fp, count, 2, spans);
    free(spans);
    unit_vector(&seed, v, n);
    npy_write_data(qf, 1, n, v);
    if (fclose(fp) != 0 || ferror(qf) || fclose(qf) != 0) {
        perror("genwindows");
        return 1;
    }
    free(v);
    return 0;
}
