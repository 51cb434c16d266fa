/* dirhist.c - soft histograms of directions on a Fibonacci lattice
 * (dirhist.h says what they are). */
#include <math.h>
#include <stdlib.h>
#include "dirhist.h"

/* How far from 1 a direction's length may be: bvh2pos and pos2dir write
 * lengths within a few units of the last place; anything else (positions,
 * angles) is not a direction and must not be binned as one. */
#define DIRHIST_UNIT_TOL 1e-6

/* The bins points of the Fibonacci lattice, x y z each, into
 * points[3 * bins]: point i at height y = 1 - 2 (i + 1/2) / bins and
 * longitude pi (1 + sqrt 5) (i + 1/2), so the points cover the sphere
 * evenly and the same bins always give the same points. */
static void dirhist_lattice(size_t bins, double *points)
{
    const double turn = M_PI * (1 + sqrt(5.0));
    for (size_t i = 0; i < bins; i++) {
        double h = (double)i + 0.5;
        double y = 1 - 2 * h / (double)bins, r = sqrt(fmax(0, 1 - y * y));
        points[3 * i] = cos(turn * h) * r;
        points[3 * i + 1] = y;
        points[3 * i + 2] = sin(turn * h) * r;
    }
}

/* Add one unit direction u's kernel weights over the lattice to acc[bins];
 * w[bins] is scratch.  The largest dot product is subtracted before exp, so
 * no weight overflows and the nearest point's is 1, whatever kappa. */
static void add_direction(const double *u, const double *lattice, size_t bins, double kappa,
                          double *w, double *acc)
{
    double top = -2, sum = 0;
    for (size_t k = 0; k < bins; k++) {
        const double *p = lattice + 3 * k;
        w[k] = u[0] * p[0] + u[1] * p[1] + u[2] * p[2];
        if (w[k] > top)
            top = w[k];
    }
    for (size_t k = 0; k < bins; k++)
        sum += w[k] = exp(kappa * (w[k] - top));
    for (size_t k = 0; k < bins; k++)
        acc[k] += w[k] / sum;
}

/* The soft histograms of x's direction triples (dirhist.h). */
int dirhist_summary(const struct matrix *x, size_t bins, double kappa, struct matrix *out,
                    struct diag *d)
{
    size_t groups = x->cols / 3;
    *out = (struct matrix){0, 0, NULL};
    if (x->rows == 0 || x->cols == 0)
        return diag_set(d, 0, "The input is a %zu x %zu matrix; a histogram of directions "
                        "needs rows and columns.", x->rows, x->cols);
    if (x->cols % 3 != 0)
        return diag_set(d, 0, "The input has %zu columns, not a multiple of 3; dirhist reads "
                        "them as x y z triples of unit directions (bvh2pos --bones).", x->cols);
    if (groups > MATRIX_MAX_ELEMENTS / bins)
        return diag_set(d, 0, "The histogram of %zu directions over %zu points would exceed the "
                        "limit of %zu elements.", groups, bins, (size_t)MATRIX_MAX_ELEMENTS);
    if (matrix_alloc(out, 1, groups * bins, d) < 0)
        return -1;
    int status = 0;
    double *lattice = malloc(3 * bins * sizeof *lattice), *w = malloc(bins * sizeof *w);
    if (!lattice || !w) {
        status = diag_set(d, 0, "Out of memory for a lattice of %zu points.", bins);
        goto done;
    }
    dirhist_lattice(bins, lattice);
    double *acc = out->data;
    for (size_t r = 0; r < x->rows; r++) {
        const double *row = MATRIX_ROW(x, r);
        for (size_t g = 0; g < groups; g++) {
            const double *u = row + 3 * g;
            double len = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
            if (!(fabs(len - 1) <= DIRHIST_UNIT_TOL)) {
                status = diag_set(d, 0, "Frame %zu, columns %zu-%zu: (%g, %g, %g) has length %g, "
                                  "not 1; dirhist summarises unit directions (bvh2pos --bones).",
                                  r + 1, 3 * g + 1, 3 * g + 3, u[0], u[1], u[2], len);
                goto done;
            }
            add_direction(u, lattice, bins, kappa, w, acc + g * bins);
        }
    }
    for (size_t i = 0; i < groups * bins; i++)
        acc[i] = sqrt(acc[i] / (double)x->rows);
done:
    free(lattice);
    free(w);
    if (status < 0)
        matrix_free(out);
    return status;
}
