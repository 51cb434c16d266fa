/* bodyframe.c - the up axis, the body frame (heading removed, origin at
 * the hips and the floor) and the body size (see bodyframe.h). */
#include <math.h>
#include "bodyframe.h"
#include "fk.h"

/* y or z: the axis holding more of head - mid-ankles over the take. */
int body_detect_up(const struct matrix *pos, const struct body_ref *r)
{
    double sy = 0, sz = 0;
    for (size_t i = 0; i < pos->rows; i++) {
        const double *p = MATRIX_ROW(pos, i);
        const double *h = p + 3 * r->head, *la = p + 3 * r->lankle, *ra = p + 3 * r->rankle;
        sy += h[1] - (la[1] + ra[1]) / 2;
        sz += h[2] - (la[2] + ra[2]) / 2;
    }
    return fabs(sz) > fabs(sy) ? BODY_UP_Z : BODY_UP_Y;
}

/* y or z: the axis the rest pose's offsets run along more. */
int body_detect_up_rest(const struct bvh *b)
{
    double sy = 0, sz = 0;
    for (size_t j = 0; j < b->njoints; j++) {
        sy += fabs(b->joints[j].offset[1]);
        sz += fabs(b->joints[j].offset[2]);
    }
    return sz > sy ? BODY_UP_Z : BODY_UP_Y;
}

/* z-up (x, y, z) -> y-up (x, z, -y). */
void body_to_y_up(struct matrix *pos, int up)
{
    if (up != BODY_UP_Z)
        return;
    size_t n = pos->rows * pos->cols;
    for (size_t k = 0; k + 2 < n; k += 3) {
        double y = pos->data[k + 1];
        pos->data[k + 1] = pos->data[k + 2];
        pos->data[k + 2] = -y;
    }
}

/* Each row relative to its hips, heading removed; y from the floor. */
void body_frame(struct matrix *pos, const struct body_ref *r)
{
    size_t nj = pos->cols / 3;
    double floor_y = INFINITY;
    for (size_t i = 0; i < pos->rows; i++) {
        const double *p = MATRIX_ROW(pos, i);
        floor_y = fmin(floor_y, fmin(p[3 * r->lankle + 1], p[3 * r->rankle + 1]));
    }
    double hx = 1, hz = 0;      /* the heading: the actor's left, horizontal */
    for (size_t i = 0; i < pos->rows; i++) {
        double *p = MATRIX_ROW(pos, i);
        const double *l = p + 3 * r->lhip, *rr = p + 3 * r->rhip;
        double lx = l[0] - rr[0], ly = l[1] - rr[1], lz = l[2] - rr[2];
        double hl = sqrt(lx * lx + lz * lz), full = sqrt(lx * lx + ly * ly + lz * lz);
        if (hl > 1e-9 * full && hl > 0) {
            hx = lx / hl;
            hz = lz / hl;
        }
        /* x axis (hx, 0, hz), y up, z = x cross y = (-hz, 0, hx). */
        double cx = p[3 * r->hips], cz = p[3 * r->hips + 2];
        for (size_t j = 0; j < nj; j++) {
            double *q = p + 3 * j;
            double dx = q[0] - cx, dz = q[2] - cz;
            q[0] = dx * hx + dz * hz;
            q[1] -= floor_y;
            q[2] = -dx * hz + dz * hx;
        }
    }
}

/* The sum of the link lengths from joint `from` up to its ancestor `to`
 * (0 when `to` is not above `from`). */
static double path_length(const struct bvh *b, long from, long to, const double *frame)
{
    double s = 0;
    long j = from;
    for (; j >= 0 && j != to; j = b->joints[j].parent)
        s += fk_link_length(b, (size_t)j, frame);
    return j == to ? s : 0;
}

/* Legs (mean of both) plus spine and neck, along the links. */
double body_size(const struct bvh *b, const skel_map m, const double *frame)
{
    double ll = path_length(b, m[CANON_LANKLE], m[CANON_LHIP], frame);
    double rl = path_length(b, m[CANON_RANKLE], m[CANON_RHIP], frame);
    return (ll + rl) / 2 + path_length(b, m[CANON_HEAD], m[CANON_HIPS], frame);
}

/* pos /= s. */
void body_scale(struct matrix *pos, double s)
{
    size_t n = pos->rows * pos->cols;
    for (size_t k = 0; k < n; k++)
        pos->data[k] /= s;
}
