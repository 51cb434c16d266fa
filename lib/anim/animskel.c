/* animskel.c - anim2bvh's skeleton: which scene nodes become BVH joints,
 * their names, offsets, channels and End Sites (rules in anim.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <assimp/scene.h>
#include "animint.h"
#include "bvh.h"
#include "quat.h"

/* assimp's float matrix as doubles. */
static void matrix_of(const struct aiMatrix4x4 *m, double a[16])
{
    const ai_real *p = &m->a1;
    for (int i = 0; i < 16; i++)
        a[i] = p[i];
}

/* The scene's nodes, depth first with children in file order (so a node's
 * first child, when it has one, follows it), each with its rest pose. */
static int node_table(const struct aiScene *s, struct node **out, size_t *nout, struct diag *d)
{
    struct pending { const struct aiNode *n; long parent; } *st;
    size_t cap = 64, n = 0, sp = 0, scap = 64;
    struct node *v = malloc(cap * sizeof *v);
    st = malloc(scap * sizeof *st);
    if (!v || !st)
        goto oom;
    st[sp].n = s->mRootNode, st[sp].parent = -1, sp++;
    while (sp > 0) {
        const struct aiNode *an = st[--sp].n;
        long parent = st[sp].parent;
        if (n == cap) {
            struct node *nv = realloc(v, 2 * cap * sizeof *v);
            if (!nv)
                goto oom;
            v = nv, cap *= 2;
        }
        struct node *nd = &v[n];
        memset(nd, 0, sizeof *nd);
        nd->n = an, nd->parent = parent, nd->joint = -1;
        nd->depth = parent < 0 ? 0 : v[parent].depth + 1;
        double a[16];
        matrix_of(&an->mTransformation, a);
        affine_decompose(a, nd->t, nd->q, nd->s);
        if (sp + an->mNumChildren > scap) {
            size_t nc = sp + an->mNumChildren + scap;
            struct pending *ns = realloc(st, nc * sizeof *st);
            if (!ns)
                goto oom;
            st = ns, scap = nc;
        }
        for (unsigned c = an->mNumChildren; c-- > 0;)
            st[sp].n = an->mChildren[c], st[sp].parent = (long)n, sp++;
        n++;
    }
    free(st);
    *out = v, *nout = n;
    return 0;
oom:
    free(v);
    free(st);
    return diag_set(d, 0, "Out of memory for the scene's %zu nodes.", n);
}

/* The first node named name, or -1. */
static long find_node(const struct node *v, size_t n, const char *name)
{
    for (size_t i = 0; i < n; i++)
        if (strcmp(v[i].n->mName.data, name) == 0)
            return (long)i;
    return -1;
}

/* Length of the UTF-8 sequence at s (n bytes left), 0 when invalid. */
static size_t utf8_len(const unsigned char *s, size_t n)
{
    size_t len = s[0] >= 0xf0 && s[0] <= 0xf4 ? 4 : s[0] >= 0xe0 ? 3 : s[0] >= 0xc2 && s[0] < 0xe0 ? 2 : 0;
    if (len == 0 || len > n)
        return 0;
    for (size_t i = 1; i < len; i++)
        if ((s[i] & 0xc0) != 0x80)
            return 0;
    if ((s[0] == 0xe0 && s[1] < 0xa0) || (s[0] == 0xed && s[1] >= 0xa0) ||
        (s[0] == 0xf0 && s[1] < 0x90) || (s[0] == 0xf4 && s[1] >= 0x90))
        return 0;
    return len;
}

/* A BVH-safe copy of a node name: whitespace, control characters, braces
 * and bytes that are not UTF-8 become '_', the length is cut (at a
 * character) to leave room for a suffix, an empty name becomes "unnamed". */
static char *safe_name(const char *src)
{
    const unsigned char *s = (const unsigned char *)src;
    size_t n = strlen(src), o = 0, max = BVH_MAX_NAME - 12;
    char *out = malloc(max + 1);
    if (!out)
        return NULL;
    for (size_t i = 0; i < n && o < max;) {
        size_t l = s[i] >= 0x80 ? utf8_len(s + i, n - i) : 1;
        if (l > 1 && o + l <= max) {
            memcpy(out + o, s + i, l);
            o += l, i += l;
            continue;
        }
        if (l > 1)
            break;
        out[o++] = s[i] <= 0x20 || s[i] >= 0x7f || s[i] == '{' || s[i] == '}' ? '_' : (char)s[i];
        i++;
    }
    if (o == 0)
        memcpy(out, "unnamed", o = 7);
    out[o] = '\0';
    return out;
}

