/* bvh_frames.c - BVH parser, the motion: the frame lines after the
 * header, streamed to a callback (bvh_read_frames) or collected into a
 * matrix (bvh_read_motion).  A hand-written scanner reads each line in
 * place in the input buffer; lines it declines take the careful path with
 * the precise messages.
 */
#include <stdlib.h>
#include <string.h>
#include "bvh_lex.h"

/* ------------------------------------------------------------ motion */

/* Count the tokens left on a line (for "too many numbers" messages). */
static size_t count_tokens(const char *p)
{
    size_t n = 0;
    for (;;) {
        while (is_space((unsigned char)*p))
            p++;
        if (!*p)
            return n;
        n++;
        while (*p && !is_space((unsigned char)*p))
            p++;
    }
}

/* The state of one bvh_read_frames() call, shared by its line parsers. */
struct motion {
    struct bvh *b;
    const struct bvh_column *cols;
    size_t ncols, nch, stride, countdown, rows, max_rows;
    double *row;                /* every number of the current frame line */
    double *out;                /* its chosen columns */
    bvh_row_fn *emit;
    void *ctx;
    struct diag *d;
};

/* A frame line was parsed into m->row: count it, and hand every stride-th
 * one's chosen columns to the caller. */
static int frame_done(struct motion *m)
{
    m->b->frames_read++;
    if (m->countdown) {
        m->countdown--;
        return 0;
    }
    m->countdown = m->stride - 1;
    if (m->rows >= m->max_rows) {
        matrix_check_shape(m->rows + 1, m->ncols, m->d);
        m->d->line = m->b->line;
        return -1;
    }
    for (size_t k = 0; k < m->ncols; k++)
        m->out[k] = m->row[m->cols[k].source];
    m->rows++;
    return m->emit(m->ctx, m->out, m->d);
}

/* Parse one frame line s (cut by the line reader, NUL-terminated) into
 * m->row with the precise messages: the careful path, taken for the lines
 * the in-place scanner declines.  Returns 1 for a frame, 0 for a blank
 * line, -1 on error. */
static int frame_line(struct motion *m, const char *s)
{
    const char *p = skip_space((char *)s);
    char q[DIAG_QUOTE_MAX];
    long line = m->b->line;
    if (!*p)
        return 0;
    size_t frame = m->b->frames_read + 1;
    for (size_t i = 0; i < m->nch; i++) {
        while (is_space((unsigned char)*p))
            p++;
        if (!*p)
            return diag_set(m->d, line, "Frame %zu has %zu number%s, expected %zu.",
                            frame, i, i == 1 ? "" : "s", m->nch);
        const char *e = parse_number(p, &m->row[i]);
        if (!e) {
            const char *t = p;
            while (*t && !is_space((unsigned char)*t))
                t++;
            char *end;
            errno = 0;
            double x = strtod(p, &end);
            int range = end == t && errno == ERANGE && isinf(x);
            return diag_set(m->d, line, "Frame %zu, number %zu: %s is %s.", frame, i + 1,
                            diag_quote(q, p, (size_t)(t - p)),
                            range ? "out of the range of a double" : "not a number");
        }
        p = e;
    }
    size_t more = count_tokens(p);
    if (more)
        return diag_set(m->d, line, "Frame %zu has %zu numbers, expected %zu.",
                        frame, m->nch + more, m->nch);
    return 1;
}

/* The fast path: parse a frame line in place in the input buffer, p at its
 * first token.  Returns the byte that ends the line (CR, LF or the NUL
 * sentinel) after exactly m->nch numbers, or NULL for anything else (an
 * error, a NUL byte, or a line cut by the end of the buffer), which the
 * caller hands to the careful path. */
static const char *scan_frame(const char *p, size_t nch, double *row)
{
    for (size_t i = 0; i < nch; i++) {
        while (cclass[(unsigned char)*p] & C_BLANK)
            p++;
        p = parse_number(p, &row[i]);
        if (!p)
            return NULL;
    }
    while (cclass[(unsigned char)*p] & C_BLANK)
        p++;
    return *p == '\n' || *p == '\r' || *p == '\0' ? p : NULL;
}

/* The careful path for the line at the start of the unread input: read
 * all of it, check it as input_getline would (length, NUL bytes), cut it at
 * its first CR or LF, and parse it with frame_line. */
static int careful_line(struct motion *m, struct input *in)
{
    struct bvh *b = m->b;
    int r = input_fill_line(in, BVH_MAX_LINE, m->d);
    if (r < 0) {
        m->d->line = b->line + 1;
        return -1;
    }
    char *p = (char *)in->buf + in->buf_start;
    size_t avail = in->buf_end - in->buf_start;
    char *nl = memchr(p, '\n', avail);
    size_t n = nl ? (size_t)(nl - p) : avail;
    if (n > BVH_MAX_LINE)
        return diag_set(m->d, b->line + 1, "The line is longer than %zu bytes.", BVH_MAX_LINE);
    if (memchr(p, '\0', n))
        return diag_set(m->d, b->line + 1, "The line holds a NUL byte; this is not a text file.");
    char *cr = memchr(p, '\r', n);
    size_t seg = cr ? (size_t)(cr - p) : n;
    size_t used = cr && seg + 1 < n ? seg + 1 : n + (nl != NULL);
    p[seg] = '\0';
    in->buf_start += used;
    b->line++;
    int f = frame_line(m, p);
    if (f <= 0)
        return f;
    return frame_done(m);
}

