/* skeleton.c - the canonical body, and mapping a BVH skeleton onto it by
 * structure and a few names (see skeleton.h). */
#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "skeleton.h"

const char *const canon_names[CANON_JOINTS] = {
    "hips", "chest", "neck", "head",
    "lshoulder", "lelbow", "lwrist", "rshoulder", "relbow", "rwrist",
    "lhip", "lknee", "lankle", "rhip", "rknee", "rankle",
};

const unsigned char canon_bones[CANON_BONES][2] = {
    {CANON_HIPS, CANON_CHEST}, {CANON_CHEST, CANON_NECK}, {CANON_NECK, CANON_HEAD},
    {CANON_CHEST, CANON_LSHOULDER}, {CANON_LSHOULDER, CANON_LELBOW}, {CANON_LELBOW, CANON_LWRIST},
    {CANON_CHEST, CANON_RSHOULDER}, {CANON_RSHOULDER, CANON_RELBOW}, {CANON_RELBOW, CANON_RWRIST},
    {CANON_HIPS, CANON_LHIP}, {CANON_LHIP, CANON_LKNEE}, {CANON_LKNEE, CANON_LANKLE},
    {CANON_HIPS, CANON_RHIP}, {CANON_RHIP, CANON_RKNEE}, {CANON_RKNEE, CANON_RANKLE},
};

/* Map a canonical name to its index, for --map files and tests. */
int canon_index(const char *name)
{
    for (int c = 0; c < CANON_JOINTS; c++)
        if (strcmp(name, canon_names[c]) == 0)
            return c;
    return -1;
}

/* Forget every entry. */
void skel_map_clear(skel_map map)
{
    for (int c = 0; c < CANON_JOINTS; c++)
        map[c] = -1;
}

/* The index of the joint named exactly name, or -1. */
static long find_joint(const struct bvh *b, const char *name, size_t len)
{
    for (size_t j = 0; j < b->njoints; j++)
        if (strlen(b->joints[j].name) == len && memcmp(b->joints[j].name, name, len) == 0)
            return (long)j;
    return -1;
}

/* One line of a map file into map; seen marks entries this file gave. */
static int map_line(char *s, size_t len, long line, const struct bvh *b, skel_map map,
                    unsigned *seen, struct diag *d)
{
    char q[DIAG_QUOTE_MAX], q2[DIAG_QUOTE_MAX];
    if (len && s[len - 1] == '\r')
        s[--len] = 0;
    if (len == 0 || s[0] == '#')
        return 0;
    char *tab = memchr(s, '\t', len);
    if (!tab)
        return diag_set(d, line, "Expected 'CANONICAL<TAB>JOINT', found %s without a TAB.",
                        diag_quote(q, s, len));
    *tab = 0;
    int c = canon_index(s);
    if (c < 0)
        return diag_set(d, line, "Unknown canonical joint %s (expected one of hips, chest, "
                        "neck, head, lshoulder ... rankle).", diag_quote(q, s, strlen(s)));
    if (*seen & (1u << c))
        return diag_set(d, line, "The canonical joint '%s' is given twice.", canon_names[c]);
    const char *jn = tab + 1;
    size_t jl = len - (size_t)(jn - s);
    long j = find_joint(b, jn, jl);
    if (j < 0)
        return diag_set(d, line, "The skeleton has no joint named %s (for %s).",
                        diag_quote(q2, jn, jl), canon_names[c]);
    *seen |= 1u << c;
    map[c] = j;
    return 0;
}

/* Read a --map file into map. */
int skel_map_read(struct input *in, const struct bvh *b, skel_map map, struct diag *d)
{
    unsigned seen = 0;
    for (;;) {
        char *s;
        size_t len;
        int r = input_getline(in, &s, &len, 4096, d);
        if (r < 0)
            return -1;
        if (r == 0)
            return 0;
        if (map_line(s, len, in->line, b, map, &seen, d) < 0)
            return -1;
    }
}

/* Normalise a joint name for the name rules into out (at most cap-1
 * bytes): the part after the last ':', lower case, without ' ', '_',
 * '-', '.', and without a leading "bip01", "bip001" or "joint". */
