/* learn.c - the learned similarity of learn.h: the model (projection,
 * class centres, outlier limit), the projection and cosine, the outlier
 * rule and the honest leave-one-out, from the steps in learn_lda.c. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <gsl/gsl_errno.h>
#include "learn_lda.h"
#include "pca.h"

/* Defaults of learn_opts; see learn.h. */
void learn_defaults(struct learn_opts *o)
{
    o->pca_dims = LEARN_PCA_DIMS;
    o->shrink = LEARN_SHRINK;
    o->axes = 0;
}

/* Free a model (see learn.h). */
void learn_free(struct learn_model *m)
{
    free(m->center);
    free(m->proj);
    free(m->class_id);
    free(m->class_count);
    free(m->class_centre);
    memset(m, 0, sizeof *m);
}

/* y = proj (x - center). */
void learn_project(const struct learn_model *m, const double *x, double *y)
{
    for (uint32_t k = 0; k < m->out_dim; k++) {
        const double *r = m->proj + (size_t)k * m->in_dim;
        double s = 0;
        for (uint32_t j = 0; j < m->in_dim; j++)
            s += r[j] * (x[j] - m->center[j]);
        y[k] = s;
    }
}

/* Cosine of two vectors, 0 for a zero one, clamped. */
double learn_cosine(const double *a, const double *b, size_t dim)
{
    double ab = 0, aa = 0, bb = 0;
    for (size_t k = 0; k < dim; k++) {
        ab += a[k] * b[k];
        aa += a[k] * a[k];
        bb += b[k] * b[k];
    }
    if (!(aa > 0) || !(bb > 0))
        return 0.0;
    double c = ab / (sqrt(aa) * sqrt(bb));
    return c > 1.0 ? 1.0 : (c < -1.0 ? -1.0 : c);
}

/* Distance to the nearest class centre (see learn.h). */
double learn_class_distance(const struct learn_model *m, const double *y, uint32_t *nearest)
{
    double best = INFINITY;
    uint32_t at = 0;
    for (uint32_t q = 0; q < m->classes; q++) {
        double dist = 1.0 - learn_cosine(y, m->class_centre + (size_t)q * m->out_dim, m->out_dim);
        if (dist < best) {
            best = dist;
            at = q;
        }
    }
    if (nearest)
        *nearest = at;
    return best;
}

/* The outlier rule (see learn.h). */
int learn_is_outlier(const struct learn_model *m, const double *y)
{
    return learn_class_distance(m, y, NULL) > m->outlier_limit;
}

/* qsort comparator for doubles, ascending. */
static int cmp_double(const void *pa, const void *pb)
{
    double a = *(const double *)pa, b = *(const double *)pb;
    return (a > b) - (a < b);
}

/* The percentile pct of v[k] (sorted here), linear between order
 * statistics as numpy.percentile's default. */
static double percentile(double *v, size_t k, double pct)
{
    qsort(v, k, sizeof *v, cmp_double);
    double h = (double)(k - 1) * pct / 100.0;
    size_t lo = (size_t)floor(h);
    if (lo + 1 >= k)
        return v[k - 1];
    return v[lo] + (h - (double)lo) * (v[lo + 1] - v[lo]);
}

/* The model from the basis and the solution: proj and center (learn.h),
 * the class ids and counts, the class centres (mean projected entry). */
static int model_build(const double *x, const struct learn_basis *b,
                       const struct learn_classes *c, const struct learn_solution *sol,
                       size_t amax, struct learn_model *m, struct diag *d)
{
    size_t dim = b->dim, p = b->p, a = sol->a;
    m->in_dim = (uint32_t)dim;
    m->out_dim = (uint32_t)a;
    m->pca_dims = (uint32_t)p;
    m->classes = (uint32_t)c->c;
    m->center = learn_dalloc(dim, 1);
    m->proj = learn_dalloc(a, dim);
    m->class_id = malloc(c->c * sizeof *m->class_id);
    m->class_count = malloc(c->c * sizeof *m->class_count);
    m->class_centre = learn_dalloc(c->c, a);
    double *y = learn_dalloc(a, 1);
    int rc = -1;
    if (!m->center || !m->proj || !m->class_id || !m->class_count || !m->class_centre || !y) {
        diag_set(d, 0, "Out of memory for a learned model of %zu x %zu.", a, dim);
        goto done;
    }
    for (size_t k = 0; k < a; k++) {
        double *r = m->proj + k * dim;
        for (size_t e = 0; e < p; e++) {
            double v = sol->v[e * amax + k];
            for (size_t j = 0; j < dim; j++)
                r[j] += v * b->axes[e * dim + j];
        }
        pca_canonical_sign(r, dim);
    }
    for (size_t j = 0; j < dim; j++) {
        double s = b->mu[j];
        for (size_t e = 0; e < p; e++)
            s += sol->o[e] * b->axes[e * dim + j];
        m->center[j] = s;
    }
    for (size_t q = 0; q < c->c; q++) {
        m->class_id[q] = c->id[q];
        m->class_count[q] = (uint32_t)c->count[q];
    }
    for (size_t i = 0; i < b->n; i++) {
        size_t q = c->pos[i];
        if (q == SIZE_MAX)
            continue;
        learn_project(m, x + i * dim, y);
        for (size_t k = 0; k < a; k++)
            m->class_centre[q * a + k] += y[k];
    }
    for (size_t q = 0; q < c->c; q++)
        for (size_t k = 0; k < a; k++)
            m->class_centre[q * a + k] /= (double)c->count[q];
    rc = 0;
done:
    free(y);
    if (rc < 0)
        learn_free(m);
    return rc;
}

