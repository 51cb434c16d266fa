/* anim.h - one animation of a 3D asset (FBX, glTF, Collada and the other
 * formats libassimp reads) as a BVH skeleton and motion, for anim2bvh.
 *
 * The skeleton is made of the scene nodes the animation moves or that are
 * bones of a mesh, with their ancestors up to the deepest node above all of
 * them (the armature root, which becomes the BVH ROOT; the transforms of
 * the nodes above it are folded into the root's channels).  Offsets are
 * the nodes' rest translations; every joint has the rotation channels
 * Zrotation Yrotation Xrotation (R = Rz Ry Rx, degrees), converted from the
 * keyframe quaternions; the root, and any joint whose translation moves,
 * has Xposition Yposition Zposition first (the joint's translation itself:
 * position channels replace the OFFSET, as assimp's BVH reader and
 * Blender's have it).  A leaf node that is not animated becomes the End
 * Site of its parent when it is the only child there.
 *
 * Frames: the key times of all channels, when they lie on one uniform
 * grid, are the frames (keys kept exactly; a channel without a key at a
 * frame is interpolated between its own keys); otherwise, or with an
 * explicit rate, frames are sampled at that rate from the first key:
 * rotations by spherical linear interpolation (slerp, the shorter way),
 * translations and scales linearly, constant before the first key and
 * after the last.
 *
 * Nothing here prints or exits: errors fill a struct diag.
 */
#ifndef MOCAPIDX_ANIM_H
#define MOCAPIDX_ANIM_H

#include <stddef.h>
#include <stdio.h>
#include "diag.h"

#define ANIM_MAX_FRAMES 10000000UL      /* frames one conversion may write */
#define ANIM_MAX_JOINTS 10000UL         /* joints of one skeleton */
#define ANIM_MAX_INPUT ((size_t)1 << 30) /* bytes read from standard input or gzip */
#define ANIM_MAX_FPS 1000.0             /* a key grid finer than this is not a frame rate */
#define ANIM_DEFAULT_FPS 30.0           /* rate for keys on no uniform grid */

/* Warnings a conversion may raise (bits of anim_bvh.warnings). */
#define ANIM_WARN_SCALE_ANIMATED 1u     /* a scale changes during the take */
#define ANIM_WARN_SCALE_NONUNIFORM 2u   /* a scale differs between axes */
#define ANIM_WARN_UNKNOWN_NODE 4u       /* a channel names no node of the scene */

/* An imported file (the assimp scene, kept opaque). */
struct anim_file {
    const void *scene;                  /* const struct aiScene * */
};

/* What anim_describe tells about one animation. */
struct anim_info {
    const char *name;                   /* the file's name for it, may be "" */
    double seconds;                     /* its duration as the file gives it */
    size_t channels;                    /* node channels */
    size_t frames;                      /* frames anim2bvh writes by default */
    double fps;                         /* their rate */
    int on_grid;                        /* 1: keys kept exactly, 0: resampled,
                                           -1: no node channels (frames 0) */
};

struct anim_joint {
    char *name;                         /* made safe for BVH, unique */
    long parent;                        /* index, -1 for the root */
    double offset[3];                   /* rest translation (scaled) */
    int position;                       /* 1: has position channels */
    double end[3];                      /* End Site offset of a leaf */
    /* Internal: */
    size_t node;                        /* index in the node table */
    double scale;                       /* cumulative scale of its parent */
};

/* A converted animation: the skeleton and the frame timing.  The frames
 * are computed as anim_write_bvh writes them (memory O(joints)). */
struct anim_bvh {
    struct anim_joint *joints;
    size_t njoints;
    size_t frames;
    double t0, dt;                      /* first frame time and frame time, s */
    int on_grid;                        /* 1: keys kept exactly */
    unsigned warnings;                  /* ANIM_WARN_* bits */
    /* Internal: */
    const void *anim;                   /* const struct aiAnimation * */
    double tick;                        /* seconds per tick */
    void *nodes;                        /* node table */
    size_t nnodes;
    double root_rot[4], root_trans[3], root_scale;   /* folded ancestors */
};

/* Import path (NULL or "-": standard input) with assimp.  Standard input
 * and gzip-compressed files are read into memory and imported from there
 * (the format found from the content), which fails for formats that refer
 * to other files, e.g. a .gltf with an external .bin buffer; a plain path
 * is imported from the file itself, other files beside it. */
int anim_load(struct anim_file *f, const char *path, struct diag *d);

/* Release the scene. */
void anim_close(struct anim_file *f);

/* The number of animations in the file. */
size_t anim_count(const struct anim_file *f);

/* Describe animation i (< anim_count); fps > 0 is an explicit rate. */
int anim_describe(const struct anim_file *f, size_t i, double fps,
                  struct anim_info *info, struct diag *d);

/* Find the animation spec names: an animation's exact name, else a
 * 0-based index.  No such name and no index in range is an error. */
int anim_select(const struct anim_file *f, const char *spec, size_t *index,
                struct diag *d);

/* Build the skeleton and timing of animation index; fps > 0 resamples at
 * that rate, 0 chooses (the key grid or ANIM_DEFAULT_FPS). */
int anim_convert(const struct anim_file *f, size_t index, double fps,
                 struct anim_bvh *b, struct diag *d);

/* Write b as BVH text to fp (numbers with 9 significant digits, which
 * read back every single-precision value exactly).  A write error is an
 * error. */
int anim_write_bvh(FILE *fp, const struct anim_bvh *b, struct diag *d);

/* Release what anim_convert allocated. */
void anim_bvh_free(struct anim_bvh *b);

#endif
