/* quat.h - rotations for anim2bvh: quaternions (w x y z), row-major 3x3
 * and 4x4 matrices, ZYX Euler angles.  Pure functions, no state. */
#ifndef MOCAPIDX_QUAT_H
#define MOCAPIDX_QUAT_H

/* Rotation matrix (row-major) of a quaternion, normalised here (a zero or
 * non-finite one gives the identity). */
void quat_to_matrix(const double q[4], double m[9]);

/* Quaternion of a rotation matrix (Shepperd's method). */
void quat_from_matrix(const double m[9], double q[4]);

/* Hamilton product r = a b (r may not alias a or b). */
void quat_mul(const double a[4], const double b[4], double r[4]);

/* v = R(q) x. */
void quat_rotate(const double q[4], const double x[3], double v[3]);

/* Spherical linear interpolation from a to b at weight u in [0, 1], the
 * shorter way round; a and b are normalised first. */
void quat_slerp(const double a[4], const double b[4], double u, double q[4]);

/* Euler angles (degrees) of R = Rz(e[0]) Ry(e[1]) Rx(e[2]): Z and X in
 * (-180, 180], Y in [-90, 90]; at Y = +-90 degrees X is 0. */
void euler_zyx_from_matrix(const double m[9], double e[3]);

/* Split an affine 4x4 (row-major, translation in column 4) into
 * translation, rotation and per-axis scale (a mirror makes the X scale
 * negative). */
void affine_decompose(const double a[16], double t[3], double q[4], double s[3]);

/* c = a b for 4x4 row-major matrices. */
void mat4_mul(const double a[16], const double b[16], double c[16]);

/* One number for a scale: the geometric mean of its axes' magnitudes;
 * *uniform is cleared when the axes differ by more than 1e-5 or mirror. */
double scale_uniform(const double s[3], int *uniform);

#endif