/* The outlier limit of m (learn.h): the percentile of the left-out
 * distances of the entries of classes with 3 or more, or, when there are
 * none, of every class entry's distance to its own centre in m.  wk is
 * the fit's eigenproblem scratch. */
static int outlier_limit(const double *x, const struct learn_basis *b,
                         struct learn_classes *c, const struct learn_opts *eff, size_t amax,
                         struct learn_work *wk, struct learn_model *m, struct diag *d)
{
    size_t n = b->n, a = amax, t = 0, nl = 0;
    for (size_t i = 0; i < n; i++)
        if (c->pos[i] != SIZE_MAX) {
            nl++;
            t += c->count[c->pos[i]] >= 3;
        }
    struct learn_loo l;
    memset(&l, 0, sizeof l);
    double *dist = learn_dalloc(nl, 1), *yi = learn_dalloc(a, 1), *zbar = learn_dalloc(b->p, 1);
    double *cen = learn_dalloc(a, 1);
    int rc = -1;
    if (!dist || !yi || !zbar || !cen || (t > 0 && learn_loo_alloc(&l, b->p, amax) < 0)) {
        diag_set(d, 0, "Out of memory for the outlier limit of %zu entries.", nl);
        goto done;
    }
    size_t k = 0;
    for (size_t i = 0; i < n; i++) {
        size_t q = c->pos[i];
        if (q == SIZE_MAX)
            continue;
        if (t == 0) {
            learn_project(m, x + i * b->dim, yi);
            dist[k++] = 1.0 - learn_cosine(yi, m->class_centre + q * m->out_dim, m->out_dim);
            continue;
        }
        if (c->count[q] < 3)
            continue;
        if (learn_loo_solve(b, c, eff, i, wk, &l, d) < 0)
            goto done;
        learn_sol_project(b, &l.sol, amax, i, yi);
        /* The centre of the others of i's class: the projection of their
         * mean in basis coordinates, (sum - z_i) / (count - 1), one
         * projection instead of one per member (linear in the entries,
         * not quadratic). */
        const double *zi = b->z + i * b->p, *sum = c->sum + q * b->p;
        for (size_t e = 0; e < b->p; e++)
            zbar[e] = (sum[e] - zi[e]) / (double)(c->count[q] - 1);
        learn_sol_project_z(&l.sol, amax, b->p, zbar, cen);
        dist[k++] = 1.0 - learn_cosine(yi, cen, l.sol.a);
    }
    m->outlier_limit = percentile(dist, k, LEARN_OUTLIER_PERCENTILE);
    rc = 0;
done:
    learn_loo_free(&l);
    free(dist);
    free(yi);
    free(zbar);
    free(cen);
    return rc;
}

/* Release what full_fit left. */
static void free_fit(struct learn_basis *b, struct learn_classes *c, struct learn_work *wk,
                     struct learn_solution *sol)
{
    learn_basis_free(b);
    learn_classes_free(c);
    learn_work_free(wk);
    free(sol->v);
    free(sol->o);
}

/* The fit of every labelled entry, shared by learn_fit and
 * learn_loo_similarity: the inputs checked (effective options into eff),
 * steps 1-3 into b and c, the eigenproblem's scratch into wk and the
 * solution, of at most *amax axes, into sol.  On failure everything is
 * released; on success the caller releases b, c, wk and sol (free_fit). */
