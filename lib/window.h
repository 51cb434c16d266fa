/* window.h - overlapping windows of a frames matrix (matwin, examples/windows).
 *
 * A motion of `rows` frames is cut into windows of `length` rows whose
 * starts are `hop` rows apart: [0, L), [H, H + L), [2H, 2H + L), ... as
 * long as a whole window fits.  The frames after the last whole window
 * (the tail) are handled by the `last` rule:
 *
 *   WINDOW_LAST_END    one more whole window, [rows - L, rows), so every
 *                      frame lies in a window (the default),
 *   WINDOW_LAST_DROP   the tail is left out,
 *   WINDOW_LAST_SHORT  one shorter window from the next start to the end.
 *
 * A motion of fewer than `length` rows (or exactly `length`) gives one
 * window, the whole motion, whatever the rule.  The spans of the windows
 * are also given in frames of the source motion: when the rows are every
 * `stride`-th frame of the source (bvh2ang --stride), row r is source
 * frame r * stride, and window [a, b) spans source frames
 * [a * stride, (b - 1) * stride + 1): from its first sampled frame to just
 * after its last one, 0-based, END exclusive.
 */
#ifndef MOCAPIDX_WINDOW_H
#define MOCAPIDX_WINDOW_H

#include <stddef.h>
#include "diag.h"

enum window_last { WINDOW_LAST_END, WINDOW_LAST_DROP, WINDOW_LAST_SHORT };

/* One window: rows [start, end) of the input. */
struct window_span {
    size_t start, end;
};

/* The windows of a motion of `rows` rows (length >= 1, hop >= 1) into
 * *spans (allocated here, free() it) and their number into *count, in
 * order of their start.  Errors: rows == 0 (no motion to cut), length or
 * hop 0, no memory. */
int window_spans(size_t rows, size_t length, size_t hop, enum window_last last,
                 struct window_span **spans, size_t *count, struct diag *d);

/* The span of rows [start, end) in source frames at `stride` source
 * frames per row (see above): *src_start, *src_end.  Errors: a span of
 * no rows, stride 0, or frame numbers past 2^53 (not exact as doubles,
 * which is how the span matrix stores them). */
int window_source_span(size_t start, size_t end, size_t stride, double *src_start,
                       double *src_end, struct diag *d);

/* A duration of `seconds` as a whole number of rows, when each row lasts
 * frame_time * stride seconds: rounded to the nearest row.  Errors: a
 * duration, frame time or stride that is not positive and finite, a
 * duration shorter than half a row (0 rows), or more than max_rows rows. */
int window_seconds_to_rows(double seconds, double frame_time, size_t stride,
                           size_t max_rows, size_t *rows, struct diag *d);

#endif
