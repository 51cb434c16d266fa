/* test_pca.c - library-level checks of lib/feature/pca.c, run by tests/pcavec.bats.
 *
 *   test_pca known            matrices whose principal axes are known exactly
 *   test_pca sign             pca_canonical_sign on hand-made vectors
 *   test_pca errors           every error pca_axes reports
 *   test_pca random R N SEED  a random structured R x N matrix: orthonormal
 *                             axes, eigen-equations, shares, invariances
 *
 * Failed checks print "FAIL: ..." and exit 1; success prints "ok: ..." and
 * exits 0.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <gsl/gsl_rng.h>
#include <gsl/gsl_randist.h>
#include "pca.h"
#include "check.h"

/* The largest absolute difference between n values. */
static double maxdiff(const double *a, const double *b, size_t n)
{
    double m = 0;
    for (size_t i = 0; i < n; i++)
        if (fabs(a[i] - b[i]) > m)
            m = fabs(a[i] - b[i]);
    return m;
}

/* Compute k axes of the r x n values and compare with the expected axes
 * and shares to tol; for the exact cases. */
static void expect_axes(const char *what, size_t r, size_t n, const double *x, size_t k,
                        const double *axes, const double *shares, double tol)
{
    struct matrix m = {r, n, (double *)x}, out;
    struct diag d = {0, ""};
    double share[8];
    size_t rank = 0;
    if (pca_axes(&m, k, &out, share, &rank, &d) < 0) {
        CHECK(0, "%s: %s", what, d.msg);
        return;
    }
    CHECK(out.rows == k && out.cols == n, "%s: %zu x %zu output", what, out.rows, out.cols);
    double e = maxdiff(out.data, axes, k * n);
    CHECK(e <= tol, "%s: axes off by %g", what, e);
    e = maxdiff(share, shares, k);
    CHECK(e <= tol, "%s: shares off by %g", what, e);
    matrix_free(&out);
}

/* Matrices whose principal axes are known in closed form. */
static int known(void)
{
    /* Points on the line c + t (3, 4): one axis (0.6, 0.8), all variance. */
    double line[] = {1 - 6, 2 - 8, 1 - 3, 2 - 4, 1, 2, 1 + 3, 2 + 4, 1 + 6, 2 + 8, 1 + 15, 2 + 20};
    expect_axes("line", 6, 2, line, 1, (double[]){0.6, 0.8}, (double[]){1}, 1e-15);

    /* +-3 e1, +-2 e2, +-1 e3: variances 18 : 8 : 2. */
    double aniso[] = {3, 0, 0, -3, 0, 0, 0, 2, 0, 0, -2, 0, 0, 0, 1, 0, 0, -1};
    expect_axes("anisotropic", 6, 3, aniso, 3, (double[]){1, 0, 0, 0, 1, 0, 0, 0, 1},
                (double[]){18.0 / 28, 8.0 / 28, 2.0 / 28}, 1e-15);

    /* The same rotated by 30 degrees in the x-y plane and shifted: the axes
     * rotate (canonical sign: largest component positive), shares stay. */
    double c = cos(M_PI / 6), s = sin(M_PI / 6), rot[18];
    for (int i = 0; i < 6; i++) {
        double x = aniso[3 * i], y = aniso[3 * i + 1];
        rot[3 * i] = c * x - s * y + 10;
        rot[3 * i + 1] = s * x + c * y - 7;
        rot[3 * i + 2] = aniso[3 * i + 2] + 0.5;
    }
    expect_axes("rotated", 6, 3, rot, 3, (double[]){c, s, 0, -s, c, 0, 0, 0, 1},
                (double[]){18.0 / 28, 8.0 / 28, 2.0 / 28}, 1e-14);
    /* Second axis (-s, c): c is the largest magnitude, positive. */

    /* Fewer rows than columns (4 x 6): +-3 e1 and +-1 e4. */
    double wide[24] = {0};
    wide[0] = 3;
    wide[6] = -3;
    wide[12 + 3] = 1;
    wide[18 + 3] = -1;
    expect_axes("wide", 4, 6, wide, 2, (double[]){1, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0},
                (double[]){0.9, 0.1}, 1e-15);

    /* A single column: the axis is (1) whatever the data's direction. */
    expect_axes("one column", 4, 1, (double[]){4, 3, 2, 1}, 1, (double[]){1}, (double[]){1}, 0);

    /* Constant columns get exactly zero components, however their values
     * round when averaged (0.1 * 3 / 3 != 0.1). */
    double cc[] = {0.1, 1, 0.7, 0.1, 2, 0.7, 0.1, 3, 0.7};
    struct matrix m = {3, 3, cc}, out;
    struct diag d = {0, ""};
    CHECK(pca_axes(&m, 1, &out, NULL, NULL, &d) == 0, "constant columns: %s", d.msg);
    CHECK(out.data[0] == 0 && out.data[1] == 1 && out.data[2] == 0,
          "constant columns: axis (%g, %g, %g)", out.data[0], out.data[1], out.data[2]);
    matrix_free(&out);
    if (!failures)
        printf("ok: known axes\n");
    return failures ? 1 : 0;
}

