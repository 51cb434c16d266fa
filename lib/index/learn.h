/* learn.h - a similarity learned from an index's own labels.
 *
 * The input is an n x D matrix X, one row per index entry: its zcos
 * embedding (query.h), or any other vector whose dot products the index
 * compares.  learn_fit finds a linear map y = P (x - c) into a space of a
 * few dimensions where entries with the same label lie close together and
 * entries with different labels far apart; similarities are then cosines
 * of the projected vectors.  The fit, in order:
 *
 *   1. Centring and principal axes (unsupervised: every row takes part,
 *      labelled or not, and no label is looked at): mu the mean row; the
 *      first p = min(pca_dims, r) principal axes of X - mu, r the number
 *      of axes whose variance exceeds lambda_max * max(n, D) * DBL_EPSILON
 *      (from the cross-product: the n x n Gram matrix when n <= D, else the
 *      D x D scatter).  z = A (x - mu), A the p x D matrix of the axes.
 *   2. The classes: the labels (cls >= 0) with at least 2 entries.  Rows
 *      labelled -1 and rows of labels with a single entry take part in
 *      step 1 only.  At least 2 classes are needed.  N_L entries in C
 *      classes, class means m_c, their mean m_L (weighted by size).
 *   3. Within-class scatter Sw = (1/N_L) sum (z - m_c)(z - m_c)^T, shrunk
 *      towards its mean eigenvalue: Sw' = (1 - s) Sw + s (tr Sw / p) I;
 *      between-class scatter Sb = (1/N_L) sum_c n_c (m_c - m_L)(m_c - m_L)^T.
 *   4. The axes: the generalised eigenvectors of Sb v = lambda Sw' v with
 *      the a largest eigenvalues, a = min(axes, C - 1, p) (axes 0: C - 1),
 *      scaled so that v^T Sw' v = 1 (the within-class spread whitened).
 *      Solved through the Cholesky factor L of Sw' as the symmetric
 *      eigenproblem of L^-1 Sb L^-T (p x p), or, with fewer classes than
 *      dimensions, of its C x C counterpart.  The eigenvalues are ratios
 *      of between- to within-class variance: a largest one of at most
 *      1e-12 means the classes have the same mean (an error); an axis
 *      whose eigenvalue is at most 1e-12 of the largest (a direction the
 *      class means do not differ along) is dropped.  With a = C - 1 the
 *      space is the span of the class-mean differences in the whitened
 *      coordinates, whatever the class sizes.
 *   5. The origin: the mean of the class means (unweighted), so that in
 *      the learned space no class sits at the centre and the cosine treats
 *      a large class and a small one alike.
 *
 * proj = V^T A (out_dim x D, each row signed so that its largest-magnitude
 * component is positive) and center = mu + A^T o (o the origin in step-1
 * coordinates), so that learn_project gives y = V^T (z - o).
 *
 * Out of distribution ("a query unlike every label"): the class centres
 * are the means of the projected entries of each class; a vector's
 * distance to a centre is 1 - cos(y, centre).  A vector is an outlier
 * when its distance to the nearest centre exceeds the limit: the 99th
 * percentile (linear between order statistics, numpy's default) of the
 * left-out distances of the labelled entries, each entry's distance to
 * the centre of the other entries of its class in the model fitted with
 * it unlabelled (as learn_loo_similarity fits).  Their distances in the
 * model itself would not do: the fit draws its own entries to their
 * centres, and on the probes (below) a limit from them flagged 70-85%
 * of held-out queries of known labels.  Only classes of 3 or more
 * entries give left-out distances (a class of 2 would be left with one);
 * when there are none, the entries' distances in the model are used.
 *
 * Everything is deterministic: fixed summation orders, eigenvectors in
 * decreasing order of their eigenvalue, no threads.
 */
#ifndef MOCAPIDX_LEARN_H
#define MOCAPIDX_LEARN_H

#include <stddef.h>
#include <stdint.h>
#include "diag.h"

/* The documented defaults that a 0 in struct learn_opts stands for,
 * chosen on probes (bandai2-dev held out by style and
 * left out, CMU left out and held out, two pipelines): 30 principal axes
 * lose 0.02-0.06 mAP; 100 gain 0.00-0.025 but learn shuffled labels more
 * (CMU left out: 0.05 above the unlearned chance level against 0.04);
 * shrink 0.1 and 0.3 differ from 0.2 by up to 0.03, either way. */
