/* npy_write.c - writing NumPy .npy v1.0 arrays ('<f8', C order, 2-D),
 * whole (npy_write) or streamed row by row (struct npy_writer); reading is
 * npy.c. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "npy.h"

/* Write the preamble and header of a rows x cols C-order array of type
 * descr ("<f8", "<f4"), padded with spaces so the data starts at a
 * multiple of 64 bytes. */
static int write_header(FILE *fp, const char *descr, unsigned long long rows, size_t cols)
{
    char hdr[192];
    int n = snprintf(hdr + 10, sizeof hdr - 10,
                     "{'descr': '%s', 'fortran_order': False, 'shape': (%llu, %zu), }", descr,
                     rows, cols);
    size_t total = 10 + (size_t)n + 1;
    total = (total + 63) / 64 * 64;
    memset(hdr + 10 + n, ' ', total - 10 - (size_t)n - 1);
    hdr[total - 1] = '\n';
    memcpy(hdr, NPY_MAGIC, 6);
    hdr[6] = 1;
    hdr[7] = 0;
    hdr[8] = (char)((total - 10) & 0xff);
    hdr[9] = (char)((total - 10) >> 8);
    return fwrite(hdr, 1, total, fp) == total ? 0 : -1;
}

/* The header of a '<f8' array, for writers that stream the rows after it. */
static int npy_write_header(FILE *fp, unsigned long long rows, size_t cols)
{
    return write_header(fp, "<f8", rows, cols);
}

/* The header of a '<f4' array (npy.h). */
int npy_write_header_f4(FILE *fp, unsigned long long rows, size_t cols)
{
    return write_header(fp, "<f4", rows, cols);
}

/* Write count floats as little-endian '<f4' (npy.h). */
int npy_write_floats(FILE *fp, const float *data, size_t count)
{
    if (!NPY_HOST_BIG_ENDIAN)
        return count && fwrite(data, sizeof *data, count, fp) != count ? -1 : 0;
    for (size_t i = 0; i < count; i++) {
        uint32_t u;
        memcpy(&u, data + i, 4);
        u = __builtin_bswap32(u);
        if (fwrite(&u, 4, 1, fp) != 1)
            return -1;
    }
    return 0;
}

/* Write count doubles as little-endian '<f8': straight on a little-endian
 * host, byte-swapped one by one on a big-endian one. */
static int write_le(FILE *fp, const double *data, size_t count)
{
    if (!NPY_HOST_BIG_ENDIAN)
        return count && fwrite(data, sizeof *data, count, fp) != count ? -1 : 0;
    for (size_t i = 0; i < count; i++) {
        uint64_t u;
        memcpy(&u, data + i, 8);
        u = __builtin_bswap64(u);
        if (fwrite(&u, 8, 1, fp) != 1)
            return -1;
    }
    return 0;
}

/* Write a block of doubles as one .npy v1.0 array, header padded to 64. */
int npy_write_data(FILE *fp, size_t rows, size_t cols, const double *data)
{
    if (npy_write_header(fp, rows, cols) < 0)
        return -1;
    return write_le(fp, data, rows * cols);
}

/* Write a matrix as one .npy array. */
int npy_write(FILE *fp, const struct matrix *m)
{
    return npy_write_data(fp, m->rows, m->cols, m->data);
}

/* Start a streamed array: the header, and a buffer of whole rows. */
int npy_writer_open(struct npy_writer *w, FILE *fp, unsigned long long rows, size_t cols,
                    size_t buf_bytes, struct diag *d)
{
    memset(w, 0, sizeof *w);
    w->cap = buf_bytes / sizeof *w->buf;
    if (w->cap < cols)
        w->cap = cols;
    if (!(w->buf = malloc((w->cap ? w->cap : 1) * sizeof *w->buf)))
        return diag_set(d, 0, "Out of memory.");
    w->fp = fp;
    if (fp)
        npy_write_header(fp, rows, cols);   /* errors surface in output_commit */
    return 0;
}

/* Room for n more doubles in the buffer, flushing it first when full. */
double *npy_writer_reserve(struct npy_writer *w, size_t n)
{
    if (w->cap - w->used < n && npy_writer_flush(w) < 0)
        return NULL;
    double *p = w->buf + w->used;
    w->used += n;
    return p;
}

/* Write the buffered values. */
int npy_writer_flush(struct npy_writer *w)
{
    size_t n = w->used;
    w->used = 0;
    if (w->failed)
        return -1;
    if (!w->fp || n == 0)
        return 0;
    if (write_le(w->fp, w->buf, n) < 0) {
        w->failed = 1;
        return -1;
    }
    return 0;
}

/* Release the buffer. */
void npy_writer_free(struct npy_writer *w)
{
    free(w->buf);
    memset(w, 0, sizeof *w);
}
