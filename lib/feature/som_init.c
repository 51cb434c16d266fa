/* som_init.c - the self-organizing map before training: somtrain's
 * defaults and option names, the paper's schedule, the normalisations and
 * the three initialisations (midpoint, random, linear through pca.c).
 * See som.h for the formulas and somtrain(1) for the choices.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <gsl/gsl_rng.h>
#include "pca.h"
#include "som.h"
#include "stats.h"

/* Largest min(rows, columns) the linear initialisation accepts (a limit
 * kept from when it decomposed a dense symmetric matrix of that order). */
#define SOM_LINEAR_MAX 2048u

/* The defaults somtrain starts from. */
void som_options_default(struct som_options *opts)
{
    *opts = (struct som_options){
        .a = SOM_DEFAULT_A, .b = SOM_DEFAULT_B,
        .init = SOM_INIT_MIDPOINT, .order = SOM_DEFAULT_ORDER, .seed = SOM_DEFAULT_SEED,
        .epochs = SOM_DEFAULT_EPOCHS, .min_steps = SOM_DEFAULT_MIN_STEPS,
    };
}

/* r = 0.5 sqrt((a-1)^2 + (b-1)^2): half the grid's diagonal. */
double som_grid_radius(unsigned a, unsigned b)
{
    double da = (double)a - 1.0, db = (double)b - 1.0;
    return 0.5 * sqrt(da * da + db * db);
}

/* Learning rate alpha(t) = 0.5 exp(-2 t / t_m). */
double som_alpha(double t, double tm)
{
    return 0.5 * exp(-2.0 * t / tm);
}

/* Radius sigma(t) = 2 r exp(-4 t / t_m). */
double som_sigma(double t, double tm, double r)
{
    return 2.0 * r * exp(-4.0 * t / tm);
}

/* Look a name up in a NULL-terminated table; its index or -1. */
static int lookup(const char *const *names, const char *s)
{
    for (int i = 0; names[i]; i++)
        if (strcmp(names[i], s) == 0)
            return i;
    return -1;
}

static const char *const init_names[] = {"midpoint", "random", "linear", NULL};
static const char *const norm_names[] = {"none", "zscore", "range", "unit", NULL};
static const char *const order_names[] = {"sequential", "shuffled", NULL};

/* --init NAME -> enum som_init, or -1. */
int som_init_parse(const char *s) { return lookup(init_names, s); }
/* --normalize NAME -> enum som_norm, or -1. */
int som_norm_parse(const char *s) { return lookup(norm_names, s); }
/* --order NAME -> enum som_order, or -1. */
int som_order_parse(const char *s) { return lookup(order_names, s); }
/* enum som_norm -> its option name (for help texts). */
const char *som_norm_name(enum som_norm norm) { return norm_names[norm]; }

/* Normalise the rows of x in place before training (som.h). */
void som_normalize(struct matrix *x, enum som_norm norm)
{
    size_t m = x->rows, n = x->cols;
    if (m == 0 || n == 0 || norm == SOM_NORM_NONE)
        return;
    if (norm == SOM_NORM_UNIT) {
        for (size_t i = 0; i < m; i++) {
            double *row = MATRIX_ROW(x, i), s = 0;
            for (size_t j = 0; j < n; j++)
                s += row[j] * row[j];
            if (s > 0) {
                double len = sqrt(s);
                for (size_t j = 0; j < n; j++)
                    row[j] /= len;
            }
        }
        return;
    }
    for (size_t j = 0; j < n; j++) {
        double lo, hi, shift, scale = 0;
        stats_column_range(x, j, &lo, &hi);
        if (norm == SOM_NORM_RANGE) {
            shift = lo;
            if (hi > lo)
                scale = hi - lo;
        } else {
            shift = stats_column_mean(x, j);
            if (hi > lo)
                scale = stats_column_sd(x, j, shift);
        }
        for (size_t i = 0; i < m; i++)
            MATRIX_AT(x, i, j) = scale > 0 ? (MATRIX_AT(x, i, j) - shift) / scale : 0.0;
    }
}

/* Linear initialisation (SOM_PAK / somtoolbox lininit): the mean plus
 * grid coordinates in [-1, 1] times the first two principal axes (pca.c)
 * scaled by their standard deviations; the longer grid side follows the
 * first axis. */
static int init_linear(const struct matrix *x, unsigned a, unsigned b, struct matrix *w,
                       struct diag *d)
{
    size_t m = x->rows, n = x->cols, k = m < n ? m : n;
    if (k > SOM_LINEAR_MAX)
        return diag_set(d, 0, "The linear initialisation handles inputs with at most %u rows "
                        "or columns; this one is %zu x %zu.", SOM_LINEAR_MAX, m, n);
    double *mean = malloc(n * sizeof *mean);
    if (!mean)
        return diag_set(d, 0, "Out of memory for the linear initialisation.");
    struct matrix axes;
    double sd[2];
    if (pca_axes_sd(x, 2, &axes, sd, d) < 0) {
        free(mean);
        return -1;
    }
    stats_columns(x, mean, NULL);
    for (size_t e = 0; e < 2; e++)
        for (size_t j = 0; j < n; j++)
            MATRIX_AT(&axes, e, j) *= sd[e];
    const double *ax = axes.data;
    const double *axx = a >= b ? ax : ax + n, *axy = a >= b ? ax + n : ax;
    for (unsigned y = 0; y < b; y++)
        for (unsigned xx = 0; xx < a; xx++) {
            double cx = a > 1 ? 2.0 * xx / (a - 1) - 1.0 : 0.0;
            double cy = b > 1 ? 2.0 * y / (b - 1) - 1.0 : 0.0;
            double *row = MATRIX_ROW(w, (size_t)y * a + xx);
            for (size_t j = 0; j < n; j++)
                row[j] = mean[j] + cx * axx[j] + cy * axy[j];
        }
    matrix_free(&axes);
    free(mean);
    return 0;
}

/* Initial weights for a fresh map (som.h). */
int som_init(const struct matrix *x, unsigned a, unsigned b, enum som_init init,
             void *rng, struct matrix *w, struct diag *d)
{
    size_t nodes = (size_t)a * b, n = x->cols;
    if (matrix_alloc(w, nodes, n, d) < 0)
        return -1;
    if (init == SOM_INIT_LINEAR) {
        if (init_linear(x, a, b, w, d) < 0) {
            matrix_free(w);
            return -1;
        }
        return 0;
    }
    double *lo = malloc(2 * (n ? n : 1) * sizeof *lo);
    if (!lo) {
        matrix_free(w);
        return diag_set(d, 0, "Out of memory for the map's initialisation.");
    }
    double *hi = lo + n;
    for (size_t j = 0; j < n; j++)
        stats_column_range(x, j, lo + j, hi + j);
    for (size_t c = 0; c < nodes; c++) {
        double *row = MATRIX_ROW(w, c);
        for (size_t j = 0; j < n; j++)
            row[j] = init == SOM_INIT_RANDOM
                ? lo[j] + (hi[j] - lo[j]) * gsl_rng_uniform(rng)
                : (lo[j] + hi[j]) / 2;
    }
    free(lo);
    return 0;
}