#define LEARN_PCA_DIMS 60       /* principal axes kept (fewer when the data has fewer) */
#define LEARN_SHRINK 0.2        /* share of the within-class scatter's mean eigenvalue */
#define LEARN_OUTLIER_PERCENTILE 99.0

/* Options of the fit; a field 0 means its default.  shrink in (0, 1]
 * (there is no unshrunk fit: shrink 0 is the default 0.2); axes 0 means
 * C - 1, and more than min(C - 1, p) are capped to that. */
struct learn_opts {
    uint32_t pca_dims;
    double shrink;
    uint32_t axes;
};

/* Set every field of o to its default: LEARN_PCA_DIMS, LEARN_SHRINK, 0. */
void learn_defaults(struct learn_opts *o);

/* A fitted model.  Free with learn_free. */
struct learn_model {
    uint32_t in_dim, out_dim;
    double *center;             /* in_dim */
    double *proj;               /* out_dim x in_dim, row-major */
    uint32_t classes;           /* C: the labels that shaped the fit */
    int32_t *class_id;          /* C ids, ascending */
    uint32_t *class_count;      /* C: their entries */
    double *class_centre;       /* C x out_dim: mean projected entry of each */
    double outlier_limit;       /* 1 - cos beyond which a vector is an outlier */
    uint32_t pca_dims;          /* p actually used */
};

/* Fit a model to the n rows of x (n x dim, row-major) with the class ids
 * cls[n] (>= 0, or -1 for unlabelled).  The outlier limit refits once per
 * entry of a class of 3 or more, so a fit takes about as long as
 * learn_loo_similarity.  Errors (-1, m left empty, nothing
 * to free): too few classes ("Learning needs at least 2 labels with 2 or
 * more entries each; ..." with the counts), dim 0, a value that is not
 * finite, a class id below -1, shrink outside [0, 1], no variance in the
 * rows, none within the classes, out of memory. */
int learn_fit(const double *x, size_t n, size_t dim, const int32_t *cls,
              const struct learn_opts *o, struct learn_model *m, struct diag *d);

/* y = proj (x - center): out_dim doubles from in_dim. */
void learn_project(const struct learn_model *m, const double *x, double *y);

/* Release a model (also one learn_fit left empty); m is zeroed. */
void learn_free(struct learn_model *m);

/* The cosine of two projected vectors a and b of dim doubles (0 when
 * either is the zero vector), clamped to [-1, 1]: the learned similarity. */
double learn_cosine(const double *a, const double *b, size_t dim);

/* The distance 1 - cos(y, centre) from the projected vector y to the
 * nearest class centre, and that class's position in m->class_id in
 * *nearest (NULL: not wanted); the first of equal distances. */
double learn_class_distance(const struct learn_model *m, const double *y, uint32_t *nearest);

/* 1 when the projected vector y is unlike every label: its distance to the
 * nearest class centre exceeds m->outlier_limit; else 0. */
int learn_is_outlier(const struct learn_model *m, const double *y);

/* The honest leave-one-out similarities: row i of sim (n x n, row-major)
 * holds the learned similarity of entry i to every entry j (sim[i][i] is
 * 1 to rounding, or 0 for a zero projection) in the model fitted with
 * entry i treated as unlabelled (cls[i] = -1), all else equal.  Centring
 * and principal axes (step 1) never see a label, so they are computed
 * once from every row, entry i included; the class means and the
 * within-class scatter lose entry i by an exact rank-one downdate, and
 * the small eigenproblem (step 4) is solved again.  The result equals a
 * refit per entry to rounding (about 1e-14 on the tests).  An entry that
 * is unlabelled or alone with its label does not shape the fit, and its
 * row is the full model's.  Errors as learn_fit, and when leaving out
 * some entry leaves fewer than 2 classes (the message names it).  1,000
 * entries of 400 values in 10 classes take about 0.6 s of one core. */
int learn_loo_similarity(const double *x, size_t n, size_t dim, const int32_t *cls,
                         const struct learn_opts *o, double *sim, struct diag *d);

#endif
