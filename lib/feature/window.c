/* window.c - overlapping windows of a frames matrix (see window.h). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "npy.h"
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

/* Parse NAME@START-END for idxquery's suppression and the tests. */
int window_parse_name(const char *name, size_t *base_len, uint64_t *start, uint64_t *end)
{
    const char *at = strrchr(name, '@');
    if (!at || at == name)
        return 0;
    uint64_t v[2] = {0, 0};
    const char *p = at + 1;
    for (int i = 0; i < 2; i++) {
        if (*p < '0' || *p > '9')
            return 0;
        for (; *p >= '0' && *p <= '9'; p++) {
            if (v[i] > (UINT64_MAX - 9) / 10)
                return 0;
            v[i] = v[i] * 10 + (uint64_t)(*p - '0');
        }
        if (*p != (i == 0 ? '-' : '\0'))
            return 0;
        p++;
    }
    if (v[0] >= v[1])
        return 0;
    *base_len = (size_t)(at - name);
    *start = v[0];
    *end = v[1];
    return 1;
}

/* NAME@START-END for idxbuild --windows. */
char *window_entry_name(const char *base, uint64_t start, uint64_t end)
{
    size_t cap = strlen(base) + 2 * 21 + 3;
    char *s = malloc(cap);
    if (s)
        snprintf(s, cap, "%s@%llu-%llu", base, (unsigned long long)start,
                 (unsigned long long)end);
    return s;
}

/* Release the vectors window_read_file read. */
void window_vectors_free(struct matrix *vecs, size_t n)
{
    for (size_t i = 0; vecs && i < n; i++)
        matrix_free(&vecs[i]);
    free(vecs);
}

/* Check the last array of a window file: N x 2 whole-number spans. */
static int check_spans(const struct matrix *s, size_t n, struct diag *d)
{
    const double top = 9007199254740992.0;     /* 2^53 */
    if (s->rows != n || s->cols != 2)
        return diag_set(d, 0, "The last array is %zu x %zu; after %zu window vectors it must "
                        "be their %zu x 2 spans.", s->rows, s->cols, n, n);
    for (size_t i = 0; i < n; i++) {
        double a = MATRIX_AT(s, i, 0), b = MATRIX_AT(s, i, 1);
        if (a != floor(a) || b != floor(b) || a < 0 || b > top || !(a < b))
            return diag_set(d, 0, "Span %zu is [%.17g, %.17g); a span is two whole frame "
                            "numbers, 0 <= START < END <= 2^53.", i + 1, a, b);
    }
    return 0;
}

/* Read a window vector file for idxbuild --windows. */
int window_read_file(struct input *in, uint32_t nblocks, struct matrix **vecs, size_t *n,
                     struct matrix *spans, struct diag *d)
{
    size_t cap = 0, count = 0;
    struct matrix *v = NULL, m;
    int rc;
    *vecs = NULL;
    *n = 0;
    if (nblocks < 1)
        nblocks = 1;
    while ((rc = npy_read(in, &m, d)) == 1) {
        if (count == cap) {
            size_t ncap = cap ? cap * 2 : 64;
            struct matrix *nv = realloc(v, ncap * sizeof *nv);
            if (!nv) {
                matrix_free(&m);
                window_vectors_free(v, count);
                return diag_set(d, 0, "Out of memory for %zu window vectors.", ncap);
            }
            v = nv;
            cap = ncap;
        }
        v[count++] = m;
    }
    if (rc < 0 || count < (size_t)nblocks + 1) {
        window_vectors_free(v, count);
        if (rc < 0)
            return -1;
        if (nblocks == 1)
            return diag_set(d, 0, "The file holds %zu array%s; a window file is N window "
                            "vectors followed by their N x 2 spans.", count,
                            count == 1 ? "" : "s");
        return diag_set(d, 0, "The file holds %zu array%s; a window file of %u blocks is "
                        "N window vectors of each block, then their N x 2 spans.", count,
                        count == 1 ? "" : "s", nblocks);
    }
    *spans = v[--count];
    if (count % nblocks) {
        diag_set(d, 0, "The file holds %zu window arrays before its spans, not a multiple of "
                 "%u: with %u blocks every window has one array in each block.", count,
                 nblocks, nblocks);
        goto fail;
    }
    size_t per = count / nblocks;
    for (size_t b = 0; b < nblocks; b++)
        for (size_t i = 1; i < per; i++) {
            const struct matrix *first = &v[b * per], *w = &v[b * per + i];
            if (w->rows == first->rows && w->cols == first->cols)
                continue;
            if (nblocks == 1)
                diag_set(d, 0, "Window vector %zu is %zu x %zu, the first is %zu x %zu; the "
                         "windows of a file have one shape.", i + 1, w->rows, w->cols,
                         first->rows, first->cols);
            else
                diag_set(d, 0, "Window vector %zu of block %zu (array %zu) is %zu x %zu, the "
                         "block's first is %zu x %zu; the windows of a block have one "
                         "shape.", i + 1, b + 1, b * per + i + 1, w->rows, w->cols,
                         first->rows, first->cols);
            goto fail;
        }
    if (check_spans(spans, per, d) < 0)
        goto fail;
    *vecs = v;
    *n = per;
    return 0;
fail:
    matrix_free(spans);
    window_vectors_free(v, count);
    return -1;
}