/* Give joint j a safe name that no earlier joint has ("NAME_2", ...). */
static int name_joint(struct anim_bvh *b, size_t j, const char *src, struct diag *d)
{
    char *base = safe_name(src);
    if (!base)
        return diag_set(d, 0, "Out of memory.");
    char *name = base;
    for (unsigned long k = 2;; k++) {
        size_t i = 0;
        while (i < j && strcmp(b->joints[i].name, name) != 0)
            i++;
        if (i == j)
            break;
        if (name != base)
            free(name);
        name = malloc(strlen(base) + 24);
        if (!name) {
            free(base);
            return diag_set(d, 0, "Out of memory.");
        }
        sprintf(name, "%s_%lu", base, k);
    }
    if (name != base)
        free(base);
    b->joints[j].name = name;
    return 0;
}

/* Release what anim_convert allocated. */
void anim_bvh_free(struct anim_bvh *b)
{
    for (size_t j = 0; j < b->njoints; j++)
        free(b->joints[j].name);
    free(b->joints);
    free(b->nodes);
    memset(b, 0, sizeof *b);
}

/* Mark the skeleton: animated nodes and mesh bones, their ancestors up to
 * the deepest node above them all (returned), End Site nodes. */
static long mark_skeleton(const struct aiScene *s, const struct aiAnimation *an,
                          struct anim_bvh *b, size_t *kids, struct diag *d)
{
    struct node *v = b->nodes;
    size_t n = b->nnodes, matched = 0;
    for (unsigned c = 0; c < an->mNumChannels; c++) {
        long i = find_node(v, n, an->mChannels[c]->mNodeName.data);
        if (i < 0)
            b->warnings |= ANIM_WARN_UNKNOWN_NODE;
        else if (!v[i].ch)
            v[i].ch = an->mChannels[c], v[i].marked = 1, matched++;
    }
    if (matched == 0)
        return diag_set(d, 0, "None of the animation's %u channels names a node of the scene.",
                        an->mNumChannels);
    for (unsigned m = 0; m < s->mNumMeshes; m++)
        for (unsigned k = 0; k < s->mMeshes[m]->mNumBones; k++) {
            long i = find_node(v, n, s->mMeshes[m]->mBones[k]->mName.data);
            if (i >= 0)
                v[i].marked = 1;
        }
    long lca = -1;
    for (size_t i = 0; i < n; i++) {
        if (!v[i].marked)
            continue;
        if (lca < 0) {
            lca = (long)i;
            continue;
        }
        long a = lca, c = (long)i;
        while (v[a].depth > v[c].depth)
            a = v[a].parent;
        while (v[c].depth > v[a].depth)
            c = v[c].parent;
        while (a != c)
            a = v[a].parent, c = v[c].parent;
        lca = a;
    }
    for (size_t i = 0; i < n; i++)
        if (v[i].marked)
            for (long a = (long)i; a != lca;)
                a = v[a].parent, v[a].marked = 1;
    for (size_t i = 0; i < n; i++)
        if (v[i].marked && (long)i != lca)
            kids[v[i].parent]++;
    for (size_t i = 0; i < n; i++)
        if (v[i].marked && (long)i != lca && !v[i].ch && kids[i] == 0 && kids[v[i].parent] == 1)
            v[i].end = 1;
    return lca;
}

/* The transform of the nodes above the skeleton root, folded into the
 * root: b->root_trans, root_rot, root_scale. */
static void fold_ancestors(struct anim_bvh *b, long lca)
{
    const struct node *v = b->nodes;
    double g[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}, m[16], r[16], s[3];
    /* Multiply from the skeleton root's parent up: G = M_top ... M_parent. */
    for (long a = v[lca].parent; a >= 0; a = v[a].parent) {
        matrix_of(&v[a].n->mTransformation, m);
        mat4_mul(m, g, r);
        memcpy(g, r, sizeof g);
    }
    affine_decompose(g, b->root_trans, b->root_rot, s);
    int uniform = 1;
    b->root_scale = scale_uniform(s, &uniform);
    if (!uniform)
        b->warnings |= ANIM_WARN_SCALE_NONUNIFORM;
}

