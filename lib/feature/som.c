/* som.c - the self-organizing map's training: the paper's online schedule,
 * the batch variant, the best-matching unit, quantization and topographic
 * error.  Defaults, normalisation and initialisation are in som_init.c, the
 * SIMD kernels in som_kernels.h.  See som.h for the formulas and
 * somtrain(1) for the choices.
 *
 * The inner loops (BMU search, neighbourhood update) are written for speed
 * without giving up exactness: the BMU search abandons a node as soon as
 * its partial squared distance exceeds the best so far (partial sums of
 * non-negative terms only grow, so the answer is the same as a full scan),
 * the Gaussian factors are computed once per step along one grid axis
 * (max(a, b) exps, not a * b), and nodes whose factor is below SOM_H_MIN
 * are not visited.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include "som.h"
#include "som_kernels.h"

/* Best-matching unit, lowest index on ties (som.h). */
SOM_HOT
static size_t bmu_hot(const double *w, size_t nodes, size_t n, const double *x, size_t hint)
{
    if (hint >= nodes)
        hint = 0;
    size_t best = hint;
    double bd = dist2_bounded(w + hint * n, x, n, INFINITY);
    for (size_t c = 0; c < nodes; c++) {
        if (c == hint)
            continue;
        double dc = dist2_bounded(w + c * n, x, n, bd);
        if (dc < bd || (dc == bd && c < best)) {
            bd = dc;
            best = c;
        }
    }
    return best;
}

/* Best-matching unit (som.h); the CPU-specific work is bmu_hot. */
size_t som_bmu(const double *w, size_t nodes, size_t n, const double *x, size_t hint)
{
    return bmu_hot(w, nodes, n, x, hint);
}

/* Best and second-best nodes of x (lowest indices on ties) and the best's
 * squared distance, for the error measures. */
static void bmu2(const double *w, size_t nodes, size_t n, const double *x, size_t *b1,
                 size_t *b2, double *d1)
{
    double bd = INFINITY, sd = INFINITY;
    size_t bi = 0, si = 0;
    for (size_t c = 0; c < nodes; c++) {
        double dc = dist2_bounded(w + c * n, x, n, sd);
        if (dc < bd) {
            sd = bd;
            si = bi;
            bd = dc;
            bi = c;
        } else if (dc < sd) {
            sd = dc;
            si = c;
        }
    }
    *b1 = bi;
    *b2 = si;
    *d1 = bd;
}

/* Quantization and topographic error of map w on the rows of x (som.h). */
SOM_HOT
static void errors_hot(const struct matrix *x, const struct matrix *w, unsigned a, unsigned b,
                       double *qe, double *te)
{
    size_t nodes = (size_t)a * b, errs = 0;
    double sum = 0;
    for (size_t i = 0; i < x->rows; i++) {
        size_t b1, b2;
        double d1;
        bmu2(w->data, nodes, x->cols, MATRIX_ROW(x, i), &b1, &b2, &d1);
        sum += sqrt(d1);
        if (nodes > 1) {
            size_t x1 = b1 % a, y1 = b1 / a, x2 = b2 % a, y2 = b2 / a;
            size_t dx = x1 > x2 ? x1 - x2 : x2 - x1, dy = y1 > y2 ? y1 - y2 : y2 - y1;
            if (dx + dy != 1)
                errs++;
        }
    }
    *qe = x->rows ? sum / (double)x->rows : 0.0;
    *te = x->rows ? (double)errs / (double)x->rows : 0.0;
}

/* Quantization and topographic error (som.h); the CPU-specific work is errors_hot. */
void som_errors(const struct matrix *x, const struct matrix *w, unsigned a, unsigned b,
                double *qe, double *te)
{
    errors_hot(x, w, a, b, qe, te);
}

/* g[k] = exp(-k^2 / (2 s^2)) for k = 0, 1, ... while it is at least
 * SOM_H_MIN and k < len; returns how many were stored (at least 1). */
