/* test_som.c - unit driver for lib/feature/som.c, run by tests/somtrain.bats.
 *
 *   test_som schedule | bmu | online | batch | init | linear | normalize | errors
 *       check one part of the library against its formula or a naive
 *       re-implementation; print "ok" and exit 0, or name the mismatch and
 *       exit 1.
 *   test_som uniform ROWS COLS SEED     write a ROWS x COLS .npy of uniform
 *       numbers in [0, 1) (GSL mt19937) on stdout: synthetic SOM input.
 *   test_som constant ROWS COLS VALUE   write a constant matrix.
 *   test_som stats < FILE.npy   print "ROWS COLS MIN MAX" of the matrix read.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <gsl/gsl_rng.h>
#include "io.h"
#include "matrix.h"
#include "npy.h"
#include "som.h"
#include "check.h"

/* A rows x cols matrix of uniform [0, 1) numbers from seed, for checks. */
static struct matrix uniform(size_t rows, size_t cols, unsigned long seed)
{
    struct matrix m;
    struct diag d;
    if (matrix_alloc(&m, rows, cols, &d) < 0) {
        fprintf(stderr, "%s\n", d.msg);
        exit(2);
    }
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r, seed);
    for (size_t i = 0; i < rows * cols; i++)
        m.data[i] = gsl_rng_uniform(r);
    gsl_rng_free(r);
    return m;
}

/* The schedule functions against the formulas written out. */
static void check_schedule(void)
{
    CHECK(som_grid_radius(10, 10) == 0.5 * sqrt(81.0 + 81.0), "r(10,10)");
    CHECK(som_grid_radius(1, 1) == 0.0, "r(1,1) is %g", som_grid_radius(1, 1));
    CHECK(som_grid_radius(1, 7) == 3.0, "r(1,7) is %g", som_grid_radius(1, 7));
    CHECK(fabs(som_grid_radius(4, 5) - 2.5) < 1e-15, "r(4,5) is %g", som_grid_radius(4, 5));
    double tm = 1000, r = som_grid_radius(10, 10);
    CHECK(som_alpha(0, tm) == 0.5, "alpha(0) is %g", som_alpha(0, tm));
    CHECK(som_sigma(0, tm, r) == 2 * r, "sigma(0) is %g", som_sigma(0, tm, r));
    for (double t = 0; t < tm; t += 37) {
        double a = 0.5 * exp(-2 * t / tm), s = 2 * r * exp(-4 * t / tm);
        CHECK(fabs(som_alpha(t, tm) - a) <= 1e-15 * a, "alpha(%g)", t);
        CHECK(fabs(som_sigma(t, tm, r) - s) <= 1e-15 * s, "sigma(%g)", t);
    }
    /* at the end of training: alpha = 0.5 e^-2, sigma = 2 r e^-4 */
    CHECK(fabs(som_alpha(tm, tm) - 0.5 * exp(-2.0)) < 1e-16, "alpha(t_m)");
    CHECK(fabs(som_sigma(tm, tm, r) - 2 * r * exp(-4.0)) < 1e-14, "sigma(t_m)");
    CHECK(som_sigma(123, tm, 0.0) == 0.0, "sigma with r = 0");
}

/* Naive BMU: full squared distances, first minimum. */
static size_t naive_bmu(const double *w, size_t nodes, size_t n, const double *x)
{
    size_t best = 0;
    double bd = INFINITY;
    for (size_t c = 0; c < nodes; c++) {
        double s = 0;
        for (size_t j = 0; j < n; j++)
            s += (w[c * n + j] - x[j]) * (w[c * n + j] - x[j]);
        if (s < bd) {
            bd = s;
            best = c;
        }
    }
    return best;
}

/* som_bmu agrees with the naive search for every hint and every row
 * length (all the blocked and tail paths), and breaks ties low. */
