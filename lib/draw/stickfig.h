/* stickfig.h - the canonical body as stick figures: the check that a
 * matrix is canonical-body joint positions, and the layout of a strip of
 * poses (which frames, turned to face one way, projected by a view and
 * scaled into cells of one size).  svg.h writes the layout as SVG.
 *
 * The canonical body (bvh2pos output): 16 joints, 3 columns each (x y z),
 * y up, x towards the actor's left, z forward:
 *   0 hips 1 chest 2 neck 3 head
 *   4 lshoulder 5 lelbow 6 lwrist  7 rshoulder 8 relbow 9 rwrist
 *  10 lhip 11 lknee 12 lankle     13 rhip 14 rknee 15 rankle
 */
#ifndef MOCAPIDX_STICKFIG_H
#define MOCAPIDX_STICKFIG_H

#include <stddef.h>
#include "diag.h"
#include "matrix.h"
#include "skeleton.h"

/* The joints (CANON_*) and bones (canon_names, canon_bones: parent joint
 * then child joint) are skeleton.h's. */
#define STICKFIG_JOINTS CANON_JOINTS
#define STICKFIG_COLS (3 * STICKFIG_JOINTS)
#define STICKFIG_BONES CANON_BONES

/* A bone may change length by at most this fraction of its mean length
 * over the frames of a take (linear resampling and rounding stay far below
 * it; rotation channels or another joint order do not). */
#define STICKFIG_BONE_TOLERANCE 0.10

/* Pixels: the margin around a figure, and the room under the ground line
 * for the time of the pose. */
#define STICKFIG_PAD 10.0
#define STICKFIG_LABEL 20.0

enum stickfig_view { STICKFIG_SIDE, STICKFIG_FRONT, STICKFIG_TOP };
enum stickfig_side { STICKFIG_CENTRE, STICKFIG_LEFT, STICKFIG_RIGHT };


/* Which side of the body bone b belongs to (for its colour). */
enum stickfig_side stickfig_bone_side(int b);

/* Parse "side", "front" or "top"; -1 for anything else. */
int stickfig_view_parse(const char *s);

/* Check that m is a canonical-body positions matrix: 48 columns, at least
 * one row, bones not all of zero length, and every bone's length within
 * STICKFIG_BONE_TOLERANCE of its mean over the frames.  The message of a
 * failure says to make the matrix with bvh2pos. */
int stickfig_check(const struct matrix *m, struct diag *d);

/* The layout of poses: pose k is frame frames[k] of the matrix, drawn in
 * a cell_w x cell_h cell; xy[k][j] are joint j's pixel coordinates inside
 * the cell (y down).  ground_y is the ground line's pixel row (has_ground
 * 0 in the top view); head_r the head circle's radius in pixels: 0.6 of
 * the neck-head bone's mean length over the poses, at least 2. */
struct stickfig_layout {
    size_t n;
    size_t *frames;
    double (*xy)[STICKFIG_JOINTS][2];
    double cell_w, cell_h, scale, ground_y, head_r;
    int has_ground;
};

/* Lay out n poses evenly spaced over frames [first, first + count) of m
 * (fewer when count < n: each frame once).  Every pose is moved so its hips
 * are above the cell's centre and turned about the vertical so the line
 * from the right hip to the left hip points along +x (the body faces +z);
 * then all poses share one projection and one scale, the largest that fits
 * every pose into its cell.  m must have passed stickfig_check. */
int stickfig_layout(const struct matrix *m, size_t first, size_t count, size_t n,
                    enum stickfig_view view, double cell_w, double cell_h,
                    struct stickfig_layout *L, struct diag *d);

/* Release a layout (safe to repeat). */
void stickfig_layout_free(struct stickfig_layout *L);

#endif