static size_t gauss_factors(double *g, size_t len, double s)
{
    double den = 2.0 * s * s;
    size_t k = 0;
    g[k++] = 1.0;
    while (k < len) {
        double v = exp(-((double)k * (double)k) / den);
        if (v < SOM_H_MIN)
            break;
        g[k++] = v;
    }
    return k;
}

/* The span [*lo, *hi] of grid coordinates within glen - 1 of c on a side
 * of length len. */
static void span(size_t c, size_t glen, size_t len, size_t *lo, size_t *hi)
{
    *lo = c >= glen - 1 ? c - (glen - 1) : 0;
    *hi = c + (glen - 1) < len - 1 ? c + (glen - 1) : len - 1;
}

/* Row of x presented at step t: t mod m, or its place in this epoch's
 * permutation, drawn afresh (from the identity) when an epoch starts. */
static size_t presented(uint64_t t, size_t m, size_t *perm, void *rng)
{
    size_t k = (size_t)(t % m);
    if (!perm)
        return k;
    if (k == 0) {
        for (size_t p = 0; p < m; p++)
            perm[p] = p;
        gsl_ran_shuffle(rng, perm, m, sizeof *perm);
    }
    return perm[k];
}

/* The BMU of xn when the nodes marked in moved already carry their exact
 * squared distances in dist: the best of those first (lowest index on
 * ties), then hint (the row's BMU when it was last presented), then the
 * others with the bounded search.  Same answer as som_bmu. */
SOM_HOT
static size_t bmu_after_move(const double *w, size_t nodes, size_t n, const double *xn,
                             const unsigned char *moved, const double *dist, size_t nmoved,
                             size_t hint)
{
    size_t best = 0;
    double bd = INFINITY;
    int have = 0;
    for (size_t c = 0; c < nodes && nmoved; c++)
        if (moved[c]) {
            nmoved--;
            if (!have || dist[c] < bd) {
                bd = dist[c];
                best = c;
                have = 1;
            }
        }
    if (hint < nodes && !moved[hint]) {
        double dh = dist2_bounded(w + hint * n, xn, n, bd);
        if (!have || dh < bd || (dh == bd && hint < best)) {
            bd = dh;
            best = hint;
            have = 1;
        }
    }
    for (size_t c = 0; c < nodes; c++) {
        if (moved[c] || c == hint)
            continue;
        double dc = dist2_bounded(w + c * n, xn, n, bd);
        if (dc < bd || (dc == bd && c < best) || !have) {
            bd = dc;
            best = c;
            have = 1;
        }
    }
    return best;
}

/* The paper's online SOM over tm presentations (som.h).  Each step moves
 * the BMU's neighbourhood toward the row presented and, in the same pass,
 * measures the moved nodes against the next row. */