/* An entry's take name, for sorting entries by take in window_table_init. */
struct take_key {
    const char *name;
    size_t len;
    uint64_t entry;
};

/* qsort order of take_key: by name bytes, then length, then entry. */
static int take_key_cmp(const void *pa, const void *pb)
{
    const struct take_key *a = pa, *b = pb;
    size_t len = a->len < b->len ? a->len : b->len;
    int c = memcmp(a->name, b->name, len);
    if (c)
        return c;
    if (a->len != b->len)
        return a->len < b->len ? -1 : 1;
    return a->entry < b->entry ? -1 : a->entry > b->entry;
}

/* Build the take numbers and spans of an index's entries for idxquery. */
int window_table_init(struct window_table *t, uint64_t count,
                      const char *(*name)(const void *ctx, uint64_t i), const void *ctx,
                      struct diag *d)
{
    memset(t, 0, sizeof *t);
    size_t n = (size_t)count;
    t->take = malloc((n ? n : 1) * sizeof *t->take);
    t->start = malloc((n ? n : 1) * sizeof *t->start);
    t->end = malloc((n ? n : 1) * sizeof *t->end);
    struct take_key *k = malloc((n ? n : 1) * sizeof *k);
    if (!t->take || !t->start || !t->end || !k) {
        free(k);
        window_table_free(t);
        return diag_set(d, 0, "Out of memory for the spans of %zu entries.", n);
    }
    t->count = count;
    size_t nk = 0;
    for (size_t i = 0; i < n; i++) {
        const char *s = name(ctx, i);
        size_t len;
        t->take[i] = -1;
        if (window_parse_name(s, &len, &t->start[i], &t->end[i]))
            k[nk++] = (struct take_key){s, len, i};
    }
    qsort(k, nk, sizeof *k, take_key_cmp);
    for (size_t i = 0; i < nk; i++) {
        if (i > 0 && (k[i].len != k[i - 1].len || memcmp(k[i].name, k[i - 1].name, k[i].len)))
            t->ntakes++;
        t->take[k[i].entry] = (int64_t)t->ntakes;
    }
    t->ntakes += nk > 0;
    free(k);
    return 0;
}

/* Release a window_table. */
void window_table_free(struct window_table *t)
{
    free(t->take);
    free(t->start);
    free(t->end);
    memset(t, 0, sizeof *t);
}

/* The kept windows of one take, sorted by start (they never overlap). */
struct kept {
    uint64_t *iv;               /* start, end pairs */
    size_t n, cap;
};

/* 1 when [a, b) overlaps a window of k, else 0; *pos: where it would go. */
static int kept_overlaps(const struct kept *k, uint64_t a, uint64_t b, size_t *pos)
{
    size_t lo = 0, hi = k->n;
    while (lo < hi) {           /* first kept window with start >= b */
        size_t mid = lo + (hi - lo) / 2;
        if (k->iv[2 * mid] < b)
            lo = mid + 1;
        else
            hi = mid;
    }
    *pos = lo;
    return lo > 0 && k->iv[2 * (lo - 1) + 1] > a;
}

