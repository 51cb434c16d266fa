/* anim.c - anim2bvh's input: a 3D asset imported with libassimp's C API,
 * its animations listed and chosen, and their frame timing (rules in
 * anim.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <assimp/cimport.h>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include "animint.h"
#include "io.h"

/* qsort order of doubles. */
static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Seconds per tick of an animation (assimp's viewer assumes 25 ticks per
 * second when the file gives none). */
double anim_tick(const struct aiAnimation *an)
{
    return an->mTicksPerSecond > 0 && isfinite(an->mTicksPerSecond) ? 1 / an->mTicksPerSecond : 1 / 25.0;
}

/* Append the times (seconds) of n keys at stride bytes from base. */
static void add_times(double *v, size_t *nv, const char *base, size_t stride, unsigned n, double tick)
{
    for (unsigned i = 0; i < n; i++) {
        double t;
        memcpy(&t, base + (size_t)i * stride, sizeof t);
        v[(*nv)++] = t * tick;
    }
}

/* The frames of animation an: first time, frame time, count, and whether
 * they are the keys' own grid (see anim.h).  fps > 0 forces that rate. */
int anim_timing(const struct aiAnimation *an, double fps, double *t0, double *dt,
                  size_t *frames, int *on_grid, struct diag *d)
{
    double tick = anim_tick(an);
    size_t total = 0, nv = 0;
    for (unsigned c = 0; c < an->mNumChannels; c++) {
        const struct aiNodeAnim *ch = an->mChannels[c];
        total += (size_t)ch->mNumPositionKeys + ch->mNumRotationKeys + ch->mNumScalingKeys;
    }
    if (total == 0)
        return diag_set(d, 0, "The animation has no keys.");
    double *v = malloc(total * sizeof *v);
    if (!v)
        return diag_set(d, 0, "Out of memory for %zu key times.", total);
    for (unsigned c = 0; c < an->mNumChannels; c++) {
        const struct aiNodeAnim *ch = an->mChannels[c];
        add_times(v, &nv, (const char *)ch->mPositionKeys, sizeof *ch->mPositionKeys, ch->mNumPositionKeys, tick);
        add_times(v, &nv, (const char *)ch->mRotationKeys, sizeof *ch->mRotationKeys, ch->mNumRotationKeys, tick);
        add_times(v, &nv, (const char *)ch->mScalingKeys, sizeof *ch->mScalingKeys, ch->mNumScalingKeys, tick);
    }
    for (size_t i = 0; i < nv; i++)
        if (!isfinite(v[i])) {
            free(v);
            return diag_set(d, 0, "A key time of the animation is not a finite number.");
        }
    qsort(v, nv, sizeof *v, cmp_double);
    /* Distinct times: keys closer than a microsecond are one time. */
    size_t nu = 1;
    for (size_t i = 1; i < nv; i++)
        if (v[i] - v[nu - 1] > 1e-6 + 1e-7 * fabs(v[i]))
            v[nu++] = v[i];
    double span = v[nu - 1] - v[0], rate = fps;
    *t0 = v[0];
    *on_grid = 0;
    if (rate <= 0 && nu == 1) {
        *on_grid = 1;
        rate = ANIM_DEFAULT_FPS;
    } else if (rate <= 0) {
        double g = span;
        for (size_t i = 1; i < nu; i++)
            g = fmin(g, v[i] - v[i - 1]);
        if (g >= 1 / ANIM_MAX_FPS * (1 - 1e-6)) {
            double k = nearbyint(span / g);
            g = span / k;
            *on_grid = 1;
            for (size_t i = 1; i < nu && *on_grid; i++) {
                double x = (v[i] - v[0]) / g;
                *on_grid = fabs(x - nearbyint(x)) <= 0.01;
            }
            if (*on_grid && k + 1 <= (double)ANIM_MAX_FRAMES) {
                free(v);
                *dt = g;
                *frames = (size_t)k + 1;
                return 0;
            }
            *on_grid = 0;
        }
        rate = ANIM_DEFAULT_FPS;
    }
    free(v);
    *dt = 1 / rate;
    double n = floor(span * rate + 0.01) + 1;
    if (n > (double)ANIM_MAX_FRAMES)
        return diag_set(d, 0, "The animation lasts %g s, which at %g frames per second "
                        "is more than %lu frames.", span, rate, ANIM_MAX_FRAMES);
    *frames = (size_t)n;
    return 0;
}

/* Read all of in into *buf (allocated), at most ANIM_MAX_INPUT bytes. */
static int slurp(struct input *in, char **buf, size_t *len, struct diag *d)
{
    size_t cap = 1 << 16, n = 0;
    char *b = malloc(cap);
    if (!b)
        return diag_set(d, 0, "Out of memory.");
    for (;;) {
        if (n == cap) {
            if (cap >= ANIM_MAX_INPUT) {
                free(b);
                return diag_set(d, 0, "The input is larger than %zu MiB, the most read into "
                                "memory; give it as an uncompressed file.", ANIM_MAX_INPUT >> 20);
            }
            char *nb = realloc(b, cap * 2);
            if (!nb) {
                free(b);
                return diag_set(d, 0, "Out of memory for %zu bytes of input.", cap * 2);
            }
            b = nb, cap *= 2;
        }
        ssize_t r = input_read(in, b + n, cap - n, d);
        if (r < 0) {
            free(b);
            return -1;
        }
        n += (size_t)r;
        if (r == 0 || n < cap) {
            int e = input_at_eof(in, d);
            if (e < 0) {
                free(b);
                return -1;
            }
            if (e == 1)
                break;
        }
    }
    *buf = b, *len = n;
    return 0;
}

