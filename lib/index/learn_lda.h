/* learn_lda.h - the discriminant's steps (learn.h, steps 1-5) shared by
 * learn.c, which builds the model, the outlier limit and the leave-one-out
 * from them, and learn_lda.c, which computes them.  Private to the two. */
#ifndef MOCAPIDX_LEARN_LDA_H
#define MOCAPIDX_LEARN_LDA_H

#include <stddef.h>
#include <stdint.h>
#include <gsl/gsl_eigen.h>
#include "diag.h"
#include "learn.h"

/* The discriminant's eigenvalues are ratios of between- to within-class
 * variance.  Classes whose largest ratio is at most LEARN_MIN_EIGEN have
 * the same mean; an axis whose ratio is at most LEARN_MIN_EIGEN times the
 * largest is a direction the class means do not differ along: dropped. */
#define LEARN_MIN_EIGEN 1e-12

/* Step 1 of learn.h: the centring and principal axes of every row. */
struct learn_basis {
    size_t n, dim, p;
    double *mu;         /* dim */
    double *axes;       /* p x dim, orthonormal rows */
    double *z;          /* n x p: the rows in the axes' coordinates */
};

/* Steps 2-3: the classes and their scatter in basis coordinates. */
struct learn_classes {
    size_t all;         /* distinct labels (cls >= 0), any size */
    size_t singles;     /* labels with one entry */
    size_t unlabelled;  /* rows with cls == -1 */
    size_t c;           /* labels with 2 or more entries: the classes */
    int32_t *id;        /* c ids, ascending */
    size_t *count;      /* c */
    double *sum;        /* c x p: the sum of each class's z */
    double *w;          /* p x p: sum over class rows of (z - m)(z - m)^T */
    size_t *pos;        /* n: each row's class, or SIZE_MAX */
};

/* What steps 3-5 give: a axes (columns of v, p x a) and the origin o. */
struct learn_solution {
    size_t a;
    double *v;          /* p x amax, column k the k-th axis */
    double *o;          /* p */
};

/* Scratch of the small eigenproblem, sized for p and c once: its p x p
 * form and, for fewer classes than dimensions, its c x c form (c or c - 1
 * classes, when one drops out in a leave-one-out). */
struct learn_work {
    size_t p, c;
    double *sw, *b, *m, *u, *ev;    /* p x p, p x c, p x p, p x p, p */
    double *k, *kv;                 /* c x c each */
    gsl_eigen_symmv_workspace *ws, *wsc, *wsc1;
};

/* Scratch of the leave-one-out refits: the downdated scatter, the left-out
 * entry's offset from its class mean, the class sum it came from, and the
 * refit's solution (axes stride amax). */
struct learn_loo {
    size_t amax;
    double *w2, *dz, *keep;
    struct learn_solution sol;
};

/* Zero-initialised n x k doubles (at least one), NULL on overflow or out
 * of memory. */
double *learn_dalloc(size_t n, size_t k);

/* Check the inputs and the options shared by learn_fit and
 * learn_loo_similarity; the effective options (defaults filled in) into
 * eff. */
int learn_check_inputs(const double *x, size_t n, size_t dim, const struct learn_opts *o,
                       struct learn_opts *eff, struct diag *d);

/* Steps 1-3 for both entry points: the label check first (its message
 * says more than a variance one), the basis, then the classes and their
 * scatter.  On failure nothing is left to free. */
int learn_prepare(const double *x, size_t n, size_t dim, const int32_t *cls,
                  const struct learn_opts *eff, struct learn_basis *b, struct learn_classes *c,
                  struct diag *d);

/* Release a basis or the classes (zeroed; also after a failure). */
void learn_basis_free(struct learn_basis *b);
void learn_classes_free(struct learn_classes *c);

/* Allocate the eigenproblem's scratch for p dimensions and c >= 2
 * classes (-1: out of memory; free with learn_work_free either way). */
int learn_work_alloc(struct learn_work *w, size_t p, size_t c);
void learn_work_free(struct learn_work *w);

/* The most axes a fit with cc classes in p dimensions may have. */
size_t learn_axes_cap(const struct learn_opts *o, size_t cc, size_t p);

/* Steps 3-5 from the class counts and sums (classes with a count below 2
 * left out), the within-class scatter w (p x p, unnormalised), shrink s
 * and at most amax axes: the axes into the columns of sol->v (p rows of
 * stride doubles; sol->a of them used) and the origin into sol->o.  -1
 * with a message when the classes do not vary within, their means do not
 * differ, or the factorisation or the eigenproblem fails. */
int learn_solve(const struct learn_classes *c, size_t p, const double *w, double s, size_t amax,
                size_t stride, struct learn_work *wk, struct learn_solution *sol,
                struct diag *d);

/* Allocate the leave-one-out scratch for p dimensions and at most amax
 * axes (-1: out of memory; free with learn_loo_free either way). */
int learn_loo_alloc(struct learn_loo *l, size_t p, size_t amax);
void learn_loo_free(struct learn_loo *l);

/* The fit with entry i (one of a class) unlabelled, into l->sol: entry i
 * leaves its class's sum and count, and the within-class scatter loses it
 * by the exact downdate W' = W - n/(n-1) (z - m)(z - m)^T (n the class's
 * size with it, m its mean); a class left with one entry drops out.  c is
 * restored, bit for bit, before returning. */
int learn_loo_solve(const struct learn_basis *b, struct learn_classes *c,
                    const struct learn_opts *eff, size_t i, struct learn_work *wk,
                    struct learn_loo *l, struct diag *d);

/* Entry j in the space of the solution sol: y = V^T (z_j - o), sol->a
 * values into y (axes of stride amax). */
void learn_sol_project(const struct learn_basis *b, const struct learn_solution *sol,
                       size_t amax, size_t j, double *y);
/* The same for any point z of the basis coordinates (p values): the
 * projection is affine, so a mean of points projects as their mean. */
void learn_sol_project_z(const struct learn_solution *sol, size_t amax, size_t p,
                         const double *z, double *y);

#endif
