/* query.h - similarities between motions and matching against an index.
 *
 * A motion is k unit rows of dimension n: principal axes (largest first)
 * with, optionally, their variance shares, or summary rows of its main
 * surface (pcavec --summary).  Four similarities:
 *
 *   first  |cos(q_1, v_1)|, the first axes only (the paper);
 *   kwas   sum_i w_i |cos(q_i, v_i)|, w_i = (qs_i + vs_i) / 2 where qs, vs
 *          are each motion's shares renormalised to sum 1 over the k axes
 *          (Li and Prabhakaran's k weighted angular similarity);
 *   eros   sum_i w_i |cos(q_i, v_i)|, w = the mean over all index entries
 *          of their renormalised shares (Yang and Shahabi's Eros, whose
 *          weight vector aggregates the eigenvalues of the whole data set);
 *   zcos   (1/k) sum_i cos(z_i(q_i), z_i(v_i)), signed, where
 *          z_i(x)_c = (x_c - m_ic) / s'_ic, m_ic the mean of column c of
 *          row i over all index entries and s'_ic = sqrt(s_ic^2 + (M_i/2)^2)
 *          its population standard deviation s_ic shrunk towards M_i, the
 *          median of s_ic over the columns of row i with s_ic >= 1e-12.
 *          A column the index barely varies in is scaled by half a
 *          typical column's spread instead of by its own, so a vector from
 *          outside the index that differs there cannot swamp the other
 *          columns (idxquery(1), NOTES).  A column with s'_ic < 1e-12 is
 *          left out (z = 0); a zero z vector gives cos 0.  Rows are
 *          summaries, not sign-ambiguous axes, so the sign counts.
 *
 * first, kwas and eros lie in [0, 1], zcos in [-1, 1].  A motion without
 * shares counts as having equal shares 1/k.  A query q matches entry v
 * when 1 - sim <= eps, or, with an angle limit, when acos(sim) in degrees
 * <= the limit.
 */
#ifndef MOCAPIDX_QUERY_H
#define MOCAPIDX_QUERY_H

#include <stddef.h>
#include <stdint.h>
#include "diag.h"
#include "index.h"
#include "io.h"
#include "matrix.h"

/* What a similarity needs to know about the index it compares against. */
struct query_sim {
    enum index_sim sim;
    uint32_t k;                 /* axes compared: 1 for first, else ix->axes */
    uint32_t dim;               /* n */
    uint32_t stride;            /* doubles from one entry to the next: axes * n */
    uint32_t share_stride;      /* shares from one entry to the next: axes */
    const double *entry_shares; /* ix->shares, or NULL when the index has none */
    double weights[INDEX_MAX_AXES]; /* eros: the data set's weights */
    /* zcos: the rows of an entry (ix->rows) and the sum of their weights;
     * blocks is 1 when the index records a layout of several blocks, whose
     * rows lie packed at their offsets whatever stride a caller passes. */
    struct index_rows rows;
    double wsum;
    int blocks;
    /* The learned similarity (query_sim_init_learned), or NULL. */
    const struct index_learned *learn;
    /* zcos only (NULL otherwise): per row and column of an entry, the
     * index's column mean and 1/std (0 for a constant column); per entry
     * and row, the norm of its standardised row; scratch for a query. */
    double *center, *inv_scale;     /* rows.values each */
    const double *znorm;            /* count * rows.n: znorm_buf or the index's stats */
    double *znorm_buf;
    double *scratch;                /* rows.values + rows.n */
};

/* Below this a column deviation counts as zero (a constant column). */
#define ZCOS_MIN_SCALE 1e-12
/* The share of the median deviation added in quadrature (1/2: a column of
 * median spread keeps 89% of its weight, a constant one gets at most twice
 * a typical column's weight instead of 1/s). */
#define ZCOS_SHRINK 0.5

/* The median of the n deviations sd[] that are at least ZCOS_MIN_SCALE
 * (0 when none is): zcos's robust scale of a row, M_i above.  tmp holds n
 * doubles.  Exported for the unit tests. */
double zcos_median_scale(const double *sd, size_t n, double *tmp);

/* Prepare s for comparing motions with the entries of ix under sim (for
 * zcos: one pass over the vector block for the column means, one for the
 * deviations, one for the entries' standardised norms).  Fails only when
 * memory runs out; free with query_sim_free (also after a failure). */
int query_sim_init(struct query_sim *s, const struct index *ix, enum index_sim sim,
                   struct diag *d);

struct query;

/* Prepare s for the learned similarity of ix (ix->learned): a query is
 * standardised by the statistics the model was fitted with (no pass over
 * the entries), embedded (query_embed), projected, and compared by cosine
 * with the entries' stored projections. */
int query_sim_init_learned(struct query_sim *s, const struct index *ix, struct diag *d);

void query_sim_free(struct query_sim *s);

