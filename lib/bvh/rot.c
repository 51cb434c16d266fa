/* rot.c - rotation maths for BVH channels: Euler angles to rotation
 * matrices, quaternions, exponential maps and the 6-D representation, and
 * the row-wise converter bvh2ang streams through. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "bvh_lex.h"

/* ------------------------------------------------------------ rotations */

static const char *const repr_names[] = { "euler", "unwrap", "expmap", "quat", "6d" };

/* Map a --repr argument to enum bvh_repr. */
int bvh_repr_parse(const char *name)
{
    for (int i = 0; i < 5; i++)
        if (strcmp(name, repr_names[i]) == 0)
            return i;
    return -1;
}

/* C = A * B for 3 x 3 row-major matrices (C may not alias A or B). */
static void mat3_mul(const double A[9], const double B[9], double C[9])
{
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            C[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
}

/* Compose the elementary rotations of a joint's channels, left to right,
 * into one rotation matrix (bvh2ang --repr and the tests). */
void bvh_euler_matrix(const int *ch, const double *a, int n, double R[9])
{
    static const double I[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
    memcpy(R, I, sizeof I);
    for (int k = 0; k < n; k++) {
        double c = cos(a[k]), s = sin(a[k]), E[9], T[9];
        int x = BVH_AXIS(ch[k]), y = (x + 1) % 3, z = (x + 2) % 3;
        memcpy(E, I, sizeof I);
        E[3 * y + y] = c;
        E[3 * y + z] = -s;
        E[3 * z + y] = s;
        E[3 * z + z] = c;
        mat3_mul(R, E, T);
        memcpy(R, T, sizeof T);
    }
}

/* The unit quaternion (w, x, y, z) of the same composition, built from
 * half-angle quaternions so it is exact to rounding. */
static void euler_quat(const int *ch, const double *a, int n, double q[4])
{
    q[0] = 1;
    q[1] = q[2] = q[3] = 0;
    for (int k = 0; k < n; k++) {
        double e[4] = { cos(a[k] / 2), 0, 0, 0 }, r[4];
        e[1 + BVH_AXIS(ch[k])] = sin(a[k] / 2);
        r[0] = q[0] * e[0] - q[1] * e[1] - q[2] * e[2] - q[3] * e[3];
        r[1] = q[0] * e[1] + q[1] * e[0] + q[2] * e[3] - q[3] * e[2];
        r[2] = q[0] * e[2] - q[1] * e[3] + q[2] * e[0] + q[3] * e[1];
        r[3] = q[0] * e[3] + q[1] * e[2] - q[2] * e[1] + q[3] * e[0];
        memcpy(q, r, sizeof r);
    }
}

/* Output columns per joint for a representation (0: as many as it has). */
size_t bvh_repr_width(int repr)
{
    static const size_t w[5] = { 0, 0, 3, 4, 6 };
    return w[repr];
}

/* Write a joint's unit quaternion q as quat or expmap to dst; prev is
 * the same joint's quaternion in the previous row. */
static void quat_repr(int repr, double q[4], double *prev, int first, double *dst)
{
    if (repr == BVH_REPR_QUAT) {
        double dot = q[0] * prev[0] + q[1] * prev[1] + q[2] * prev[2] + q[3] * prev[3];
        if (first ? q[0] < 0 : dot < 0)
            for (int k = 0; k < 4; k++)
                q[k] = -q[k];
        memcpy(prev, q, 4 * sizeof *q);
        memcpy(dst, q, 4 * sizeof *q);
        return;
    }
    /* expmap: axis times angle, angle in [0, pi]. */
    if (q[0] < 0)
        for (int k = 0; k < 4; k++)
            q[k] = -q[k];
    double s = sqrt(q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    double f = s > 0 ? 2 * atan2(s, q[0]) / s : 2.0;
    for (int k = 0; k < 3; k++)
        dst[k] = f * q[1 + k];
}

/* The 6d representation (the first two columns of the rotation matrix R,
 * row-major) into dst. */
static void matrix_6d(const double R[9], double *dst)
{
    const double v[6] = { R[0], R[3], R[6], R[1], R[4], R[7] };
    memcpy(dst, v, sizeof v);
}

/* Write one joint's rotation in the chosen representation to dst; prev is
 * the same joint's quaternion in the previous row (or NULL). */
static void joint_repr(int repr, const int *ch, const double *a, int n,
                       double *prev, int first, double *dst)
{
    if (repr == BVH_REPR_6D) {
        double R[9];
        bvh_euler_matrix(ch, a, n, R);
        matrix_6d(R, dst);
        return;
    }
    double q[4];
    euler_quat(ch, a, n, q);
    quat_repr(repr, q, prev, first, dst);
}

/* The rotation a fraction w of the way from unit quaternion p to q along
 * the shorter arc (spherical linear interpolation), into r. */
static void quat_slerp(const double p[4], const double q[4], double w, double r[4])
{
    double dot = p[0] * q[0] + p[1] * q[1] + p[2] * q[2] + p[3] * q[3];
    double sign = dot < 0 ? -1 : 1, a = 1 - w, b = w;
    dot = fabs(dot);
    if (dot < 1 - 1e-12) {
        double theta = acos(dot), s = sin(theta);
        a = sin((1 - w) * theta) / s;
        b = sin(w * theta) / s;
    }
    double len = 0;
    for (int k = 0; k < 4; k++) {
        r[k] = a * p[k] + sign * b * q[k];
        len += r[k] * r[k];
    }
    len = sqrt(len);
    for (int k = 0; k < 4; k++)
        r[k] /= len;
}

/* The rotation matrix of the unit quaternion q (w x y z), row-major. */
static void quat_matrix(const double q[4], double R[9])
{
    double w = q[0], x = q[1], y = q[2], z = q[3];
    R[0] = 1 - 2 * (y * y + z * z);
    R[1] = 2 * (x * y - w * z);
    R[2] = 2 * (x * z + w * y);
    R[3] = 2 * (x * y + w * z);
    R[4] = 1 - 2 * (x * x + z * z);
    R[5] = 2 * (y * z - w * x);
    R[6] = 2 * (x * z - w * y);
    R[7] = 2 * (y * z + w * x);
    R[8] = 1 - 2 * (x * x + y * y);
}

/* Prepare row-wise conversion for bvh2ang's streaming output and for
 * bvh_convert. */
int bvh_converter_init(struct bvh_converter *c, const struct bvh_column *cols,
                       size_t ncols, int repr, int radians, struct diag *d)
{
    memset(c, 0, sizeof *c);
    if (repr < 0 || repr > BVH_REPR_6D)
        return diag_set(d, 0, "Unknown rotation representation %d.", repr);
    size_t joints = 0;
    for (size_t i = 0; i < ncols; i++)
        joints += i == 0 || cols[i - 1].joint != cols[i].joint;
    size_t w = bvh_repr_width(repr);
    c->cols = cols;
    c->ncols = ncols;
    c->repr = repr;
    c->radians = radians;
    c->out_cols = w ? w * joints : ncols;
    /* unwrap: the previous row; quat: each joint's previous quaternion. */
    size_t nprev = repr == BVH_REPR_UNWRAP ? ncols : repr == BVH_REPR_QUAT ? 4 * joints : 0;
    c->prev = malloc((nprev ? nprev : 1) * sizeof *c->prev);
    c->mix = malloc((ncols ? ncols : 1) * sizeof *c->mix);
    if (!c->prev || !c->mix)
        return diag_set(d, 0, "Out of memory for %zu columns.", ncols);
    return 0;
}

/* Convert the next row: src holds ncols Euler angles in degrees, dst gets
 * out_cols values.  unwrap moves each value by a multiple of 360 degrees
 * to within [-180, 180) of the one above it; quat picks the sign of each
 * quaternion nearest the one above it (w >= 0 in the first row). */
void bvh_convert_row(struct bvh_converter *c, const double *src, double *dst)
{
    const double f = M_PI / 180.0;
    size_t ncols = c->ncols;
    if (c->repr == BVH_REPR_EULER) {
        if (!c->radians)
            memmove(dst, src, ncols * sizeof *dst);
        else
            for (size_t j = 0; j < ncols; j++)
                dst[j] = src[j] * f;
    } else if (c->repr == BVH_REPR_UNWRAP) {
        for (size_t j = 0; j < ncols; j++) {
            double v = src[j];
            if (c->rows)
                v -= 360.0 * floor((v - c->prev[j] + 180.0) / 360.0);
            c->prev[j] = v;
            dst[j] = c->radians ? v * f : v;
        }
    } else {
        const struct bvh_column *cols = c->cols;
        size_t w = bvh_repr_width(c->repr), g = 0;
        for (size_t j = 0; j < ncols;) {
            int ch[3];
            double a[3];
            int n = 0;
            size_t j0 = j;
            for (; j < ncols && cols[j].joint == cols[j0].joint; j++) {
                if (n < 3) {
                    ch[n] = cols[j].channel;
                    a[n++] = src[j] * f;
                }
            }
            joint_repr(c->repr, ch, a, n, c->prev + 4 * g, c->rows == 0, dst + w * g);
            g++;
        }
    }
    c->rows++;
}

/* The next row, a fraction w of the way from row src to row next (see
 * bvh.h): Euler angles angle by angle the shorter way round, the other
 * representations from each joint's rotation interpolated on the sphere. */
void bvh_convert_between(struct bvh_converter *c, const double *src, const double *next,
                         double w, double *dst)
{
    const double f = M_PI / 180.0;
    size_t ncols = c->ncols;
    if (c->repr == BVH_REPR_EULER || c->repr == BVH_REPR_UNWRAP) {
        for (size_t j = 0; j < ncols; j++) {
            double step = next[j] - src[j];
            step -= 360.0 * floor((step + 180.0) / 360.0);
            c->mix[j] = src[j] + w * step;
        }
        bvh_convert_row(c, c->mix, dst);
        return;
    }
    const struct bvh_column *cols = c->cols;
    size_t width = bvh_repr_width(c->repr), g = 0;
    for (size_t j = 0; j < ncols; g++) {
        int ch[3], n = 0;
        double a[3], b[3], qa[4], qb[4], q[4];
        for (size_t j0 = j; j < ncols && cols[j].joint == cols[j0].joint; j++) {
            if (n < 3) {
                ch[n] = cols[j].channel;
                a[n] = src[j] * f;
                b[n++] = next[j] * f;
            }
        }
        euler_quat(ch, a, n, qa);
        euler_quat(ch, b, n, qb);
        quat_slerp(qa, qb, w, q);
        if (c->repr == BVH_REPR_6D) {
            double R[9];
            quat_matrix(q, R);
            matrix_6d(R, dst + width * g);
        } else {
            quat_repr(c->repr, q, c->prev + 4 * g, c->rows == 0, dst + width * g);
        }
    }
    c->rows++;
}

/* Release a converter. */
void bvh_converter_free(struct bvh_converter *c)
{
    free(c->prev);
    free(c->mix);
    memset(c, 0, sizeof *c);
}

/* Turn bvh_read_motion's Euler matrix into the representation bvh2ang
 * writes, and name its columns (tests and the fuzz harness). */
int bvh_convert(const struct bvh *b, const struct bvh_column *cols,
                size_t ncols, int repr, int radians, struct matrix *m,
                char ***names, size_t *nnames, struct diag *d)
{
    char **nm = NULL;
    size_t nn = 0;
    struct bvh_converter c;
    if (bvh_column_names(b, cols, ncols, repr, &nm, &nn, d) < 0)
        return -1;
    if (bvh_converter_init(&c, cols, ncols, repr, radians, d) < 0) {
        bvh_free_names(nm, nn);
        return -1;
    }
    if (repr == BVH_REPR_EULER || repr == BVH_REPR_UNWRAP) {
        for (size_t i = 0; i < m->rows; i++)
            bvh_convert_row(&c, MATRIX_ROW(m, i), MATRIX_ROW(m, i));
    } else {
        struct matrix out;
        if (matrix_alloc(&out, m->rows, c.out_cols, d) < 0) {
            bvh_converter_free(&c);
            bvh_free_names(nm, nn);
            return diag_set(d, 0, "Out of memory for a %zu x %zu matrix.", m->rows, c.out_cols);
        }
        for (size_t i = 0; i < m->rows; i++)
            bvh_convert_row(&c, MATRIX_ROW(m, i), MATRIX_ROW(&out, i));
        matrix_free(m);
        *m = out;
    }
    bvh_converter_free(&c);
    if (names) {
        *names = nm;
        *nnames = nn;
    } else {
        bvh_free_names(nm, nn);
    }
    return 0;
}
