/* quat.c - rotations for anim2bvh: quaternions (w x y z), row-major 3x3
 * and 4x4 matrices, ZYX Euler angles. */
#include <math.h>
#include <string.h>
#include "quat.h"

#define PI 3.14159265358979323846

/* Rotation matrix (row-major) of a quaternion w x y z, normalised here. */
void quat_to_matrix(const double q0[4], double m[9])
{
    double n = sqrt(q0[0] * q0[0] + q0[1] * q0[1] + q0[2] * q0[2] + q0[3] * q0[3]);
    double w = 1, x = 0, y = 0, z = 0;
    if (n > 0 && isfinite(n))
        w = q0[0] / n, x = q0[1] / n, y = q0[2] / n, z = q0[3] / n;
    m[0] = 1 - 2 * (y * y + z * z); m[1] = 2 * (x * y - w * z); m[2] = 2 * (x * z + w * y);
    m[3] = 2 * (x * y + w * z); m[4] = 1 - 2 * (x * x + z * z); m[5] = 2 * (y * z - w * x);
    m[6] = 2 * (x * z - w * y); m[7] = 2 * (y * z + w * x); m[8] = 1 - 2 * (x * x + y * y);
}

/* Quaternion of a rotation matrix (Shepperd's method, stable everywhere). */
void quat_from_matrix(const double m[9], double q[4])
{
    double tr = m[0] + m[4] + m[8], s;
    if (tr > 0) {
        s = 2 * sqrt(tr + 1);
        q[0] = s / 4; q[1] = (m[7] - m[5]) / s; q[2] = (m[2] - m[6]) / s; q[3] = (m[3] - m[1]) / s;
    } else if (m[0] > m[4] && m[0] > m[8]) {
        s = 2 * sqrt(1 + m[0] - m[4] - m[8]);
        q[0] = (m[7] - m[5]) / s; q[1] = s / 4; q[2] = (m[1] + m[3]) / s; q[3] = (m[2] + m[6]) / s;
    } else if (m[4] > m[8]) {
        s = 2 * sqrt(1 + m[4] - m[0] - m[8]);
        q[0] = (m[2] - m[6]) / s; q[1] = (m[1] + m[3]) / s; q[2] = s / 4; q[3] = (m[5] + m[7]) / s;
    } else {
        s = 2 * sqrt(1 + m[8] - m[0] - m[4]);
        q[0] = (m[3] - m[1]) / s; q[1] = (m[2] + m[6]) / s; q[2] = (m[5] + m[7]) / s; q[3] = s / 4;
    }
}

/* Hamilton product r = a b (r may not alias a or b). */
void quat_mul(const double a[4], const double b[4], double r[4])
{
    r[0] = a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3];
    r[1] = a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2];
    r[2] = a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1];
    r[3] = a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0];
}

/* Euler angles (degrees) of R = Rz(e[0]) Ry(e[1]) Rx(e[2]), each in
 * (-180, 180], Y in [-90, 90]; at Y = +-90 degrees X is 0. */
void euler_zyx_from_matrix(const double m[9], double e[3])
{
    double cy = hypot(m[0], m[3]);
    double z, y = atan2(-m[6], cy), x;
    if (cy > 1e-12) {
        z = atan2(m[3], m[0]);
        x = atan2(m[7], m[8]);
    } else {
        z = atan2(-m[1], m[4]);
        x = 0;
    }
    e[0] = z * (180 / PI); e[1] = y * (180 / PI); e[2] = x * (180 / PI);
}

/* Split an affine 4x4 (assimp's row-major, translation in column 4) into
 * translation, rotation quaternion and per-axis scale (a mirror makes the
 * X scale negative). */
void affine_decompose(const double a[16], double t[3], double q[4], double s[3])
{
    double r[9];
    t[0] = a[3]; t[1] = a[7]; t[2] = a[11];
    for (int c = 0; c < 3; c++) {
        s[c] = sqrt(a[c] * a[c] + a[4 + c] * a[4 + c] + a[8 + c] * a[8 + c]);
        for (int row = 0; row < 3; row++)
            r[3 * row + c] = s[c] > 0 ? a[4 * row + c] / s[c] : (row == c);
    }
    double det = r[0] * (r[4] * r[8] - r[5] * r[7]) - r[1] * (r[3] * r[8] - r[5] * r[6])
               + r[2] * (r[3] * r[7] - r[4] * r[6]);
    if (det < 0) {
        s[0] = -s[0];
        r[0] = -r[0]; r[3] = -r[3]; r[6] = -r[6];
    }
    quat_from_matrix(r, q);
}

/* c = a b for 4x4 row-major matrices. */
void mat4_mul(const double a[16], const double b[16], double c[16])
{
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            double v = 0;
            for (int k = 0; k < 4; k++)
                v += a[4 * i + k] * b[4 * k + j];
            c[4 * i + j] = v;
        }
}

/* One number for a scale: the geometric mean of its axes' magnitudes;
 * *uniform is cleared when the axes differ by more than 1e-5. */
double scale_uniform(const double s[3], int *uniform)
{
    double a = fabs(s[0]), b = fabs(s[1]), c = fabs(s[2]);
    double hi = fmax(a, fmax(b, c)), lo = fmin(a, fmin(b, c));
    if (hi - lo > 1e-5 * hi || s[0] * s[1] * s[2] < 0)
        *uniform = 0;
    return cbrt(a * b * c);
}

/* v = R(q) x. */
void quat_rotate(const double q[4], const double x[3], double v[3])
{
    double m[9];
    quat_to_matrix(q, m);
    for (int i = 0; i < 3; i++)
        v[i] = m[3 * i] * x[0] + m[3 * i + 1] * x[1] + m[3 * i + 2] * x[2];
}

/* Spherical linear interpolation from a to b (unit or not: both are
 * normalised) at weight u in [0, 1], the shorter way round. */
void quat_slerp(const double a0[4], const double b0[4], double u, double q[4])
{
    double a[4], b[4], dot = 0;
    double na = sqrt(a0[0] * a0[0] + a0[1] * a0[1] + a0[2] * a0[2] + a0[3] * a0[3]);
    double nb = sqrt(b0[0] * b0[0] + b0[1] * b0[1] + b0[2] * b0[2] + b0[3] * b0[3]);
    if (!(na > 0) || !(nb > 0)) {
        memcpy(q, u < 0.5 ? a0 : b0, 4 * sizeof *q);
        return;
    }
    for (int c = 0; c < 4; c++)
        a[c] = a0[c] / na, b[c] = b0[c] / nb, dot += a[c] * b[c];
    if (dot < 0) {
        dot = -dot;
        for (int c = 0; c < 4; c++)
            b[c] = -b[c];
    }
    double wa = 1 - u, wb = u;
    if (dot < 1 - 1e-12) {
        double th = acos(dot > 1 ? 1 : dot), st = sin(th);
        wa = sin((1 - u) * th) / st;
        wb = sin(u * th) / st;
    }
    for (int c = 0; c < 4; c++)
        q[c] = wa * a[c] + wb * b[c];
}
