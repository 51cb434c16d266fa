/* limb.h - which arm moves and how: one summary row of a take's canonical
 * positions (pos2limb).
 *
 * The input is the frames x 48 matrix bvh2pos writes by default: the 16
 * canonical joints (skeleton.h's order) x y z, in the body frame (x to the
 * actor's left, y up, z forward), in body sizes, at fps frames a second.
 * For each side s (left, then right), frames t = 0 .. T-1:
 *   h_t     = wrist_y - shoulder_y            (the wrist's height over the shoulder)
 *   w_t     = wrist - shoulder                (a 3-vector)
 *   u_t     = (w_t - w_{t-1}) fps, t >= 1     (the wrist's velocity relative to the
 *                                              shoulder, per second)
 *   speed_t = |u_t|
 * and frame t (>= 1) is raised when h_t > 0.  The row, LIMB_COLS values:
 *   0-5   left:  mean, std, p90 of h; mean, std, p90 of speed
 *   6-11  right: the same
 *   12-15 left:  rms of u_x, u_y, u_z over the raised frames (0 when none
 *                is), the share of frames raised (raised / (T - 1))
 *   16-19 right: the same
 * every statistic over t = 1 .. T-1 (the frames that have a velocity).
 * std is the population standard deviation (divided by T - 1, two
 * passes); p90 is numpy's default 'linear' percentile: the m = T - 1
 * values sorted, p = 0.9 (m - 1), the value at floor(p) plus (p - floor(p))
 * times the step to the value at ceil(p).
 *
 * The ends' row (pos2limb --ends), LIMB_END_COLS values, says which limb
 * moves and along which axis: for each limb end e relative to its root r,
 * the left wrist and the right wrist to their shoulders, then the left
 * ankle and the right ankle to their hips,
 *   v_t = ((e_t - r_t) - (e_{t-1} - r_{t-1})) fps,  t = 1 .. T-1
 * and the mean over those frames of |v_x|, |v_y| and |v_z|: 3 columns an
 * end.  A wave moves the wrist sideways (x), a raise up and down (y), a
 * step the ankle forward (z); the row's direction, not its size (the
 * style's energy), tells them apart once the row is normalised.
 */
#ifndef MOCAPIDX_LIMB_H
#define MOCAPIDX_LIMB_H

#include <stddef.h>
#include "diag.h"
#include "matrix.h"

#define LIMB_COLS 20
#define LIMB_END_COLS 12
#define LIMB_IN_COLS 48     /* 16 canonical joints x 3 */

/* The largest absolute input value accepted: canonical positions are in
 * body sizes (a few units at most), and the bound keeps every feature
 * finite at any frame rate up to 1e6 a second. */
#define LIMB_MAX_ABS 1e6

/* Write the name of output column c (0 .. LIMB_COLS - 1) into buf (at
 * least 32 bytes): "lwrist.height.mean" ... "rwrist.raised.share". */
void limb_column_name(int c, char *buf, size_t size);

/* The summary row of pos (frames x 48, see above) at fps frames a second
 * (> 0) into out[LIMB_COLS].  -1 (d->line 0) when pos has another column
 * count, fewer than 2 rows, or a value that is not finite or exceeds
 * LIMB_MAX_ABS in magnitude (the message names the frame and the column,
 * both counted from 1), or when the scratch memory cannot be had. */
int limb_features(const struct matrix *pos, double fps, double out[LIMB_COLS],
                  struct diag *d);

/* The name of the ends' column c (0 .. LIMB_END_COLS - 1) into buf (at
 * least 32 bytes): "lwrist.vx.absmean" ... "rankle.vz.absmean". */
void limb_end_column_name(int c, char *buf, size_t size);

/* The ends' row of pos (see above) at fps frames a second (> 0) into
 * out[LIMB_END_COLS]; the same checks and errors as limb_features. */
int limb_end_features(const struct matrix *pos, double fps, double out[LIMB_END_COLS],
                      struct diag *d);

#endif
