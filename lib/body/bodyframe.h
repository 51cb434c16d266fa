/* bodyframe.h - joint positions in the body's own frame, at the body's
 * own size.
 *
 * Rows hold joint positions, 3 columns (x y z) per joint.  Output axes are
 * right-handed with y up.  The body frame of a frame (row) puts the
 * horizontal origin at the hips joint, turns the x axis to the horizontal
 * direction from the right hip joint to the left one (the actor's left)
 * and the z axis to x cross y (the way the actor faces), and measures y
 * from the floor: the lowest ankle height over the whole take.  When the
 * hip joints are vertically above each other (the horizontal part of
 * their distance is below 1e-9 of it, or they coincide), the previous
 * row's heading is kept (the world x axis for the first row).
 */
#ifndef MOCAPIDX_BODYFRAME_H
#define MOCAPIDX_BODYFRAME_H

#include <stddef.h>
#include "bvh.h"
#include "matrix.h"
#include "skeleton.h"

enum body_up { BODY_UP_DETECT, BODY_UP_Y, BODY_UP_Z };

/* Which joints (indexes of 3-column groups in a row) define the frame. */
struct body_ref {
    size_t hips, lhip, rhip, lankle, rankle, head;
};

/* The up axis of positions in the file's axes: BODY_UP_Y or BODY_UP_Z,
 * whichever holds the larger part of the head's offset from the midpoint
 * of the ankles summed over all rows (BODY_UP_Y for no rows or a tie). */
int body_detect_up(const struct matrix *pos, const struct body_ref *r);

/* The up axis of skeleton b from its OFFSETs alone, for a skeleton without
 * a canonical mapping: BODY_UP_Z when the offsets' z components add up to
 * more (in absolute value) than their y components, else BODY_UP_Y (bones
 * of legs, spine and neck run along the up axis in a rest pose). */
int body_detect_up_rest(const struct bvh *b);

/* Turn positions with up axis up (BODY_UP_Y or BODY_UP_Z) into y-up axes
 * in place: z-up (x, y, z) becomes (x, z, -y), a proper rotation; y-up is
 * left alone. */
void body_to_y_up(struct matrix *pos, int up);

/* Re-express every row in its body frame (see above), in place. */
void body_frame(struct matrix *pos, const struct body_ref *r);

/* The body size of skeleton b mapped by map, measured along its links in
 * frame (a frame line of b->nchannels numbers; only position channels
 * matter, so any frame gives the same size unless bones stretch): the mean
 * of the two legs' lengths (hip joint to knee to ankle) plus the length of
 * the spine and neck (hips to chest to neck to head), each the sum of the
 * lengths of the hierarchy's links between the joints.  That is the
 * standing height from the ankles to the base of the skull.  0 when the
 * skeleton has no such lengths. */
double body_size(const struct bvh *b, const skel_map map, const double *frame);

/* Divide every value of pos by s. */
void body_scale(struct matrix *pos, double s);

#endif
