/* window.h - overlapping windows of a frames matrix (matwin, scripts/windows).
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


/* ---- window entries of an index (idxbuild --windows, idxquery --suppress) */
#include <stdint.h>
#include "io.h"
#include "matrix.h"
#include "query.h"

/* Parse an entry name NAME@START-END (START < END, plain decimal numbers,
 * NAME not empty): 1 and *base_len, *start, *end set when it is one, 0
 * when it is not. */
int window_parse_name(const char *name, size_t *base_len, uint64_t *start, uint64_t *end);

/* The entry name NAME@START-END, allocated (free() it); NULL when out of
 * memory. */
char *window_entry_name(const char *base, uint64_t start, uint64_t end);

/* Read a window vector file (what scripts/windows writes): N arrays of
 * one shape, the window vectors in order, then one N x 2 array of their
 * [start, end) frames.  With nblocks > 1 (idxbuild --blocks) every window
 * is nblocks arrays, one per block, and the file holds each block's N
 * arrays in turn (block 1 of every window, then block 2 ...: the blocks'
 * window streams joined as cat(1) joins them), each block's arrays of one
 * shape.  *vecs (nblocks x N matrices, block-major, allocated here; free
 * with window_vectors_free(*vecs, nblocks * N)) and spans receive them,
 * *n = N.  Errors name the array: fewer than nblocks + 1 arrays, a count
 * that is not nblocks windows' worth, vectors of different shapes, a last
 * array that is not N x 2, a span that is not whole numbers with
 * 0 <= START < END <= 2^53. */
int window_read_file(struct input *in, uint32_t nblocks, struct matrix **vecs, size_t *n,
                     struct matrix *spans, struct diag *d);
void window_vectors_free(struct matrix *vecs, size_t n);

/* Which entries of an index are windows of which take: take[i] is the
 * number of entry i's NAME among the names of window entries (-1 when its
 * name has no span), start[i], end[i] its span. */
struct window_table {
    uint64_t count;
    int64_t *take;
    uint64_t *start, *end;
    size_t ntakes;
};

/* Parse every name of the index's `count` entries, got from name(ctx, i),
 * into t.  Fails only when out of memory. */
int window_table_init(struct window_table *t, uint64_t count,
                      const char *(*name)(const void *ctx, uint64_t i), const void *ctx,
                      struct diag *d);
void window_table_free(struct window_table *t);

/* Non-maximum suppression of a ranked list of entries (best first):
 * walking down entry[0 .. *count), a window entry is dropped when it
 * overlaps (shares a frame with) a window of the same take kept before
 * it; entries without a span are always kept.  The kept entries are
 * moved to the front, in order, and *count becomes their number, at most
 * keep (0: no limit).  Fails only when out of memory. */
int window_suppress(const struct window_table *t, struct query_match *m, size_t *count,
                    size_t keep, struct diag *d);

/* Where idxsplit cuts count = t->count entries into shards runs so that
 * every take's windows lie in one shard (then idxquery --suppress on each
 * shard gives the shard's part of the whole index's suppressed ranking):
 * cut[0] = 0, cut[shards] = count, and cut[k] = floor(k count / shards),
 * moved, when entries cut[k] - 1 and cut[k] are windows of one take, to
 * the nearer end of that take's run of entries (the start on a tie), or
 * to its end when its start would leave shard k empty.
 * Errors: a shard left empty (too few takes for the shards), a take whose
 * windows are not together in the index and so land in two shards (the
 * message names it, through name(ctx, i) as window_table_init's). */
int window_split_cuts(const struct window_table *t, uint32_t shards, uint64_t *cut,
                      const char *(*name)(const void *ctx, uint64_t i), const void *ctx,
                      struct diag *d);

#endif