/* The zcos embedding of a motion x (its values packed as an entry's) into
 * e (rows.values doubles): each row standardised by the statistics of s,
 * divided by its standardised norm (0 for a zero one) and multiplied by
 * sqrt(w_j / sum w), so that e(q) . e(v) is zcos(q, v).  s is zcos or
 * learned. */
void query_embed(const struct query_sim *s, const double *x, double *e);

/* With the learned similarity: query q's values (packed as an entry's)
 * embedded and projected, out_dim doubles in s's scratch (valid until the
 * next call); the scan ranks entries by their cosine with it. */
const double *query_learned_project(const struct query_sim *s, const double *q);

/* With the learned similarity: the distance 1 - cos from query q's
 * projection to the nearest class centre into *dist and an entry of that
 * class into *entry; 1 when it exceeds the model's outlier limit (a query
 * unlike every label the index learned from), else 0. */
int query_learned_outlier(const struct query_sim *s, const struct query *q, double *dist,
                          uint64_t *entry);

/* Similarity of two motions given as s->k rows of s->dim doubles each
 * (a_stride, b_stride: doubles between a motion's rows) and their shares
 * (NULL: none).  The rows must be unit vectors; the result is clamped to
 * [0, 1] ([-1, 1] for zcos).  For idxeval's pairwise matrix and for tests;
 * query_scan computes the same numbers. */
double query_similarity(const struct query_sim *s, const double *a, size_t a_stride,
                        const double *as, const double *b, size_t b_stride,
                        const double *bs);

/* One query: axes rows of dim doubles (unit length), shares or NULL. */
struct query {
    const double *axes;
    uint32_t naxes;
    const double *shares;
};

/* How matches are kept. */
struct query_opts {
    int threshold;              /* 1: keep only matches (eps or angle) */
    int by_angle;               /* 1: match on angle_deg, 0: on eps */
    double eps;                 /* match when 1 - sim <= eps */
    double angle_deg;           /* match when acos(sim) in degrees <= this */
    uint64_t top_k;             /* 0: all kept; else the best top_k of them */
};

struct query_match {
    uint64_t entry;             /* index entry number, 0-based */
    double sim;
};

/* Matches of one query, best first (higher sim, then lower entry). */
struct query_result {
    struct query_match *m;
    size_t count, cap;
};

/* Scan every entry of ix once for q and fill r (reused between calls; free
 * with query_result_free).  q must have at least s->k axes.  Fails only
 * when memory runs out. */
int query_scan(const struct query_sim *s, const struct index *ix, const struct query *q,
               const struct query_opts *o, struct query_result *r, struct diag *d);

/* 1 when query_sim_init(ix, sim) computes from the entries' values (zcos
 * without the stats record): an index opened unchecked must then be
 * checked first (index_check_vectors). */
int query_sim_init_reads_vectors(const struct index *ix, enum index_sim sim);

/* query_scan of an index opened with index_open_unchecked, its vectors
 * checked (index_check_piece) as the scan reads them, a piece at a time:
 * one pass over them, not two.  A bad index fails with index_open's
 * message, and the result must then not be used; an index already
 * checked is simply scanned. */
int query_scan_checking(const struct query_sim *s, struct index *ix, const struct query *q,
                        const struct query_opts *o, struct query_result *r, struct diag *d);

void query_result_free(struct query_result *r);

/* acos(sim) in degrees (sim clamped to [-1, 1]), as printed and as -a
 * compares it. */
double query_angle_deg(double sim);

/* The queries read from one input stream (see idxquery(1)): owns the
 * matrices the queries point into. */
struct query_list {
    struct query *q;
    size_t count, cap;
    struct matrix *mats;
    size_t nmats, mats_cap;
};

/* Read every array of in as queries against an index of dimension dim and
 * axes per entry, needing need_axes axes per query (1 for first, else
 * axes), the index holding vectors of the given kind.  Rows are
 * normalised to unit length.  An array of the wrong width, a zero row, a
 * negative share, too few axes, an empty stream, or an array that is not
 * of the kind (a summary index: exactly axes rows, not pairwise
 * orthogonal when there are two or more; an axes index: pairwise
 * orthogonal rows) is an error naming the array and the sizes.  Free ql with query_list_free
 * after a failure too. */
int query_list_read(struct query_list *ql, struct input *in, uint32_t dim, uint32_t axes,
                    uint32_t need_axes, enum index_kind kind, struct diag *d);

/* The same for an index whose entries are several blocks (its layout l):
 * every query is l->nblocks consecutive arrays, array b exactly
 * l->rows[b] x l->cols[b]; rows are normalised one by one and each query's
 * blocks are packed into one 1 x values row (query.naxes 1), as the index
 * stores its entries.  An array of another size, a zero row, a stream that
 * ends inside a query, or an empty one is an error naming the array. */
int query_list_read_blocks(struct query_list *ql, struct input *in, const struct index_layout *l,
                           struct diag *d);

void query_list_free(struct query_list *ql);

#endif