/* Greedy non-maximum suppression for idxquery --suppress. */
int window_suppress(const struct window_table *t, struct query_match *m, size_t *count,
                    size_t keep, struct diag *d)
{
    struct kept *k = calloc(t->ntakes ? t->ntakes : 1, sizeof *k);
    if (!k)
        return diag_set(d, 0, "Out of memory for the suppression of %zu matches.", *count);
    size_t out = 0, pos;
    int rc = 0;
    for (size_t i = 0; i < *count && (keep == 0 || out < keep); i++) {
        uint64_t e = m[i].entry;
        int64_t take = e < t->count ? t->take[e] : -1;
        if (take >= 0) {
            struct kept *kt = &k[take];
            if (kept_overlaps(kt, t->start[e], t->end[e], &pos))
                continue;
            if (kt->n == kt->cap) {
                size_t ncap = kt->cap ? kt->cap * 2 : 8;
                uint64_t *niv = realloc(kt->iv, 2 * ncap * sizeof *niv);
                if (!niv) {
                    rc = diag_set(d, 0, "Out of memory for the suppression of %zu matches.",
                                  *count);
                    break;
                }
                kt->iv = niv;
                kt->cap = ncap;
            }
            memmove(kt->iv + 2 * (pos + 1), kt->iv + 2 * pos, 2 * (kt->n - pos) * sizeof *kt->iv);
            kt->iv[2 * pos] = t->start[e];
            kt->iv[2 * pos + 1] = t->end[e];
            kt->n++;
        }
        m[out++] = m[i];
    }
    for (size_t i = 0; i < t->ntakes; i++)
        free(k[i].iv);
    free(k);
    if (rc == 0)
        *count = out;
    return rc;
}

/* The nearer end of the run of take t->take[e] around the cut e, or its
 * end when its start is at or before prev, the cut before (window.h). */
static uint64_t take_boundary(const struct window_table *t, uint64_t e, uint64_t prev)
{
    uint64_t a = e, b = e;
    int64_t take = t->take[e];
    while (a > 0 && t->take[a - 1] == take)
        a--;
    while (b < t->count && t->take[b] == take)
        b++;
    return e - a <= b - e && a > prev ? a : b;
}

/* Cuts that keep every take in one shard (window.h). */
int window_split_cuts(const struct window_table *t, uint32_t shards, uint64_t *cut,
                      const char *(*name)(const void *ctx, uint64_t i), const void *ctx,
                      struct diag *d)
{
    uint64_t c = t->count;
    cut[0] = 0;
    for (uint32_t k = 1; k <= shards; k++) {
        uint64_t e = k * c / shards;
        if (e > 0 && e < c && t->take[e] >= 0 && t->take[e] == t->take[e - 1])
            e = take_boundary(t, e, cut[k - 1]);
        cut[k] = e;
        if (cut[k] <= cut[k - 1])
            return diag_set(d, 0, "Keeping each take's windows in one shard leaves shard %u "
                            "empty: the index's %llu entries are %zu take%s; split it in "
                            "fewer shards (or give --cut-takes).", k, (unsigned long long)c,
                            t->ntakes, t->ntakes == 1 ? "" : "s");
    }
    /* A take's windows must be one run: where two runs of it lie in two
     * shards, say which. */
    uint64_t *seen = malloc((t->ntakes ? t->ntakes : 1) * sizeof *seen);
    if (!seen)
        return diag_set(d, 0, "Out of memory for the takes of %llu entries.", (unsigned long long)c);
    for (size_t i = 0; i < t->ntakes; i++)
        seen[i] = UINT64_MAX;
    int rc = 0;
    for (uint32_t k = 1; k <= shards && rc == 0; k++)
        for (uint64_t e = cut[k - 1]; e < cut[k] && rc == 0; e++) {
            int64_t take = t->take[e];
            if (take < 0)
                continue;
            uint64_t was = seen[take];
            if (was != UINT64_MAX && was < cut[k - 1]) {
                const char *s = name(ctx, e);
                size_t len = 0;
                uint64_t a, b;
                window_parse_name(s, &len, &a, &b);
                rc = diag_set(d, 0, "Take %.*s has windows in two shards (entries %llu and "
                              "%llu): its windows are not together in the index; build it "
                              "with each take's windows in a row.", (int)(len > 200 ? 200 : len),
                              s, (unsigned long long)was + 1, (unsigned long long)e + 1);
            }
            seen[take] = e;
        }
    free(seen);
    return rc;
}
