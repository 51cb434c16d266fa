/* learn_lda.c - the steps of the learned discriminant (learn.h, steps
 * 1-5): centring and principal axes, the classes and their scatter, the
 * shrunk generalised eigenproblem, and its exact leave-one-out downdate.
 * GSL for the eigenproblems and the Cholesky factor; every sum in a fixed
 * order. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include "learn_lda.h"
#include "pca.h"

/* Zero-initialised n x k doubles, NULL on overflow or out of memory. */
double *learn_dalloc(size_t n, size_t k)
{
    if (k != 0 && n > SIZE_MAX / sizeof(double) / k)
        return NULL;
    return calloc(n * k > 0 ? n * k : 1, sizeof(double));
}

/* Release a basis (learn_lda.h). */
void learn_basis_free(struct learn_basis *b)
{
    free(b->mu);
    free(b->axes);
    free(b->z);
    memset(b, 0, sizeof *b);
}

/* Release the classes (learn_lda.h). */
void learn_classes_free(struct learn_classes *c)
{
    free(c->id);
    free(c->count);
    free(c->sum);
    free(c->w);
    free(c->pos);
    memset(c, 0, sizeof *c);
}

/* Release the eigenproblem's scratch (learn_lda.h). */
void learn_work_free(struct learn_work *w)
{
    free(w->sw);
    free(w->b);
    free(w->m);
    free(w->u);
    free(w->ev);
    free(w->k);
    free(w->kv);
    if (w->ws)
        gsl_eigen_symmv_free(w->ws);
    if (w->wsc)
        gsl_eigen_symmv_free(w->wsc);
    if (w->wsc1)
        gsl_eigen_symmv_free(w->wsc1);
    memset(w, 0, sizeof *w);
}

/* Allocate the eigenproblem's scratch (learn_lda.h). */
int learn_work_alloc(struct learn_work *w, size_t p, size_t c)
{
    memset(w, 0, sizeof *w);
    w->p = p;
    w->c = c;
    w->sw = learn_dalloc(p, p);
    w->b = learn_dalloc(p, c);
    w->m = learn_dalloc(p, p);
    w->u = learn_dalloc(p, p);
    w->ev = learn_dalloc(p > c ? p : c, 1);
    w->k = learn_dalloc(c, c);
    w->kv = learn_dalloc(c, c);
    w->ws = gsl_eigen_symmv_alloc(p);
    w->wsc = gsl_eigen_symmv_alloc(c);
    w->wsc1 = gsl_eigen_symmv_alloc(c - 1);
    return w->sw && w->b && w->m && w->u && w->ev && w->k && w->kv && w->ws && w->wsc
                   && w->wsc1
               ? 0 : -1;
}

/* The eigenvalues (descending, into ev) and eigenvectors (columns of
 * vec, k x k) of the symmetric k x k matrix a, which is destroyed. */
static int sym_eigen(double *a, size_t k, double *ev, double *vec,
                     gsl_eigen_symmv_workspace *ws)
{
    gsl_matrix_view am = gsl_matrix_view_array(a, k, k);
    gsl_matrix_view vm = gsl_matrix_view_array(vec, k, k);
    gsl_vector_view evv = gsl_vector_view_array(ev, k);
    if (gsl_eigen_symmv(&am.matrix, &evv.vector, &vm.matrix, ws) != GSL_SUCCESS)
        return -1;
    return gsl_eigen_symmv_sort(&evv.vector, &vm.matrix, GSL_EIGEN_SORT_VAL_DESC) == GSL_SUCCESS
               ? 0 : -1;
}

/* Step 1: centre the rows and find their first min(pca_dims, rank)
 * principal axes from the smaller cross-product matrix; the rows'
 * coordinates along them into b->z. */
