/* bonedir.h - the direction of every canonical bone, from canonical joint
 * positions (bvh2pos output): a skeleton-independent pose feature.
 *
 * A row of 16 x 3 positions (the canonical joints in skeleton.h's order)
 * becomes 15 x 3 unit vectors, bone b pointing from canon_bones[b][0] to
 * canon_bones[b][1], in the positions' own frame (bvh2pos's body frame by
 * default).  Unit length removes body size and bone lengths; directions
 * need no rest pose, so two skeletons with different rest poses, joint
 * offsets or rotation conventions give the same row for the same pose.
 *
 * The local directions (bonedir_features with local) add 9 x 3 columns:
 * the limbs' and the head's bones in a frame of the torso part they hang
 * from, so that a lean or twist of the torso no longer moves every limb's
 * direction.  Two frames per row, rows x y z, right-handed and with the
 * body frame's convention (x to the actor's left, y up the spine, z
 * forward):
 *   chest:  y = unit(neck - chest),
 *           x = unit(lshoulder - rshoulder with its y component removed),
 *           z = x cross y;
 *   pelvis: y = unit(chest - hips),
 *           x = unit(lhip - rhip with its y component removed),
 *           z = x cross y.
 * A bone's local direction is R d (d its unit direction, R the frame's
 * rows x, y, z): in the chest frame lshoulder-lelbow, lelbow-lwrist,
 * rshoulder-relbow, relbow-rwrist, neck-head; in the pelvis frame
 * lhip-lknee, lknee-lankle, rhip-rknee, rknee-rankle (BONEDIR_OUT_COLS + 3k
 * .. + 3k + 2 for the k-th of them).  For an upright torso facing +z with
 * its shoulder and hip lines along x, R is the identity and the local
 * directions equal the global ones.  Rotating the whole body, by any
 * rotation, leaves them unchanged.
 */
#ifndef MOCAPIDX_BONEDIR_H
#define MOCAPIDX_BONEDIR_H

#include "diag.h"
#include "matrix.h"
#include "skeleton.h"

#define BONEDIR_IN_COLS (3 * CANON_JOINTS)   /* 48 */
#define BONEDIR_OUT_COLS (3 * CANON_BONES)   /* 45 */
#define BONEDIR_LOCAL_BONES 9
#define BONEDIR_LOCAL_COLS (3 * BONEDIR_LOCAL_BONES)             /* 27 */
#define BONEDIR_ALL_COLS (BONEDIR_OUT_COLS + BONEDIR_LOCAL_COLS) /* 72 */

/* Bones shorter than this (in the positions' units) have no direction. */
#define BONEDIR_MIN_LENGTH 1e-9

/* A torso frame needs its side line (lshoulder - rshoulder, lhip - rhip)
 * at least BONEDIR_MIN_LENGTH long and at an angle from its spine bone
 * whose sine is at least this (0.57 degrees): below it the x axis is
 * decided by the rounding of the positions (a position error e moves it
 * by about e / (sine x the line's length) radians).  Real bodies keep the
 * sine far above it (over the 98 CMU takes at least 0.6 for the
 * shoulders, 0.23 for the hips). */
#define BONEDIR_MIN_SINE 0.01

/* Write the column name of output column c into buf (at least 40 bytes):
 * "hips-chest.x" ... for c < BONEDIR_OUT_COLS, then the local columns,
 * "chest:lshoulder-lelbow.x" ... "pelvis:rknee-rankle.z" (FRAME:BONE.AXIS)
 * up to BONEDIR_ALL_COLS - 1. */
void bonedir_column_name(int c, char *buf, size_t size);

/* The bone directions of the positions in (rows x 48) into out (allocated
 * here, rows x 45; free with matrix_free).  A matrix of another column
 * count, or a bone shorter than BONEDIR_MIN_LENGTH in some row (its two
 * joints at one place: no direction), is an error (d->line is 0; the
 * message names the frame, counted from 1, and the bone).
 * With local nonzero: rows x 72, the 45 global columns then the 27 local
 * ones (above).  A row whose chest or pelvis frame does not exist
 * (a side line shorter than BONEDIR_MIN_LENGTH, or nearer than
 * BONEDIR_MIN_SINE to parallel with its spine bone) is an error naming the
 * frame, the line and the torso frame, as a bone of length 0 is. */
int bonedir_features(const struct matrix *in, int local, struct matrix *out,
                     struct diag *d);

#endif
