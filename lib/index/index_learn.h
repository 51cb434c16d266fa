/* index_learn.h - idxbuild --learn: learn a similarity from the labels of
 * an index being built (learn.h has the method).  Every entry's zcos
 * embedding (query_embed, with the zcos statistics of all entries) is the
 * input; labels '-' are unlabelled; the model, the statistics and every
 * entry's projection go into the builder's learned record (index.h). */
#ifndef MOCAPIDX_INDEX_LEARN_H
#define MOCAPIDX_INDEX_LEARN_H

#include "diag.h"
#include "index.h"
#include "learn.h"
#include "query.h"

/* Learn from the entries of b (a zcos index); errors: another similarity,
 * no labelled entry, learn_fit's (too few labels with 2 or more entries,
 * ...), out of memory. */
int index_learn(struct index_builder *b, const struct learn_opts *o, struct diag *d);

/* The honest leave-one-out similarities of a learned index ix (idxeval):
 * sim (n x n) as learn_loo_similarity gives them, from the entries'
 * embeddings by s (query_sim_init_learned on ix), the labels (labels[i]
 * of entry i) and the settings the index was learned with. */
int index_learn_loo(const struct index *ix, const struct query_sim *s, const char *const *labels,
                    double *sim, struct diag *d);

#endif