static int basis_compute(const double *x, size_t n, size_t dim, size_t pca_dims,
                         struct learn_basis *b, struct diag *d)
{
    memset(b, 0, sizeof *b);
    b->n = n;
    b->dim = dim;
    size_t k = n <= dim ? n : dim;
    double *xc = learn_dalloc(n, dim), *g = learn_dalloc(k, k), *vec = learn_dalloc(k, k);
    double *ev = learn_dalloc(k, 1);
    gsl_eigen_symmv_workspace *ws = gsl_eigen_symmv_alloc(k);
    int rc = -1;
    b->mu = learn_dalloc(dim, 1);
    if (!xc || !g || !vec || !ev || !ws || !b->mu) {
        diag_set(d, 0, "Out of memory for the principal axes of %zu entries of %zu values.",
                 n, dim);
        goto done;
    }
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < dim; j++)
            b->mu[j] += x[i * dim + j];
    for (size_t j = 0; j < dim; j++)
        b->mu[j] /= (double)n;
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < dim; j++)
            xc[i * dim + j] = x[i * dim + j] - b->mu[j];
    if (n <= dim) {
        /* The Gram matrix of the centred rows. */
        for (size_t i = 0; i < n; i++)
            for (size_t j = 0; j <= i; j++) {
                double s = 0;
                for (size_t l = 0; l < dim; l++)
                    s += xc[i * dim + l] * xc[j * dim + l];
                g[i * n + j] = g[j * n + i] = s;
            }
    } else {
        /* The scatter matrix, a row at a time (lower triangle). */
        for (size_t i = 0; i < n; i++) {
            const double *r = xc + i * dim;
            for (size_t j = 0; j < dim; j++)
                for (size_t l = 0; l <= j; l++)
                    g[j * dim + l] += r[j] * r[l];
        }
        for (size_t j = 0; j < dim; j++)
            for (size_t l = 0; l < j; l++)
                g[l * dim + j] = g[j * dim + l];
    }
    if (sym_eigen(g, k, ev, vec, ws) < 0) {
        diag_set(d, 0, "The eigenproblem of the principal axes of %zu entries failed.", n);
        goto done;
    }
    if (!(ev[0] > 0)) {
        diag_set(d, 0, "All %zu entries are equal; with no variance there is nothing to learn.",
                 n);
        goto done;
    }
    size_t rank = 0;
    double tol = ev[0] * (double)(n > dim ? n : dim) * DBL_EPSILON;
    while (rank < k && ev[rank] > tol)
        rank++;
    b->p = pca_dims < rank ? pca_dims : rank;
    b->axes = learn_dalloc(b->p, dim);
    b->z = learn_dalloc(n, b->p);
    if (!b->axes || !b->z) {
        diag_set(d, 0, "Out of memory for %zu principal axes of %zu values.", b->p, dim);
        goto done;
    }
    for (size_t a = 0; a < b->p; a++) {
        double *row = b->axes + a * dim;
        if (n <= dim) {
            /* axis = Xc^T u, made unit. */
            for (size_t i = 0; i < n; i++) {
                double u = vec[i * k + a];
                for (size_t j = 0; j < dim; j++)
                    row[j] += u * xc[i * dim + j];
            }
            double ss = 0;
            for (size_t j = 0; j < dim; j++)
                ss += row[j] * row[j];
            double nrm = sqrt(ss);
            for (size_t j = 0; j < dim; j++)
                row[j] /= nrm;
        } else {
            for (size_t j = 0; j < dim; j++)
                row[j] = vec[j * k + a];
        }
        pca_canonical_sign(row, dim);
    }
    for (size_t i = 0; i < n; i++)
        for (size_t a = 0; a < b->p; a++) {
            double s = 0;
            for (size_t j = 0; j < dim; j++)
                s += xc[i * dim + j] * b->axes[a * dim + j];
            b->z[i * b->p + a] = s;
        }
    rc = 0;
done:
    free(xc);
    free(g);
    free(vec);
    free(ev);
    if (ws)
        gsl_eigen_symmv_free(ws);
    if (rc < 0)
        learn_basis_free(b);
    return rc;
}

/* qsort comparator for class ids. */
static int cmp_i32(const void *pa, const void *pb)
{
    int32_t a = *(const int32_t *)pa, b = *(const int32_t *)pb;
    return (a > b) - (a < b);
}

