/* limb.c - the arms' height, speed and raised-arm velocity summary of a
 * take's canonical positions (see limb.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include "limb.h"
#include "skeleton.h"
#include "stats.h"

/* The limb ends and their roots, in column order: the two arms (the
 * sides of the 20-column row, left first), then the legs (the ends' row
 * has all four). */
static const struct end {
    int root, end;
} ends[4] = {
    {CANON_LSHOULDER, CANON_LWRIST},
    {CANON_RSHOULDER, CANON_RWRIST},
    {CANON_LHIP, CANON_LANKLE},
    {CANON_RHIP, CANON_RANKLE},
};

/* The velocity of end e relative to its root from frame q to frame p,
 * per second, into u. */
static void end_velocity(const double *p, const double *q, const struct end *e, double fps,
                         double u[3])
{
    const double *pe = p + 3 * e->end, *pr = p + 3 * e->root;
    const double *qe = q + 3 * e->end, *qr = q + 3 * e->root;
    for (int k = 0; k < 3; k++)
        u[k] = ((pe[k] - pr[k]) - (qe[k] - qr[k])) * fps;
}

/* The per-side column names after the wrist's name, in order. */
static const char *const block1[6] = {
    "height.mean", "height.std", "height.p90", "speed.mean", "speed.std", "speed.p90",
};
static const char *const block2[4] = {
    "raised.x.rms", "raised.y.rms", "raised.z.rms", "raised.share",
};

/* The name of output column c, for pos2limb --channels. */
void limb_column_name(int c, char *buf, size_t size)
{
    int s = c < 12 ? c / 6 : (c - 12) / 4;
    const char *what = c < 12 ? block1[c % 6] : block2[(c - 12) % 4];
    snprintf(buf, size, "%s.%s", canon_names[ends[s].end], what);
}

/* Ascending order of doubles, for qsort (no NaN reaches it). */
static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The 90th percentile of column j of x by numpy's 'linear' method, sorting
 * a copy in buf (x->rows values). */
static double p90(const struct matrix *x, size_t j, double *buf)
{
    size_t m = x->rows;
    for (size_t i = 0; i < m; i++)
        buf[i] = MATRIX_AT(x, i, j);
    qsort(buf, m, sizeof *buf, cmp_double);
    double p = 0.9 * (double)(m - 1), lo = floor(p), t = p - lo;
    double a = buf[(size_t)lo], b = buf[(size_t)ceil(p)];
    /* numpy's lerp: from the nearer end, so t = 0 and t = 1 are exact. */
    return t < 0.5 ? a + (b - a) * t : b - (b - a) * (1 - t);
}

/* Every value of pos within LIMB_MAX_ABS (NaN and infinities are not);
 * -1 naming the first other one's frame and column, from 1. */
static int check_values(const struct matrix *pos, struct diag *d)
{
    for (size_t i = 0; i < pos->rows; i++)
        for (size_t j = 0; j < pos->cols; j++) {
            double v = MATRIX_AT(pos, i, j);
            if (!(fabs(v) <= LIMB_MAX_ABS))
                return diag_set(d, 0, "Frame %zu, column %zu (%s.%c) holds %g, not a "
                                "position in body sizes (at most %g in magnitude); use the "
                                "canonical positions bvh2pos writes.", i + 1,
                                j + 1, canon_names[j / 3], "xyz"[j % 3], v, LIMB_MAX_ABS);
        }
    return 0;
}

/* The per-frame heights and speeds of both sides into x (T - 1 rows:
 * h_l, speed_l, h_r, speed_r), and the sums of squares of u's components
 * over the raised frames and their counts into ss[2][3], n[2]. */
static void per_frame(const struct matrix *pos, double fps, struct matrix *x,
                      double ss[2][3], size_t n[2])
{
    for (size_t t = 1; t < pos->rows; t++) {
        const double *p = MATRIX_ROW(pos, t), *q = MATRIX_ROW(pos, t - 1);
        for (int s = 0; s < 2; s++) {
            double u[3], h = p[3 * ends[s].end + 1] - p[3 * ends[s].root + 1];
            end_velocity(p, q, &ends[s], fps, u);
            MATRIX_AT(x, t - 1, 2 * s) = h;
            MATRIX_AT(x, t - 1, 2 * s + 1) = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
            if (h > 0) {
                for (int k = 0; k < 3; k++)
                    ss[s][k] += u[k] * u[k];
                n[s]++;
            }
        }
    }
}

/* The checks both rows make of their input (see limb.h). */
static int check_input(const struct matrix *pos, struct diag *d)
{
    if (pos->cols != LIMB_IN_COLS)
        return diag_set(d, 0, "The input has %zu columns, expected %d (the 16 canonical "
                        "joints x 3): use the canonical positions bvh2pos writes by "
                        "default.", pos->cols, LIMB_IN_COLS);
    if (pos->rows < 2)
        return diag_set(d, 0, "The input has %zu frame%s; at least 2 are needed (the "
                        "velocities are differences of successive frames).", pos->rows,
                        pos->rows == 1 ? "" : "s");
    return check_values(pos, d);
}

/* pos2limb's row: the checks, the per-frame values, their statistics. */
int limb_features(const struct matrix *pos, double fps, double out[LIMB_COLS],
                  struct diag *d)
{
    if (check_input(pos, d) < 0)
        return -1;
    struct matrix x, buf;
    if (matrix_alloc(&x, pos->rows - 1, 4, d) < 0)
        return -1;
    if (matrix_alloc(&buf, pos->rows - 1, 1, d) < 0) {
        matrix_free(&x);
        return -1;
    }
    double ss[2][3] = {{0, 0, 0}, {0, 0, 0}}, mean[4], sd[4];
    size_t n[2] = {0, 0};
    per_frame(pos, fps, &x, ss, n);
    stats_columns(&x, mean, sd);
    for (int s = 0; s < 2; s++) {
        double *o = out + 6 * s, *r = out + 12 + 4 * s;
        for (int k = 0; k < 2; k++) {   /* height, speed */
            o[3 * k] = mean[2 * s + k];
            o[3 * k + 1] = sd[2 * s + k];
            o[3 * k + 2] = p90(&x, (size_t)(2 * s + k), buf.data);
        }
        for (int k = 0; k < 3; k++)
            r[k] = n[s] ? sqrt(ss[s][k] / (double)n[s]) : 0;
        r[3] = (double)n[s] / (double)x.rows;
    }
    matrix_free(&buf);
    matrix_free(&x);
    return 0;
}

/* The name of the ends' column c, for pos2limb --ends --channels. */
void limb_end_column_name(int c, char *buf, size_t size)
{
    snprintf(buf, size, "%s.v%c.absmean", canon_names[ends[c / 3].end], "xyz"[c % 3]);
}

/* pos2limb --ends' row: the mean absolute velocity components of each end
 * relative to its root (see limb.h). */
int limb_end_features(const struct matrix *pos, double fps, double out[LIMB_END_COLS],
                      struct diag *d)
{
    if (check_input(pos, d) < 0)
        return -1;
    double sum[LIMB_END_COLS] = {0};
    for (size_t t = 1; t < pos->rows; t++) {
        const double *p = MATRIX_ROW(pos, t), *q = MATRIX_ROW(pos, t - 1);
        for (int e = 0; e < 4; e++) {
            double u[3];
            end_velocity(p, q, &ends[e], fps, u);
            for (int k = 0; k < 3; k++)
                sum[3 * e + k] += fabs(u[k]);
        }
    }
    for (int c = 0; c < LIMB_END_COLS; c++)
        out[c] = sum[c] / (double)(pos->rows - 1);
    return 0;
}
