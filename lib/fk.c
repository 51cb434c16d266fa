/* fk.c - forward kinematics over a parsed BVH skeleton (see fk.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "fk.h"

#define DEG ((double)3.14159265358979323846 / 180.0)

/* Prepare the list of joints to compute: the wanted ones and their
 * ancestors, in file order (a parent always precedes its children). */
int fk_init(struct fk *f, const struct bvh *b, const unsigned char *want, struct diag *d)
{
    memset(f, 0, sizeof *f);
    f->b = b;
    f->njoints = b->njoints;
    size_t n = b->njoints ? b->njoints : 1;
    unsigned char *mark = calloc(n, 1);
    f->need = malloc(n * sizeof *f->need);
    f->rot = malloc(n * 9 * sizeof *f->rot);
    if (!mark || !f->need || !f->rot) {
        free(mark);
        fk_free(f);
        return diag_set(d, 0, "Out of memory for the forward kinematics of %zu joints.",
                        b->njoints);
    }
    for (size_t j = b->njoints; j-- > 0;)
        if (!want || want[j] || mark[j]) {
            mark[j] = 1;
            if (b->joints[j].parent >= 0)
                mark[b->joints[j].parent] = 1;
        }
    for (size_t j = 0; j < b->njoints; j++)
        if (mark[j])
            f->need[f->nneed++] = j;
    free(mark);
    return 0;
}

/* The local translation t_j of joint j in this frame: its offset, each
 * position channel's value replacing its axis' component. */
static void local_translation(const struct bvh_joint *jt, const double *frame, double t[3])
{
    t[0] = jt->offset[0];
    t[1] = jt->offset[1];
    t[2] = jt->offset[2];
    for (int k = 0; k < jt->nchannels; k++)
        if (frame && !BVH_IS_ROTATION(jt->channel[k]))
            t[BVH_AXIS(jt->channel[k])] = frame[jt->first_column + k];
}

/* The local rotation R_j of joint j: its rotation channels in file order. */
static void local_rotation(const struct bvh_joint *jt, const double *frame, double R[9])
{
    int ch[BVH_MAX_CHANNELS];
    double a[BVH_MAX_CHANNELS];
    int n = 0;
    for (int k = 0; k < jt->nchannels; k++)
        if (BVH_IS_ROTATION(jt->channel[k])) {
            ch[n] = jt->channel[k];
            a[n++] = frame[jt->first_column + k] * DEG;
        }
    bvh_euler_matrix(ch, a, n, R);
}

/* World positions (and rotations) of the needed joints, parents first. */
void fk_frame(const struct fk *f, const double *frame, double *pos, double *rot)
{
    static const double I[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
    const struct bvh *b = f->b;
    double *W = f->rot;
    for (size_t n = 0; n < f->nneed; n++) {
        size_t j = f->need[n];
        const struct bvh_joint *jt = &b->joints[j];
        double t[3], R[9];
        local_translation(jt, frame, t);
        local_rotation(jt, frame, R);
        const double *P = I, *pp = NULL;
        if (jt->parent >= 0) {
            P = W + 9 * (size_t)jt->parent;
            pp = pos + 3 * (size_t)jt->parent;
        }
        double *p = pos + 3 * j, *Wj = W + 9 * j;
        for (int i = 0; i < 3; i++) {
            p[i] = (pp ? pp[i] : 0) + P[3 * i] * t[0] + P[3 * i + 1] * t[1] + P[3 * i + 2] * t[2];
            for (int k = 0; k < 3; k++)
                Wj[3 * i + k] = P[3 * i] * R[k] + P[3 * i + 1] * R[3 + k] + P[3 * i + 2] * R[6 + k];
        }
        if (rot)
            memcpy(rot + 9 * j, Wj, 9 * sizeof *Wj);
    }
}

/* |t_j| in this frame (frame NULL: the offset alone). */
double fk_link_length(const struct bvh *b, size_t j, const double *frame)
{
    double t[3];
    local_translation(&b->joints[j], frame, t);
    return sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
}

/* Release f's buffers. */
void fk_free(struct fk *f)
{
    free(f->need);
    free(f->rot);
    f->need = NULL;
    f->rot = NULL;
    f->nneed = 0;
}