static int full_fit(const double *x, size_t n, size_t dim, const int32_t *cls,
                    const struct learn_opts *o, struct learn_opts *eff, struct learn_basis *b,
                    struct learn_classes *c, struct learn_work *wk, struct learn_solution *sol,
                    size_t *amax, struct diag *d)
{
    memset(wk, 0, sizeof *wk);
    sol->v = sol->o = NULL;
    if (learn_check_inputs(x, n, dim, o, eff, d) < 0
        || learn_prepare(x, n, dim, cls, eff, b, c, d) < 0)
        return -1;
    *amax = learn_axes_cap(eff, c->c, b->p);
    sol->v = learn_dalloc(b->p, *amax);
    sol->o = learn_dalloc(b->p, 1);
    int rc = -1;
    if (!sol->v || !sol->o || learn_work_alloc(wk, b->p, c->c) < 0)
        diag_set(d, 0, "Out of memory for the discriminant of %zu classes.", c->c);
    else
        rc = learn_solve(c, b->p, c->w, eff->shrink, *amax, *amax, wk, sol, d);
    if (rc < 0)
        free_fit(b, c, wk, sol);
    return rc;
}

/* Fit a model (see learn.h). */
int learn_fit(const double *x, size_t n, size_t dim, const int32_t *cls,
              const struct learn_opts *o, struct learn_model *m, struct diag *d)
{
    memset(m, 0, sizeof *m);
    gsl_error_handler_t *old = gsl_set_error_handler_off();
    struct learn_opts eff;
    struct learn_basis b;
    struct learn_classes c;
    struct learn_work wk;
    struct learn_solution sol;
    size_t amax;
    int rc = -1;
    if (full_fit(x, n, dim, cls, o, &eff, &b, &c, &wk, &sol, &amax, d) == 0) {
        if (model_build(x, &b, &c, &sol, amax, m, d) == 0) {
            rc = outlier_limit(x, &b, &c, &eff, amax, &wk, m, d);
            if (rc < 0)
                learn_free(m);
        }
        free_fit(&b, &c, &wk, &sol);
    }
    gsl_set_error_handler(old);
    return rc;
}

/* Every entry in the space of the solution sol: y_j at y + j * amax. */
static void sol_project_all(const struct learn_basis *b, const struct learn_solution *sol,
                            size_t amax, double *y)
{
    for (size_t j = 0; j < b->n; j++)
        learn_sol_project(b, sol, amax, j, y + j * amax);
}

/* Row i of the leave-one-out matrix: the cosines of y_i to every y_j of
 * the projections y (a values each, stride amax). */
static void loo_row(size_t n, const double *y, size_t a, size_t amax, size_t i, double *row)
{
    for (size_t j = 0; j < n; j++)
        row[j] = learn_cosine(y + i * amax, y + j * amax, a);
}

/* The honest leave-one-out similarities (see learn.h). */
int learn_loo_similarity(const double *x, size_t n, size_t dim, const int32_t *cls,
                         const struct learn_opts *o, double *sim, struct diag *d)
{
    gsl_error_handler_t *old = gsl_set_error_handler_off();
    struct learn_opts eff;
    struct learn_basis b;
    struct learn_classes c;
    struct learn_work wk;
    struct learn_solution full;
    size_t amax;
    if (full_fit(x, n, dim, cls, o, &eff, &b, &c, &wk, &full, &amax, d) < 0) {
        gsl_set_error_handler(old);
        return -1;
    }
    struct learn_loo l;
    memset(&l, 0, sizeof l);
    double *y = learn_dalloc(n, amax), *yfull = learn_dalloc(n, amax);
    int rc = -1;
    if (!y || !yfull || learn_loo_alloc(&l, b.p, amax) < 0) {
        diag_set(d, 0, "Out of memory for the leave-one-out of %zu entries.", n);
        goto done;
    }
    /* The full model's projections serve every entry outside the classes. */
    sol_project_all(&b, &full, amax, yfull);
    for (size_t i = 0; i < n; i++) {
        if (c.pos[i] == SIZE_MAX) {
            loo_row(n, yfull, full.a, amax, i, sim + i * n);
            continue;
        }
        if (learn_loo_solve(&b, &c, &eff, i, &wk, &l, d) < 0)
            goto done;
        sol_project_all(&b, &l.sol, amax, y);
        loo_row(n, y, l.sol.a, amax, i, sim + i * n);
    }
    rc = 0;
done:
    free_fit(&b, &c, &wk, &full);
    learn_loo_free(&l);
    free(y);
    free(yfull);
    gsl_set_error_handler(old);
    return rc;
}