/* Import path with assimp (see anim.h). */
int anim_load(struct anim_file *f, const char *path, struct diag *d)
{
    struct input in;
    int from_memory = !path || strcmp(path, "-") == 0;
    f->scene = NULL;
    if (input_open(&in, path, d) < 0)
        return -1;
    if (!from_memory) {
        FILE *fp = fopen(path, "rb");
        unsigned char m[2];
        from_memory = fp && fread(m, 1, 2, fp) == 2 && m[0] == 0x1f && m[1] == 0x8b;
        if (fp)
            fclose(fp);
    }
    char *buf = NULL;
    size_t len = 0;
    if (from_memory && slurp(&in, &buf, &len, d) < 0) {
        input_close(&in);
        return -1;
    }
    input_close(&in);
    if (from_memory && len == 0) {
        free(buf);
        return diag_set(d, 0, "The input is empty.");
    }
    struct aiPropertyStore *props = aiCreatePropertyStore();
    /* One node per FBX bone, not a chain of pivot helper nodes. */
    aiSetImportPropertyInteger(props, AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS, 0);
    unsigned flags = aiProcess_ValidateDataStructure;
    const struct aiScene *s;
    if (from_memory)    /* glTF binary is not recognised without its extension */
        s = aiImportFileFromMemoryWithProperties(buf, (unsigned)len, flags,
                len >= 4 && memcmp(buf, "glTF", 4) == 0 ? "glb" : "", props);
    else
        s = aiImportFileExWithProperties(path, flags, NULL, props);
    aiReleasePropertyStore(props);
    free(buf);
    if (!s || !s->mRootNode) {
        char msg[320];
        const char *e = aiGetErrorString();
        size_t n = 0;
        for (; e && e[n] && n < sizeof msg - 2; n++)
            msg[n] = (unsigned char)e[n] < 0x20 ? ' ' : e[n];
        while (n > 0 && (msg[n - 1] == ' ' || msg[n - 1] == '.'))
            n--;
        msg[n] = '\0';
        if (s)
            aiReleaseImport(s);
        return diag_set(d, 0, "assimp cannot read the file: %s.%s", n ? msg : "unknown error",
                        from_memory ? " (Read from memory: a format that refers to other "
                                      "files needs a path.)" : "");
    }
    f->scene = s;
    return 0;
}

/* Release the scene. */
void anim_close(struct anim_file *f)
{
    if (f->scene)
        aiReleaseImport(f->scene);
    f->scene = NULL;
}

/* The number of animations in the file. */
size_t anim_count(const struct anim_file *f)
{
    const struct aiScene *s = f->scene;
    return s ? s->mNumAnimations : 0;
}

/* Describe animation i. */
int anim_describe(const struct anim_file *f, size_t i, double fps,
                  struct anim_info *info, struct diag *d)
{
    const struct aiAnimation *an = ((const struct aiScene *)f->scene)->mAnimations[i];
    double t0, dt;
    info->name = an->mName.data;
    info->seconds = an->mDuration * anim_tick(an);
    info->channels = an->mNumChannels;
    if (an->mNumChannels == 0) {        /* mesh or morph channels only */
        info->frames = 0, info->fps = 0, info->on_grid = -1;
        return 0;
    }
    if (anim_timing(an, fps, &t0, &dt, &info->frames, &info->on_grid, d) < 0)
        return -1;
    info->fps = 1 / dt;
    return 0;
}

/* Find an animation by exact name, else by 0-based index. */
int anim_select(const struct anim_file *f, const char *spec, size_t *index, struct diag *d)
{
    const struct aiScene *s = f->scene;
    size_t n = anim_count(f);
    char q[DIAG_QUOTE_MAX];
    if (n == 0)
        return diag_set(d, 0, "The file holds no animation (%u mesh%s, no motion to convert).",
                        s->mNumMeshes, s->mNumMeshes == 1 ? "" : "es");
    if (!spec) {
        *index = 0;
        return 0;
    }
    for (size_t i = 0; i < n; i++)
        if (strcmp(s->mAnimations[i]->mName.data, spec) == 0) {
            *index = i;
            return 0;
        }
    size_t len = strlen(spec), k = 0;
    if (len > 0 && strspn(spec, "0123456789") == len) {
        for (size_t i = 0; i < len && k <= n; i++)
            k = k * 10 + (size_t)(spec[i] - '0');
        if (k < n) {
            *index = k;
            return 0;
        }
        return diag_set(d, 0, "Animation index %s is out of range: the file holds %zu "
                        "animation%s (index 0 to %zu).", diag_quote(q, spec, len), n,
                        n == 1 ? "" : "s", n - 1);
    }
    return diag_set(d, 0, "No animation is named %s, and it is not an index "
                    "(--list shows the file's %zu animation%s).", diag_quote(q, spec, len),
                    n, n == 1 ? "" : "s");
}

