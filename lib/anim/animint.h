/* animint.h - what the parts of anim2bvh's library code share (anim.c:
 * import and timing, animskel.c: skeleton, animout.c: frames and text). */
#ifndef MOCAPIDX_ANIMINT_H
#define MOCAPIDX_ANIMINT_H

#include <stddef.h>
#include <assimp/scene.h>
#include "anim.h"

/* One scene node, in depth-first (file) order. */
struct node {
    const struct aiNode *n;
    long parent;                /* index, -1 for the scene root */
    size_t depth;
    const struct aiNodeAnim *ch;    /* its channel in the animation, or NULL */
    int marked;                 /* in the skeleton */
    int end;                    /* the End Site of its parent */
    long joint;                 /* index in anim_bvh.joints, or -1 */
    double t[3], q[4], s[3];    /* rest translation, rotation (w x y z), scale */
};


/* Seconds per tick of an animation. */
double anim_tick(const struct aiAnimation *an);

/* The frames of animation an: first time, frame time, count, and whether
 * they are the keys' own grid (see anim.h).  fps > 0 forces that rate. */
int anim_timing(const struct aiAnimation *an, double fps, double *t0, double *dt,
                size_t *frames, int *on_grid, struct diag *d);

/* A node's translation, rotation and scale at time t (seconds; a key
 * within tol of t is taken exactly); NULL outputs are skipped. */
void anim_eval_node(const struct node *nd, double tick, double t, double tol,
                    double tr[3], double q[4], double s[3]);

#endif