/* "N label(s)" for the too-few-classes message. */
static const char *plural(size_t k)
{
    return k == 1 ? "" : "s";
}

/* Steps 2-3: which labels are classes, their sums and the within-class
 * scatter of the rows in basis coordinates z (n x p). */
static int classes_build(const double *z, size_t n, size_t p, const int32_t *cls,
                         struct learn_classes *c, struct diag *d)
{
    memset(c, 0, sizeof *c);
    int32_t *ids = malloc((n ? n : 1) * sizeof *ids);
    size_t *cnt = malloc((n ? n : 1) * sizeof *cnt);
    c->pos = malloc((n ? n : 1) * sizeof *c->pos);
    int rc = -1;
    if (!ids || !cnt || !c->pos) {
        diag_set(d, 0, "Out of memory for the labels of %zu entries.", n);
        goto done;
    }
    size_t nl = 0;
    for (size_t i = 0; i < n; i++) {
        if (cls[i] < -1) {
            diag_set(d, 0, "Entry %zu has class %ld; a class is -1 (unlabelled) or at least 0.",
                     i, (long)cls[i]);
            goto done;
        }
        if (cls[i] >= 0)
            ids[nl++] = cls[i];
    }
    c->unlabelled = n - nl;
    qsort(ids, nl, sizeof *ids, cmp_i32);
    /* Distinct ids with their counts, in place. */
    size_t u = 0;
    for (size_t i = 0; i < nl; i++) {
        if (u > 0 && ids[u - 1] == ids[i]) {
            cnt[u - 1]++;
        } else {
            ids[u] = ids[i];
            cnt[u++] = 1;
        }
    }
    c->all = u;
    size_t k = 0;
    for (size_t i = 0; i < u; i++) {
        if (cnt[i] >= 2) {
            ids[k] = ids[i];
            cnt[k++] = cnt[i];
        } else {
            c->singles++;
        }
    }
    c->c = k;
    if (k < 2) {
        if (k == 0)
            diag_set(d, 0, "Learning needs at least 2 labels with 2 or more entries each; the "
                           "index has none, %zu label%s with one entry and %zu unlabelled "
                           "entr%s.", c->singles, plural(c->singles), c->unlabelled,
                     c->unlabelled == 1 ? "y" : "ies");
        else
            diag_set(d, 0, "Learning needs at least 2 labels with 2 or more entries each; the "
                           "index has 1 (label %ld: %zu entries), %zu label%s with one entry "
                           "and %zu unlabelled entr%s.", (long)ids[0], cnt[0], c->singles,
                     plural(c->singles), c->unlabelled, c->unlabelled == 1 ? "y" : "ies");
        goto done;
    }
    c->id = malloc(k * sizeof *c->id);
    c->count = malloc(k * sizeof *c->count);
    c->sum = learn_dalloc(k, p);
    c->w = learn_dalloc(p, p);
    if (!c->id || !c->count || !c->sum || !c->w) {
        diag_set(d, 0, "Out of memory for the scatter of %zu classes.", k);
        goto done;
    }
    memcpy(c->id, ids, k * sizeof *ids);
    memcpy(c->count, cnt, k * sizeof *cnt);
    for (size_t i = 0; i < n; i++) {
        c->pos[i] = SIZE_MAX;
        if (cls[i] < 0)
            continue;
        const int32_t *hit = bsearch(&cls[i], c->id, k, sizeof *c->id, cmp_i32);
        if (!hit)
            continue;
        size_t q = (size_t)(hit - c->id);
        c->pos[i] = q;
        for (size_t a = 0; a < p; a++)
            c->sum[q * p + a] += z[i * p + a];
    }
    /* The within-class scatter about the class means (two passes). */
    double *dz = learn_dalloc(p, 1);
    if (!dz) {
        diag_set(d, 0, "Out of memory for the scatter of %zu classes.", k);
        goto done;
    }
    for (size_t i = 0; i < n; i++) {
        size_t q = c->pos[i];
        if (q == SIZE_MAX)
            continue;
        for (size_t a = 0; a < p; a++)
            dz[a] = z[i * p + a] - c->sum[q * p + a] / (double)c->count[q];
        for (size_t a = 0; a < p; a++)
            for (size_t e = 0; e <= a; e++)
                c->w[a * p + e] += dz[a] * dz[e];
    }
    free(dz);
    for (size_t a = 0; a < p; a++)
        for (size_t e = 0; e < a; e++)
            c->w[e * p + a] = c->w[a * p + e];
    rc = 0;
done:
    free(ids);
    free(cnt);
    if (rc < 0)
        learn_classes_free(c);
    return rc;
}