SOM_HOT
static int train_online_hot(const struct matrix *x, struct matrix *w, unsigned a, unsigned b,
                            uint64_t tm, enum som_order order, void *rng, struct diag *d)
{
    size_t m = x->rows, n = x->cols, side = a > b ? a : b, nodes = (size_t)a * b;
    if (tm == 0)
        return 0;
    double r = som_grid_radius(a, b), dtm = (double)tm;
    int shuffled = order == SOM_ORDER_SHUFFLED;
    double *g = malloc((side + nodes) * sizeof *g);                 /* then dist */
    unsigned char *moved = calloc(nodes, 1);
    size_t *last = malloc((shuffled ? 2 * m : m) * sizeof *last);   /* then perm */
    if (!g || !moved || !last) {
        free(g);
        free(moved);
        free(last);
        return diag_set(d, 0, "Out of memory for training on %zu rows.", m);
    }
    double *dist = g + side;
    size_t *perm = shuffled ? last + m : NULL;   /* last: each row's last BMU */
    size_t i = presented(0, m, perm, rng);
    size_t bmu = bmu_hot(w->data, nodes, n, MATRIX_ROW(x, i), 0);
    last[i] = bmu;
    for (uint64_t t = 0; t < tm; t++) {
        const double *xi = MATRIX_ROW(x, i), *xn = NULL;
        size_t inext = 0, nmoved = 0;
        if (t + 1 < tm) {
            inext = presented(t + 1, m, perm, rng);
            xn = MATRIX_ROW(x, inext);
            /* shuffled rows come from anywhere: fetch the one after next */
            size_t k2 = (size_t)((t + 2) % m);
            if (perm && k2 != 0 && t + 2 < tm) {
                const char *row = (const char *)MATRIX_ROW(x, perm[k2]);
                for (size_t off = 0; off < n * sizeof(double); off += 64)
                    __builtin_prefetch(row + off);
            }
        }
        double alpha = som_alpha((double)t, dtm), s = som_sigma((double)t, dtm, r);
        if (s == 0) {
            dist[bmu] = move_toward(MATRIX_ROW(w, bmu), xi, xn, n, alpha);
            moved[bmu] = 1;
            nmoved = 1;
        } else {
            size_t glen = gauss_factors(g, side, s), cx = bmu % a, cy = bmu / a;
            size_t x0, x1, y0, y1;
            span(cx, glen, a, &x0, &x1);
            span(cy, glen, b, &y0, &y1);
            for (size_t y = y0; y <= y1; y++) {
                double gy = g[y > cy ? y - cy : cy - y];
                for (size_t xx = x0; xx <= x1; xx++) {
                    double gx = g[xx > cx ? xx - cx : cx - xx];
                    if (gx * gy < SOM_H_MIN)
                        continue;
                    size_t c = y * a + xx;
                    dist[c] = move_toward(MATRIX_ROW(w, c), xi, xn, n, alpha * gx * gy);
                    moved[c] = 1;
                    nmoved++;
                }
            }
        }
        if (!xn)
            break;
        bmu = bmu_after_move(w->data, nodes, n, xn, moved, dist, nmoved,
                             t + 1 < m ? nodes : last[inext]);
        last[inext] = bmu;
        memset(moved, 0, nodes);
        i = inext;
    }
    free(g);        /* and dist */
    free(moved);
    free(last);     /* and perm */
    return 0;
}

/* Online training (som.h); the CPU-specific work is train_online_hot. */
int som_train_online(const struct matrix *x, struct matrix *w, unsigned a, unsigned b,
                     uint64_t tm, enum som_order order, void *rng, struct diag *d)
{
    return train_online_hot(x, w, a, b, tm, order, rng, d);
}

/* out[j] = sum over k of g(|j - k|) in[k] along one grid axis: count lines
 * of len nodes, stride apart (nodes), each carrying width values per node
 * at step apart; g has glen factors. */
static void smooth_axis(const double *in, double *out, size_t len, size_t count,
                        size_t node_stride, size_t line_stride, size_t width,
                        const double *g, size_t glen)
{
    for (size_t l = 0; l < count; l++) {
        const double *src = in + l * line_stride * width;
        double *dst = out + l * line_stride * width;
        for (size_t j = 0; j < len; j++) {
            double *o = dst + j * node_stride * width;
            memset(o, 0, width * sizeof *o);
            size_t lo, hi;
            span(j, glen, len, &lo, &hi);
            for (size_t k = lo; k <= hi; k++) {
                double f = g[k > j ? k - j : j - k];
                const double *s = src + k * node_stride * width;
                for (size_t v = 0; v < width; v++)
                    o[v] += f * s[v];
            }
        }
    }
}

/* The batch SOM: each epoch every node becomes the neighbourhood-weighted
 * mean of the inputs, radius 2 r exp(-4 e / epochs) at epoch e (som.h). */