static void normalise(const char *name, char *out, size_t cap)
{
    const char *colon = strrchr(name, ':');
    if (colon)
        name = colon + 1;
    size_t n = 0;
    for (; *name && n + 1 < cap; name++) {
        unsigned char ch = (unsigned char)*name;
        if (ch == ' ' || ch == '_' || ch == '-' || ch == '.')
            continue;
        out[n++] = (char)tolower(ch);
    }
    out[n] = 0;
    static const char *const prefixes[] = { "bip001", "bip01", "joint" };
    for (size_t k = 0; k < sizeof prefixes / sizeof *prefixes; k++) {
        size_t pl = strlen(prefixes[k]);
        if (strncmp(out, prefixes[k], pl) == 0 && out[pl]) {
            memmove(out, out + pl, strlen(out + pl) + 1);
            break;
        }
    }
}

/* 1 when the normalised name n is SIDE+word or word+SIDE for side 'l' or
 * 'r' (side 0: the word alone). */
static int name_is(const char *n, int side, const char *word)
{
    if (!side)
        return strcmp(n, word) == 0;
    const char *full = side == 'l' ? "left" : "right";
    const char *forms[2] = { full, side == 'l' ? "l" : "r" };
    size_t wl = strlen(word), nl = strlen(n);
    for (int k = 0; k < 2; k++) {
        size_t sl = strlen(forms[k]);
        if (nl != sl + wl)
            continue;
        if (strncmp(n, forms[k], sl) == 0 && strcmp(n + sl, word) == 0)
            return 1;
        if (strncmp(n, word, wl) == 0 && strcmp(n + wl, forms[k]) == 0)
            return 1;
    }
    return 0;
}

/* The first joint whose name is side+word for the first word of words[]
 * that any joint has, or -1. */
static long by_name(const struct bvh *b, int side, const char *const *words, size_t nwords)
{
    char n[BVH_MAX_NAME + 1];
    for (size_t w = 0; w < nwords; w++)
        for (size_t j = 0; j < b->njoints; j++) {
            normalise(b->joints[j].name, n, sizeof n);
            if (name_is(n, side, words[w]))
                return (long)j;
        }
    return -1;
}

/* 1 for a mid-bone helper joint: "twist" or "roll" in its name. */
static int is_helper(const struct bvh *b, long j)
{
    char n[BVH_MAX_NAME + 1];
    normalise(b->joints[j].name, n, sizeof n);
    return strstr(n, "twist") || strstr(n, "roll");
}

/* 1 when joint j sits at its parent's place in the rest pose and in every
 * frame: a zero offset and no position channel. */
static int zero_link(const struct bvh *b, long j)
{
    const struct bvh_joint *jt = &b->joints[j];
    for (int k = 0; k < jt->nchannels; k++)
        if (!BVH_IS_ROTATION(jt->channel[k]))
            return 0;
    return jt->offset[0] == 0 && jt->offset[1] == 0 && jt->offset[2] == 0;
}

/* The structural parent of joint j: the nearest ancestor at another place
 * that is not a twist/roll helper, or -1. */
static long body_parent(const struct bvh *b, long j)
{
    if (j < 0)
        return -1;
    while (zero_link(b, j) && b->joints[j].parent >= 0)
        j = b->joints[j].parent;
    long p = b->joints[j].parent;
    while (p >= 0 && is_helper(b, p)) {
        long q = b->joints[p].parent;
        if (q < 0)
            break;
        p = q;
    }
    return p;
}

/* The depth of joint j (0 for a ROOT). */
static size_t depth(const struct bvh *b, long j)
{
    size_t n = 0;
    while (b->joints[j].parent >= 0) {
        j = b->joints[j].parent;
        n++;
    }
    return n;
}

/* The nearest common ancestor of joints a and b (a joint counts as its own
 * ancestor), or -1 when they are in different hierarchies. */
static long common_ancestor(const struct bvh *b, long x, long y)
{
    if (x < 0 || y < 0)
        return -1;
    size_t dx = depth(b, x), dy = depth(b, y);
    for (; dx > dy; dx--)
        x = b->joints[x].parent;
    for (; dy > dx; dy--)
        y = b->joints[y].parent;
    while (x != y && x >= 0) {
        x = b->joints[x].parent;
        y = b->joints[y].parent;
    }
    return x;
}

/* Set map[c] to v unless it is already known. */
static void fill(skel_map map, int c, long v)
{
    if (map[c] < 0)
        map[c] = v;
}