/* Steps 3-5 (learn_lda.h): Sw', its Cholesky factor L, the eigenproblem
 * of L^-1 Sb L^-T and the axes V = L^-T U. */
int learn_solve(const struct learn_classes *c, size_t p, const double *w, double s, size_t amax,
                size_t stride, struct learn_work *wk, struct learn_solution *sol,
                struct diag *d)
{
    size_t nl = 0, cc = 0;
    for (size_t q = 0; q < c->c; q++)
        if (c->count[q] >= 2) {
            nl += c->count[q];
            cc++;
        }
    double tr = 0;
    for (size_t a = 0; a < p; a++)
        tr += w[a * p + a];
    double t = tr / ((double)nl * (double)p);
    if (!(t > 0))
        return diag_set(d, 0, "The %zu labelled entries do not vary within their labels; "
                              "there is no within-label spread to learn from.", nl);
    /* Sw' = (1 - s) Sw + s t I, Sw = w / nl. */
    for (size_t a = 0; a < p; a++)
        for (size_t e = 0; e < p; e++)
            wk->sw[a * p + e] = (1 - s) * (w[a * p + e] / (double)nl) + (a == e ? s * t : 0.0);
    gsl_matrix_view swm = gsl_matrix_view_array(wk->sw, p, p);
    if (gsl_linalg_cholesky_decomp1(&swm.matrix) != GSL_SUCCESS)
        return diag_set(d, 0, "The shrunk within-label scatter is not positive definite "
                              "(shrink %g).", s);
    const double *l = wk->sw;   /* lower triangle: L, Sw' = L L^T */
    /* The weighted mean m_L, the origin (mean of the class means) and B,
     * column q sqrt(n_q / nl) (m_q - m_L), solved for Y = L^-1 B. */
    double *ml = wk->ev;        /* p scratch until the eigenproblem */
    for (size_t a = 0; a < p; a++) {
        double sl = 0, so = 0;
        for (size_t q = 0; q < c->c; q++)
            if (c->count[q] >= 2) {
                sl += c->sum[q * p + a];
                so += c->sum[q * p + a] / (double)c->count[q];
            }
        ml[a] = sl / (double)nl;
        sol->o[a] = so / (double)cc;
    }
    size_t col = 0;
    for (size_t q = 0; q < c->c; q++) {
        if (c->count[q] < 2)
            continue;
        double wq = sqrt((double)c->count[q] / (double)nl);
        for (size_t a = 0; a < p; a++) {
            double y = wq * (c->sum[q * p + a] / (double)c->count[q] - ml[a]);
            for (size_t e = 0; e < a; e++)
                y -= l[a * p + e] * wk->b[e * wk->c + col];
            wk->b[a * wk->c + col] = y / l[a * p + a];
        }
        col++;
    }
    /* The eigenvectors of M = Y Y^T (p x p) into the columns of u (stride
     * p): directly, or, with fewer classes than dimensions, from those of
     * K = Y^T Y (col x col, the same non-zero eigenvalues): u = Y w / |Y w|. */
    int small = col < p;
    int bad;
    if (small) {
        for (size_t k = 0; k < col; k++)
            for (size_t e = 0; e <= k; e++) {
                double m = 0;
                for (size_t a = 0; a < p; a++)
                    m += wk->b[a * wk->c + k] * wk->b[a * wk->c + e];
                wk->k[k * col + e] = wk->k[e * col + k] = m;
            }
        bad = sym_eigen(wk->k, col, wk->ev, wk->kv, col == wk->c ? wk->wsc : wk->wsc1);
    } else {
        for (size_t a = 0; a < p; a++)
            for (size_t e = 0; e <= a; e++) {
                double m = 0;
                for (size_t k = 0; k < col; k++)
                    m += wk->b[a * wk->c + k] * wk->b[e * wk->c + k];
                wk->m[a * p + e] = wk->m[e * p + a] = m;
            }
        bad = sym_eigen(wk->m, p, wk->ev, wk->u, wk->ws);
    }
    if (bad < 0)
        return diag_set(d, 0, "The eigenproblem of the discriminant (%zu dimensions) failed.", p);
    if (!(wk->ev[0] > LEARN_MIN_EIGEN))
        return diag_set(d, 0, "The %zu labels have the same mean; there is nothing to learn.",
                        cc);
    size_t na = amax < cc - 1 ? amax : cc - 1;
    if (na > p)
        na = p;
    size_t a = 0;
    while (a < na && wk->ev[a] > LEARN_MIN_EIGEN * wk->ev[0])
        a++;
    sol->a = a;
    if (small)
        for (size_t k = 0; k < a; k++) {
            double ss = 0;
            for (size_t i = 0; i < p; i++) {
                double v = 0;
                for (size_t e = 0; e < col; e++)
                    v += wk->b[i * wk->c + e] * wk->kv[e * col + k];
                wk->u[i * p + k] = v;
                ss += v * v;
            }
            double nrm = sqrt(ss);
            for (size_t i = 0; i < p; i++)
                wk->u[i * p + k] /= nrm;
        }
    /* V = L^-T U: back substitution, column by column. */
    for (size_t k = 0; k < a; k++)
        for (size_t i = p; i-- > 0;) {
            double v = wk->u[i * p + k];
            for (size_t e = i + 1; e < p; e++)
                v -= l[e * p + i] * sol->v[e * stride + k];
            sol->v[i * stride + k] = v / l[i * p + i];
        }
    return 0;
}

