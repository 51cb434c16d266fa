/* rootmotion.h - what bvh2root computes: the motion of the body root in
 * the body's own heading frame, for any skeleton.
 *
 * The body root is the canonical hips joint (skeleton.h), where bvhpos.h
 * puts it: world positions turned to y up, resampled when asked, divided
 * by the body size (bvh2pos --frame world --scale body).  The heading of a
 * row is the angle theta about the up axis y with the body's forward
 * direction, the horizontal part of (rhip -> lhip) cross y as bvh2pos's
 * body frame takes it, equal to (sin theta, 0, cos theta):
 * theta = atan2(-lz, lx) for l = lhip - rhip; its left unit vector is
 * (cos theta, 0, -sin theta).  theta grows counterclockwise seen from
 * above: a positive heading rate is a left turn.  A row whose hip joints
 * are vertically above each other (the horizontal part of their distance
 * at most 1e-9 of it, or 0) keeps the previous row's heading, or, before
 * the first row with a heading, takes that row's.
 *
 * Per row i of n >= 2 rows dt seconds apart, with D the finite difference
 * of numpy.gradient (central inside, one-sided at the ends:
 * D(x)_0 = (x_1 - x_0) / dt, D(x)_i = (x_{i+1} - x_{i-1}) / (2 dt),
 * D(x)_{n-1} = (x_{n-1} - x_{n-2}) / dt), v = D(hips) and u the heading
 * unwrapped (a step of more than pi between rows is taken as the step less
 * or more 2 pi, as numpy.unwrap):
 *   forward = v_x sin theta + v_z cos theta,
 *   lateral = v_x cos theta - v_z sin theta (positive: to the actor's left),
 *   vertical = v_y, heading_rate = D(u)_i.
 * Body sizes per second, and radians per second.  No smoothing.
 */
#ifndef MOCAPIDX_ROOTMOTION_H
#define MOCAPIDX_ROOTMOTION_H

#include "bvh.h"
#include "diag.h"
#include "io.h"
#include "matrix.h"
#include "skeleton.h"

#define ROOTMOTION_COLUMNS 4

/* The column names: forward, lateral, vertical, heading_rate. */
extern const char *const rootmotion_names[ROOTMOTION_COLUMNS];

struct rootmotion_opts {
    int up;             /* enum body_up: BODY_UP_DETECT (default), _Y, _Z */
    double fps;         /* > 0: resample to this rate first; 0: the file's */
};

/* The default options: detected up axis, the file's rate. */
void rootmotion_defaults(struct rootmotion_opts *o);

/* The whole computation over a BVH take: read its frame lines from in
 * after bvh_read_header() (as bvhpos_read, whose errors, *missing and
 * mapping rules are those here), then rootmotion_from_positions at the
 * file's rate or at o->fps.  A Frame Time of 0 without fps is an error
 * before any frame is read. */
int rootmotion_read(struct input *in, struct bvh *b, const struct rootmotion_opts *o,
                    skel_map map, unsigned *missing, struct matrix *out, struct diag *d);

#endif
