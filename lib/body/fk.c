/* fk.c - forward kinematics over a parsed BVH skeleton (see fk.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "fk.h"

#define DEG ((double)3.14159265358979323846 / 180.0)

/* Sort joint jt's channels once, for fk_frame: the rotation channels'
 * axes and columns in file order, the position channels' axes and
 * columns. */
static void plan_joint(const struct bvh_joint *jt, struct fk_plan *p)
{
    p->nrot = p->npos = p->inner = 0;
    for (int k = 0; k < jt->nchannels; k++) {
        size_t col = jt->first_column + (size_t)k;
        if (BVH_IS_ROTATION(jt->channel[k])) {
            p->rot_axis[p->nrot] = (unsigned char)BVH_AXIS(jt->channel[k]);
            p->rot_col[p->nrot++] = col;
        } else {
            p->pos_axis[p->npos] = (unsigned char)BVH_AXIS(jt->channel[k]);
            p->pos_col[p->npos++] = col;
        }
    }
}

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
    f->plan = malloc(n * sizeof *f->plan);
    if (!mark || !f->need || !f->rot || !f->plan) {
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
    for (size_t j = 0; j < b->njoints; j++)
        plan_joint(&b->joints[j], &f->plan[j]);
    for (size_t k = 0; k < f->nneed; k++)
        if (b->joints[f->need[k]].parent >= 0)
            f->plan[b->joints[f->need[k]].parent].inner = 1;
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

/* One entry of T = R E, the sum bvh_euler_matrix's product forms. */
#define FK_MUL(i, k) \
    T[3 * (i) + (k)] = R[3 * (i)] * E[k] + R[3 * (i) + 1] * E[3 + (k)] + R[3 * (i) + 2] * E[6 + (k)]

/* R = R E, E the elementary rotation about axis X by the angle whose cosine
 * and sine are c and s: the product bvh_euler_matrix forms (the same sums
 * in the same order, so the same bits), written out so that with X a
 * constant once inlined the compiler knows E's zeros and ones and makes
 * only the exact simplifications (x * 1 = x; x * 0 stays, for its sign). */
static inline __attribute__((always_inline)) void
rotate_by(double R[9], const int X, double c, double s)
{
    double E[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 }, T[9];
    const int y = (X + 1) % 3, z = (X + 2) % 3;
    E[3 * y + y] = c;
    E[3 * y + z] = -s;
    E[3 * z + y] = s;
    E[3 * z + z] = c;
    FK_MUL(0, 0); FK_MUL(0, 1); FK_MUL(0, 2);
    FK_MUL(1, 0); FK_MUL(1, 1); FK_MUL(1, 2);
    FK_MUL(2, 0); FK_MUL(2, 1); FK_MUL(2, 2);
    memcpy(R, T, sizeof T);
}

/* The local rotation R_j of a joint: its rotation channels in file order,
 * composed left to right from the identity as bvh_euler_matrix does. */
static void local_rotation(const struct fk_plan *p, const double *frame, double R[9])
{
    static const double I[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
    memcpy(R, I, sizeof I);
    for (int k = 0; k < p->nrot; k++) {
        double a = frame[p->rot_col[k]] * DEG, c = 1, s = a;
        if (a != 0) {           /* cos(+-0) = 1 and sin(+-0) = +-0 exactly */
            c = cos(a);
            s = sin(a);
        }
        switch (p->rot_axis[k]) {
        case 0: rotate_by(R, 0, c, s); break;
        case 1: rotate_by(R, 1, c, s); break;
        default: rotate_by(R, 2, c, s); break;
        }
    }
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
        const struct fk_plan *pl = &f->plan[j];
        double t[3] = { jt->offset[0], jt->offset[1], jt->offset[2] }, R[9];
        for (int k = 0; k < pl->npos; k++)
            t[pl->pos_axis[k]] = frame[pl->pos_col[k]];
        const double *P = I, *pp = NULL;
        if (jt->parent >= 0) {
            P = W + 9 * (size_t)jt->parent;
            pp = pos + 3 * (size_t)jt->parent;
        }
        double *p = pos + 3 * j, *Wj = W + 9 * j;
        for (int i = 0; i < 3; i++)
            p[i] = (pp ? pp[i] : 0) + P[3 * i] * t[0] + P[3 * i + 1] * t[1] + P[3 * i + 2] * t[2];
        if (!rot && !pl->inner)
            continue;           /* no computed child needs W_j, nor the caller */
        local_rotation(pl, frame, R);
        for (int i = 0; i < 3; i++)
            for (int k = 0; k < 3; k++)
                Wj[3 * i + k] = P[3 * i] * R[k] + P[3 * i + 1] * R[3 + k] + P[3 * i + 2] * R[6 + k];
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
    free(f->plan);
    f->need = NULL;
    f->rot = NULL;
    f->plan = NULL;
    f->nneed = 0;
}
