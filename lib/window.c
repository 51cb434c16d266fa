/* window.c - overlapping windows of a frames matrix (see window.h). */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include "window.h"

/* The window starts and ends for matwin: whole windows hop rows apart,
 * then the tail by the `last` rule; a short motion is one window. */
int window_spans(size_t rows, size_t length, size_t hop, enum window_last last,
                 struct window_span **spans, size_t *count, struct diag *d)
{
    *spans = NULL;
    *count = 0;
    if (rows == 0)
        return diag_set(d, 0, "The motion has no frames, so it has no window.");
    if (length == 0 || hop == 0)
        return diag_set(d, 0, "A window of %zu frames every %zu frames is not a window; both "
                        "must be at least 1.", length, hop);
    size_t whole = rows <= length ? 1 : (rows - length) / hop + 1;
    size_t n = whole + 1;       /* room for one tail window */
    struct window_span *s = malloc(n * sizeof *s);
    if (!s)
        return diag_set(d, 0, "Out of memory for %zu windows.", n);
    if (rows <= length) {
        s[0].start = 0;
        s[0].end = rows;
        *spans = s;
        *count = 1;
        return 0;
    }
    for (size_t i = 0; i < whole; i++) {
        s[i].start = i * hop;
        s[i].end = i * hop + length;
    }
    n = whole;
    size_t covered = s[whole - 1].end;
    if (covered < rows && last == WINDOW_LAST_END) {
        s[n].start = rows - length;
        s[n++].end = rows;
    } else if (covered < rows && last == WINDOW_LAST_SHORT) {
        s[n].start = whole * hop;
        s[n++].end = rows;
    }
    *spans = s;
    *count = n;
    return 0;
}

/* Rows [start, end) as source frames at `stride` frames per row, for the
 * span matrix matwin writes and idxbuild names entries by. */
int window_source_span(size_t start, size_t end, size_t stride, double *src_start,
                       double *src_end, struct diag *d)
{
    const uint64_t exact = (uint64_t)1 << 53;
    if (end <= start)
        return diag_set(d, 0, "The window [%zu, %zu) holds no frame.", start, end);
    if (stride == 0)
        return diag_set(d, 0, "A stride of 0 source frames per row is not a stride.");
    if ((uint64_t)(end - 1) > (exact - 1) / stride)
        return diag_set(d, 0, "Window end %zu at stride %zu is past 2^53 source frames.",
                        end, stride);
    *src_start = (double)((uint64_t)start * stride);
    *src_end = (double)((uint64_t)(end - 1) * stride + 1);
    return 0;
}

/* Convert a duration in seconds to rows for matwin's --length and --hop. */
int window_seconds_to_rows(double seconds, double frame_time, size_t stride,
                           size_t max_rows, size_t *rows, struct diag *d)
{
    if (!(isfinite(seconds) && seconds > 0))
        return diag_set(d, 0, "A duration of %g seconds is not a positive time.", seconds);
    if (!(isfinite(frame_time) && frame_time > 0))
        return diag_set(d, 0, "A frame time of %g seconds is not a positive time.", frame_time);
    if (stride == 0)
        return diag_set(d, 0, "A stride of 0 source frames per row is not a stride.");
    double r = seconds / (frame_time * (double)stride);
    if (!(r < (double)max_rows + 0.5))
        return diag_set(d, 0, "%g seconds at %g seconds a row is more than %zu rows.",
                        seconds, frame_time * (double)stride, max_rows);
    double k = floor(r + 0.5);
    if (k < 1)
        return diag_set(d, 0, "%g seconds is less than half a row of %g seconds.", seconds,
                        frame_time * (double)stride);
    *rows = (size_t)k;
    return 0;
}
