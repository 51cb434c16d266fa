/* stickfig.c - canonical-body stick figures: the positions check and the
 * strip layout (frame choice, facing, projection, one scale). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "stickfig.h"

/* Left or right by the child joint's name, for the bone colours. */
enum stickfig_side stickfig_bone_side(int b)
{
    const char *name = canon_names[canon_bones[b][1]];
    return name[0] == 'l' ? STICKFIG_LEFT : name[0] == 'r' ? STICKFIG_RIGHT : STICKFIG_CENTRE;
}

/* --view's argument to the enum; -1 when unknown. */
int stickfig_view_parse(const char *s)
{
    if (strcmp(s, "side") == 0)
        return STICKFIG_SIDE;
    if (strcmp(s, "front") == 0)
        return STICKFIG_FRONT;
    if (strcmp(s, "top") == 0)
        return STICKFIG_TOP;
    return -1;
}

/* Length of bone b in row r of m. */
static double bone_length(const struct matrix *m, size_t r, int b)
{
    const double *p = MATRIX_ROW(m, r) + 3 * canon_bones[b][0];
    const double *q = MATRIX_ROW(m, r) + 3 * canon_bones[b][1];
    return sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                (p[2] - q[2]) * (p[2] - q[2]));
}

/* The canonical-body rule for pos2svg and idxsheet (see stickfig.h). */
int stickfig_check(const struct matrix *m, struct diag *d)
{
    if (m->cols != STICKFIG_COLS)
        return diag_set(d, 0, "The matrix has %zu columns, not the %d (16 joints x 3) of "
                        "canonical-body joint positions; make them with bvh2pos first.",
                        m->cols, STICKFIG_COLS);
    if (m->rows == 0)
        return diag_set(d, 0, "The matrix has no rows (frames); make the joint positions "
                        "of a motion with bvh2pos first.");
    double mean[STICKFIG_BONES], total = 0;
    for (int b = 0; b < STICKFIG_BONES; b++) {
        double s = 0;
        for (size_t r = 0; r < m->rows; r++)
            s += bone_length(m, r, b);
        mean[b] = s / (double)m->rows;
        total += mean[b];
    }
    if (!(total > 0))
        return diag_set(d, 0, "Every bone of the canonical body has zero length: not joint "
                        "positions; make them with bvh2pos first.");
    for (int b = 0; b < STICKFIG_BONES; b++) {
        /* Bones much shorter than the body (a coincident joint pair) are
         * held to a fraction of the mean bone instead of their own. */
        double ref = fmax(mean[b], total / STICKFIG_BONES * 0.05);
        for (size_t r = 0; r < m->rows; r++) {
            double len = bone_length(m, r, b);
            if (fabs(len - mean[b]) > STICKFIG_BONE_TOLERANCE * ref)
                return diag_set(d, 0, "Bone %s-%s is %.4g long in frame %zu but %.4g on "
                                "average (more than %.0f%% off): not canonical-body joint "
                                "positions; make them with bvh2pos first.",
                                canon_names[canon_bones[b][0]],
                                canon_names[canon_bones[b][1]], len, r + 1,
                                mean[b], STICKFIG_BONE_TOLERANCE * 100);
        }
    }
    return 0;
}

/* One pose of row r, moved and turned to face +z (see stickfig_layout),
 * then projected by the view: uv[j] = (right, up) in body units. */
static void project_pose(const struct matrix *m, size_t r, enum stickfig_view view,
                         double uv[STICKFIG_JOINTS][2])
{
    const double *p = MATRIX_ROW(m, r);
    double hx = p[3 * CANON_HIPS], hz = p[3 * CANON_HIPS + 2];
    /* Heading from the hip joints, else the shoulders. */
    double vx = p[3 * CANON_LHIP] - p[3 * CANON_RHIP], vz = p[3 * CANON_LHIP + 2] - p[3 * CANON_RHIP + 2];
    if (hypot(vx, vz) < 1e-12) {
        vx = p[3 * CANON_LSHOULDER] - p[3 * CANON_RSHOULDER];
        vz = p[3 * CANON_LSHOULDER + 2] - p[3 * CANON_RSHOULDER + 2];
    }
    double len = hypot(vx, vz);
    double c = len < 1e-12 ? 1 : vx / len, s = len < 1e-12 ? 0 : vz / len;
    for (int j = 0; j < STICKFIG_JOINTS; j++) {
        double x = p[3 * j] - hx, y = p[3 * j + 1], z = p[3 * j + 2] - hz;
        /* Rotate about y by the heading angle: (vx, vz) goes to (len, 0). */
        double xr = x * c + z * s, zr = -x * s + z * c;
        switch (view) {
        case STICKFIG_SIDE:     /* from the actor's right: forward is right */
            uv[j][0] = zr, uv[j][1] = y;
            break;
        case STICKFIG_FRONT:    /* facing the actor: their left is our right */
            uv[j][0] = xr, uv[j][1] = y;
            break;
        case STICKFIG_TOP:      /* from above, forward up the page */
            uv[j][0] = -xr, uv[j][1] = zr;
            break;
        }
    }
}