/* Canonical signs: largest magnitude positive, the first on a tie. */
static int sign(void)
{
    static const struct {
        double in[3], out[3];
    } cases[] = {
        {{-3, 1, 2}, {3, -1, -2}},
        {{3, -1, -2}, {3, -1, -2}},
        {{0.1, -0.9, 0.3}, {-0.1, 0.9, -0.3}},
        {{1, -1, 0}, {1, -1, 0}},
        {{-1, 1, 0}, {1, -1, 0}},
        {{0, -0.5, 0.5}, {0, 0.5, -0.5}},
        {{-0.0, 2, -0.0}, {0, 2, 0}},
        {{0, 0, 0}, {0, 0, 0}},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        double v[3];
        memcpy(v, cases[i].in, sizeof v);
        pca_canonical_sign(v, 3);
        CHECK(memcmp(v, cases[i].out, sizeof v) == 0,
              "case %zu: (%g, %g, %g)", i, v[0], v[1], v[2]);
    }
    double one = -2;
    pca_canonical_sign(&one, 1);
    CHECK(one == 2, "a 1-vector became %g", one);
    if (!failures)
        printf("ok: signs\n");
    return failures ? 1 : 0;
}

/* Every error pca_axes reports, with its message. */
static int errors(void)
{
    static const double same[] = {1, 2, 3, 1, 2, 3, 1, 2, 3};
    static const double tenths[] = {0.1, 0.1, 0.1};
    static const double varied[] = {1, 2, 3, 4, 5, 7};
    static const double rank1[] = {1, 2, 3, 2, 3, 3, 3, 4, 3, 0, 1, 3};
    static const struct {
        size_t r, n, k;
        const double *x;
        const char *msg;
    } cases[] = {
        {0, 3, 1, same, "The input is a 0 x 3 matrix; principal axes need rows and columns."},
        {3, 0, 1, same, "The input is a 3 x 0 matrix"},
        {1, 3, 1, same, "The input has a single row; it has no variance"},
        {3, 3, 1, same, "All 3 rows of the input are equal; with no variance there is no principal axis."},
        {3, 1, 1, tenths, "All 3 rows of the input are equal"},
        {2, 3, 0, varied, "At least one principal axis must be asked for."},
        {4, 3, 2, rank1, "2 principal axes were asked for, but the 4 x 3 input varies along only 1."},
        {2, 3, 2, varied, "2 principal axes were asked for, but the 2 x 3 input varies along only 1."},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        struct matrix m = {cases[i].r, cases[i].n, (double *)cases[i].x}, out = {9, 9, NULL};
        struct diag d = {0, ""};
        size_t rank = 99;
        int rc = pca_axes(&m, cases[i].k, &out, NULL, &rank, &d);
        CHECK(rc == -1 && strstr(d.msg, cases[i].msg) && out.data == NULL && out.rows == 0,
              "case %zu: rc %d, '%s'", i, rc, d.msg);
        if (cases[i].x == rank1)
            CHECK(rank == 1, "rank %zu, expected 1", rank);
    }
    if (!failures)
        printf("ok: errors\n");
    return failures ? 1 : 0;
}

