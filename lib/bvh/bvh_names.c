/* bvh_names.c - which columns of a BVH file bvh2ang writes, and their
 * names in each rotation representation. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "bvh_lex.h"

/* ------------------------------------------------------------ columns */

/* Choose the rotation columns bvh2ang writes. */
int bvh_rotation_columns(const struct bvh *b, int no_root,
                         const char *const *exclude, size_t nexclude,
                         struct bvh_column **cols, size_t *ncols,
                         struct diag *d)
{
    *cols = NULL;
    *ncols = 0;
    for (size_t k = 0; k < nexclude; k++) {
        size_t i;
        for (i = 0; i < b->njoints; i++)
            if (strcmp(b->joints[i].name, exclude[k]) == 0)
                break;
        if (i == b->njoints) {
            char q[DIAG_QUOTE_MAX];
            return diag_set(d, 0, "No joint is named %s.", diag_quote(q, exclude[k], strlen(exclude[k])));
        }
    }
    struct bvh_column *c = malloc((b->nchannels ? b->nchannels : 1) * sizeof *c);
    if (!c)
        return diag_set(d, 0, "Out of memory for %zu columns.", b->nchannels);
    size_t n = 0;
    for (size_t i = 0; i < b->njoints; i++) {
        const struct bvh_joint *j = &b->joints[i];
        if (no_root && j->parent < 0)
            continue;
        size_t k;
        for (k = 0; k < nexclude; k++)
            if (strcmp(j->name, exclude[k]) == 0)
                break;
        if (k < nexclude)
            continue;
        for (int ch = 0; ch < j->nchannels; ch++)
            if (BVH_IS_ROTATION(j->channel[ch]))
                c[n++] = (struct bvh_column){ j->first_column + (size_t)ch, i, j->channel[ch] };
    }
    *cols = c;
    *ncols = n;
    return 0;
}

/* Free the column names bvh_convert made. */
void bvh_free_names(char **names, size_t n)
{
    if (!names)
        return;
    for (size_t i = 0; i < n; i++)
        free(names[i]);
    free(names);
}

/* Column names for bvh2ang --channels and bvh_convert: JOINT.Xrotation
 * for euler and unwrap, JOINT.ex/ey/ez, JOINT.qw/qx/qy/qz,
 * JOINT.r00/r10/r20/r01/r11/r21. */
int bvh_column_names(const struct bvh *b, const struct bvh_column *cols,
                     size_t ncols, int repr, char ***names, size_t *nnames,
                     struct diag *d)
{
    if (repr < 0 || repr > BVH_REPR_6D)
        return diag_set(d, 0, "Unknown rotation representation %d.", repr);
    static const char *const suffix[5][6] = {
        { 0 }, { 0 }, { "ex", "ey", "ez" }, { "qw", "qx", "qy", "qz" },
        { "r00", "r10", "r20", "r01", "r11", "r21" }
    };
    size_t w = bvh_repr_width(repr), n = 0, cap = ncols * (w ? w : 1);
    char **v = calloc(cap ? cap : 1, sizeof *v);
    if (!v)
        return diag_set(d, 0, "Out of memory for column names.");
    for (size_t i = 0; i < ncols; i++) {
        const char *joint = b->joints[cols[i].joint].name;
        int first = i == 0 || cols[i - 1].joint != cols[i].joint;
        size_t k = w ? (first ? w : 0) : 1;
        for (size_t j = 0; j < k; j++) {
            const char *sfx = w ? suffix[repr][j] : bvh_channel_name(cols[i].channel);
            size_t len = strlen(joint) + strlen(sfx) + 2;
            if (!(v[n] = malloc(len))) {
                bvh_free_names(v, n);
                return diag_set(d, 0, "Out of memory for column names.");
            }
            snprintf(v[n++], len, "%s.%s", joint, sfx);
        }
    }
    *names = v;
    *nnames = n;
    return 0;
}
