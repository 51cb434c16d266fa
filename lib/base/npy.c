/* npy.c - reading NumPy .npy arrays, the matrix format on every pipe
 * (writing: npy_write.c). */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "npy.h"

#define NPY_MAX_HEADER (1u << 20)

/* Skip spaces in the header text. */
static const char *skip_ws(const char *p, const char *end)
{
    while (p < end && (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r'))
        p++;
    return p;
}

/* Parse a quoted Python string literal without escapes ('...' or "..."). */
static const char *parse_str(const char *p, const char *end, const char **s, size_t *n)
{
    if (p >= end || (*p != '\'' && *p != '"'))
        return NULL;
    char q = *p++;
    const char *start = p;
    while (p < end && *p != q) {
        if (*p == '\\')
            return NULL;
        p++;
    }
    if (p >= end)
        return NULL;
    *s = start;
    *n = (size_t)(p - start);
    return p + 1;
}

/* Parse the header dict for the three keys numpy writes, in any order. */
int npy_parse_header(const char *hdr, size_t len, size_t *rows, size_t *cols,
                     int *is_f4, struct diag *d)
{
    const char *p = hdr, *end = hdr + len;
    char q[DIAG_QUOTE_MAX];
    int have_descr = 0, have_order = 0, have_shape = 0;
    size_t dims[3] = {0, 0, 0};
    int ndim = 0;

    p = skip_ws(p, end);
    if (p >= end || *p != '{')
        return diag_set(d, 0, "The .npy header is not a dictionary: %s.", diag_quote(q, hdr, len));
    p++;
    for (;;) {
        p = skip_ws(p, end);
        if (p < end && *p == '}')
            break;
        const char *key;
        size_t klen;
        p = parse_str(p, end, &key, &klen);
        if (!p)
            return diag_set(d, 0, "The .npy header has a malformed key: %s.", diag_quote(q, hdr, len));
        p = skip_ws(p, end);
        if (p >= end || *p != ':')
            return diag_set(d, 0, "The .npy header lacks ':' after a key: %s.", diag_quote(q, hdr, len));
        p = skip_ws(p + 1, end);
        if ((klen == 5 && memcmp(key, "descr", 5) == 0 && have_descr) ||
            (klen == 13 && memcmp(key, "fortran_order", 13) == 0 && have_order) ||
            (klen == 5 && memcmp(key, "shape", 5) == 0 && have_shape))
            return diag_set(d, 0, "The .npy header names the key %s twice.", diag_quote(q, key, klen));
        if (klen == 5 && memcmp(key, "descr", 5) == 0) {
            const char *v;
            size_t vlen;
            p = parse_str(p, end, &v, &vlen);
            if (!p)
                return diag_set(d, 0, "The .npy header's 'descr' is not a string.");
            if (vlen == 3 && memcmp(v, "<f8", 3) == 0)
                *is_f4 = 0;
            else if (vlen == 3 && memcmp(v, "<f4", 3) == 0)
                *is_f4 = 1;
            else
                return diag_set(d, 0, "The array's dtype %s is not supported; expected '<f8' or '<f4'.",
                                diag_quote(q, v, vlen));
            have_descr = 1;
        } else if (klen == 13 && memcmp(key, "fortran_order", 13) == 0) {
            if (end - p >= 5 && memcmp(p, "False", 5) == 0)
                p += 5;
            else if (end - p >= 4 && memcmp(p, "True", 4) == 0)
                return diag_set(d, 0, "The array is in Fortran order; only C order is supported "
                                      "(save it with numpy.ascontiguousarray).");
            else
                return diag_set(d, 0, "The .npy header's 'fortran_order' is neither True nor False.");
            have_order = 1;
        } else if (klen == 5 && memcmp(key, "shape", 5) == 0) {
            if (p >= end || *p != '(')
                return diag_set(d, 0, "The .npy header's 'shape' is not a tuple.");
            p++;
            for (;;) {
                p = skip_ws(p, end);
                if (p < end && *p == ')') {
                    p++;
                    break;
                }
                if (p >= end || !isdigit((unsigned char)*p))
                    return diag_set(d, 0, "The .npy header's 'shape' is malformed: %s.",
                                    diag_quote(q, hdr, len));
                size_t v = 0;
                while (p < end && isdigit((unsigned char)*p)) {
                    if (v > (SIZE_MAX - 9) / 10)
                        return diag_set(d, 0, "The .npy header's shape has a dimension too large.");
                    v = v * 10 + (size_t)(*p++ - '0');
                }
                if (p < end && *p == 'L')
                    p++;
                if (ndim < 3)
                    dims[ndim] = v;
                ndim++;
                p = skip_ws(p, end);
                if (p < end && *p == ',')
                    p++;
                else if (p < end && *p == ')') {
                    p++;
                    break;
                } else
                    return diag_set(d, 0, "The .npy header's 'shape' is malformed: %s.",
                                    diag_quote(q, hdr, len));
            }
            have_shape = 1;
        } else {
            return diag_set(d, 0, "The .npy header has an unknown key %s.", diag_quote(q, key, klen));
        }
        p = skip_ws(p, end);
        if (p < end && *p == ',') {
            p++;
            continue;
        }
        p = skip_ws(p, end);
        if (p < end && *p == '}')
            break;
        return diag_set(d, 0, "The .npy header is malformed: %s.", diag_quote(q, hdr, len));
    }
    /* After the closing brace only the padding may follow. */
    p = skip_ws(p + 1, end);
    if (p < end)
        return diag_set(d, 0, "The .npy header has text after its dictionary: %s.",
                        diag_quote(q, p, (size_t)(end - p)));
    if (!have_descr || !have_order || !have_shape)
        return diag_set(d, 0, "The .npy header lacks '%s'.",
                        !have_descr ? "descr" : !have_order ? "fortran_order" : "shape");
    if (ndim == 0)
        return diag_set(d, 0, "The array is 0-dimensional (a scalar); a matrix is expected.");
    if (ndim > 2)
        return diag_set(d, 0, "The array has %d dimensions; only 1-D and 2-D arrays are supported.", ndim);
    if (ndim == 1) {
        *rows = 1;
        *cols = dims[0];
    } else {
        *rows = dims[0];
        *cols = dims[1];
    }
    return matrix_check_shape(*rows, *cols, d);
}

/* Decode count little-endian values of the given width into doubles. */
static void decode(double *dst, const unsigned char *src, size_t count, int is_f4)
{
    if (is_f4) {
        for (size_t i = 0; i < count; i++) {
            uint32_t u;
            memcpy(&u, src + 4 * i, 4);
            if (NPY_HOST_BIG_ENDIAN)
                u = __builtin_bswap32(u);
            float f;
            memcpy(&f, &u, 4);
            dst[i] = f;
        }
    } else if (NPY_HOST_BIG_ENDIAN) {
        for (size_t i = 0; i < count; i++) {
            uint64_t u;
            memcpy(&u, src + 8 * i, 8);
            u = __builtin_bswap64(u);
            memcpy(dst + i, &u, 8);
        }
    } else {
        memcpy(dst, src, count * 8);
    }
}

/* 1 when the bytes p[0..n) start like a BVH file: an optional UTF-8 byte
 * order mark and white space, then HIERARCHY in any case, as the BVH
 * parser accepts it. */
static int looks_like_bvh(const unsigned char *p, size_t n)
{
    static const char word[] = "HIERARCHY";
    size_t i = 0;
    if (n >= 3 && p[0] == 0xef && p[1] == 0xbb && p[2] == 0xbf)
        i = 3;
    while (i < n && (p[i] == ' ' || p[i] == '\t' || p[i] == '\r' || p[i] == '\n'))
        i++;
    size_t k = 0;
    while (k < 9 && i + k < n && toupper(p[i + k]) == (unsigned char)word[k])
        k++;
    return k == 9;
}

/* The error for an input that is not a .npy array: a BVH file (common: a
 * motion given straight to somtrain or pcavec) gets a message saying what
 * to run first.  Reads up to 256 more bytes to see past white space. */
static int not_npy(struct input *in, const unsigned char *pre, size_t got, struct diag *d)
{
    unsigned char head[266];
    memcpy(head, pre, got);
    ssize_t more = input_read(in, head + got, sizeof head - got, d);
    size_t n = got + (more > 0 ? (size_t)more : 0);
    if (looks_like_bvh(head, n))
        return diag_set(d, 0, "This is a BVH file, not a .npy matrix; convert it first "
                              "with bvh2ang (or scripts/pipeline).");
    return diag_set(d, 0, "This is not a .npy array (no \\x93NUMPY magic at its start).");
}

/* Read the next array of a stream. */
int npy_read(struct input *in, struct matrix *m, struct diag *d)
{
    unsigned char pre[12];
    m->rows = m->cols = 0;
    m->data = NULL;
    ssize_t got = input_read(in, pre, 10, d);
    if (got < 0)
        return -1;
    if (got == 0)
        return 0;
    if (memcmp(pre, NPY_MAGIC, (size_t)got < 6 ? (size_t)got : 6) != 0)
        return not_npy(in, pre, (size_t)got, d);
    if (got < 10)
        return diag_set(d, 0, "The .npy header is truncated.");
    unsigned major = pre[6];
    if (pre[7] != 0)
        return diag_set(d, 0, "The .npy format version %u.%u is not supported (expected 1.0, 2.0 or 3.0).",
                        major, pre[7]);
    size_t hlen, prelen = 10;
    if (major == 1) {
        hlen = (size_t)pre[8] | (size_t)pre[9] << 8;
    } else if (major == 2 || major == 3) {
        if (input_read(in, pre + 10, 2, d) != 2)
            return diag_set(d, 0, "The .npy header is truncated.");
        hlen = (size_t)pre[8] | (size_t)pre[9] << 8 | (size_t)pre[10] << 16 | (size_t)pre[11] << 24;
        prelen = 12;
        if (hlen > NPY_MAX_HEADER)
            return diag_set(d, 0, "The .npy header claims %zu bytes; the limit is %u.", hlen, NPY_MAX_HEADER);
    } else {
        return diag_set(d, 0, "The .npy format version %u.%u is not supported (expected 1.0, 2.0 or 3.0).",
                        major, pre[7]);
    }
    (void)prelen;
    char *hdr = malloc(hlen + 1);
    if (!hdr)
        return diag_set(d, 0, "Out of memory.");
    got = input_read(in, hdr, hlen, d);
    if (got < 0 || (size_t)got != hlen) {
        free(hdr);
        return got < 0 ? -1 : diag_set(d, 0, "The .npy header is truncated.");
    }
    size_t rows, cols;
    int is_f4;
    int rc = npy_parse_header(hdr, hlen, &rows, &cols, &is_f4, d);
    free(hdr);
    if (rc < 0)
        return -1;

    /* Read the body in growing pieces: a header that lies about the size
     * costs only the bytes actually present. */
    size_t total = rows * cols, width = is_f4 ? 4 : 8, done = 0;
    size_t cap = total < (1u << 16) ? total : (1u << 16);
    double *data = malloc((cap ? cap : 1) * sizeof *data);
    unsigned char *raw = malloc(((cap ? cap : 1) < (1u << 16) ? (cap ? cap : 1) : (1u << 16)) * width);
    if (!data || !raw) {
        free(data);
        free(raw);
        return diag_set(d, 0, "Out of memory.");
    }
    size_t rawcap = (cap ? cap : 1) < (1u << 16) ? (cap ? cap : 1) : (1u << 16);
    while (done < total) {
        size_t want = total - done < rawcap ? total - done : rawcap;
        if (done + want > cap) {
            size_t ncap = cap * 2 > total ? total : cap * 2;
            if (ncap < done + want)
                ncap = done + want;
            double *nd = realloc(data, ncap * sizeof *data);
            if (!nd) {
                free(data);
                free(raw);
                return diag_set(d, 0, "Out of memory for a %zu x %zu array.", rows, cols);
            }
            data = nd;
            cap = ncap;
        }
        got = input_read(in, raw, want * width, d);
        if (got < 0) {
            free(data);
            free(raw);
            return -1;
        }
        decode(data + done, raw, (size_t)got / width, is_f4);
        done += (size_t)got / width;
        if ((size_t)got < want * width) {
            free(data);
            free(raw);
            return diag_set(d, 0, "The array is truncated: its header promises %zu x %zu values "
                                  "but only %zu follow.", rows, cols, done);
        }
    }
    free(raw);
    for (size_t i = 0; i < total; i++)
        if (!isfinite(data[i])) {
            double v = data[i];
            free(data);
            return diag_set(d, 0, "The array holds %s at row %zu, column %zu (counting from 0).",
                            isnan(v) ? "NaN" : "an infinity", i / cols, i % cols);
        }
    m->rows = rows;
    m->cols = cols;
    m->data = data;
    return 1;
}
