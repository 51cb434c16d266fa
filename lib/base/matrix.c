/* matrix.c - allocation of the row-major double matrices tools pass on. */
#include <stdint.h>
#include <stdlib.h>
#include "matrix.h"

/* Refuse shapes whose element count overflows or exceeds the limit, so no
 * count read from a file can size an absurd allocation. */
int matrix_check_shape(size_t rows, size_t cols, struct diag *d)
{
    /* Each dimension is bounded on its own too: 10^12 x 0 holds nothing
     * but would have a program loop over 10^12 empty rows. */
    if (rows > MATRIX_MAX_ELEMENTS || cols > MATRIX_MAX_ELEMENTS ||
        (cols != 0 && rows > MATRIX_MAX_ELEMENTS / cols))
        return diag_set(d, 0, "A %zu x %zu matrix exceeds the limit of %zu elements.",
                        rows, cols, MATRIX_MAX_ELEMENTS);
    return 0;
}

/* Allocate a zeroed rows x cols matrix for any caller that fills one. */
int matrix_alloc(struct matrix *m, size_t rows, size_t cols, struct diag *d)
{
    m->rows = m->cols = 0;
    m->data = NULL;
    if (matrix_check_shape(rows, cols, d) < 0)
        return -1;
    size_t n = rows * cols;
    m->data = calloc(n ? n : 1, sizeof *m->data);
    if (!m->data)
        return diag_set(d, 0, "Out of memory for a %zu x %zu matrix.", rows, cols);
    m->rows = rows;
    m->cols = cols;
    return 0;
}

/* Free a matrix and leave it empty, so freeing twice is harmless. */
void matrix_free(struct matrix *m)
{
    free(m->data);
    m->data = NULL;
    m->rows = m->cols = 0;
}
