/* animout.c - anim2bvh's frames: the animation's keys interpolated at
 * the frame times, written with the skeleton as BVH text. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <assimp/scene.h>
#include "animint.h"
#include "quat.h"

/* Index of the last key with time <= t + tol (seconds), -1 when none;
 * times are read at stride bytes from base (aiVectorKey or aiQuatKey). */
static long key_find(const char *base, size_t stride, unsigned n, double tick,
                     double t, double tol)
{
    long lo = 0, hi = (long)n - 1, best = -1;
    while (lo <= hi) {
        long mid = lo + (hi - lo) / 2;
        double kt;
        memcpy(&kt, base + (size_t)mid * stride, sizeof kt);
        if (kt * tick <= t + tol)
            best = mid, lo = mid + 1;
        else
            hi = mid - 1;
    }
    return best;
}

/* The interpolation weight of key i+1 between keys i and i+1 at time t,
 * 0 when t is within tol of key i (the key taken exactly). */
static double key_weight(const char *base, size_t stride, long i, double tick,
                         double t, double tol)
{
    double a, b;
    memcpy(&a, base + (size_t)i * stride, sizeof a);
    memcpy(&b, base + (size_t)(i + 1) * stride, sizeof b);
    a *= tick, b *= tick;
    if (t - a <= tol || !(b > a))
        return 0;
    double u = (t - a) / (b - a);
    return u > 1 ? 1 : u;
}

/* The key to start from at time t: the last at or before it (the first
 * when t comes before every key), and in *u the weight of the next key
 * (0 at the last key); for both kinds of channel. */
static long key_at(const char *base, size_t stride, unsigned n, double tick, double t,
                   double tol, double *u)
{
    long i = key_find(base, stride, n, tick, t, tol);
    if (i < 0)
        i = 0;
    *u = (size_t)i + 1 < n ? key_weight(base, stride, i, tick, t, tol) : 0;
    return i;
}

/* A vector channel of n > 0 keys at time t: linear between keys,
 * constant outside. */
static void eval_vec(const struct aiVectorKey *k, unsigned n, double tick, double t,
                     double tol, double v[3])
{
    double u;
    long i = key_at((const char *)k, sizeof *k, n, tick, t, tol, &u);
    const struct aiVector3D *a = &k[i].mValue, *b = u > 0 ? &k[i + 1].mValue : a;
    v[0] = a->x + u * ((double)b->x - a->x);
    v[1] = a->y + u * ((double)b->y - a->y);
    v[2] = a->z + u * ((double)b->z - a->z);
}

/* A rotation channel of n > 0 keys at time t: slerp between keys (the
 * shorter way), constant outside. */
static void eval_quat(const struct aiQuatKey *k, unsigned n, double tick, double t,
                      double tol, double q[4])
{
    double u;
    long i = key_at((const char *)k, sizeof *k, n, tick, t, tol, &u);
    const struct aiQuaternion *a = &k[i].mValue;
    q[0] = a->w; q[1] = a->x; q[2] = a->y; q[3] = a->z;
    if (u <= 0)
        return;
    const struct aiQuaternion *bq = &k[i + 1].mValue;
    double qa[4] = {q[0], q[1], q[2], q[3]}, qb[4] = {bq->w, bq->x, bq->y, bq->z};
    quat_slerp(qa, qb, u, q);
}

/* A node's translation, rotation and scale at time t (seconds): the
 * node's own, each replaced by its channel's keys where it has any. */
void anim_eval_node(const struct node *nd, double tick, double t, double tol,
                      double tr[3], double q[4], double s[3])
{
    const struct aiNodeAnim *c = nd->ch;
    if (tr) memcpy(tr, nd->t, sizeof nd->t);
    if (q) memcpy(q, nd->q, sizeof nd->q);
    if (s) memcpy(s, nd->s, sizeof nd->s);
    if (!c)
        return;
    if (tr && c->mNumPositionKeys)
        eval_vec(c->mPositionKeys, c->mNumPositionKeys, tick, t, tol, tr);
    if (q && c->mNumRotationKeys)
        eval_quat(c->mRotationKeys, c->mNumRotationKeys, tick, t, tol, q);
    if (s && c->mNumScalingKeys)
        eval_vec(c->mScalingKeys, c->mNumScalingKeys, tick, t, tol, s);
}

/* Print n tabs. */
static void indent(FILE *fp, size_t n)
{
    while (n-- > 0)
        putc('\t', fp);
}

