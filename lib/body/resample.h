/* resample.h - a take at another frame rate.
 *
 * Output row k is the take at time k / fps seconds (input row i is at time
 * i * frame_time), for every k with that time inside the take (up to the
 * last input row's time, with 1e-9 of a frame of slack), each value
 * linearly interpolated between the two input rows around it (the input row
 * itself when the time falls on it).  When the file's rate is within
 * RESAMPLE_SNAP (relative) of a whole multiple m of fps, as a rounded
 * Frame Time makes it (.0083333 s is 120.0005 fps), output row k is input
 * row k m exactly.  Positions interpolate well linearly;
 * angles would not, which is why bvh2pos resamples after forward
 * kinematics and bvh2ang interpolates rotations (bvh_convert_between)
 * at the places resample_at gives.
 */
#ifndef MOCAPIDX_RESAMPLE_H
#define MOCAPIDX_RESAMPLE_H

#include "diag.h"
#include "matrix.h"

/* The relative slack of a whole-multiple rate: 0.1%, far above a Frame
 * Time printed to 5 or more significant digits, far below any two frame
 * rates in use (23.976 and 24 differ by 0.1%, and 24 fps to 24 keeps the
 * rows either way). */
#define RESAMPLE_SNAP 1e-3

/* Input rows per output row for a take of frame_time seconds a row
 * resampled to fps rows a second, into *step: 1 / (fps frame_time), or the
 * whole number within RESAMPLE_SNAP of it.  frame_time and fps must be
 * above 0 (else an error saying so). */
int resample_step(double frame_time, double fps, double *step, struct diag *d);

/* The number of output rows of in_rows input rows at step into *rows
 * (0 for none; too many is an error). */
int resample_rows(size_t in_rows, double step, size_t *rows, struct diag *d);

/* Where output row k of in_rows >= 1 input rows at step lies: between
 * input rows *i and *i + 1, a fraction *w of the way (*w is exactly 0 on
 * row *i itself and at the last row). */
void resample_at(double step, size_t k, size_t in_rows, size_t *i, double *w);

/* Resample in (rows at frame_time seconds apart) to fps rows per second
 * into out (allocated here).  frame_time must be > 0 and fps > 0 (else an
 * error saying so); no input row gives no output row. */
int resample_linear(const struct matrix *in, double frame_time, double fps,
                    struct matrix *out, struct diag *d);

#endif
