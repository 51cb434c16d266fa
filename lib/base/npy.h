/* npy.h - the matrix format on every pipe: NumPy .npy version 1.0.
 *
 * Writers emit '<f8', C order, 2-D shapes.  Readers accept '<f8' and '<f4',
 * 1-D shapes (read as 1 x n), any key order and the spacing numpy produces,
 * and reject another dtype, fortran_order True, 0-D or 3-D and larger
 * shapes, a truncated body, NaN and infinity.  A stream may hold several
 * arrays back to back.
 */
#ifndef MOCAPIDX_NPY_H
#define MOCAPIDX_NPY_H

#include <stdio.h>
#include "diag.h"
#include "io.h"
#include "matrix.h"

/* The six bytes every .npy array starts with. */
#define NPY_MAGIC "\x93NUMPY"

/* 1 on a big-endian host, where '<f8' data is byte-swapped. */
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
#define NPY_HOST_BIG_ENDIAN 1
#else
#define NPY_HOST_BIG_ENDIAN 0
#endif


/* ------------------------------------------------------------ npy.c */

/* Read the next array of the stream into m (allocated here; free with
 * matrix_free).  Returns 1 when an array was read, 0 at a clean end of
 * stream (no byte left), -1 on error (m is then empty).  The body is read
 * in pieces so a header that claims more than the input holds costs no
 * more memory than the bytes actually present. */
int npy_read(struct input *in, struct matrix *m, struct diag *d);

/* Parse a v1.0 header dict (the HLEN bytes after the preamble).  Sets
 * *rows, *cols (1-D: rows = 1), *is_f4.  For the fuzz harness and tests. */
int npy_parse_header(const char *hdr, size_t len, size_t *rows, size_t *cols,
                     int *is_f4, struct diag *d);

/* ------------------------------------------------------------ npy_write.c */

/* Write m as one .npy v1.0 array.  Returns 0, or -1 with errno set. */
int npy_write(FILE *fp, const struct matrix *m);


/* The same for a '<f4' array (idxexport), and count floats written
 * little-endian after it.  0, or -1 with errno. */
int npy_write_header_f4(FILE *fp, unsigned long long rows, size_t cols);
int npy_write_floats(FILE *fp, const float *data, size_t count);

/* Write a rows x cols block of doubles given as a pointer. */
int npy_write_data(FILE *fp, size_t rows, size_t cols, const double *data);

/* A streaming writer of one rows x cols array whose rows are produced one
 * by one (bvh2ang): the header first, then the rows through a fixed
 * buffer, so memory stays O(buffer) whatever the row count.  With a NULL
 * fp nothing is written (a dry run that still checks the input). */
struct npy_writer {
    FILE *fp;
    double *buf;
    size_t used, cap;           /* doubles */
    int failed;                 /* an fwrite failed; errno tells why */
};

/* Start the array: write its header to fp (unless NULL; a failed header
 * write surfaces at output_commit) and allocate a buffer of about
 * buf_bytes, at least one row.  0, or -1 with d set (out of memory). */
int npy_writer_open(struct npy_writer *w, FILE *fp, unsigned long long rows, size_t cols,
                    size_t buf_bytes, struct diag *d);

/* Room for the next n doubles (n at most the buffer, which holds a row),
 * flushing the buffer when full; NULL when that write failed. */
double *npy_writer_reserve(struct npy_writer *w, size_t n);

/* Write what the buffer holds (as little-endian doubles).  0, or -1 when
 * this or an earlier write failed. */
int npy_writer_flush(struct npy_writer *w);

/* Release the buffer (without writing it). */
void npy_writer_free(struct npy_writer *w);

#endif
