/* export.h - an index's entries, and queries, as rows of a space where
 * the plain inner product is the index's own similarity (idxexport): what
 * an inner-product vector engine (FAISS IndexFlatIP, dense vectors with
 * dot_product) ranks exactly as idxquery does.
 *
 *   zcos     row j of a motion standardised by the index's column means
 *            and shrunk deviations (query.h), divided by its standardised
 *            norm (a zero one stays zero) and multiplied by
 *            sqrt(w_j / sum w), w_j its weight (1, or W_b / rows_b with
 *            blocks); the rows concatenated: rows.values values.  Then
 *            e(q) . e(v) = sum_j w_j cos_j / sum w = zcos(q, v).
 *   learned  the zcos embedding projected by the stored projection and
 *            divided by its norm: out_dim values, e(q) . e(v) the cosine
 *            the learned similarity ranks by.
 *
 * first, kwas and eros are refused: each adds absolute values of cosines
 * (|cos|, a principal axis's sign being arbitrary), which no inner
 * product of fixed vectors equals; kwas also weighs each pair by both
 * motions' shares.
 */
#ifndef MOCAPIDX_EXPORT_H
#define MOCAPIDX_EXPORT_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include "diag.h"
#include "index.h"
#include "query.h"

struct export_space {
    const struct index *ix;
    struct query_sim qs;        /* zcos, or the learned similarity */
    int learned;                /* 1: the learned similarity's space */
    uint32_t dim;               /* values per exported row */
    double *scratch;            /* rows.values doubles */
};

/* Prepare the space of ix under sim (-1: the one idxquery ranks by with
 * no --sim: the learned similarity when ix has one, else the recorded
 * one).  A similarity that is no inner product is refused with d saying
 * why.  Free with export_free (also after a failure). */
int export_init(struct export_space *x, const struct index *ix, int sim, struct diag *d);

/* Entry i's row (x->dim floats). */
void export_entry(const struct export_space *x, uint64_t i, float *row);

/* A query's row: q as query_list_read (or _blocks) made it for ix. */
void export_query(const struct export_space *x, const struct query *q, float *row);

void export_free(struct export_space *x);

/* 0 when s is valid UTF-8, which JSON text must be; else -1 with d set
 * naming it as what ("name", "label") and the first bad byte. */
int export_check_utf8(const char *s, const char *what, struct diag *d);

/* Write s (valid UTF-8) as a JSON string to fp, quotes included: '"', '\\'
 * and control characters escaped. */
void export_json_string(FILE *fp, const char *s);

#endif
