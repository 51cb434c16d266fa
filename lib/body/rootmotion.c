/* rootmotion.c - bvh2root's computation: the body root's velocity in the
 * body's heading frame and the heading rate, from bvhpos's canonical
 * world positions (see rootmotion.h). */
#include <math.h>
#include <stdlib.h>
#include "bodyframe.h"
#include "bvhpos.h"
#include "rootmotion.h"

const char *const rootmotion_names[ROOTMOTION_COLUMNS] = {
    "forward", "lateral", "vertical", "heading_rate"
};

/* Detected up axis, the file's rate. */
void rootmotion_defaults(struct rootmotion_opts *o)
{
    o->up = BODY_UP_DETECT;
    o->fps = 0;
}

/* The error for a take of rows < 2 (rows) frames, at fps when resampled. */
static int too_few(size_t rows, double fps, struct diag *d)
{
    if (fps > 0)
        return diag_set(d, 0, "The take has %zu frame%s at %g frames per second, and a "
                        "velocity needs at least 2.", rows, rows == 1 ? "" : "s", fps);
    return diag_set(d, 0, "The take has %zu frame%s, and a velocity needs at least 2.",
                    rows, rows == 1 ? "" : "s");
}

/* Each row's heading angle theta (radians, in (-pi, pi]) from its hip
 * joints, a degenerate row keeping the previous one's (the first's: the
 * first row with a heading). */
static int headings(const struct matrix *pos, double *theta, struct diag *d)
{
    size_t first = pos->rows;
    for (size_t i = 0; i < pos->rows; i++) {
        const double *p = MATRIX_ROW(pos, i);
        const double *l = p + 3 * CANON_LHIP, *r = p + 3 * CANON_RHIP;
        double lx = l[0] - r[0], ly = l[1] - r[1], lz = l[2] - r[2];
        double hl = sqrt(lx * lx + lz * lz), full = sqrt(lx * lx + ly * ly + lz * lz);
        if (hl > 1e-9 * full && hl > 0) {
            theta[i] = atan2(-lz, lx);
            if (first == pos->rows)
                first = i;
        } else {
            theta[i] = NAN;
        }
    }
    if (first == pos->rows)
        return diag_set(d, 0, "No frame has a heading: the hip joints (lhip, rhip) are "
                        "vertically above each other, or at one place, in every frame.");
    for (size_t i = 0; i < pos->rows; i++)
        if (isnan(theta[i]))
            theta[i] = i < first ? theta[first] : theta[i - 1];
    return 0;
}

/* numpy.gradient's difference of x (n >= 2 values stride apart) at i. */
static double gradient(const double *x, size_t stride, size_t n, size_t i, double dt)
{
    if (i == 0)
        return (x[stride] - x[0]) / dt;
    if (i == n - 1)
        return (x[i * stride] - x[(i - 1) * stride]) / dt;
    return (x[(i + 1) * stride] - x[(i - 1) * stride]) / (2 * dt);
}

/* The root motion (above) of canonical positions pos (rows x 48, as
 * bvhpos_read gives them: y up, world frame), rows dt seconds apart,
 * into out (rows x 4, allocated here).  Fewer than 2 rows, a dt that is
 * not above 0 and no row with a heading are errors. */
static int rootmotion_from_positions(const struct matrix *pos, double dt, struct matrix *out,
                                     struct diag *d)
{
    out->rows = out->cols = 0;
    out->data = NULL;
    if (pos->cols != 3 * CANON_JOINTS)
        return diag_set(d, 0, "The positions have %zu columns, not the canonical body's %d.",
                        pos->cols, 3 * CANON_JOINTS);
    if (pos->rows < 2)
        return too_few(pos->rows, 0, d);
    if (!(dt > 0))
        return diag_set(d, 0, "The frames are %g s apart, so no velocity can be computed "
                        "(it must be above 0).", dt);
    size_t n = pos->rows;
    double *theta = malloc(2 * n * sizeof *theta);
    if (!theta)
        return diag_set(d, 0, "Out of memory for %zu frames.", n);
    double *u = theta + n;
    if (headings(pos, theta, d) < 0 || matrix_alloc(out, n, ROOTMOTION_COLUMNS, d) < 0) {
        free(theta);
        return -1;
    }
    /* Unwrapped: u_i = theta_i + 2 pi k_i, k changing where theta steps by
     * more than pi. */
    long k = 0;
    u[0] = theta[0];
    for (size_t i = 1; i < n; i++) {
        double step = theta[i] - theta[i - 1];
        k += step > M_PI ? -1 : step < -M_PI ? 1 : 0;
        u[i] = theta[i] + 2 * M_PI * (double)k;
    }
    const double *hips = pos->data + 3 * CANON_HIPS;
    for (size_t i = 0; i < n; i++) {
        double vx = gradient(hips, pos->cols, n, i, dt);
        double vy = gradient(hips + 1, pos->cols, n, i, dt);
        double vz = gradient(hips + 2, pos->cols, n, i, dt);
        double s = sin(theta[i]), c = cos(theta[i]);
        double *o = MATRIX_ROW(out, i);
        /* + 0.0 turns a -0 (a body standing still) into 0. */
        o[0] = vx * s + vz * c + 0.0;
        o[1] = vx * c - vz * s + 0.0;
        o[2] = vy + 0.0;
        o[3] = gradient(u, 1, n, i, dt) + 0.0;
    }
    free(theta);
    return 0;
}

/* bvhpos's canonical world positions at body scale, then the above. */
int rootmotion_read(struct input *in, struct bvh *b, const struct rootmotion_opts *o,
                    skel_map map, unsigned *missing, struct matrix *out, struct diag *d)
{
    struct bvhpos_opts po;
    struct matrix pos;
    bvhpos_defaults(&po);
    po.frame = BVHPOS_WORLD;
    po.up = o->up;
    po.fps = o->fps;
    *missing = 0;
    out->rows = out->cols = 0;
    out->data = NULL;
    if (!(o->fps > 0) && !(b->frame_time > 0))
        return diag_set(d, b->frame_time_line, "The Frame Time is %g, so no velocity can be "
                        "computed (it must be above 0).", b->frame_time);
    if (bvhpos_read(in, b, &po, map, missing, &pos, d) < 0)
        return -1;
    int rc = pos.rows < 2 ? too_few(pos.rows, o->fps, d)
        : rootmotion_from_positions(&pos, o->fps > 0 ? 1 / o->fps : b->frame_time, out, d);
    matrix_free(&pos);
    return rc;
}
