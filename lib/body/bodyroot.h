/* bodyroot.h - the body root: the joint that carries the motion.
 *
 * The body root is the first joint in the hierarchy (file order) whose
 * position channels change during the take; the first ROOT when none
 * change (or no joint has position channels).  A static reference root
 * (Bandai-Namco's joint_Root, constant above Hips) is thus never the body
 * root.  bvh2ang --no-root-rotation drops the rotations of the body root
 * and of every joint above it; the canonical body's heading refers to it.
 */
#ifndef MOCAPIDX_BODYROOT_H
#define MOCAPIDX_BODYROOT_H

#include <stddef.h>
#include "bvh.h"
#include "diag.h"
#include "matrix.h"

/* 1 when the body root can only be found from the motion: some joint other
 * than a ROOT has position channels (else the body root is the first ROOT,
 * and bvh_body_root needs no frames). */
int bvh_body_root_needs_motion(const struct bvh *b);

/* The index (in b->joints) of the body root.  motion holds whole frame
 * lines (frames x b->nchannels, as bvh_read_motion gives with
 * bvh_all_columns), or is NULL when bvh_body_root_needs_motion is 0. */
size_t bvh_body_root(const struct bvh *b, const struct matrix *motion);

/* The column list that selects every number of a frame line, in order
 * (for bvh_read_frames / bvh_read_motion).  *cols is allocated. */
int bvh_all_columns(const struct bvh *b, struct bvh_column **cols, size_t *ncols,
                    struct diag *d);

/* The rotation columns bvh2ang --no-root-rotation keeps: those of
 * bvh_rotation_columns(b, 0, exclude, ...) minus the rotations of joint
 * root, of every joint above it, and of every other ROOT. */
int bvh_body_root_columns(const struct bvh *b, size_t root,
                          const char *const *exclude, size_t nexclude,
                          struct bvh_column **cols, size_t *ncols,
                          struct diag *d);

/* Hand the columns cols[0..ncols-1] of every stride-th row of motion
 * (frames x b->nchannels) to emit, as bvh_read_frames would have. */
int bvh_replay_rows(const struct matrix *motion, const struct bvh_column *cols,
                    size_t ncols, size_t stride, bvh_row_fn *emit, void *ctx,
                    struct diag *d);

#endif