SOM_HOT
static int train_batch_hot(const struct matrix *x, struct matrix *w, unsigned a, unsigned b,
                           uint64_t epochs, struct diag *d)
{
    size_t m = x->rows, n = x->cols, nodes = (size_t)a * b, side = a > b ? a : b;
    size_t width = n + 1;   /* per node: sum of its inputs, then their count */
    if (epochs == 0)
        return 0;
    double r = som_grid_radius(a, b);
    double *acc = calloc(2 * nodes * width + side, sizeof *acc);    /* then tmp, g */
    size_t *prev = calloc(m, sizeof *prev);
    if (!acc || !prev) {
        free(acc);
        free(prev);
        return diag_set(d, 0, "Out of memory for batch training of %zu nodes.", nodes);
    }
    double *tmp = acc + nodes * width, *g = tmp + nodes * width;
    for (uint64_t e = 0; e < epochs; e++) {
        memset(acc, 0, nodes * width * sizeof *acc);
        for (size_t i = 0; i < m; i++) {
            const double *xi = MATRIX_ROW(x, i);
            size_t c = bmu_hot(w->data, nodes, n, xi, prev[i]);
            double *s = acc + c * width;
            prev[i] = c;
            for (size_t j = 0; j < n; j++)
                s[j] += xi[j];
            s[n] += 1.0;
        }
        double s = som_sigma((double)e, (double)epochs, r);
        const double *sum = acc;
        if (s > 0) {
            size_t glen = gauss_factors(g, side, s);
            smooth_axis(acc, tmp, a, b, 1, a, width, g, glen);   /* along x */
            smooth_axis(tmp, acc, b, a, a, 1, width, g, glen);   /* along y */
        }
        for (size_t c = 0; c < nodes; c++) {
            const double *sc = sum + c * width;
            if (sc[n] > 0) {
                double *wc = MATRIX_ROW(w, c);
                for (size_t j = 0; j < n; j++)
                    wc[j] = sc[j] / sc[n];
            }
        }
    }
    free(acc);      /* and tmp and g */
    free(prev);
    return 0;
}

/* Batch training (som.h); the CPU-specific work is train_batch_hot. */
int som_train_batch(const struct matrix *x, struct matrix *w, unsigned a, unsigned b,
                    uint64_t epochs, struct diag *d)
{
    return train_batch_hot(x, w, a, b, epochs, d);
}

/* Checks, initialisation, training and the error measures (som.h). */
int som_train(const struct matrix *x, const struct som_options *opts, struct matrix *w,
              struct som_report *rep, struct diag *d)
{
    size_t m = x->rows, n = x->cols;
    unsigned a = opts->a, b = opts->b;
    *w = (struct matrix){0, 0, NULL};
    if (m == 0)
        return diag_set(d, 0, "The input has no rows; at least one frame is needed to train a map.");
    if (n == 0)
        return diag_set(d, 0, "The input has no columns; frames of at least one number are needed.");
    if (a == 0 || b == 0 || (uint64_t)a * b > SOM_MAX_NODES)
        return diag_set(d, 0, "A %u x %u map is outside the limit of 1 to %u nodes.",
                        a, b, SOM_MAX_NODES);
    uint64_t tm;
    if (opts->batch)
        tm = opts->use_steps ? (opts->steps + m - 1) / m : opts->epochs;
    else if (opts->use_steps)
        tm = opts->steps;
    else if (opts->epochs > SOM_MAX_STEPS / m)
        return diag_set(d, 0, "%llu epochs of %zu rows exceed the limit of 2^53 presentations.",
                        (unsigned long long)opts->epochs, m);
    else
        tm = opts->epochs * m;
    if (!opts->batch && !opts->use_steps && tm < opts->min_steps)
        tm = opts->min_steps;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    if (!rng)
        return diag_set(d, 0, "Out of memory for the random number generator.");
    gsl_rng_set(rng, opts->seed);
    int rc = som_init(x, a, b, opts->init, rng, w, d);
    if (rc == 0 && rep) {
        rep->tm = tm;
        som_errors(x, w, a, b, &rep->qe0, &rep->te0);
    }
    if (rc == 0)
        rc = opts->batch ? som_train_batch(x, w, a, b, tm, d)
                         : som_train_online(x, w, a, b, tm, opts->order, rng, d);
    if (rc == 0 && rep)
        som_errors(x, w, a, b, &rep->qe, &rep->te);
    if (rc < 0)
        matrix_free(w);
    gsl_rng_free(rng);
    return rc;
}