/* The most axes a fit with cc classes may have. */
size_t learn_axes_cap(const struct learn_opts *o, size_t cc, size_t p)
{
    size_t a = o->axes ? o->axes : cc - 1;
    if (a > cc - 1)
        a = cc - 1;
    return a < p ? a : p;
}

/* Check the inputs and the options shared by learn_fit and
 * learn_loo_similarity; the effective options into eff. */
int learn_check_inputs(const double *x, size_t n, size_t dim, const struct learn_opts *o,
                       struct learn_opts *eff, struct diag *d)
{
    learn_defaults(eff);
    if (o) {
        if (o->pca_dims)
            eff->pca_dims = o->pca_dims;
        if (!(o->shrink >= 0 && o->shrink <= 1))
            return diag_set(d, 0, "The shrinkage is %g; it must lie in [0, 1] (0: the "
                                  "default %g).", o->shrink, LEARN_SHRINK);
        if (o->shrink > 0)
            eff->shrink = o->shrink;
        eff->axes = o->axes;
    }
    if (dim == 0 || dim > UINT32_MAX)
        return diag_set(d, 0, "Learning needs vectors of 1 to %lu values, not %zu.",
                        (unsigned long)UINT32_MAX, dim);
    if (n > UINT32_MAX || (n > 0 && dim > SIZE_MAX / sizeof(double) / n))
        return diag_set(d, 0, "%zu entries of %zu values are too many to learn from.", n, dim);
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < dim; j++)
            if (!isfinite(x[i * dim + j]))
                return diag_set(d, 0, "Entry %zu, value %zu is %g; learning needs finite "
                                      "values.", i, j, x[i * dim + j]);
    return 0;
}

