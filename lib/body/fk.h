/* fk.h - forward kinematics over a parsed BVH skeleton.
 *
 * Each joint j has a local transform in its parent's frame: a translation
 * t_j, its OFFSET with every position channel's value replacing that axis'
 * component (a position channel is the joint's translation; this holds for
 * the ROOT and for any other joint that has position channels, as the
 * exporters that give every joint six channels write their bone offsets
 * there), then a rotation R_j = R_c1 R_c2 R_c3 of its rotation channels in
 * the file's order (bvh_euler_matrix), whatever the place of the position
 * channels among them.  World rotation and position:
 *     W_j = W_parent R_j,   p_j = p_parent + W_parent t_j
 * with W = identity and p = 0 above a ROOT.  Angles are in degrees, as in
 * BVH; positions come out in the file's units and axes.
 */
#ifndef MOCAPIDX_FK_H
#define MOCAPIDX_FK_H

#include <stddef.h>
#include "bvh.h"
#include "diag.h"

/* One joint's channels, sorted once by fk_init (private to fk.c). */
struct fk_plan {
    int nrot, npos;
    int inner;          /* 1: a computed joint's parent (its W_j is needed) */
    unsigned char rot_axis[BVH_MAX_CHANNELS], pos_axis[BVH_MAX_CHANNELS];
    size_t rot_col[BVH_MAX_CHANNELS], pos_col[BVH_MAX_CHANNELS];
};

struct fk {
    const struct bvh *b;        /* borrowed: must outlive the fk */
    size_t njoints;
    size_t nneed;               /* joints computed, in file order ... */
    size_t *need;               /* ... their indexes (parents come first) */
    double *rot;                /* scratch: 9 per joint, world rotations */
    struct fk_plan *plan;       /* per joint: its channels, sorted */
};

/* Prepare forward kinematics for b.  want (njoints flags, or NULL for every
 * joint) says whose positions are needed: those joints and their ancestors
 * are computed, the rest are not (their positions are left untouched). */
int fk_init(struct fk *f, const struct bvh *b, const unsigned char *want,
            struct diag *d);

/* The world positions of one frame: frame holds the b->nchannels numbers
 * of a frame line (angles in degrees); pos gets 3 values per joint, joint j
 * at pos[3j..3j+2] (only the joints fk_init was asked for and their
 * ancestors are written).  rot, when not NULL, gets each computed joint's
 * world rotation W_j (9 values, row-major). */
void fk_frame(const struct fk *f, const double *frame, double *pos, double *rot);

/* The length of the link from joint j's parent to j in this frame: |t_j|
 * (the offset with position channels replacing it, as above; frame NULL:
 * the offset alone). */
double fk_link_length(const struct bvh *b, size_t j, const double *frame);

/* Release f. */
void fk_free(struct fk *f);

#endif