/* A random r x n matrix with a few strong directions plus noise, checked
 * for the properties principal axes must have. */
static int random_case(size_t r, size_t n, unsigned long seed)
{
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, seed);
    struct matrix x;
    struct diag d = {0, ""};
    if (matrix_alloc(&x, r, n, &d) < 0)
        return 2;
    for (size_t i = 0; i < r; i++)
        for (size_t j = 0; j < n; j++)
            MATRIX_AT(&x, i, j) = 5 * sin((double)(i + 1) * (double)(j + 1) / (double)n) *
                                      gsl_ran_gaussian(rng, 1.0) +
                                  gsl_ran_gaussian(rng, 0.1) + (double)j;
    size_t full = r - 1 < n ? r - 1 : n, rank = 0;
    double *share = malloc(full * sizeof *share);
    struct matrix ax;
    if (pca_axes(&x, full, &ax, share, &rank, &d) < 0) {
        printf("FAIL: %s\n", d.msg);
        return 1;
    }
    CHECK(rank == full, "rank %zu, expected %zu", rank, full);

    /* Orthonormal rows, decreasing shares summing to 1. */
    double worst = 0, sum = 0;
    for (size_t a = 0; a < full; a++) {
        for (size_t b = a; b < full; b++) {
            double dot = 0;
            for (size_t j = 0; j < n; j++)
                dot += MATRIX_AT(&ax, a, j) * MATRIX_AT(&ax, b, j);
            double e = fabs(dot - (a == b));
            if (e > worst)
                worst = e;
        }
        sum += share[a];
        if (a > 0)
            CHECK(share[a] <= share[a - 1], "share %zu rises", a);
    }
    CHECK(worst < 1e-12, "rows not orthonormal: %g", worst);
    CHECK(fabs(sum - 1) < 1e-12, "shares sum to %.17g", sum);

    /* Each axis v satisfies C v = lambda v with C the scatter matrix of the
     * centred rows and lambda = share * trace(C). */
    double *mean = calloc(n, sizeof *mean), *cv = malloc(n * sizeof *cv), trace = 0;
    for (size_t i = 0; i < r; i++)
        for (size_t j = 0; j < n; j++)
            mean[j] += MATRIX_AT(&x, i, j) / (double)r;
    for (size_t i = 0; i < r; i++)
        for (size_t j = 0; j < n; j++)
            trace += (MATRIX_AT(&x, i, j) - mean[j]) * (MATRIX_AT(&x, i, j) - mean[j]);
    worst = 0;
    for (size_t a = 0; a < 3 && a < full; a++) {
        const double *v = MATRIX_ROW(&ax, a);
        memset(cv, 0, n * sizeof *cv);
        for (size_t i = 0; i < r; i++) {
            double p = 0;
            for (size_t j = 0; j < n; j++)
                p += (MATRIX_AT(&x, i, j) - mean[j]) * v[j];
            for (size_t j = 0; j < n; j++)
                cv[j] += p * (MATRIX_AT(&x, i, j) - mean[j]);
        }
        for (size_t j = 0; j < n; j++) {
            double e = fabs(cv[j] - share[a] * trace * v[j]) / trace;
            if (e > worst)
                worst = e;
        }
        /* Canonical sign: the largest-magnitude component is positive. */
        size_t big = 0;
        for (size_t j = 1; j < n; j++)
            if (fabs(v[j]) > fabs(v[big]))
                big = j;
        CHECK(v[big] > 0, "axis %zu has a negative largest component", a);
    }
    CHECK(worst < 1e-12, "C v != lambda v: relative error %g", worst);

    /* Shifting every row or scaling the matrix leaves the axes alone (to
     * rounding); the same input gives bit-identical axes. */
    struct matrix y, ay, az;
    size_t two = full < 2 ? full : 2;
    matrix_alloc(&y, r, n, &d);
    for (size_t i = 0; i < r * n; i++)
        y.data[i] = 2 * x.data[i] + 100;
    if (pca_axes(&y, two, &ay, NULL, NULL, &d) < 0 || pca_axes(&x, two, &az, NULL, NULL, &d) < 0) {
        printf("FAIL: shifted or repeated: %s\n", d.msg);
        return 1;
    }
    CHECK(maxdiff(ay.data, ax.data, two * n) < 1e-9, "shifted axes differ by %g",
          maxdiff(ay.data, ax.data, two * n));
    CHECK(memcmp(az.data, ax.data, two * n * sizeof(double)) == 0, "a second run differs");
    matrix_free(&az);
    CHECK(pca_axes(&x, full + 1, &az, NULL, NULL, &d) == -1 && strstr(d.msg, "varies along only"),
          "k beyond the rank accepted: '%s'", d.msg);
    matrix_free(&ay);
    matrix_free(&y);
    matrix_free(&ax);
    matrix_free(&x);
    free(mean);
    free(cv);
    free(share);
    gsl_rng_free(rng);
    if (!failures)
        printf("ok: %zu x %zu, %zu axes\n", r, n, full);
    return failures ? 1 : 0;
}