static void check_bmu(void)
{
    for (size_t n = 1; n <= 41; n++) {
        struct matrix w = uniform(30, n, 100 + n), x = uniform(20, n, 200 + n);
        for (size_t i = 0; i < x.rows; i++) {
            size_t want = naive_bmu(w.data, w.rows, n, MATRIX_ROW(&x, i));
            for (size_t hint = 0; hint < w.rows + 2; hint += 7) {
                size_t got = som_bmu(w.data, w.rows, n, MATRIX_ROW(&x, i), hint);
                CHECK(got == want, "n=%zu row %zu hint %zu: BMU %zu, expected %zu",
                      n, i, hint, got, want);
            }
        }
        /* exact ties: nodes 3, 11 and 17 all equal the row */
        for (size_t j = 0; j < n; j++)
            MATRIX_AT(&w, 3, j) = MATRIX_AT(&w, 11, j) = MATRIX_AT(&w, 17, j) = MATRIX_AT(&x, 0, j);
        for (size_t hint = 0; hint < w.rows; hint++) {
            size_t got = som_bmu(w.data, w.rows, n, MATRIX_ROW(&x, 0), hint);
            CHECK(got == 3, "n=%zu tie with hint %zu: BMU %zu, expected 3", n, hint, got);
        }
        matrix_free(&w);
        matrix_free(&x);
    }
    double same[6] = {1, 2, 1, 2, 1, 2}, q[2] = {0, 0};
    CHECK(som_bmu(same, 3, 2, q, 2) == 0, "identical nodes: lowest index");
}

/* The online SOM written straight from the formulas: full-scan BMU, every
 * node visited, h = alpha * gx * gy, nodes whose factor is below
 * SOM_H_MIN left alone, sequential rows. */
static void naive_online(const struct matrix *x, struct matrix *w, unsigned a, unsigned b,
                         uint64_t tm)
{
    double r = 0.5 * sqrt(((double)a - 1) * ((double)a - 1) + ((double)b - 1) * ((double)b - 1));
    for (uint64_t t = 0; t < tm; t++) {
        const double *xi = MATRIX_ROW(x, t % x->rows);
        size_t c = naive_bmu(w->data, w->rows, w->cols, xi);
        double alpha = 0.5 * exp(-2.0 * (double)t / (double)tm);
        double s = 2.0 * r * exp(-4.0 * (double)t / (double)tm);
        for (size_t node = 0; node < w->rows; node++) {
            double gx, gy;
            if (s == 0) {
                gx = gy = node == c ? 1.0 : 0.0;
            } else {
                double dx = (double)(node % a) - (double)(c % a);
                double dy = (double)(node / a) - (double)(c / a);
                gx = exp(-(dx * dx) / (2.0 * s * s));
                gy = exp(-(dy * dy) / (2.0 * s * s));
            }
            if (gx < SOM_H_MIN || gy < SOM_H_MIN || gx * gy < SOM_H_MIN)
                continue;
            double h = alpha * gx * gy;
            double *wn = MATRIX_ROW(w, node);
            for (size_t j = 0; j < w->cols; j++)
                wn[j] += h * (xi[j] - wn[j]);
        }
    }
}

/* Largest absolute difference between two equal-shaped matrices. */
static double max_diff(const struct matrix *p, const struct matrix *q)
{
    double m = 0;
    for (size_t i = 0; i < p->rows * p->cols; i++)
        m = fmax(m, fabs(p->data[i] - q->data[i]));
    return m;
}

/* som_train_online (blocked distances, fused update, truncated
 * neighbourhood) gives exactly the naive formula's weights. */
static void check_online(void)
{
    static const unsigned shapes[][2] = {{10, 10}, {5, 3}, {1, 6}, {6, 1}, {1, 1}, {4, 4}};
    static const size_t cols[] = {2, 5, 13, 93};
    for (size_t s = 0; s < sizeof shapes / sizeof *shapes; s++)
        for (size_t k = 0; k < sizeof cols / sizeof *cols; k++) {
            unsigned a = shapes[s][0], b = shapes[s][1];
            struct matrix x = uniform(57, cols[k], 7 + k), w1, w2;
            struct diag d;
            gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
            if (som_init(&x, a, b, SOM_INIT_RANDOM, rng, &w1, &d) < 0
                || som_init(&x, a, b, SOM_INIT_MIDPOINT, NULL, &w2, &d) < 0)
                exit(2);
            memcpy(w2.data, w1.data, w1.rows * w1.cols * sizeof *w1.data);
            uint64_t tm = 400;
            if (som_train_online(&x, &w1, a, b, tm, SOM_ORDER_SEQUENTIAL, NULL, &d) < 0)
                exit(2);
            naive_online(&x, &w2, a, b, tm);
            double diff = max_diff(&w1, &w2);
            CHECK(diff == 0, "%ux%u map, %zu columns: online differs from the formula by %g",
                  a, b, cols[k], diff);
            gsl_rng_free(rng);
            matrix_free(&x);
            matrix_free(&w1);
            matrix_free(&w2);
        }
}

