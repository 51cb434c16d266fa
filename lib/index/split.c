/* split.c - shards of an index (split.h). */
#include <string.h>
#include "split.h"

/* Prepare the split (split.h). */
int index_split_init(struct index_split *sp, const struct index *ix, uint32_t shards,
                     struct diag *d)
{
    memset(sp, 0, sizeof *sp);
    sp->ix = ix;
    sp->shards = shards;
    if (ix->is_shard)
        return diag_set(d, 0, "The index is shard %u of %u already; split the whole index.",
                        ix->shard.shard, ix->shard.shards);
    if (shards < 2 || shards > ix->count)
        return diag_set(d, 0, "The index has %llu entries, so it splits into 2 to %llu shards, "
                        "not %u.", (unsigned long long)ix->count,
                        (unsigned long long)ix->count, shards);
    /* Every similarity a query may ask for (idxquery --sim) that depends
     * on the whole index: zcos's statistics, eros's weights. */
    if (query_sim_init(&sp->zcos, ix, INDEX_SIM_ZCOS, d) < 0)
        return -1;
    sp->have_eros = ix->layout.nblocks <= 1;
    if (sp->have_eros && query_sim_init(&sp->eros, ix, INDEX_SIM_EROS, d) < 0)
        return -1;
    return 0;
}

/* The entries of shard k (from 1): sp->cut's, or entries floor((k-1) c / N)
 * to floor(k c / N) - 1 of c, in order. */
static void index_split_range(const struct index_split *sp, uint32_t k, uint64_t *first,
                              uint64_t *n)
{
    uint64_t c = sp->ix->count;
    *first = sp->cut ? sp->cut[k - 1] : (k - 1) * c / sp->shards;
    *n = (sp->cut ? sp->cut[k] : k * c / sp->shards) - *first;
}

/* The learned record of a shard of entries first .. first + n - 1: the
 * whole index's model unchanged (so that a query projects as in the whole
 * index) and those entries' projections; class_entry keeps the whole
 * index's numbers (idxquery names a class's label only in the shard that
 * holds its entry). */
static int split_learned(struct index_builder *b, const struct index *ix, uint64_t first,
                         struct diag *d)
{
    struct index_learned l = ix->learn;
    l.projected += first * l.out_dim;
    return index_builder_set_learned(b, &l, d);
}

/* Shard k as a builder (split.h). */
struct index_builder *index_split_shard(const struct index_split *sp, uint32_t k, struct diag *d)
{
    const struct index *ix = sp->ix;
    struct index_shard sh = {k, sp->shards, 0, ix->count, sp->zcos.rows.values,
                             sp->have_eros ? sp->eros.k : 0, sp->zcos.center,
                             sp->zcos.inv_scale, sp->eros.weights};
    uint64_t n;
    index_split_range(sp, k, &sh.first, &n);
    struct index_builder *b = index_builder_new();
    if (!b) {
        diag_set(d, 0, "Out of memory.");
        return NULL;
    }
    index_builder_set_sim(b, ix->sim);
    index_builder_set_kind(b, ix->kind);
    if (ix->float32)
        index_builder_set_float32(b);   /* a shard stores what the whole stores */
    /* The pipeline goes with every shard, so that a shard is searched (and
     * the shards merged back) as the whole index. */
    if (index_builder_add_range(b, ix, sh.first, n, d) < 0 ||
        index_builder_set_pipeline(b, ix->pipeline, d) < 0 ||
        (ix->learned && split_learned(b, ix, sh.first, d) < 0) ||
        index_builder_set_shard(b, &sh, d) < 0) {
        index_builder_free(b);
        return NULL;
    }
    return b;
}

void index_split_free(struct index_split *sp)
{
    query_sim_free(&sp->zcos);
    query_sim_free(&sp->eros);
}
