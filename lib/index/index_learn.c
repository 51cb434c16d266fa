/* index_learn.c - idxbuild --learn: the entries' zcos embeddings, a
 * projection learned from their labels (learn.h), every entry projected,
 * recorded in the builder (index.h, struct index_learned). */
#include <stdlib.h>
#include <string.h>
#include "index_learn.h"
#include "query.h"
#include "strmap.h"

/* Class ids of n labels for the fit: distinct labels numbered in order of
 * first appearance, -1 for '-'; *labelled counts the others. */
static int index_label_ids(const char *const *labels, uint64_t n, int32_t *cls,
                           uint64_t *labelled, struct diag *d)
{
    struct strmap ids = {0, 0, NULL, NULL};
    uint64_t next = 0, id;
    *labelled = 0;
    for (uint64_t i = 0; i < n; i++) {
        if (strcmp(labels[i], "-") == 0) {
            cls[i] = -1;
            continue;
        }
        if (!strmap_get(&ids, labels[i], &id)) {
            id = next++;
            if (strmap_put(&ids, labels[i], id) < 0) {
                strmap_free(&ids);
                return diag_set(d, 0, "Out of memory.");
            }
        }
        cls[i] = (int32_t)id;
        (*labelled)++;
    }
    strmap_free(&ids);
    return 0;
}

/* learn_fit's first check, with the labels named: at least 2 labels of 2
 * or more entries (ids from index_label_ids). */
static int few_labels(const char *const *labels, const int32_t *cls, uint64_t n, struct diag *d)
{
    uint64_t *count = calloc(n, sizeof *count), big = 0, single = 0, none = 0, which = 0;
    if (!count)
        return diag_set(d, 0, "Out of memory.");
    for (uint64_t i = 0; i < n; i++)
        if (cls[i] >= 0)
            count[cls[i]]++;
        else
            none++;
    for (uint64_t c = 0; c < n; c++) {
        single += count[c] == 1;
        if (count[c] >= 2 && big++ == 0)
            which = c;
    }
    uint64_t members = count[which];
    free(count);
    if (big >= 2)
        return 0;
    const char *name = "";
    for (uint64_t i = 0; i < n && big; i++)
        if (cls[i] == (int32_t)which) {
            name = labels[i];
            break;
        }
    char one[128] = "none";
    if (big)
        snprintf(one, sizeof one, "1 (%.80s: %llu entries)", name, (unsigned long long)members);
    return diag_set(d, 0, "Learning needs at least 2 labels with 2 or more entries each; the index "
                    "has %s, %llu label%s with one entry and %llu unlabelled entr%s.", one,
                    (unsigned long long)single, single == 1 ? "" : "s", (unsigned long long)none,
                    none == 1 ? "y" : "ies");
}

/* The learned record's settings as learn_fit takes them. */
static struct learn_opts record_opts(const struct index_learned *l)
{
    struct learn_opts o;
    learn_defaults(&o);
    if (l->pca_dims)
        o.pca_dims = l->pca_dims;
    if (l->shrink > 0)
        o.shrink = l->shrink;
    o.axes = l->axes;
    return o;
}

/* The honest leave-one-out similarities of a learned index (index_learn.h). */
int index_learn_loo(const struct index *ix, const struct query_sim *s, const char *const *labels,
                    double *sim, struct diag *d)
{
    uint64_t n = ix->count, labelled;
    size_t dim = s->rows.values;
    int rc = -1;
    int32_t *cls = malloc(n * sizeof *cls);
    double *x = malloc(n * dim * sizeof *x);
    if (!cls || !x) {
        diag_set(d, 0, "Out of memory for the embeddings of %llu entries.", (unsigned long long)n);
        goto done;
    }
    if (index_label_ids(labels, n, cls, &labelled, d) < 0)
        goto done;
    for (uint64_t i = 0; i < n; i++)
        query_embed(s, ix->vectors + i * dim, x + i * dim);
    struct learn_opts o = record_opts(&ix->learn);
    rc = learn_loo_similarity(x, n, dim, cls, &o, sim, d);
done:
    free(cls);
    free(x);
    return rc;
}

/* Learn the similarity of b's entries from their labels (index_learn.h). */
int index_learn(struct index_builder *b, const struct learn_opts *o, struct diag *d)
{
    struct index ix;
    struct query_sim s;
    struct learn_model m;
    int rc = -1;
    index_builder_view(b, &ix);
    if (ix.sim != INDEX_SIM_ZCOS)
        return diag_set(d, 0, "--learn learns from zcos's embedding of summary rows, but the index "
                        "records %s; build it with -s zcos (or --blocks).", index_sim_name(ix.sim));
    uint64_t n = ix.count, labelled;
    size_t dim = 0;
    memset(&m, 0, sizeof m);
    int32_t *cls = malloc(n * sizeof *cls);
    const char **labels = malloc(n * sizeof *labels);
    uint64_t *first = NULL;
    double *x = NULL, *y = NULL;
    if (query_sim_init(&s, &ix, INDEX_SIM_ZCOS, d) < 0)
        goto fail;
    if (!cls || !labels) {
        diag_set(d, 0, "Out of memory.");
        goto fail;
    }
    dim = s.rows.values;
    for (uint64_t i = 0; i < n; i++)
        labels[i] = index_builder_label(b, i);
    if (index_label_ids(labels, n, cls, &labelled, d) < 0)
        goto fail;
    if (labelled == 0) {
        diag_set(d, 0, "--learn learns from the entries' labels, but all %llu entries are "
                 "unlabelled ('-'), as the windows of long takes are; label them (-l, -f) or "
                 "leave --learn out.", (unsigned long long)n);
        goto fail;
    }
    if (few_labels(labels, cls, n, d) < 0)
        goto fail;
    x = malloc(n * dim * sizeof *x);
    if (!x) {
        diag_set(d, 0, "Out of memory for the embeddings of %llu entries.", (unsigned long long)n);
        goto fail;
    }
    for (uint64_t i = 0; i < n; i++)
        query_embed(&s, ix.vectors + i * dim, x + i * dim);
    if (learn_fit(x, n, dim, cls, o, &m, d) < 0)
        goto fail;
    y = malloc(n * m.out_dim * sizeof *y);
    first = malloc(m.classes * sizeof *first);
    if (!y || !first) {
        diag_set(d, 0, "Out of memory for the projections of %llu entries.", (unsigned long long)n);
        goto fail;
    }
    for (uint64_t i = 0; i < n; i++)
        learn_project(&m, x + i * dim, y + i * m.out_dim);
    /* An entry of each class, for its label: the first (class ids ascend). */
    for (uint32_t c = 0; c < m.classes; c++)
        for (uint64_t i = 0; i < n; i++)
            if (cls[i] == m.class_id[c]) {
                first[c] = i;
                break;
            }
    struct index_learned l = {
        .in_dim = (uint32_t)dim, .out_dim = m.out_dim, .classes = m.classes,
        .pca_dims = o->pca_dims, .axes = o->axes, .shrink = o->shrink,
        .outlier_limit = m.outlier_limit, .zcenter = s.center, .zinv = s.inv_scale,
        .center = m.center, .proj = m.proj, .class_centre = m.class_centre,
        .class_entry = first, .projected = y,
    };
    rc = index_builder_set_learned(b, &l, d);
fail:
    query_sim_free(&s);
    learn_free(&m);
    free(cls);
    free(labels);
    free(first);
    free(x);
    free(y);
    return rc;
}