/* Read every frame line, handing rows to emit (see bvh.h). */
int bvh_read_frames(struct input *in, struct bvh *b,
                    const struct bvh_column *cols, size_t ncols,
                    size_t stride, int strict, bvh_row_fn *emit, void *ctx,
                    struct diag *d)
{
    struct motion m = {
        .b = b, .cols = cols, .ncols = ncols, .nch = b->nchannels,
        .stride = stride < 1 ? 1 : stride, .emit = emit, .ctx = ctx, .d = d,
        .max_rows = ncols ? MATRIX_MAX_ELEMENTS / ncols : MATRIX_MAX_ELEMENTS,
    };
    int rc = -1;
    m.row = malloc((m.nch ? m.nch : 1) * sizeof *m.row);
    m.out = malloc((ncols ? ncols : 1) * sizeof *m.out);
    if (!m.row || !m.out) {
        diag_set(d, b->line, "Out of memory for a frame of %zu numbers.", m.nch);
        goto done;
    }
    b->frames_read = 0;
    b->extra_lines = 0;
    while (b->frames_read < b->frames_declared) {
        if (b->rest) {
            /* The rest of the Frame Time: line after a lone CR. */
            char *s;
            size_t len;
            if (bvh_next_line(in, b, &s, &len, d) < 0)
                goto done;
            int f = frame_line(&m, s);
            if (f < 0 || (f && frame_done(&m) < 0))
                goto done;
            continue;
        }
        if (in->buf_start == in->buf_end) {
            int r = input_fill_line(in, BVH_MAX_LINE, d);
            if (r < 0) {
                d->line = b->line + 1;
                goto done;
            }
            if (r == 0) {
                diag_set(d, b->line, "The file ends after %zu frame%s, but Frames: says %llu; "
                         "it is truncated.", b->frames_read, b->frames_read == 1 ? "" : "s",
                         b->frames_declared);
                goto done;
            }
        }
        const char *p = (const char *)in->buf + in->buf_start;
        const char *end = (const char *)in->buf + in->buf_end;
        const char *q = p;
        while (cclass[(unsigned char)*q] & C_BLANK)
            q++;
        if (q < end && *q != '\0') {
            int blank = *q == '\n' || *q == '\r';
            if (!blank)
                q = scan_frame(q, m.nch, m.row);
            /* Taken when the line ends inside the buffer (a CR as its last
             * byte might be half of a CRLF) or at the end of the input. */
            if (q && (q < end ? *q != '\0' && !(*q == '\r' && q + 1 == end && !in->eof) : in->eof)
                && (size_t)(q - p) <= BVH_MAX_LINE) {
                q += q < end ? 1 + (q[0] == '\r' && q[1] == '\n') : 0;
                in->buf_start = (size_t)(q - (const char *)in->buf);
                b->line++;
                if (!blank && frame_done(&m) < 0)
                    goto done;
                continue;
            }
        } else if (q == end && in->eof) {
            in->buf_start = in->buf_end;        /* blanks end the input */
            b->line++;
            continue;
        }
        if (careful_line(&m, in) < 0)
            goto done;
    }
    for (;;) {
        char *s;
        size_t len;
        int r = bvh_next_line(in, b, &s, &len, d);
        if (r < 0)
            goto done;
        if (r == 0)
            break;
        if (!*skip_space(s))
            continue;
        if (strict) {
            diag_set(d, b->line, "A frame line follows the %llu frame%s that Frames: declares.",
                     b->frames_declared, b->frames_declared == 1 ? "" : "s");
            goto done;
        }
        if (b->extra_lines++ == 0)
            b->extra_first = b->line;
        b->extra_last = b->line;
    }
    rc = 0;
done:
    free(m.row);
    free(m.out);
    return rc;
}

/* Collects bvh_read_motion's rows into a growing matrix. */
struct collect {
    const struct bvh *b;
    double *data;
    size_t rows, cap, ncols;
};

/* Append one row; the matrix grows as rows arrive, never by a count read
 * from the file. */
static int collect_row(void *ctx, const double *row, struct diag *d)
{
    struct collect *c = ctx;
    if (c->rows == c->cap) {
        size_t ncap = c->cap ? c->cap * 2 : 64;
        size_t max = c->ncols ? MATRIX_MAX_ELEMENTS / c->ncols : ncap;
        if (ncap > max)
            ncap = max;         /* > rows: bvh_read_frames checked the shape */
        double *nd = realloc(c->data, (ncap * c->ncols != 0 ? ncap * c->ncols : 1) * sizeof *nd);
        if (!nd)
            return diag_set(d, c->b->line, "Out of memory for %zu frames of %zu columns.",
                            ncap, c->ncols);
        c->data = nd;
        c->cap = ncap;
    }
    memcpy(c->data + c->rows * c->ncols, row, c->ncols * sizeof *row);
    c->rows++;
    return 0;
}

/* Read the frames into a matrix of the chosen columns. */
int bvh_read_motion(struct input *in, struct bvh *b,
                    const struct bvh_column *cols, size_t ncols,
                    size_t stride, int strict, struct matrix *out,
                    struct diag *d)
{
    struct collect c = { .b = b, .ncols = ncols };
    out->rows = out->cols = 0;
    out->data = NULL;
    if (bvh_read_frames(in, b, cols, ncols, stride, strict, collect_row, &c, d) < 0) {
        free(c.data);
        return -1;
    }
    if (!c.data && !(c.data = malloc(sizeof *c.data)))
        return diag_set(d, b->line, "Out of memory.");
    out->data = c.data;
    out->rows = c.rows;
    out->cols = ncols;
    return 0;
}