/* Offsets, scales, position channels and End Sites of the joints. */
static void fill_joints(struct anim_bvh *b, const size_t *kids, double *cum)
{
    struct node *v = b->nodes;
    double tol = 0.01 * b->dt, len = 0;
    for (size_t j = 0; j < b->njoints; j++) {
        const double *t = v[b->joints[j].node].t;
        len = fmax(len, sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]));
    }
    double eps = 1e-6 * (len > 0 ? len : 1);
    for (size_t j = 0; j < b->njoints; j++) {
        struct anim_joint *jt = &b->joints[j];
        const struct node *nd = &v[jt->node];
        const struct aiNodeAnim *c = nd->ch;
        double sc[3];
        int uniform = 1;
        jt->scale = jt->parent < 0 ? b->root_scale : cum[jt->parent];
        anim_eval_node(nd, b->tick, b->t0, tol, NULL, NULL, sc);
        cum[j] = jt->scale * scale_uniform(sc, &uniform);
        if (!uniform)
            b->warnings |= ANIM_WARN_SCALE_NONUNIFORM;
        for (unsigned k = 1; c && k < c->mNumScalingKeys; k++) {
            const struct aiVector3D *a = &c->mScalingKeys[0].mValue, *e = &c->mScalingKeys[k].mValue;
            if (fabs(a->x - e->x) + fabs(a->y - e->y) + fabs(a->z - e->z) > 1e-5 * (fabs(a->x) + fabs(a->y) + fabs(a->z)))
                b->warnings |= ANIM_WARN_SCALE_ANIMATED;
        }
        if (jt->parent < 0) {
            quat_rotate(b->root_rot, nd->t, jt->offset);
            for (int i = 0; i < 3; i++)
                jt->offset[i] = b->root_trans[i] + b->root_scale * jt->offset[i];
            jt->position = 1;
        } else {
            for (int i = 0; i < 3; i++)
                jt->offset[i] = jt->scale * nd->t[i];
            for (unsigned k = 0; c && k < c->mNumPositionKeys && !jt->position; k++) {
                const struct aiVector3D *p = &c->mPositionKeys[k].mValue;
                jt->position = fabs(p->x - nd->t[0]) > eps || fabs(p->y - nd->t[1]) > eps ||
                               fabs(p->z - nd->t[2]) > eps;
            }
        }
        /* A leaf's End Site: its End Site node, else its first child node. */
        size_t i = jt->node;
        if (kids[i] == 0 && i + 1 < b->nnodes && v[i + 1].parent == (long)i)
            for (int k = 0; k < 3; k++)
                jt->end[k] = cum[j] * v[i + 1].t[k];
        if (kids[i] == 1)
            for (size_t e = i + 1; e < b->nnodes && v[e].depth > nd->depth; e++)
                if (v[e].end && v[e].parent == (long)i)
                    for (int k = 0; k < 3; k++)
                        jt->end[k] = cum[j] * v[e].t[k];
    }
}

/* Build the skeleton and timing of animation index. */
int anim_convert(const struct anim_file *f, size_t index, double fps,
                 struct anim_bvh *b, struct diag *d)
{
    const struct aiScene *s = f->scene;
    const struct aiAnimation *an = s->mAnimations[index];
    memset(b, 0, sizeof *b);
    b->anim = an;
    b->tick = anim_tick(an);
    if (an->mNumChannels == 0)
        return diag_set(d, 0, "Animation %zu moves no node (it has only %u mesh and %u "
                        "morph target channels), so there is no skeleton to write.", index,
                        an->mNumMeshChannels, an->mNumMorphMeshChannels);
    if (anim_timing(an, fps, &b->t0, &b->dt, &b->frames, &b->on_grid, d) < 0)
        return -1;
    struct node *v = NULL;
    if (node_table(s, &v, &b->nnodes, d) < 0)
        return -1;
    b->nodes = v;
    size_t *kids = calloc(b->nnodes, sizeof *kids);
    double *cum = NULL;
    if (!kids)
        goto oom;
    long lca = mark_skeleton(s, an, b, kids, d);
    if (lca < 0)
        goto fail;
    size_t nj = 0;
    for (size_t i = 0; i < b->nnodes; i++)
        nj += v[i].marked && !v[i].end;
    if (nj > ANIM_MAX_JOINTS) {
        diag_set(d, 0, "The skeleton has %zu joints, more than %lu.", nj, ANIM_MAX_JOINTS);
        goto fail;
    }
    b->joints = calloc(nj, sizeof *b->joints);
    cum = malloc(nj * sizeof *cum);
    if (!b->joints || !cum)
        goto oom;
    for (size_t i = 0; i < b->nnodes; i++) {
        if (!v[i].marked || v[i].end)
            continue;
        struct anim_joint *jt = &b->joints[b->njoints];
        v[i].joint = (long)b->njoints;
        jt->node = i;
        jt->parent = (long)i == lca ? -1 : v[v[i].parent].joint;
        if (name_joint(b, b->njoints, v[i].n->mName.data, d) < 0)
            goto fail;
        b->njoints++;
    }
    fold_ancestors(b, lca);
    fill_joints(b, kids, cum);
    free(kids);
    free(cum);
    return 0;
oom:
    diag_set(d, 0, "Out of memory.");
fail:
    free(kids);
    free(cum);
    anim_bvh_free(b);
    return -1;
}

