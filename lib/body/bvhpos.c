/* bvhpos.c - bvh2pos's computation: forward kinematics, the canonical
 * joints, the up axis, resampling, the body frame and the body size, in
 * that order (see bvhpos.h). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "bodyframe.h"
#include "bodyroot.h"
#include "bonedir.h"
#include "bvhpos.h"
#include "fk.h"
#include "resample.h"

/* Canonical joints, body frame, detected up, body scale, file rate,
 * positions. */
void bvhpos_defaults(struct bvhpos_opts *o)
{
    o->all_joints = 0;
    o->frame = BVHPOS_BODY;
    o->up = BODY_UP_DETECT;
    o->scale_body = 1;
    o->fps = 0;
    o->bones = 0;
    o->local = 0;
}

/* 1 when the options need the canonical mapping (canonical joints, the body
 * frame or the body scale); 0 for --joints all --frame world --scale none. */
static int bvhpos_needs_map(const struct bvhpos_opts *o)
{
    return !o->all_joints || o->frame == BVHPOS_BODY || o->scale_body;
}

/* Collects the output joints' world positions frame by frame, as a
 * bvh_row_fn over whole frame lines (streamed by bvh_read_frames or
 * replayed from a motion matrix). */
struct collector {
    const struct bvh *b;
    struct fk f;
    const long *joints;         /* output joint indexes, njoints of them */
    size_t njoints;
    double *all;                /* scratch: 3 per skeleton joint */
    double *data;               /* the rows so far, 3 * njoints each */
    size_t rows, cap;
    int want_size;              /* measure the body size on the first frame */
    const long *map;
    double size;
};

/* Prepare c for the output joints (NULL: every joint in file order). */
static int collector_init(struct collector *c, const struct bvh *b, const long *joints,
                          size_t njoints, const long *map, int want_size, struct diag *d)
{
    memset(c, 0, sizeof *c);
    c->b = b;
    c->joints = joints;
    c->njoints = njoints;
    c->map = map;
    c->want_size = want_size;
    unsigned char *want = NULL;
    if (joints) {
        if (!(want = calloc(b->njoints ? b->njoints : 1, 1)))
            return diag_set(d, 0, "Out of memory for %zu joints.", b->njoints);
        for (size_t k = 0; k < njoints; k++)
            want[joints[k]] = 1;
    }
    int rc = fk_init(&c->f, b, want, d);
    free(want);
    if (rc < 0)
        return -1;
    if (!(c->all = calloc(3 * (b->njoints ? b->njoints : 1), sizeof *c->all))) {
        fk_free(&c->f);
        return diag_set(d, 0, "Out of memory for %zu joints.", b->njoints);
    }
    return 0;
}

/* bvh_row_fn: forward kinematics of one frame line, its output joints
 * appended to the rows (grown as rows arrive, never by a count read from
 * the file). */
static int collector_row(void *ctx, const double *frame, struct diag *d)
{
    struct collector *c = ctx;
    size_t cols = 3 * c->njoints;
    if (c->rows == c->cap) {
        size_t ncap = c->cap ? c->cap * 2 : 256;
        size_t max = cols ? MATRIX_MAX_ELEMENTS / cols : ncap;
        if (c->rows >= max)
            return matrix_check_shape(c->rows + 1, cols, d);
        if (ncap > max)
            ncap = max;
        double *nd = realloc(c->data, (ncap * cols != 0 ? ncap * cols : 1) * sizeof *nd);
        if (!nd)
            return diag_set(d, 0, "Out of memory for %zu frames of %zu columns.", ncap, cols);
        c->data = nd;
        c->cap = ncap;
    }
    if (c->want_size && c->rows == 0)
        c->size = body_size(c->b, c->map, frame);
    double *out = c->data + c->rows * cols;
    if (!c->joints) {
        fk_frame(&c->f, frame, out, NULL);
    } else {
        fk_frame(&c->f, frame, c->all, NULL);
        for (size_t k = 0; k < c->njoints; k++)
            memcpy(out + 3 * k, c->all + 3 * (size_t)c->joints[k], 3 * sizeof *out);
    }
    c->rows++;
    return 0;
}

/* Release c's scratch and, unless it was handed on, its rows. */
static void collector_free(struct collector *c)
{
    fk_free(&c->f);
    free(c->all);
    free(c->data);
    c->all = c->data = NULL;
}

/* What both entry points do before the frames: the mapping, the checks of
 * the options against the file, the collector for the output joints. */