/* Free a layout's arrays and leave it empty (zero poses, no arrays). */
void stickfig_layout_free(struct stickfig_layout *L)
{
    free(L->frames);
    free(L->xy);
    memset(L, 0, sizeof *L);
}

/* See stickfig.h.  Scale: the largest s such that every pose's widest
 * joint, s * max|u|, stays PAD inside half the cell's width, and the
 * height from the lowest point (the ground or a lower joint) to the
 * highest joint, times s, fits cell_h - PAD - LABEL. */
int stickfig_layout(const struct matrix *m, size_t first, size_t count, size_t n,
                    enum stickfig_view view, double cell_w, double cell_h,
                    struct stickfig_layout *L, struct diag *d)
{
    memset(L, 0, sizeof *L);
    if (count == 0 || first > m->rows || count > m->rows - first || n == 0)
        return diag_set(d, 0, "No frames to draw (frames %zu to %zu of %zu).", first + 1,
                        first + count, m->rows);
    if (n > count)
        n = count;
    L->frames = malloc(n * sizeof *L->frames);
    L->xy = malloc(n * sizeof *L->xy);
    if (!L->frames || !L->xy) {
        stickfig_layout_free(L);
        return diag_set(d, 0, "Out of memory for %zu poses.", n);
    }
    L->n = n;
    L->cell_w = cell_w;
    L->cell_h = cell_h;
    L->has_ground = view != STICKFIG_TOP;
    double umax = 0, vmax = -INFINITY, vlow = INFINITY, ground = INFINITY, neck = 0;
    for (size_t k = 0; k < n; k++) {
        L->frames[k] = first + (n == 1 ? 0 : (size_t)floor((double)k * (double)(count - 1) /
                                                          (double)(n - 1) + 0.5));
        project_pose(m, L->frames[k], view, L->xy[k]);
        neck += bone_length(m, L->frames[k], 2) / (double)n;
        for (int j = 0; j < STICKFIG_JOINTS; j++) {
            umax = fmax(umax, fabs(L->xy[k][j][0]));
            vmax = fmax(vmax, L->xy[k][j][1]);
            vlow = fmin(vlow, L->xy[k][j][1]);
        }
        if (L->has_ground)
            ground = fmin(ground, fmin(L->xy[k][CANON_LANKLE][1], L->xy[k][CANON_RANKLE][1]));
    }
    double span = vmax - vlow;
    double sw = umax > 0 ? (cell_w / 2 - STICKFIG_PAD) / umax : INFINITY;
    double sh = span > 0 ? (cell_h - STICKFIG_PAD - STICKFIG_LABEL) / span : INFINITY;
    L->scale = fmin(sw, sh);
    if (!isfinite(L->scale) || L->scale <= 0)
        L->scale = 1;
    /* The highest joint PAD below the top; y grows downwards. */
    for (size_t k = 0; k < n; k++)
        for (int j = 0; j < STICKFIG_JOINTS; j++) {
            double u = L->xy[k][j][0], v = L->xy[k][j][1];
            L->xy[k][j][0] = cell_w / 2 + L->scale * u;
            L->xy[k][j][1] = STICKFIG_PAD + L->scale * (vmax - v);
        }
    L->head_r = fmax(2.0, 0.6 * neck * L->scale);
    L->ground_y = STICKFIG_PAD + L->scale * (vmax - (L->has_ground ? ground : vlow));
    return 0;
}