/* The batch SOM written straight out: every node the h-weighted mean of
 * all rows (h from the BMU, full Gaussian, no truncation). */
static void naive_batch(const struct matrix *x, struct matrix *w, unsigned a, unsigned b,
                        uint64_t epochs)
{
    double r = som_grid_radius(a, b);
    size_t nodes = w->rows, n = w->cols;
    size_t *bmu = malloc(x->rows * sizeof *bmu);
    double *num = malloc(n * sizeof *num);
    for (uint64_t e = 0; e < epochs; e++) {
        double s = 2 * r * exp(-4.0 * (double)e / (double)epochs);
        for (size_t i = 0; i < x->rows; i++)
            bmu[i] = naive_bmu(w->data, nodes, n, MATRIX_ROW(x, i));
        struct matrix nw;
        struct diag d;
        matrix_alloc(&nw, nodes, n, &d);
        for (size_t c = 0; c < nodes; c++) {
            double den = 0;
            memset(num, 0, n * sizeof *num);
            for (size_t i = 0; i < x->rows; i++) {
                double dx = (double)(c % a) - (double)(bmu[i] % a);
                double dy = (double)(c / a) - (double)(bmu[i] / a);
                double h = s == 0 ? (c == bmu[i]) : exp(-(dx * dx) / (2 * s * s)) * exp(-(dy * dy) / (2 * s * s));
                den += h;
                for (size_t j = 0; j < n; j++)
                    num[j] += h * MATRIX_AT(x, i, j);
            }
            for (size_t j = 0; j < n; j++)
                MATRIX_AT(&nw, c, j) = den > 0 ? num[j] / den : MATRIX_AT(w, c, j);
        }
        memcpy(w->data, nw.data, nodes * n * sizeof *nw.data);
        matrix_free(&nw);
    }
    free(bmu);
    free(num);
}

/* som_train_batch (per-BMU sums smoothed by the separable kernel) agrees
 * with the direct weighted means to rounding. */
static void check_batch(void)
{
    static const unsigned shapes[][2] = {{10, 10}, {5, 3}, {1, 6}, {6, 1}, {1, 1}};
    for (size_t s = 0; s < sizeof shapes / sizeof *shapes; s++) {
        unsigned a = shapes[s][0], b = shapes[s][1];
        struct matrix x = uniform(80, 3, 11 + s), w1, w2;
        struct diag d;
        gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
        if (som_init(&x, a, b, SOM_INIT_RANDOM, rng, &w1, &d) < 0
            || som_init(&x, a, b, SOM_INIT_MIDPOINT, NULL, &w2, &d) < 0)
            exit(2);
        memcpy(w2.data, w1.data, w1.rows * w1.cols * sizeof *w1.data);
        if (som_train_batch(&x, &w1, a, b, 6, &d) < 0)
            exit(2);
        naive_batch(&x, &w2, a, b, 6);
        double diff = max_diff(&w1, &w2);
        CHECK(diff < 1e-9, "%ux%u map: batch differs from the direct means by %g", a, b, diff);
        gsl_rng_free(rng);
        matrix_free(&x);
        matrix_free(&w1);
        matrix_free(&w2);
    }
}

/* Midpoint weights are exactly (min + max) / 2 of each column; random
 * weights lie within each column's range; a constant column stays put. */
static void check_init(void)
{
    struct matrix x = uniform(33, 7, 5), w;
    struct diag d;
    for (size_t i = 0; i < x.rows; i++)
        MATRIX_AT(&x, i, 6) = 0.1;      /* constant column */
    if (som_init(&x, 4, 3, SOM_INIT_MIDPOINT, NULL, &w, &d) < 0)
        exit(2);
    CHECK(w.rows == 12 && w.cols == 7, "midpoint shape %zu x %zu", w.rows, w.cols);
    for (size_t j = 0; j < x.cols; j++) {
        double lo = INFINITY, hi = -INFINITY;
        for (size_t i = 0; i < x.rows; i++) {
            lo = fmin(lo, MATRIX_AT(&x, i, j));
            hi = fmax(hi, MATRIX_AT(&x, i, j));
        }
        for (size_t c = 0; c < w.rows; c++)
            CHECK(MATRIX_AT(&w, c, j) == (lo + hi) / 2, "midpoint node %zu column %zu", c, j);
    }
    matrix_free(&w);
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    if (som_init(&x, 4, 3, SOM_INIT_RANDOM, rng, &w, &d) < 0)
        exit(2);
    size_t distinct = 0;
    for (size_t j = 0; j < x.cols; j++) {
        double lo = INFINITY, hi = -INFINITY;
        for (size_t i = 0; i < x.rows; i++) {
            lo = fmin(lo, MATRIX_AT(&x, i, j));
            hi = fmax(hi, MATRIX_AT(&x, i, j));
        }
        for (size_t c = 0; c < w.rows; c++) {
            double v = MATRIX_AT(&w, c, j);
            CHECK(v >= lo && v <= hi, "random node %zu column %zu: %g outside [%g, %g]", c, j, v, lo, hi);
            distinct += c > 0 && v != MATRIX_AT(&w, c - 1, j);
        }
    }
    CHECK(distinct >= 6 * 11, "random weights are not spread (%zu distinct steps)", distinct);
    gsl_rng_free(rng);
    matrix_free(&w);
    matrix_free(&x);
}