/* Steps 1-3 for both entry points. */
int learn_prepare(const double *x, size_t n, size_t dim, const int32_t *cls,
                  const struct learn_opts *eff, struct learn_basis *b, struct learn_classes *c,
                  struct diag *d)
{
    memset(b, 0, sizeof *b);
    memset(c, 0, sizeof *c);
    /* The label check first: its message says more than a variance one. */
    if (classes_build(NULL, n, 0, cls, c, d) < 0)
        return -1;
    learn_classes_free(c);
    if (basis_compute(x, n, dim, eff->pca_dims, b, d) < 0)
        return -1;
    if (classes_build(b->z, n, b->p, cls, c, d) < 0) {
        learn_basis_free(b);
        return -1;
    }
    return 0;
}


/* Release the leave-one-out scratch (learn_lda.h). */
void learn_loo_free(struct learn_loo *l)
{
    free(l->w2);
    free(l->dz);
    free(l->keep);
    free(l->sol.v);
    free(l->sol.o);
    memset(l, 0, sizeof *l);
}

/* Allocate the leave-one-out scratch (learn_lda.h). */
int learn_loo_alloc(struct learn_loo *l, size_t p, size_t amax)
{
    l->amax = amax;
    l->w2 = learn_dalloc(p, p);
    l->dz = learn_dalloc(p, 1);
    l->keep = learn_dalloc(p, 1);
    l->sol.a = 0;
    l->sol.v = learn_dalloc(p, amax);
    l->sol.o = learn_dalloc(p, 1);
    return l->w2 && l->dz && l->keep && l->sol.v && l->sol.o ? 0 : -1;
}

/* The fit with entry i (one of a class) unlabelled, into l->sol: entry i
 * leaves its class's sum and count, and the within-class scatter loses it
 * by the exact downdate W' = W - n/(n-1) (z - m)(z - m)^T (n the class's
 * size with it, m its mean); a class left with one entry drops out.  c is
 * restored before returning. */
int learn_loo_solve(const struct learn_basis *b, struct learn_classes *c,
                    const struct learn_opts *eff, size_t i, struct learn_work *wk,
                    struct learn_loo *l, struct diag *d)
{
    size_t p = b->p, q = c->pos[i], nq = c->count[q];
    const double *z = b->z + i * p;
    for (size_t a = 0; a < p; a++)
        l->dz[a] = z[a] - c->sum[q * p + a] / (double)nq;
    double f = (double)nq / (double)(nq - 1);
    for (size_t a = 0; a < p; a++)
        for (size_t e = 0; e < p; e++)
            l->w2[a * p + e] = c->w[a * p + e] - f * l->dz[a] * l->dz[e];
    memcpy(l->keep, c->sum + q * p, p * sizeof *l->keep);
    for (size_t a = 0; a < p; a++)
        c->sum[q * p + a] -= z[a];
    c->count[q] = nq - 1;
    size_t cc = nq - 1 >= 2 ? c->c : c->c - 1;
    int rc;
    if (cc < 2)
        rc = diag_set(d, 0, "Leaving out entry %zu leaves 1 label with 2 or more entries; "
                            "learning needs at least 2.", i);
    else
        rc = learn_solve(c, p, l->w2, eff->shrink, learn_axes_cap(eff, cc, p), l->amax, wk,
                         &l->sol, d);
    c->count[q] = nq;
    memcpy(c->sum + q * p, l->keep, p * sizeof *l->keep);
    return rc;
}

/* Entry j in the space of the solution sol: y = V^T (z_j - o), sol->a
 * values into y. */
void learn_sol_project(const struct learn_basis *b, const struct learn_solution *sol,
                       size_t amax, size_t j, double *y)
{
    learn_sol_project_z(sol, amax, b->p, b->z + j * b->p, y);
}

/* Any point z of the basis coordinates (p values) in the space of sol. */
void learn_sol_project_z(const struct learn_solution *sol, size_t amax, size_t p,
                         const double *z, double *y)
{
    for (size_t k = 0; k < sol->a; k++)
        y[k] = 0;
    for (size_t e = 0; e < p; e++) {
        double ze = z[e] - sol->o[e];
        const double *v = sol->v + e * amax;
        for (size_t k = 0; k < sol->a; k++)
            y[k] += v[k] * ze;
    }
}