/* Column means and standard deviations by hand: columns (1, 2, 3, 6)
 * mean 3, deviations -2 -1 0 3, sd sqrt(14/4); (0.1, 0.1, 0.1, 0.1) is
 * constant: mean exactly 0.1 and sd exactly 0 (summing would round);
 * (-4, 4, -4, 4) mean 0, sd 4; one row: mean the row, sd 0. */
static int stats(void)
{
    double data[] = {1, 0.1, -4, 2, 0.1, 4, 3, 0.1, -4, 6, 0.1, 4};
    struct matrix x = {4, 3, data};
    double mean[3], sd[3];
    pca_column_stats(&x, mean, sd);
    CHECK(fabs(mean[0] - 3) < 1e-15 && fabs(sd[0] - sqrt(3.5)) < 1e-15, "column 0: %g %g",
          mean[0], sd[0]);
    CHECK(mean[1] == 0.1 && sd[1] == 0.0, "constant column: %.17g %.17g", mean[1], sd[1]);
    CHECK(mean[2] == 0.0 && sd[2] == 4.0, "column 2: %g %g", mean[2], sd[2]);
    CHECK(!signbit(mean[2]), "mean -0 written as +0");
    struct matrix one = {1, 3, data + 3};
    pca_column_stats(&one, mean, sd);
    CHECK(mean[0] == 2 && mean[1] == 0.1 && mean[2] == 4, "one row: mean is the row");
    CHECK(sd[0] == 0 && sd[1] == 0 && sd[2] == 0, "one row: sd 0");
    if (!failures)
        printf("ok: stats\n");
    return failures ? 1 : 0;
}

int main(int argc, char **argv)
{
    if (argc == 2 && strcmp(argv[1], "stats") == 0)
        return stats();
    if (argc == 2 && strcmp(argv[1], "known") == 0)
        return known();
    if (argc == 2 && strcmp(argv[1], "sign") == 0)
        return sign();
    if (argc == 2 && strcmp(argv[1], "errors") == 0)
        return errors();
    if (argc == 5 && strcmp(argv[1], "random") == 0)
        return random_case(strtoul(argv[2], NULL, 10), strtoul(argv[3], NULL, 10),
                           strtoul(argv[4], NULL, 10));
    fprintf(stderr, "usage: test_pca known | sign | errors | stats | random R N SEED\n");
    return 2;
}