/* Linear init on points of a known plane: x = m + u p + v q with p, q
 * orthonormal, (u, v) on an even grid over [-3, 3] x [-1, 1].  The map's corners are m +- sd_u p +- sd_v q. */
static void check_linear(void)
{
    const size_t rows = 2000;
    struct matrix x, w;
    struct diag d;
    matrix_alloc(&x, rows, 3, &d);
    const double p[3] = {0.6, 0.8, 0}, q[3] = {0, 0, 1}, mu[3] = {1, 2, 3};
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    for (size_t i = 0; i < rows; i++) {
        /* a 50 x 40 grid of (u, v): uncorrelated, so p and q are exact */
        double u = -3 + 6 * ((double)(i % 50) + 0.5) / 50;
        double v = -1 + 2 * ((double)(i / 50) + 0.5) / 40;
        for (size_t j = 0; j < 3; j++)
            MATRIX_AT(&x, i, j) = mu[j] + u * p[j] + v * q[j];
    }
    /* the exact moments of the sample define the expectation */
    double mean[3] = {0, 0, 0}, su = 0, sv = 0;
    for (size_t i = 0; i < rows; i++)
        for (size_t j = 0; j < 3; j++)
            mean[j] += MATRIX_AT(&x, i, j) / rows;
    for (size_t i = 0; i < rows; i++) {
        double u = 0, v = 0;
        for (size_t j = 0; j < 3; j++) {
            u += (MATRIX_AT(&x, i, j) - mean[j]) * p[j];
            v += (MATRIX_AT(&x, i, j) - mean[j]) * q[j];
        }
        su += u * u / rows;
        sv += v * v / rows;
    }
    su = sqrt(su);
    sv = sqrt(sv);
    /* 5 x 3 map: x follows the first axis */
    if (som_init(&x, 5, 3, SOM_INIT_LINEAR, NULL, &w, &d) < 0) {
        fprintf(stderr, "%s\n", d.msg);
        exit(2);
    }
    for (unsigned y = 0; y < 3; y++)
        for (unsigned xx = 0; xx < 5; xx++) {
            double cx = xx / 2.0 - 1, cy = y - 1.0;
            for (size_t j = 0; j < 3; j++) {
                /* sign canonical: largest component positive (p: 0.8 > 0, q: 1 > 0) */
                double want = mean[j] + cx * su * p[j] + cy * sv * q[j];
                CHECK(fabs(MATRIX_AT(&w, y * 5 + xx, j) - want) < 1e-9,
                      "linear node (%u,%u) column %zu: %g, expected %g", xx, y, j,
                      MATRIX_AT(&w, y * 5 + xx, j), want);
            }
        }
    matrix_free(&w);
    /* a 1 x 4 map: y is the long side and follows the first axis */
    if (som_init(&x, 1, 4, SOM_INIT_LINEAR, NULL, &w, &d) < 0)
        exit(2);
    for (unsigned y = 0; y < 4; y++)
        for (size_t j = 0; j < 3; j++) {
            double want = mean[j] + (2.0 * y / 3 - 1) * su * p[j];
            CHECK(fabs(MATRIX_AT(&w, y, j) - want) < 1e-9, "1x4 linear node %u", y);
        }
    matrix_free(&w);
    /* fewer rows than columns: the Gram matrix path gives the same plane */
    struct matrix few = uniform(4, 50, 9);
    if (som_init(&few, 3, 3, SOM_INIT_LINEAR, NULL, &w, &d) < 0)
        exit(2);
    /* every node is in the affine span of the rows: the residual of the
     * centre node (the mean) to the mean is zero */
    double mres = 0;
    for (size_t j = 0; j < 50; j++) {
        double m = 0;
        for (size_t i = 0; i < 4; i++)
            m += MATRIX_AT(&few, i, j) / 4;
        mres = fmax(mres, fabs(MATRIX_AT(&w, 4, j) - m));
    }
    CHECK(mres < 1e-12, "Gram path: centre node off the mean by %g", mres);
    matrix_free(&w);
    matrix_free(&few);
    /* a single row: every node is that row */
    struct matrix one = uniform(1, 5, 3);
    if (som_init(&one, 2, 2, SOM_INIT_LINEAR, NULL, &w, &d) < 0)
        exit(2);
    for (size_t c = 0; c < 4; c++)
        for (size_t j = 0; j < 5; j++)
            CHECK(MATRIX_AT(&w, c, j) == MATRIX_AT(&one, 0, j), "single-row linear init");
    matrix_free(&w);
    matrix_free(&one);
    gsl_rng_free(rng);
    matrix_free(&x);
}