static int prepare(const struct bvh *b, const struct bvhpos_opts *o, skel_map map,
                   unsigned *missing, struct collector *c, struct diag *d)
{
    *missing = 0;
    if (o->bones && o->all_joints)
        return diag_set(d, 0, "The bone directions are those of the canonical joints, "
                        "not of every joint.");
    if (o->local && !o->bones)
        return diag_set(d, 0, "The local directions are columns of the bones' directions.");
    if (bvhpos_needs_map(o) && skel_map_rules(b, map, missing, d) < 0)
        return -1;
    if (o->fps > 0 && !(b->frame_time > 0))
        return diag_set(d, b->frame_time_line, "The Frame Time is %g, so --fps cannot resample "
                        "the take (it must be above 0).", b->frame_time);
    return collector_init(c, b, o->all_joints ? NULL : map,
                          o->all_joints ? b->njoints : CANON_JOINTS, map, o->scale_body, d);
}

/* After the frames: up axis, resampling, body frame, body size. */
static int finish(const struct bvh *b, const struct bvhpos_opts *o, const skel_map map,
                  struct collector *c, struct matrix *out, struct diag *d)
{
    struct matrix pos = { c->rows, 3 * c->njoints, c->data };
    if (!pos.data && matrix_alloc(&pos, 0, 3 * c->njoints, d) < 0)
        return -1;
    c->data = NULL;
    double size = 1;
    if (o->scale_body) {
        size = c->rows ? c->size : body_size(b, map, NULL);
        if (!(size > 0)) {
            matrix_free(&pos);
            return diag_set(d, 0, "The body size (legs plus spine, along the bones) of this "
                            "skeleton is 0, so --scale body cannot divide by it.");
        }
    }
    int mapped = bvhpos_needs_map(o);
    struct body_ref r = { 0, 0, 0, 0, 0, 0 };
    if (mapped && o->all_joints)
        r = (struct body_ref){ map[CANON_HIPS], map[CANON_LHIP], map[CANON_RHIP],
                               map[CANON_LANKLE], map[CANON_RANKLE], map[CANON_HEAD] };
    else if (mapped)
        r = (struct body_ref){ CANON_HIPS, CANON_LHIP, CANON_RHIP,
                               CANON_LANKLE, CANON_RANKLE, CANON_HEAD };
    int up = o->up != BODY_UP_DETECT ? o->up
        : mapped ? body_detect_up(&pos, &r) : body_detect_up_rest(b);
    body_to_y_up(&pos, up);
    if (o->fps > 0) {
        struct matrix rs;
        int rc = resample_linear(&pos, b->frame_time, o->fps, &rs, d);
        matrix_free(&pos);
        if (rc < 0)
            return -1;
        pos = rs;
    }
    if (o->frame == BVHPOS_BODY)
        body_frame(&pos, &r);
    if (o->scale_body)
        body_scale(&pos, size);
    if (o->bones) {
        int rc = bonedir_features(&pos, o->local, out, d);
        matrix_free(&pos);
        return rc;
    }
    *out = pos;
    return 0;
}

/* The whole computation, reading the frames from in as they come. */
int bvhpos_read(struct input *in, struct bvh *b, const struct bvhpos_opts *o,
                skel_map map, unsigned *missing, struct matrix *out, struct diag *d)
{
    struct collector c;
    struct bvh_column *cols;
    size_t ncols;
    out->rows = out->cols = 0;
    out->data = NULL;
    if (prepare(b, o, map, missing, &c, d) < 0)
        return -1;
    int rc = bvh_all_columns(b, &cols, &ncols, d);
    if (rc == 0) {
        rc = bvh_read_frames(in, b, cols, ncols, 1, 0, collector_row, &c, d);
        free(cols);
    }
    if (rc == 0)
        rc = finish(b, o, map, &c, out, d);
    collector_free(&c);
    return rc;
}

/* "JOINT.x" ... per output joint. */
int bvhpos_column_names(const struct bvh *b, const struct bvhpos_opts *o,
                        char ***names, size_t *nnames, struct diag *d)
{
    size_t nj = o->bones ? CANON_BONES + (o->local ? BONEDIR_LOCAL_BONES : 0)
                         : o->all_joints ? b->njoints : CANON_JOINTS;
    *nnames = 0;
    if (!(*names = calloc(3 * nj + 1, sizeof **names)))
        return diag_set(d, 0, "Out of memory for %zu column names.", 3 * nj);
    for (size_t c = 0; o->bones && c < 3 * nj; c++) {
        char buf[40];
        bonedir_column_name((int)c, buf, sizeof buf);
        if (!((*names)[c] = strdup(buf))) {
            bvh_free_names(*names, *nnames);
            return diag_set(d, 0, "Out of memory for %zu column names.", 3 * nj);
        }
        *nnames = c + 1;
    }
    for (size_t j = 0; !o->bones && j < nj; j++) {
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
