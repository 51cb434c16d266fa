/* dirhist.h - soft histograms of directions: how a motion's frames spread
 * each bone's direction over the sphere (pcavec --summary=dirhist).
 *
 * The columns of a frames matrix are read as x y z triples of unit vectors
 * (bvh2pos --bones, pos2dir).  Each triple of each frame is shared among
 * the points of a fixed Fibonacci lattice on the sphere with weights
 * proportional to exp(kappa (u . p - 1)) (a von Mises-Fisher kernel), the
 * weights summing to 1; the summary is the square root of each point's
 * mean weight over the frames.  A bone's block of the result is therefore a
 * unit vector (its squares sum to 1), and the cosine of two blocks is the
 * Bhattacharyya coefficient of the two distributions.  Unlike a mean and a
 * spread, it tells a motion whose arm dwells in two places from one whose
 * arm stays between them.
 */
#ifndef MOCAPIDX_DIRHIST_H
#define MOCAPIDX_DIRHIST_H

#include <stddef.h>
#include "diag.h"
#include "matrix.h"

/* The soft histogram of every direction triple of x (x->cols a multiple of
 * 3, x->rows >= 1) over the lattice of bins points, with concentration
 * kappa > 0, as the 1 x (x->cols / 3 * bins) matrix *out (triple g's bins
 * at columns g * bins ...), which the caller frees with matrix_free.  A
 * triple whose length is not 1 (within 1e-6), or not finite, is an error
 * naming its frame and columns; so is a column count that is not a
 * multiple of 3, or no rows.  Returns 0, or -1 with d filled and *out
 * empty. */
int dirhist_summary(const struct matrix *x, size_t bins, double kappa, struct matrix *out,
                    struct diag *d);

#endif