/* zscore: mean 0, sd 1; range: min 0, max 1; unit: rows of length 1;
 * a constant column becomes 0, a zero row stays 0. */
static void check_normalize(void)
{
    for (int norm = SOM_NORM_NONE; norm <= SOM_NORM_UNIT; norm++) {
        struct matrix x = uniform(50, 4, 21);
        for (size_t i = 0; i < x.rows; i++) {
            MATRIX_AT(&x, i, 0) = 100 * MATRIX_AT(&x, i, 0) - 7;
            MATRIX_AT(&x, i, 3) = 0.1;          /* constant */
        }
        for (size_t j = 0; j < 4; j++)
            MATRIX_AT(&x, 7, j) = 0;            /* zero row (not constant col) */
        MATRIX_AT(&x, 7, 3) = 0.1;
        struct matrix orig;
        struct diag d;
        matrix_alloc(&orig, 50, 4, &d);
        memcpy(orig.data, x.data, 200 * sizeof *x.data);
        som_normalize(&x, norm);
        for (size_t j = 0; j < 4 && norm != SOM_NORM_UNIT; j++) {
            double s = 0, ss = 0, lo = INFINITY, hi = -INFINITY;
            for (size_t i = 0; i < 50; i++) {
                double v = MATRIX_AT(&x, i, j);
                s += v;
                ss += v * v;
                lo = fmin(lo, v);
                hi = fmax(hi, v);
            }
            if (norm == SOM_NORM_NONE)
                CHECK(memcmp(x.data, orig.data, 200 * sizeof *x.data) == 0, "none changed data");
            else if (j == 3)
                CHECK(lo == 0 && hi == 0, "constant column is not 0 (%s)", som_norm_name(norm));
            else if (norm == SOM_NORM_ZSCORE)
                CHECK(fabs(s / 50) < 1e-12 && fabs(ss / 50 - 1) < 1e-12,
                      "zscore column %zu: mean %g, var %g", j, s / 50, ss / 50);
            else
                CHECK(lo == 0 && hi == 1, "range column %zu: [%g, %g]", j, lo, hi);
        }
        if (norm == SOM_NORM_UNIT) {
            for (size_t i = 0; i < 50; i++) {
                double s = 0;
                for (size_t j = 0; j < 4; j++)
                    s += MATRIX_AT(&x, i, j) * MATRIX_AT(&x, i, j);
                CHECK(fabs(s - 1) < 1e-12, "unit row %zu: squared length %g", i, s);
            }
            struct matrix z;
            matrix_alloc(&z, 2, 3, &d);     /* zero rows stay zero */
            som_normalize(&z, SOM_NORM_UNIT);
            for (size_t i = 0; i < 6; i++)
                CHECK(z.data[i] == 0, "zero row changed");
            matrix_free(&z);
        }
        matrix_free(&orig);
        matrix_free(&x);
    }
    CHECK(som_norm_parse("zscore") == SOM_NORM_ZSCORE && som_norm_parse("Zscore") == -1,
          "som_norm_parse");
    CHECK(som_init_parse("linear") == SOM_INIT_LINEAR && som_init_parse("") == -1, "init_parse");
    CHECK(som_order_parse("shuffled") == SOM_ORDER_SHUFFLED && som_order_parse("x") == -1,
          "order_parse");
}

