/* bodyroot.c - the body root: the first joint whose position channels
 * change during the take (see bodyroot.h), and bvh2ang's columns without
 * its rotation. */
#include <stdlib.h>
#include <string.h>
#include "bodyroot.h"

/* 1 when a non-ROOT joint has a position channel. */
int bvh_body_root_needs_motion(const struct bvh *b)
{
    for (size_t j = 0; j < b->njoints; j++) {
        const struct bvh_joint *jt = &b->joints[j];
        if (jt->parent < 0)
            continue;
        for (int k = 0; k < jt->nchannels; k++)
            if (!BVH_IS_ROTATION(jt->channel[k]))
                return 1;
    }
    return 0;
}

/* 1 when one of joint j's position channels takes two values in motion. */
static int positions_change(const struct bvh_joint *jt, const struct matrix *motion)
{
    for (int k = 0; k < jt->nchannels; k++) {
        if (BVH_IS_ROTATION(jt->channel[k]))
            continue;
        size_t col = jt->first_column + (size_t)k;
        for (size_t i = 1; i < motion->rows; i++)
            if (MATRIX_AT(motion, i, col) != MATRIX_AT(motion, 0, col))
                return 1;
    }
    return 0;
}

/* The first joint whose position channels change, else the first ROOT. */
size_t bvh_body_root(const struct bvh *b, const struct matrix *motion)
{
    if (motion && motion->cols >= b->nchannels)
        for (size_t j = 0; j < b->njoints; j++)
            if (positions_change(&b->joints[j], motion))
                return j;
    return 0;
}

/* Every column of a frame line, in order. */
int bvh_all_columns(const struct bvh *b, struct bvh_column **cols, size_t *ncols,
                    struct diag *d)
{
    *ncols = 0;
    if (!(*cols = malloc((b->nchannels ? b->nchannels : 1) * sizeof **cols)))
        return diag_set(d, 0, "Out of memory for %zu columns.", b->nchannels);
    for (size_t j = 0; j < b->njoints; j++) {
        const struct bvh_joint *jt = &b->joints[j];
        for (int k = 0; k < jt->nchannels; k++) {
            struct bvh_column *c = &(*cols)[(*ncols)++];
            c->source = jt->first_column + (size_t)k;
            c->joint = j;
            c->channel = jt->channel[k];
        }
    }
    return 0;
}

/* The rotation columns without those of the body root, its ancestors and
 * the other ROOTs. */
int bvh_body_root_columns(const struct bvh *b, size_t root,
                          const char *const *exclude, size_t nexclude,
                          struct bvh_column **cols, size_t *ncols, struct diag *d)
{
    if (bvh_rotation_columns(b, 0, exclude, nexclude, cols, ncols, d) < 0)
        return -1;
    unsigned char *drop = calloc(b->njoints ? b->njoints : 1, 1);
    if (!drop) {
        free(*cols);
        return diag_set(d, 0, "Out of memory for %zu joints.", b->njoints);
    }
    for (long j = root < b->njoints ? (long)root : -1; j >= 0; j = b->joints[j].parent)
        drop[j] = 1;
    for (size_t j = 0; j < b->njoints; j++)
        if (b->joints[j].parent < 0)
            drop[j] = 1;
    size_t n = 0;
    for (size_t k = 0; k < *ncols; k++)
        if (!drop[(*cols)[k].joint])
            (*cols)[n++] = (*cols)[k];
    *ncols = n;
    free(drop);
    return 0;
}

/* Replay stored frame lines through a row function. */
int bvh_replay_rows(const struct matrix *motion, const struct bvh_column *cols,
                    size_t ncols, size_t stride, bvh_row_fn *emit, void *ctx,
                    struct diag *d)
{
    double *row = malloc((ncols ? ncols : 1) * sizeof *row);
    if (!row)
        return diag_set(d, 0, "Out of memory for a row of %zu numbers.", ncols);
    int rc = 0;
    for (size_t i = 0; i < motion->rows && rc == 0; i += stride ? stride : 1) {
        for (size_t k = 0; k < ncols; k++)
            row[k] = MATRIX_AT(motion, i, cols[k].source);
        rc = emit(ctx, row, d);
    }
    free(row);
    return rc;
}
