/* bvhpos.c - bvh2pos's computation: forward kinematics, the canonical
 * joints, the up axis, resampling, the body frame and the body size, in
 * that order (see bvhpos.h). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "bodyframe.h"
#include "bvhpos.h"
#include "fk.h"
#include "resample.h"

/* Canonical joints, body frame, detected up, body scale, file rate. */
void bvhpos_defaults(struct bvhpos_opts *o)
{
    o->all_joints = 0;
    o->frame = BVHPOS_BODY;
    o->up = BODY_UP_DETECT;
    o->scale_body = 1;
    o->fps = 0;
}

/* Only --joints all --frame world --scale none needs no mapping. */
int bvhpos_needs_map(const struct bvhpos_opts *o)
{
    return !o->all_joints || o->frame == BVHPOS_BODY || o->scale_body;
}

/* Forward kinematics of every frame into pos (frames x 3 * njoints; only
 * the wanted joints and their ancestors are computed, the rest are 0). */
static int all_positions(const struct bvh *b, const struct matrix *motion,
                         const unsigned char *want, struct matrix *pos, struct diag *d)
{
    struct fk f;
    if (fk_init(&f, b, want, d) < 0)
        return -1;
    if (matrix_alloc(pos, motion->rows, 3 * b->njoints, d) < 0) {
        fk_free(&f);
        return -1;
    }
    for (size_t i = 0; i < motion->rows; i++)
        fk_frame(&f, MATRIX_ROW(motion, i), MATRIX_ROW(pos, i), NULL);
    fk_free(&f);
    return 0;
}

/* Keep the canonical joints' columns of pos, in canonical order. */
static int pick_canonical(struct matrix *pos, const skel_map map, struct diag *d)
{
    struct matrix c;
    if (matrix_alloc(&c, pos->rows, 3 * CANON_JOINTS, d) < 0)
        return -1;
    for (size_t i = 0; i < pos->rows; i++)
        for (int k = 0; k < CANON_JOINTS; k++)
            memcpy(MATRIX_ROW(&c, i) + 3 * k, MATRIX_ROW(pos, i) + 3 * (size_t)map[k],
                   3 * sizeof(double));
    matrix_free(pos);
    *pos = c;
    return 0;
}

/* The whole computation. */
int bvhpos_compute(const struct bvh *b, const struct matrix *motion,
                   const struct bvhpos_opts *o, skel_map map, unsigned *missing,
                   struct matrix *out, struct diag *d)
{
    *missing = 0;
    out->rows = out->cols = 0;
    out->data = NULL;
    int mapped = bvhpos_needs_map(o);
    if (mapped && skel_map_rules(b, map, missing, d) < 0)
        return -1;
    if (o->fps > 0 && !(b->frame_time > 0))
        return diag_set(d, b->frame_time_line, "The Frame Time is %g, so --fps cannot resample "
                        "the take (it must be above 0).", b->frame_time);
    double size = 1;
    if (o->scale_body) {
        size = body_size(b, map, motion->rows ? MATRIX_ROW(motion, 0) : NULL);
        if (!(size > 0))
            return diag_set(d, 0, "The body size (legs plus spine, along the bones) of this "
                            "skeleton is 0, so --scale body cannot divide by it.");
    }
    unsigned char *want = NULL;
    if (!o->all_joints) {
        if (!(want = calloc(b->njoints ? b->njoints : 1, 1)))
            return diag_set(d, 0, "Out of memory for %zu joints.", b->njoints);
        for (int k = 0; k < CANON_JOINTS; k++)
            want[map[k]] = 1;
    }
    struct matrix pos;
    int rc = all_positions(b, motion, want, &pos, d);
    free(want);
    if (rc < 0)
        return -1;
    struct body_ref r = { 0, 0, 0, 0, 0, 0 };
    if (mapped) {
        if (!o->all_joints && pick_canonical(&pos, map, d) < 0) {
            matrix_free(&pos);
            return -1;
        }
        if (o->all_joints)
            r = (struct body_ref){ map[CANON_HIPS], map[CANON_LHIP], map[CANON_RHIP],
                                   map[CANON_LANKLE], map[CANON_RANKLE], map[CANON_HEAD] };
        else
            r = (struct body_ref){ CANON_HIPS, CANON_LHIP, CANON_RHIP,
                                   CANON_LANKLE, CANON_RANKLE, CANON_HEAD };
    }
    int up = o->up != BODY_UP_DETECT ? o->up
        : mapped ? body_detect_up(&pos, &r) : body_detect_up_rest(b);
    body_to_y_up(&pos, up);
    if (o->fps > 0) {
        struct matrix rs;
        rc = resample_linear(&pos, b->frame_time, o->fps, &rs, d);
        matrix_free(&pos);
        if (rc < 0)
            return -1;
        pos = rs;
    }
    if (o->frame == BVHPOS_BODY)
        body_frame(&pos, &r);
    if (o->scale_body)
        body_scale(&pos, size);
    *out = pos;
    return 0;
}

/* "JOINT.x" ... per output joint. */
int bvhpos_column_names(const struct bvh *b, const struct bvhpos_opts *o,
                        char ***names, size_t *nnames, struct diag *d)
{
    size_t nj = o->all_joints ? b->njoints : CANON_JOINTS;
    *nnames = 0;
    if (!(*names = calloc(3 * nj + 1, sizeof **names)))
        return diag_set(d, 0, "Out of memory for %zu column names.", 3 * nj);
    for (size_t j = 0; j < nj; j++) {
        const char *jn = o->all_joints ? b->joints[j].name : canon_names[j];
        for (int a = 0; a < 3; a++) {
            size_t len = strlen(jn) + 3;
            char *s = malloc(len);
            if (!s) {
                bvh_free_names(*names, *nnames);
                return diag_set(d, 0, "Out of memory for %zu column names.", 3 * nj);
            }
            snprintf(s, len, "%s.%c", jn, "xyz"[a]);
            (*names)[(*nnames)++] = s;
        }
    }
    return 0;
}