/* Print one number of the text, " %.9g" (a negative zero as 0). */
static void number(FILE *fp, double x, int first)
{
    fprintf(fp, first ? "%.9g" : " %.9g", x == 0 ? 0.0 : x);
}

/* Close joint j (at depth dep): its End Site when it is a leaf, then "}". */
static void close_joint(FILE *fp, const struct anim_bvh *b, size_t j, size_t dep, const char *leaf)
{
    if (leaf[j]) {
        indent(fp, dep + 1);
        fputs("End Site\n", fp);
        indent(fp, dep + 1);
        fputs("{\n", fp);
        indent(fp, dep + 2);
        fputs("OFFSET ", fp);
        for (int k = 0; k < 3; k++)
            number(fp, b->joints[j].end[k], k == 0);
        putc('\n', fp);
        indent(fp, dep + 1);
        fputs("}\n", fp);
    }
    indent(fp, dep);
    fputs("}\n", fp);
}

/* The HIERARCHY section, written without recursion. */
static int write_hierarchy(FILE *fp, const struct anim_bvh *b, struct diag *d)
{
    size_t *stack = malloc(b->njoints * sizeof *stack), sp = 0;
    char *leaf = malloc(b->njoints);
    if (!stack || !leaf) {
        free(stack);
        free(leaf);
        return diag_set(d, 0, "Out of memory.");
    }
    memset(leaf, 1, b->njoints);
    for (size_t j = 0; j < b->njoints; j++)
        if (b->joints[j].parent >= 0)
            leaf[b->joints[j].parent] = 0;
    fputs("HIERARCHY\n", fp);
    for (size_t j = 0; j < b->njoints; j++) {
        const struct anim_joint *jt = &b->joints[j];
        while (sp > 0 && (long)stack[sp - 1] != jt->parent) {
            sp--;
            close_joint(fp, b, stack[sp], sp, leaf);
        }
        indent(fp, sp);
        fprintf(fp, "%s %s\n", jt->parent < 0 ? "ROOT" : "JOINT", jt->name);
        indent(fp, sp);
        fputs("{\n", fp);
        indent(fp, sp + 1);
        fputs("OFFSET ", fp);
        for (int k = 0; k < 3; k++)
            number(fp, jt->offset[k], k == 0);
        putc('\n', fp);
        indent(fp, sp + 1);
        fputs(jt->position ? "CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n"
                           : "CHANNELS 3 Zrotation Yrotation Xrotation\n", fp);
        stack[sp++] = j;
    }
    while (sp > 0) {
        sp--;
        close_joint(fp, b, stack[sp], sp, leaf);
    }
    free(stack);
    free(leaf);
    return 0;
}

/* Write b as BVH text. */
int anim_write_bvh(FILE *fp, const struct anim_bvh *b, struct diag *d)
{
    const struct node *v = b->nodes;
    double tol = 0.01 * b->dt;
    if (write_hierarchy(fp, b, d) < 0)
        return -1;
    /* Times on the keys' grid have single-precision noise beyond 7 digits. */
    fprintf(fp, b->on_grid ? "MOTION\nFrames: %zu\nFrame Time: %.7g\n"
                           : "MOTION\nFrames: %zu\nFrame Time: %.9g\n", b->frames, b->dt);
    for (size_t k = 0; k < b->frames && !ferror(fp); k++) {
        double t = b->t0 + (double)k * b->dt;
        for (size_t j = 0; j < b->njoints; j++) {
            const struct anim_joint *jt = &b->joints[j];
            double tr[3], q[4], p[3], m[9], e[3];
            anim_eval_node(&v[jt->node], b->tick, t, tol, tr, q, NULL);
            if (jt->parent < 0) {
                double r[4];
                quat_mul(b->root_rot, q, r);
                memcpy(q, r, sizeof q);
                quat_rotate(b->root_rot, tr, p);
                for (int i = 0; i < 3; i++)
                    p[i] = b->root_trans[i] + b->root_scale * p[i];
            } else {
                for (int i = 0; i < 3; i++)
                    p[i] = jt->scale * tr[i];
            }
            for (int i = 0; jt->position && i < 3; i++)
                number(fp, p[i], j == 0 && i == 0);
            quat_to_matrix(q, m);
            euler_zyx_from_matrix(m, e);
            for (int i = 0; i < 3; i++)
                number(fp, e[i], j == 0 && i == 0 && !jt->position);
        }
        putc('\n', fp);
    }
    if (ferror(fp))
        return diag_set(d, 0, "Cannot write the output.");
    return 0;
}

