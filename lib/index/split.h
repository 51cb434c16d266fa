/* split.h - an index split into shards that rank as the whole does
 * (idxsplit): contiguous runs of entries, each shard recording where its
 * entries start and the whole index's statistics (struct index_shard). */
#ifndef MOCAPIDX_SPLIT_H
#define MOCAPIDX_SPLIT_H

#include <stdint.h>
#include "diag.h"
#include "index.h"
#include "query.h"

/* The whole index's statistics, computed once for every shard. */
struct index_split {
    const struct index *ix;
    uint32_t shards;
    struct query_sim zcos, eros;        /* eros only without blocks */
    int have_eros;
    /* Where the shards start: shard k holds entries cut[k - 1] to
     * cut[k] - 1 (shards + 1 of them, set by the caller after
     * index_split_init); NULL: floor((k - 1) c / N) to floor(k c / N) - 1. */
    const uint64_t *cut;
};

/* Prepare to split ix into shards (2 to ix->count) shards.  Refused: an
 * index that is itself a shard (split the whole index).  Free with
 * index_split_free, also after a failure. */
int index_split_init(struct index_split *sp, const struct index *ix, uint32_t shards,
                     struct diag *d);

/* A builder holding shard k, ready for index_builder_write. */
struct index_builder *index_split_shard(const struct index_split *sp, uint32_t k, struct diag *d);

void index_split_free(struct index_split *sp);

#endif