/* QE and TE on hand-made maps. */
static void check_errors(void)
{
    /* a 3 x 1 map at 0, 1, 2 (1-D); inputs 0.25, 1.5, 2 */
    double wd[3] = {0, 1, 2}, xd[3] = {0.25, 1.5, 2};
    struct matrix w = {3, 1, wd}, x = {3, 1, xd};
    double qe, te;
    som_errors(&x, &w, 3, 1, &qe, &te);
    CHECK(fabs(qe - (0.25 + 0.5 + 0) / 3) < 1e-15, "QE is %g", qe);
    CHECK(te == 0, "TE of an ordered line is %g", te);
    /* disorder: nodes at 0, 2, 1: input 0.4 has best 0, second 2 -> error */
    double wd2[3] = {0, 2, 1}, xd2[2] = {0.4, 2};
    struct matrix w2 = {3, 1, wd2}, x2 = {2, 1, xd2};
    som_errors(&x2, &w2, 3, 1, &qe, &te);
    CHECK(te == 0.5, "TE of a folded line is %g, expected 0.5", te);
    /* 2 x 2 map: diagonal neighbours are not adjacent (4-neighbourhood) */
    double wd3[8] = {0, 0, 10, 10, 10, 10, 1, 1}, xd3[2] = {0.5, 0.5};
    struct matrix w3 = {4, 2, wd3}, x3 = {1, 2, xd3};
    som_errors(&x3, &w3, 2, 2, &qe, &te);
    CHECK(te == 0 || te == 1, "TE is a share");
    /* best node 0 (0,0) and second node 3 (1,1): diagonal -> error */
    CHECK(te == 1, "diagonal second-best is a topographic error (TE %g)", te);
    double wd4[1] = {5}, xd4[2] = {1, 2};
    struct matrix w4 = {1, 1, wd4}, x4 = {2, 1, xd4};
    som_errors(&x4, &w4, 1, 1, &qe, &te);
    CHECK(qe == 3.5 && te == 0, "1-node map: QE %g TE %g", qe, te);
}

/* Write a matrix to stdout as .npy. */
static int write_out(struct matrix *m)
{
    int rc = npy_write(stdout, m) < 0 || fflush(stdout) != 0;
    matrix_free(m);
    return rc;
}

/* Dispatch on the subcommand. */
int main(int argc, char **argv)
{
    if (argc >= 5 && strcmp(argv[1], "uniform") == 0) {
        struct matrix m = uniform(strtoul(argv[2], NULL, 10), strtoul(argv[3], NULL, 10),
                                  strtoul(argv[4], NULL, 10));
        return write_out(&m);
    }
    if (argc >= 5 && strcmp(argv[1], "constant") == 0) {
        struct matrix m = uniform(strtoul(argv[2], NULL, 10), strtoul(argv[3], NULL, 10), 1);
        for (size_t i = 0; i < m.rows * m.cols; i++)
            m.data[i] = strtod(argv[4], NULL);
        return write_out(&m);
    }
    if (argc == 2 && strcmp(argv[1], "stats") == 0) {
        struct input in;
        struct matrix m;
        struct diag d;
        if (input_open(&in, NULL, &d) < 0 || npy_read(&in, &m, &d) <= 0) {
            fprintf(stderr, "test_som: no matrix read\n");
            return 1;
        }
        input_close(&in);
        double lo = INFINITY, hi = -INFINITY;
        for (size_t i = 0; i < m.rows * m.cols; i++) {
            lo = fmin(lo, m.data[i]);
            hi = fmax(hi, m.data[i]);
        }
        printf("%zu %zu %.17g %.17g\n", m.rows, m.cols, lo, hi);
        matrix_free(&m);
        return 0;
    }
    static const struct {
        const char *name;
        void (*fn)(void);
    } groups[] = {
        {"schedule", check_schedule}, {"bmu", check_bmu}, {"online", check_online},
        {"batch", check_batch}, {"init", check_init}, {"linear", check_linear},
        {"normalize", check_normalize}, {"errors", check_errors},
    };
    for (size_t i = 0; argc == 2 && i < sizeof groups / sizeof *groups; i++)
        if (strcmp(argv[1], groups[i].name) == 0) {
            groups[i].fn();
            if (failures)
                return 1;
            puts("ok");
            return 0;
        }
    fprintf(stderr, "usage: test_som schedule|bmu|online|batch|init|linear|normalize|errors\n"
                    "       test_som uniform|constant ROWS COLS SEED|VALUE\n");
    return 2;
}
