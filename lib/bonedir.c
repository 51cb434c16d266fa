/* bonedir.c - canonical bone directions from canonical joint positions
 * (see bonedir.h). */
#include <math.h>
#include <stdio.h>
#include "bonedir.h"

/* The name of output column c: the bone "PARENT-CHILD" and the axis, for
 * pos2dir --channels. */
void bonedir_column_name(int c, char *buf, size_t size)
{
    int b = c / 3;
    snprintf(buf, size, "%s-%s.%c", canon_names[canon_bones[b][0]],
             canon_names[canon_bones[b][1]], "xyz"[c % 3]);
}

/* Every row's 15 bone vectors, each divided by its length; for pos2dir. */
int bonedir_compute(const struct matrix *in, struct matrix *out, struct diag *d)
{
    out->rows = out->cols = 0;
    out->data = NULL;
    if (in->cols != BONEDIR_IN_COLS)
        return diag_set(d, 0, "The input has %zu columns, expected %d (the 16 canonical "
                        "joints x 3 that bvh2pos writes by default).", in->cols,
                        BONEDIR_IN_COLS);
    if (matrix_alloc(out, in->rows, BONEDIR_OUT_COLS, d) < 0)
        return -1;
    for (size_t i = 0; i < in->rows; i++) {
        const double *p = MATRIX_ROW(in, i);
        double *o = MATRIX_ROW(out, i);
        for (int b = 0; b < CANON_BONES; b++) {
            const double *a = p + 3 * canon_bones[b][0], *c = p + 3 * canon_bones[b][1];
            double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
            double len = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
            if (!(len >= BONEDIR_MIN_LENGTH)) {
                matrix_free(out);
                return diag_set(d, 0, "Frame %zu: the bone %s-%s has length %g, so no "
                                "direction (its two joints are at one place).", i + 1,
                                canon_names[canon_bones[b][0]],
                                canon_names[canon_bones[b][1]], len);
            }
            for (int k = 0; k < 3; k++)
                o[3 * b + k] = v[k] / len;
        }
    }
    return 0;
}
