/* bonedir.h - the direction of every canonical bone, from canonical joint
 * positions (bvh2pos output): a skeleton-independent pose feature.
 *
 * A row of 16 x 3 positions (the canonical joints in skeleton.h's order)
 * becomes 15 x 3 unit vectors, bone b pointing from canon_bones[b][0] to
 * canon_bones[b][1], in the positions' own frame (bvh2pos's body frame by
 * default).  Unit length removes body size and bone lengths; directions
 * need no rest pose, so two skeletons with different rest poses, joint
 * offsets or rotation conventions give the same row for the same pose.
 */
#ifndef MOCAPIDX_BONEDIR_H
#define MOCAPIDX_BONEDIR_H

#include "diag.h"
#include "matrix.h"
#include "skeleton.h"

#define BONEDIR_IN_COLS (3 * CANON_JOINTS)   /* 48 */
#define BONEDIR_OUT_COLS (3 * CANON_BONES)   /* 45 */

/* Bones shorter than this (in the positions' units) have no direction. */
#define BONEDIR_MIN_LENGTH 1e-9

/* Write the column name of output column c (0 .. 44), "hips-chest.x" and
 * so on, into buf (at least 32 bytes). */
void bonedir_column_name(int c, char *buf, size_t size);

/* The bone directions of the positions in (rows x 48) into out (allocated
 * here, rows x 45; free with matrix_free).  A matrix of another column
 * count, or a bone shorter than BONEDIR_MIN_LENGTH in some row (its two
 * joints at one place: no direction), is an error (d->line is 0; the
 * message names the frame, counted from 1, and the bone). */
int bonedir_compute(const struct matrix *in, struct matrix *out, struct diag *d);

#endif