/* Apply the name and structure rules to the unknown entries of map. */
int skel_map_rules(const struct bvh *b, skel_map map, unsigned *missing, struct diag *d)
{
    static const char *const head[] = { "head" };
    static const char *const wrist[] = { "wrist", "hand" };
    static const char *const ankle[] = { "ankle", "foot" };
    fill(map, CANON_HEAD, by_name(b, 0, head, 1));
    fill(map, CANON_LWRIST, by_name(b, 'l', wrist, 2));
    fill(map, CANON_RWRIST, by_name(b, 'r', wrist, 2));
    fill(map, CANON_LANKLE, by_name(b, 'l', ankle, 2));
    fill(map, CANON_RANKLE, by_name(b, 'r', ankle, 2));
    /* The chains, each joint from the one below it. */
    static const unsigned char chain[][2] = {
        {CANON_LELBOW, CANON_LWRIST}, {CANON_LSHOULDER, CANON_LELBOW},
        {CANON_RELBOW, CANON_RWRIST}, {CANON_RSHOULDER, CANON_RELBOW},
        {CANON_LKNEE, CANON_LANKLE}, {CANON_LHIP, CANON_LKNEE},
        {CANON_RKNEE, CANON_RANKLE}, {CANON_RHIP, CANON_RKNEE},
        {CANON_NECK, CANON_HEAD},
    };
    for (size_t k = 0; k < sizeof chain / sizeof *chain; k++)
        fill(map, chain[k][0], body_parent(b, map[chain[k][1]]));
    fill(map, CANON_CHEST, common_ancestor(b, common_ancestor(b, map[CANON_LSHOULDER],
                                                             map[CANON_RSHOULDER]),
                                           map[CANON_NECK]));
    long legs = common_ancestor(b, map[CANON_LHIP], map[CANON_RHIP]);
    fill(map, CANON_HIPS, map[CANON_CHEST] < 0 ? legs : common_ancestor(b, legs, map[CANON_CHEST]));
    unsigned miss = 0;
    for (int c = 0; c < CANON_JOINTS; c++)
        if (map[c] < 0)
            miss |= 1u << c;
    if (missing)
        *missing = miss;
    if (!miss)
        return 0;
    char list[200] = "";
    size_t used = 0;
    for (int c = 0; c < CANON_JOINTS; c++)
        if (miss & (1u << c))
            used += (size_t)snprintf(list + used, sizeof list - used, "%s%s",
                                     used ? ", " : "", canon_names[c]);
    return diag_set(d, 0, "The skeleton has no joint for the canonical %s; give them with "
                    "--map FILE.", list);
}

/* Append s to the growing string *buf (length *len, capacity *cap). */
static int append(char **buf, size_t *len, size_t *cap, const char *s)
{
    size_t n = strlen(s);
    if (*len + n + 1 > *cap) {
        size_t ncap = (*len + n + 1) * 2;
        char *nb = realloc(*buf, ncap);
        if (!nb)
            return -1;
        *buf = nb;
        *cap = ncap;
    }
    memcpy(*buf + *len, s, n + 1);
    *len += n;
    return 0;
}

/* The full one-line message for a failed mapping. */
char *skel_missing_message(const struct bvh *b, unsigned missing)
{
    char *buf = NULL, q[DIAG_QUOTE_MAX];
    size_t len = 0, cap = 0;
    int bad = append(&buf, &len, &cap, "No joint of the skeleton maps to the canonical ");
    int first = 1;
    for (int c = 0; c < CANON_JOINTS; c++)
        if (missing & (1u << c)) {
            bad |= append(&buf, &len, &cap, first ? "" : ", ");
            bad |= append(&buf, &len, &cap, canon_names[c]);
            first = 0;
        }
    bad |= append(&buf, &len, &cap, "; its joints are");
    for (size_t j = 0; j < b->njoints; j++) {
        bad |= append(&buf, &len, &cap, j ? ", " : " ");
        bad |= append(&buf, &len, &cap, diag_quote(q, b->joints[j].name, strlen(b->joints[j].name)));
    }
    bad |= append(&buf, &len, &cap, "; give the missing ones with --map FILE "
                  "(lines CANONICAL<TAB>JOINT).");
    if (bad) {
        free(buf);
        return NULL;
    }
    return buf;
}
