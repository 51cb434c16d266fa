/* bonedir.c - canonical bone directions from canonical joint positions,
 * globally and in the torso's own frames (see bonedir.h). */
#include <math.h>
#include <stdio.h>
#include "bonedir.h"

/* The two torso frames: the name, the spine bone that is y (an index into
 * canon_bones), the side line's joints (x points from right to left). */
static const struct torso {
    const char *name;
    int spine, left, right;
} torso[2] = {
    {"chest", 1, CANON_LSHOULDER, CANON_RSHOULDER},   /* chest-neck */
    {"pelvis", 0, CANON_LHIP, CANON_RHIP},            /* hips-chest */
};

/* The local bones in column order: the torso frame (0 chest, 1 pelvis)
 * and the bone (an index into canon_bones). */
static const unsigned char local_bones[BONEDIR_LOCAL_BONES][2] = {
    {0, 4}, {0, 5}, {0, 7}, {0, 8}, {0, 2},   /* the arms, neck-head */
    {1, 10}, {1, 11}, {1, 13}, {1, 14},       /* the legs */
};

/* The name of output column c: the bone "PARENT-CHILD" and the axis, after
 * "FRAME:" for a local column; for pos2dir --channels and bvh2pos. */
void bonedir_column_name(int c, char *buf, size_t size)
{
    const char *frame = "", *colon = "";
    int b = c / 3;
    if (c >= BONEDIR_OUT_COLS) {
        int k = (c - BONEDIR_OUT_COLS) / 3;
        frame = torso[local_bones[k][0]].name;
        colon = ":";
        b = local_bones[k][1];
    }
    snprintf(buf, size, "%s%s%s-%s.%c", frame, colon, canon_names[canon_bones[b][0]],
             canon_names[canon_bones[b][1]], "xyz"[c % 3]);
}

/* The 15 unit bone vectors of one row p into o; -1 naming frame i (from
 * 0) and the bone when one has no length. */
static int global_row(const double *p, double *o, size_t i, struct diag *d)
{
    for (int b = 0; b < CANON_BONES; b++) {
        const double *a = p + 3 * canon_bones[b][0], *c = p + 3 * canon_bones[b][1];
        double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        double len = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        if (!(len >= BONEDIR_MIN_LENGTH))
            return diag_set(d, 0, "Frame %zu: the bone %s-%s has length %g, so no "
                            "direction (its two joints are at one place).", i + 1,
                            canon_names[canon_bones[b][0]],
                            canon_names[canon_bones[b][1]], len);
        for (int k = 0; k < 3; k++)
            o[3 * b + k] = v[k] / len;
    }
    return 0;
}

/* Torso frame t of row p into R (rows x, y, z), y being the spine bone's
 * direction from the global columns g; -1 naming frame i (from 0) when
 * the side line is too short or too near the spine's direction. */
static int torso_frame(const struct torso *t, const double *p, const double *g,
                       double R[3][3], size_t i, struct diag *d)
{
    const double *y = g + 3 * t->spine, *l = p + 3 * t->left, *r = p + 3 * t->right;
    double s[3] = {l[0] - r[0], l[1] - r[1], l[2] - r[2]};
    double slen = sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    const char *rn = canon_names[t->right], *ln = canon_names[t->left];
    const char *sa = canon_names[canon_bones[t->spine][0]];
    const char *sb = canon_names[canon_bones[t->spine][1]];
    if (!(slen >= BONEDIR_MIN_LENGTH))
        return diag_set(d, 0, "Frame %zu: %s and %s are %g apart, so the %s has no "
                        "frame (its left-right axis needs them at two places).", i + 1,
                        rn, ln, slen, t->name);
    double sy = s[0] * y[0] + s[1] * y[1] + s[2] * y[2];
    double x[3] = {s[0] - sy * y[0], s[1] - sy * y[1], s[2] - sy * y[2]};
    double xlen = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    if (!(xlen >= BONEDIR_MIN_SINE * slen))
        return diag_set(d, 0, "Frame %zu: the line %s-%s is %.3g degrees from the "
                        "direction of %s-%s (at least %.3g needed), so the %s has no "
                        "frame.", i + 1, rn, ln, asin(fmin(xlen / slen, 1)) * 180 / M_PI,
                        sa, sb, asin(BONEDIR_MIN_SINE) * 180 / M_PI, t->name);
    for (int k = 0; k < 3; k++) {
        R[0][k] = x[k] / xlen;
        R[1][k] = y[k];
    }
    R[2][0] = R[0][1] * y[2] - R[0][2] * y[1];
    R[2][1] = R[0][2] * y[0] - R[0][0] * y[2];
    R[2][2] = R[0][0] * y[1] - R[0][1] * y[0];
    return 0;
}

/* The 27 local columns of row p into o, from its global columns g. */
static int local_row(const double *p, const double *g, double *o, size_t i, struct diag *d)
{
    double R[2][3][3];
    for (int t = 0; t < 2; t++)
        if (torso_frame(&torso[t], p, g, R[t], i, d) < 0)
            return -1;
    for (int k = 0; k < BONEDIR_LOCAL_BONES; k++) {
        double (*F)[3] = R[local_bones[k][0]];
        const double *v = g + 3 * local_bones[k][1];
        for (int a = 0; a < 3; a++)
            o[3 * k + a] = F[a][0] * v[0] + F[a][1] * v[1] + F[a][2] * v[2];
    }
    return 0;
}

/* Every row's 15 bone directions, and with local the 9 local ones; for
 * pos2dir and bvh2pos --bones. */
int bonedir_features(const struct matrix *in, int local, struct matrix *out,
                     struct diag *d)
{
    out->rows = out->cols = 0;
    out->data = NULL;
    if (in->cols != BONEDIR_IN_COLS)
        return diag_set(d, 0, "The input has %zu columns, expected %d (the 16 canonical "
                        "joints x 3 that bvh2pos writes by default).", in->cols,
                        BONEDIR_IN_COLS);
    if (matrix_alloc(out, in->rows, local ? BONEDIR_ALL_COLS : BONEDIR_OUT_COLS, d) < 0)
        return -1;
    for (size_t i = 0; i < in->rows; i++) {
        const double *p = MATRIX_ROW(in, i);
        double *o = MATRIX_ROW(out, i);
        if (global_row(p, o, i, d) < 0
            || (local && local_row(p, o, o + BONEDIR_OUT_COLS, i, d) < 0)) {
            matrix_free(out);
            return -1;
        }
    }
    return 0;
}
