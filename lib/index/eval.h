/* eval.h - retrieval quality of a labelled index (idxeval): leave-one-out,
 * or held out, with the queries taken from a second labelled index.
 *
 * Leave-one-out: every entry of a class (label) with at least min_class
 * members queries all other entries; the relevant ones share its label.
 * Held out: every entry of the query index whose label is a class of the
 * index (at least min_class entries there) queries all entries of the
 * index; the others are skipped (counted).  For each epsilon,
 * the retrieved set is every other entry with 1 - sim <= eps.  Per query:
 * precision = relevant retrieved / retrieved (0 when nothing is retrieved,
 * as trec_eval's set_P and scikit-learn's default do), recall = relevant
 * retrieved / relevant.  Per class: the mean of its queries' precision and
 * recall, and F1 = 2PR / (P + R) of those means (0 when both are 0).
 * Macro: the mean over the classes of P, R and F1.  Average precision of
 * a query is over its full ranking (sim descending, ties in entry order);
 * a class's mAP is the mean over its queries, macro mAP the mean over the
 * classes, "all" the mean over every query; precision at K (the relevant
 * share of the first K of the ranking, K capped at the ranking's length)
 * likewise.  Hubness: every query entry, whatever its label (leave-one-out:
 * every entry of the index), has a top hit; the hub is the entry that is
 * the top hit of the most queries (the first on ties), its share those
 * queries over all of them.  The wrong hub counts only the queries it tops
 * with another label than the query's (queries whose label the index has):
 * one actor's slow walks finding another's slow walk are right answers,
 * an entry that tops queries of other labels is the hub that harms.
 * Leave-one-out computes the similarities once
 * per pair; each query's row is sorted once for every epsilon.
 */
#ifndef MOCAPIDX_EVAL_H
#define MOCAPIDX_EVAL_H

#include <stdint.h>
#include <stdio.h>
#include "diag.h"
#include "index.h"

/* At most this many epsilons in one sweep. */
#define EVAL_MAX_EPS 100000u
/* At most this many entries: the packed pair matrix then holds at most
 * 2^30 doubles (8 GiB), MATRIX_MAX_ELEMENTS. */
#define EVAL_MAX_ENTRIES 46341u
/* Leave-one-out of a learned index keeps n x n similarities (each row from
 * its own refit): at most this many entries (2 GiB). */
#define EVAL_MAX_LEARNED 16384u

struct eval_opts {
    enum index_sim sim;
    int learned;                /* 1: the index's learned similarity (sim unused);
                                   leave-one-out refits without each query's label */
    const double *eps;          /* neps values, reported in this order */
    size_t neps;
    uint64_t min_class;         /* classes with fewer members are left out (>= 2) */
    uint64_t at_k;              /* precision at this rank (0: 1) */
    /* Called now and then with the work done and the total (NULL: not),
     * for a progress line; it must not fail. */
    void (*progress)(void *arg, uint64_t done, uint64_t total);
    void *progress_arg;
};

struct eval_class {
    const char *label;
    uint64_t members;           /* entries of the index with the label */
    uint64_t queries;           /* queries with the label (leave-one-out: members) */
    double p_at_k;              /* mean precision at K of its queries */
    double *precision, *recall, *f1;    /* neps each */
    size_t best;                /* eps with the highest F1, first of ties */
    double map;
};

struct eval_result {
    size_t neps;
    double *eps;
    size_t nclasses;            /* included classes, in byte order of label */
    struct eval_class *c;
    double *macro_p, *macro_r, *macro_f1;
    size_t macro_best;
    double macro_map;           /* mean of the classes' mAP */
    double all_map;             /* mean AP over every query */
    uint64_t queries;           /* entries that queried */
    uint64_t excluded_classes;  /* classes below min_class (their entries still compete) */
    int held_out;               /* queries from a second index */
    uint64_t skipped;           /* held out: queries whose label is not a class */
    uint64_t at_k;
    double macro_p_at_k, all_p_at_k;
    /* Hubness over hub_queries queries (see above). */
    uint64_t hub_queries, hub_entry, hub_hits;
    double hub_share;
    /* The wrong hub: the same over top hits of another label (see above). */
    uint64_t whub_entry, whub_hits;
    double whub_share;
};

/* Run the evaluation.  labels: one per entry, or NULL to take them from
 * index_label.  Entries with an empty label are never queries but still
 * compete as non-relevant answers.  No class with min_class members, or
 * more entries than the pairwise matrix can hold, is an error. */
int eval_run(const struct index *ix, const char *const *labels, const struct eval_opts *o,
             struct eval_result *r, struct diag *d);

/* Held-out evaluation: the entries of queries (same dimension and axes,
 * labels from index_label) query ix.  Errors as eval_run's, and no query
 * whose label is a class of ix. */
int eval_run_held_out(const struct index *ix, const struct index *queries,
                      const struct eval_opts *o, struct eval_result *r, struct diag *d);

/* Print the summary (idxeval(1), OUTPUT): per class and macro the best-F1
 * epsilon with its precision, recall and F1, precision at K and mAP, then
 * the hubness line; names come from ix. */
void eval_write_summary(FILE *fp, const struct eval_result *r, const struct index *ix);

/* eval_write, then the hubness line as a fourth section (idxeval --sweep). */
void eval_write_sweep(FILE *fp, const struct eval_result *r, const struct index *ix);

void eval_result_free(struct eval_result *r);

/* Parse an epsilon sweep: FROM:TO:STEP or a comma list, every value in
 * [0, 1].  Sweep values are FROM + i * STEP rounded to 12 significant
 * digits, up to TO inclusive (within 1e-9 steps).  *eps is malloc'ed. */
int eval_parse_eps(const char *arg, double **eps, size_t *n, struct diag *d);

#endif
