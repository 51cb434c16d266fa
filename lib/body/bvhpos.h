/* bvhpos.h - what bvh2pos computes: joint positions of a BVH take by
 * forward kinematics (fk.h), on the canonical body (skeleton.h) or every
 * joint, in the world or the body frame (bodyframe.h), at the file's size
 * or divided by the body size, at the file's frame rate or resampled
 * (resample.h).
 *
 * Steps, for every frame: world positions by forward kinematics; turned to
 * y up (the file's up axis given, or detected: body_detect_up from the
 * canonical head and ankles, body_detect_up_rest when unmapped); then, when asked, resampled,
 * put into the body frame and divided by the body size; with bones, each
 * row's positions then become the canonical bones' directions (with local,
 * followed by the local ones), exactly as bonedir_features (pos2dir) makes
 * them from those positions.
 */
#ifndef MOCAPIDX_BVHPOS_H
#define MOCAPIDX_BVHPOS_H

#include <stddef.h>
#include "bvh.h"
#include "diag.h"
#include "io.h"
#include "matrix.h"
#include "skeleton.h"

enum bvhpos_frame { BVHPOS_BODY, BVHPOS_WORLD };

struct bvhpos_opts {
    int all_joints;     /* 0: the 16 canonical joints; 1: every joint, file order */
    int frame;          /* BVHPOS_BODY (default) or BVHPOS_WORLD */
    int up;             /* enum body_up: BODY_UP_DETECT (default), _Y, _Z */
    int scale_body;     /* 1: divide by body_size() (default); 0: file units */
    double fps;         /* > 0: resample to this rate; 0: keep the file's */
    int bones;          /* 1: the 15 canonical bones' unit directions (bonedir.h)
                           instead of the positions; needs all_joints 0 */
    int local;          /* with bones, 1: their 27 local columns too (bonedir.h) */
};

/* The default options: canonical joints, body frame, detected up axis,
 * body scale, the file's rate, positions (not bones). */
void bvhpos_defaults(struct bvhpos_opts *o);

/* Compute the positions of skeleton b into out (allocated here): one row
 * per (resampled) frame, 3 columns per output joint.  The frame lines
 * (angles in degrees) are read from in after bvh_read_header() and each
 * is computed as it arrives (the frames are never stored whole: memory is
 * the output's).  A malformed frame line is an error with its line
 * number, as from bvh_read_frames; frame lines after the Frames: count
 * are counted in b->extra_lines.  map holds entries fixed by a --map file
 * (or all -1); the rules fill the rest when the options need the mapping,
 * and a joint they cannot find makes this return -1 with *missing set
 * (bit c for canonical joint c; see skel_missing_message) and d set; the
 * mapping is checked before any frame is read.  Other errors (a zero body
 * size, a frame time of 0 with fps, with bones a bone of length 0 or with
 * local a torso without a frame, bones with all_joints, local without
 * bones) are -1 with d set and *missing 0. */
int bvhpos_read(struct input *in, struct bvh *b, const struct bvhpos_opts *o,
                skel_map map, unsigned *missing, struct matrix *out, struct diag *d);

/* The output column names, "JOINT.x", "JOINT.y", "JOINT.z" per output joint
 * (canonical names, or the skeleton's joint names in file order with
 * --joints all), or with bones "PARENT-CHILD.x" ... per canonical bone,
 * then with local "FRAME:PARENT-CHILD.x" ... (as pos2dir --channels).  *names is allocated (free with bvh_free_names). */
int bvhpos_column_names(const struct bvh *b, const struct bvhpos_opts *o,
                        char ***names, size_t *nnames, struct diag *d);

#endif
