/* eval.c - leave-one-out precision, recall, F1 and mAP over a labelled
 * index, for an epsilon sweep (idxeval; the paper's Table 2 and Fig. 4). */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "eval.h"
#include "index_learn.h"
#include "matrix.h"
#include "query.h"

/* One other entry in a query's ranking. */
struct ranked {
    double sim;
    uint64_t entry;
};

/* Best first: higher similarity, then lower entry number. */
static int cmp_ranked(const void *pa, const void *pb)
{
    const struct ranked *a = pa, *b = pb;
    if (a->sim != b->sim)
        return a->sim > b->sim ? -1 : 1;
    return a->entry < b->entry ? -1 : (a->entry > b->entry);
}

/* An entry and its label, for grouping the entries by label. */
struct labelled {
    const char *label;
    uint64_t entry;
};

/* By label, then entry number. */
static int cmp_labelled(const void *pa, const void *pb)
{
    const struct labelled *a = pa, *b = pb;
    int c = strcmp(a->label, b->label);
    if (c)
        return c;
    return a->entry < b->entry ? -1 : (a->entry > b->entry);
}

/* Where pair (i, j), i < j, sits in the packed upper triangle. */
static inline size_t tri(uint64_t i, uint64_t j, uint64_t n)
{
    return (size_t)(i * n - i * (i + 1) / 2 + (j - i - 1));
}

/* Number of leading entries of a ranking retrieved at eps (1 - sim <= eps);
 * 1 - sim only grows along the ranking, so this is a binary search. */
static size_t retrieved_at(const struct ranked *row, size_t len, double eps)
{
    size_t lo = 0, hi = len;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (1.0 - row[mid].sim <= eps)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo;
}

/* Free a class's sweep. */
static void class_free(struct eval_class *c)
{
    free(c->precision);
    free(c->recall);
    free(c->f1);
}

/* Free what eval_run allocated (safe on a partly filled result). */
void eval_result_free(struct eval_result *r)
{
    for (size_t c = 0; c < r->nclasses; c++)
        class_free(&r->c[c]);
    free(r->c);
    free(r->eps);
    free(r->macro_p);
    free(r->macro_r);
    free(r->macro_f1);
    memset(r, 0, sizeof *r);
}

/* calloc that never asks for zero bytes (so NULL always means failure). */
static void *xcalloc(size_t n, size_t size)
{
    return calloc(n ? n : 1, size);
}

/* Index of the highest value, the first one on ties. */
static size_t argmax(const double *v, size_t n)
{
    size_t b = 0;
    for (size_t i = 1; i < n; i++)
        if (v[i] > v[b])
            b = i;
    return b;
}

/* F1 of a precision and a recall (0 when both are 0). */
static double f1_of(double p, double r)
{
    return p + r > 0 ? 2 * p * r / (p + r) : 0.0;
}

/* Group the entries into classes, fill r->c for those with at least
 * min_class members, and give every entry its class number (-1: none). */
static int make_classes(const char *const *labels, uint64_t count, const struct eval_opts *o,
                        struct eval_result *r, long *cls, struct diag *d)
{
    struct labelled *order = xcalloc(count, sizeof *order);
    if (!order)
        return diag_set(d, 0, "Out of memory grouping %llu entries by label.",
                        (unsigned long long)count);
    for (uint64_t i = 0; i < count; i++) {
        order[i].label = labels[i];
        order[i].entry = i;
        cls[i] = -1;
    }
    qsort(order, count, sizeof *order, cmp_labelled);
    size_t ngroups = 0;
    for (uint64_t i = 0; i < count; i++)
        if (i == 0 || strcmp(order[i].label, order[i - 1].label))
            ngroups++;
    r->c = xcalloc(ngroups, sizeof *r->c);
    if (!r->c) {
        free(order);
        return diag_set(d, 0, "Out of memory for %zu classes.", ngroups);
    }
    for (uint64_t i = 0, j; i < count; i = j) {
        for (j = i + 1; j < count && !strcmp(order[j].label, order[i].label); j++)
            ;
        const char *lab = order[i].label;
        if (!lab[0] || !strcmp(lab, "-"))
            continue;               /* unlabelled: competes, never queries */
        if (j - i < o->min_class) {
            r->excluded_classes++;
            continue;
        }
        struct eval_class *c = &r->c[r->nclasses++];
        c->label = lab;
        c->members = j - i;
        c->precision = xcalloc(o->neps, sizeof(double));
        c->recall = xcalloc(o->neps, sizeof(double));
        c->f1 = xcalloc(o->neps, sizeof(double));
        if (!c->precision || !c->recall || !c->f1) {
            free(order);
            return diag_set(d, 0, "Out of memory for the sweep of class %s.", lab);
        }
        for (uint64_t t = i; t < j; t++)
            cls[order[t].entry] = (long)(r->nclasses - 1);
    }
    free(order);
    if (r->nclasses == 0)
        return diag_set(d, 0, "No label has at least %llu entries; there is nothing to evaluate.",
                        (unsigned long long)o->min_class);
    return 0;
}

/* The packed upper triangle of similarities between all entry pairs,
 * reporting progress row by row. */
static double *pair_matrix(const struct index *ix, const struct query_sim *s,
                           const struct eval_opts *o, struct diag *d)
{
    uint64_t n = ix->count;
    uint64_t pairs = n * (n - 1) / 2;   /* n <= EVAL_MAX_ENTRIES: no overflow */
    double *t = malloc((size_t)(pairs ? pairs : 1) * sizeof *t);
    if (!t) {
        diag_set(d, 0, "Out of memory for the %llu pairwise similarities.",
                 (unsigned long long)pairs);
        return NULL;
    }
    size_t stride = s->stride;
    for (uint64_t i = 0; i < n; i++) {
        const double *a = ix->vectors + i * stride;
        const double *as = s->entry_shares ? s->entry_shares + i * s->share_stride : NULL;
        for (uint64_t j = i + 1; j < n; j++)
            t[tri(i, j, n)] = query_similarity(
                s, a, s->dim, as, ix->vectors + j * stride, s->dim,
                s->entry_shares ? s->entry_shares + j * s->share_stride : NULL);
        /* progress in pairs; the queries that follow count n - 1 each */
        if (o->progress)
            o->progress(o->progress_arg, (i + 1) * n - (i + 1) * (i + 2) / 2, pairs + n * (n - 1));
    }
    return t;
}

/* The class of label lab among r's classes (sorted by label), or -1. */
static long find_class(const struct eval_result *r, const char *lab)
{
    size_t lo = 0, hi = r->nclasses;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        int c = strcmp(lab, r->c[mid].label);
        if (c == 0)
            return (long)mid;
        if (c < 0)
            hi = mid;
        else
            lo = mid + 1;
    }
    return -1;
}

/* Held out: drop the classes no query carries (they have nothing to
 * average) and renumber the queries' classes; an error when none is left. */
static int drop_empty_classes(struct eval_result *r, long *qcls, uint64_t nq,
                              uint64_t min_class, struct diag *d)
{
    long *map = xcalloc(r->nclasses, sizeof *map);
    if (!map)
        return diag_set(d, 0, "Out of memory for %zu classes.", r->nclasses);
    size_t k = 0;
    for (size_t c = 0; c < r->nclasses; c++) {
        if (r->c[c].queries == 0) {
            class_free(&r->c[c]);
            map[c] = -1;
            continue;
        }
        map[c] = (long)k;
        r->c[k++] = r->c[c];
    }
    r->nclasses = k;
    for (uint64_t i = 0; i < nq; i++)
        if (qcls[i] >= 0)
            qcls[i] = map[qcls[i]];
    free(map);
    if (k == 0)
        return diag_set(d, 0, "No query carries the label of a class of the index (a label with "
                        "at least %llu entries there); there is nothing to evaluate.",
                        (unsigned long long)min_class);
    return 0;
}

/* What the queries add up: per class (and epsilon) their precision,
 * recall, precision at K and average precision; per entry of the index
 * the queries it tops. */
struct query_sums {
    double *p, *r;              /* nclasses x neps */
    double *pk, *ap;            /* nclasses */
    double ap_total;            /* average precision over every query */
    double *top, *wtop;         /* queries topped, and those of another label (counts,
                                 * exact as doubles, so that argmax finds the hubs) */
    size_t *relpre;             /* scratch: relevant entries in a ranking's first t */
};

static int sums_alloc(struct query_sums *q, size_t nclasses, size_t neps, uint64_t n)
{
    q->p = xcalloc(nclasses * neps, sizeof *q->p);
    q->r = xcalloc(nclasses * neps, sizeof *q->r);
    q->pk = xcalloc(nclasses, sizeof *q->pk);
    q->ap = xcalloc(nclasses, sizeof *q->ap);
    q->top = xcalloc(n, sizeof *q->top);
    q->wtop = xcalloc(n, sizeof *q->wtop);
    q->relpre = xcalloc(n + 1, sizeof *q->relpre);
    return q->p && q->r && q->pk && q->ap && q->top && q->wtop && q->relpre ? 0 : -1;
}

static void sums_free(struct query_sums *q)
{
    free(q->p);
    free(q->r);
    free(q->pk);
    free(q->ap);
    free(q->top);
    free(q->wtop);
    free(q->relpre);
}

/* Score one query's ranking row[0..len) (best first) for class c with
 * rel relevant entries among the candidates; cls gives every candidate's
 * class.  Adds to the class's sums and returns the average precision. */
static double score_query(const struct ranked *row, size_t len, const long *cls, size_t c,
                          double rel, const struct eval_opts *o, uint64_t at_k,
                          struct query_sums *q)
{
    size_t *relpre = q->relpre;
    double ap = 0;
    relpre[0] = 0;
    for (size_t t = 0; t < len; t++) {
        int hit = cls[row[t].entry] == (long)c;
        relpre[t + 1] = relpre[t] + (size_t)hit;
        if (hit)
            ap += (double)relpre[t + 1] / (double)(t + 1);
    }
    for (size_t e = 0; e < o->neps; e++) {
        size_t got = retrieved_at(row, len, o->eps[e]);
        double tp = (double)relpre[got];
        q->p[c * o->neps + e] += got ? tp / (double)got : 0.0;
        q->r[c * o->neps + e] += tp / rel;
    }
    size_t kk = at_k < len ? (size_t)at_k : len;
    q->pk[c] += kk ? (double)relpre[kk] / (double)kk : 0.0;
    return ap / rel;
}

/* Add one query's ranking: its top hit, and, when its label is a class
 * (qc >= 0), its scores.  Held out, every entry of the class is relevant;
 * left out, all but the query itself. */
static void add_query(struct eval_result *r, const struct ranked *row, size_t len, const long *cls,
                      long qc, const struct eval_opts *o, struct query_sums *q)
{
    q->top[row[0].entry]++;
    if (qc >= 0 && cls[row[0].entry] != qc)
        q->wtop[row[0].entry]++;
    if (qc < 0)
        return;
    size_t c = (size_t)qc;
    double rel = (double)(r->c[c].members - (r->held_out ? 0 : 1));
    double ap = score_query(row, len, cls, c, rel, o, r->at_k, q);
    q->ap[c] += ap;
    q->ap_total += ap;
    r->queries++;
}

/* The hub and the wrong hub (eval.h) over queries queries: the entries
 * that top the most queries (first on ties), from top[] and wtop[] (per
 * candidate entry, the queries it tops). */
static void set_hub(struct eval_result *r, const double *top, const double *wtop, uint64_t n,
                    uint64_t queries)
{
    r->hub_queries = queries;
    r->hub_entry = argmax(top, (size_t)n);
    r->hub_hits = (uint64_t)top[r->hub_entry];
    r->hub_share = queries ? (double)r->hub_hits / (double)queries : 0.0;
    r->whub_entry = argmax(wtop, (size_t)n);
    r->whub_hits = (uint64_t)wtop[r->whub_entry];
    r->whub_share = queries ? (double)r->whub_hits / (double)queries : 0.0;
}

/* Sum up nq queries of an index of n entries: per class the means of
 * its queries, F1 and the best epsilon; the macro and overall figures;
 * the hubs. */
static void sum_up(struct eval_result *r, const struct query_sums *q, const struct eval_opts *o,
                   uint64_t n, uint64_t nq)
{
    double pk_total = 0;
    set_hub(r, q->top, q->wtop, n, nq);
    for (size_t c = 0; c < r->nclasses; c++) {
        struct eval_class *k = &r->c[c];
        double m = (double)k->queries;
        for (size_t e = 0; e < o->neps; e++) {
            k->precision[e] = q->p[c * o->neps + e] / m;
            k->recall[e] = q->r[c * o->neps + e] / m;
            k->f1[e] = f1_of(k->precision[e], k->recall[e]);
            r->macro_p[e] += k->precision[e] / (double)r->nclasses;
            r->macro_r[e] += k->recall[e] / (double)r->nclasses;
            r->macro_f1[e] += k->f1[e] / (double)r->nclasses;
        }
        k->best = argmax(k->f1, o->neps);
        k->map = q->ap[c] / m;
        k->p_at_k = q->pk[c] / m;
        r->macro_map += k->map / (double)r->nclasses;
        r->macro_p_at_k += k->p_at_k / (double)r->nclasses;
        pk_total += q->pk[c];
    }
    r->macro_best = argmax(r->macro_f1, o->neps);
    r->all_map = q->ap_total / (double)r->queries;
    r->all_p_at_k = pk_total / (double)r->queries;
}

/* Where the queries' rankings come from: leave-one-out over the packed
 * pair similarities; leave-one-out of a learned index, row i from the
 * model refitted without entry i's label (index_learn_loo), so that no
 * query ranks by a model that saw its own label; or held out, each entry
 * of qix scanned against the index. */
struct ranking_source {
    const struct index *ix, *qix;       /* qix NULL: leave-one-out */
    const struct eval_opts *o;
    struct query_sim s;
    double *pairs;              /* leave-one-out: packed upper triangle */
    double *refit;              /* learned leave-one-out: n x n, row by row */
    struct query_result qr;     /* held out: the last scan */
};

static int source_open(struct ranking_source *src, const struct index *ix,
                       const struct index *qix, const char *const *labels,
                       const struct eval_opts *o, struct diag *d)
{
    uint64_t n = ix->count;
    src->ix = ix;
    src->qix = qix;
    src->o = o;
    if ((o->learned ? query_sim_init_learned(&src->s, ix, d) : query_sim_init(&src->s, ix, o->sim, d)) < 0)
        return -1;
    if (qix)
        return 0;
    if (!o->learned)
        return (src->pairs = pair_matrix(ix, &src->s, o, d)) ? 0 : -1;
    /* Leaving an entry out refits the model from every other entry's
     * label, and a shard holds only its own. */
    if (ix->is_shard)
        return diag_set(d, 0, "The index is shard %u of %u of a learned index; idxeval leaves "
                        "each entry out by refitting the learned similarity from the labels of "
                        "all the others, which only the whole index holds: evaluate the whole "
                        "index (or give --queries, or --sim).", ix->shard.shard, ix->shard.shards);
    if (n > EVAL_MAX_LEARNED)
        return diag_set(d, 0, "The index has %llu entries; idxeval refits the learned similarity for "
                        "each and handles at most %u.", (unsigned long long)n, EVAL_MAX_LEARNED);
    if (!(src->refit = xcalloc((size_t)n * n, sizeof *src->refit)))
        return diag_set(d, 0, "Out of memory for %llu x %llu similarities.", (unsigned long long)n,
                        (unsigned long long)n);
    return index_learn_loo(ix, &src->s, labels, src->refit, d);
}

static void source_close(struct ranking_source *src)
{
    query_sim_free(&src->s);
    query_result_free(&src->qr);
    free(src->pairs);
    free(src->refit);
}

/* Held out: query i of qix against every entry of the index. */
static int rank_held_out(struct ranking_source *src, uint64_t i, struct ranked *row, size_t *len,
                         struct diag *d)
{
    const struct index *qix = src->qix;
    struct query q = {index_vector(qix, i), qix->axes,
                      qix->has_shares ? qix->shares + i * qix->axes : NULL};
    struct query_opts all = {0, 0, 0, 0, 0};
    if (query_scan(&src->s, src->ix, &q, &all, &src->qr, d) < 0)
        return -1;
    for (*len = 0; *len < src->qr.count; (*len)++) {
        row[*len].sim = src->qr.m[*len].sim;
        row[*len].entry = src->qr.m[*len].entry;
    }
    if (src->o->progress)
        src->o->progress(src->o->progress_arg, i + 1, qix->count);
    return 0;
}

/* Left out: entry i against every other entry, from the similarities
 * computed beforehand. */
static void rank_left_out(const struct ranking_source *src, uint64_t i, struct ranked *row,
                          size_t *len)
{
    uint64_t n = src->ix->count;
    size_t k = 0;
    for (uint64_t j = 0; j < n; j++) {
        if (j == i)
            continue;
        row[k].sim = src->refit ? src->refit[i * n + j]
                                : j < i ? src->pairs[tri(j, i, n)] : src->pairs[tri(i, j, n)];
        row[k++].entry = j;
    }
    qsort(row, k, sizeof *row, cmp_ranked);
    *len = k;
    if (src->o->progress)
        src->o->progress(src->o->progress_arg, n * (n - 1) / 2 + (i + 1) * (n - 1),
                         n * (n - 1) / 2 + n * (n - 1));
}

/* Query i's ranking of the index's entries, best first, into row. */
static int source_rank(struct ranking_source *src, uint64_t i, struct ranked *row, size_t *len,
                       struct diag *d)
{
    if (src->qix)
        return rank_held_out(src, i, row, len, d);
    rank_left_out(src, i, row, len);
    return 0;
}

/* What leave-one-out (qix NULL) or held out needs of the indexes. */
static int check_indexes(const struct index *ix, const struct index *qix, struct diag *d)
{
    uint64_t n = ix->count;
    if (!qix && n < 2)
        return diag_set(d, 0, "The index has %llu entries; leave-one-out needs at least 2.",
                        (unsigned long long)n);
    if (!qix && n > EVAL_MAX_ENTRIES)
        return diag_set(d, 0, "The index has %llu entries; idxeval keeps one similarity per pair "
                        "and handles at most %u entries.", (unsigned long long)n, EVAL_MAX_ENTRIES);
    if (qix && (qix->dim != ix->dim || qix->axes != ix->axes || qix->kind != ix->kind))
        return diag_set(d, 0, "The query index holds %u x %u %s vectors, the index %u x %u %s; the "
                        "queries and the index must come from the same pipeline and skeleton.",
                        qix->axes, qix->dim, index_kind_name(qix->kind), ix->axes, ix->dim,
                        index_kind_name(ix->kind));
    if (qix && !index_layout_equal(&qix->layout, &ix->layout)) {
        char lq[256], li[256];
        return diag_set(d, 0, "The query index's entries are laid out as %s, the index's as %s; "
                        "the queries and the index must come from the same pipeline.",
                        index_layout_format(&qix->layout, 1, lq, sizeof lq),
                        index_layout_format(&ix->layout, 1, li, sizeof li));
    }
    return 0;
}

/* Every query's class (held out: by its label; -1, and counted as
 * skipped, when the index has no such class) and the classes' queries. */
static void count_queries(struct eval_result *r, const struct index *qix, long *qcls, uint64_t nq)
{
    for (uint64_t i = 0; i < nq; i++) {
        if (qix) {
            const char *lab = index_label(qix, i);
            qcls[i] = (!lab[0] || !strcmp(lab, "-")) ? -1 : find_class(r, lab);
            r->skipped += qcls[i] < 0;
        }
        if (qcls[i] >= 0)
            r->c[qcls[i]].queries++;
    }
}

/* The result's epsilons (o's) and its macro sweep, zeroed. */
static int result_sweep_alloc(struct eval_result *r, const struct eval_opts *o)
{
    r->neps = o->neps;
    r->eps = xcalloc(o->neps, sizeof *r->eps);
    r->macro_p = xcalloc(o->neps, sizeof(double));
    r->macro_r = xcalloc(o->neps, sizeof(double));
    r->macro_f1 = xcalloc(o->neps, sizeof(double));
    if (!r->eps || !r->macro_p || !r->macro_r || !r->macro_f1)
        return -1;
    memcpy(r->eps, o->eps, o->neps * sizeof *r->eps);
    return 0;
}

/* Leave-one-out (qix NULL) or held-out evaluation (see eval.h). */
static int eval_core(const struct index *ix, const char *const *labels, const struct index *qix,
                     const struct eval_opts *o, struct eval_result *r, struct diag *d)
{
    uint64_t n = ix->count, nq = qix ? qix->count : n;
    const char **own = NULL;
    long *cls = NULL, *qcls = NULL;
    struct ranked *row = NULL;
    struct query_sums q;
    struct ranking_source src;
    int rc = -1;

    memset(&q, 0, sizeof q);
    memset(&src, 0, sizeof src);
    memset(r, 0, sizeof *r);
    r->held_out = qix != NULL;
    r->at_k = o->at_k ? o->at_k : 1;
    if (check_indexes(ix, qix, d) < 0)
        return -1;
    if (!labels) {
        own = xcalloc(n, sizeof *own);
        if (!own)
            return diag_set(d, 0, "Out of memory for %llu labels.", (unsigned long long)n);
        for (uint64_t i = 0; i < n; i++)
            own[i] = index_label(ix, i);
        labels = own;
    }
    cls = xcalloc(n, sizeof *cls);
    qcls = qix ? xcalloc(nq, sizeof *qcls) : cls;
    row = xcalloc(n, sizeof *row);
    if (result_sweep_alloc(r, o) < 0 || !cls || !qcls || !row) {
        diag_set(d, 0, "Out of memory evaluating %llu entries.", (unsigned long long)n);
        goto out;
    }
    if (make_classes(labels, n, o, r, cls, d) < 0)
        goto out;
    count_queries(r, qix, qcls, nq);
    if (qix && drop_empty_classes(r, qcls, nq, o->min_class, d) < 0)
        goto out;
    if (sums_alloc(&q, r->nclasses, o->neps, n) < 0) {
        diag_set(d, 0, "Out of memory evaluating %llu entries.", (unsigned long long)n);
        goto out;
    }
    if (source_open(&src, ix, qix, labels, o, d) < 0)
        goto out;
    for (uint64_t i = 0; i < nq; i++) {
        size_t len;
        if (source_rank(&src, i, row, &len, d) < 0)
            goto out;
        add_query(r, row, len, cls, qcls[i], o, &q);
    }
    sum_up(r, &q, o, n, nq);
    rc = 0;
out:
    source_close(&src);
    sums_free(&q);
    free(own);
    if (qcls != cls)
        free(qcls);
    free(cls);
    free(row);
    if (rc < 0)
        eval_result_free(r);
    return rc;
}

/* Leave-one-out evaluation (see eval.h). */
int eval_run(const struct index *ix, const char *const *labels, const struct eval_opts *o,
             struct eval_result *r, struct diag *d)
{
    return eval_core(ix, labels, NULL, o, r, d);
}

/* Held-out evaluation (see eval.h). */
int eval_run_held_out(const struct index *ix, const struct index *queries,
                      const struct eval_opts *o, struct eval_result *r, struct diag *d)
{
    return eval_core(ix, NULL, queries, o, r, d);
}

/* One row of the sweep or best section. */
static void write_row(FILE *fp, const char *kind, double eps, const char *label, double p,
                      double r, double f1)
{
    fprintf(fp, "%s\t%.12g\t%s\t%.6f\t%.6f\t%.6f\n", kind, eps, label, p, r, f1);
}

/* Print the result: three sections, each with a header line, separated by
 * two blank lines (gnuplot's "index"); the sweep has one block per class
 * (one blank line apart) so each class draws as its own curve. */
static void eval_write(FILE *fp, const struct eval_result *r)
{
    fputs("kind\teps\tlabel\tprecision\trecall\tf1\n", fp);
    for (size_t c = 0; c < r->nclasses; c++) {
        for (size_t e = 0; e < r->neps; e++)
            write_row(fp, "sweep", r->eps[e], r->c[c].label, r->c[c].precision[e],
                      r->c[c].recall[e], r->c[c].f1[e]);
        fputc('\n', fp);
    }
    for (size_t e = 0; e < r->neps; e++)
        write_row(fp, "sweep", r->eps[e], "macro", r->macro_p[e], r->macro_r[e], r->macro_f1[e]);
    fputs("\n\nkind\teps\tlabel\tprecision\trecall\tf1\n", fp);
    for (size_t c = 0; c < r->nclasses; c++) {
        size_t b = r->c[c].best;
        write_row(fp, "best", r->eps[b], r->c[c].label, r->c[c].precision[b],
                  r->c[c].recall[b], r->c[c].f1[b]);
    }
    size_t b = r->macro_best;
    write_row(fp, "best", r->eps[b], "macro", r->macro_p[b], r->macro_r[b], r->macro_f1[b]);
    fputs("\n\nkind\tlabel\tqueries\tmap\n", fp);
    for (size_t c = 0; c < r->nclasses; c++)
        fprintf(fp, "map\t%s\t%llu\t%.6f\n", r->c[c].label,
                (unsigned long long)r->c[c].queries, r->c[c].map);
    fprintf(fp, "map\tmacro\t%llu\t%.6f\n", (unsigned long long)r->queries, r->macro_map);
    fprintf(fp, "map\tall\t%llu\t%.6f\n", (unsigned long long)r->queries, r->all_map);
}

/* The hubness line (idxeval(1), OUTPUT), after its header. */
static void write_hub(FILE *fp, const struct eval_result *r, const struct index *ix)
{
    fputs("kind\tname\tlabel\ttop_hits\tqueries\tshare\n", fp);
    fprintf(fp, "hubness\t%s\t%s\t%llu\t%llu\t%.6f\n", index_name(ix, r->hub_entry),
            index_label(ix, r->hub_entry), (unsigned long long)r->hub_hits,
            (unsigned long long)r->hub_queries, r->hub_share);
    /* No top hit of another label: no entry to name. */
    fprintf(fp, "wronghub\t%s\t%s\t%llu\t%llu\t%.6f\n",
            r->whub_hits ? index_name(ix, r->whub_entry) : "-",
            r->whub_hits ? index_label(ix, r->whub_entry) : "-", (unsigned long long)r->whub_hits,
            (unsigned long long)r->hub_queries, r->whub_share);
}

/* The summary: one row per class, macro and all, then the hubness line
 * (two blank lines apart, as the sections of the sweep). */
void eval_write_summary(FILE *fp, const struct eval_result *r, const struct index *ix)
{
    fprintf(fp, "kind\tlabel\tqueries\teps\tprecision\trecall\tf1\tp_at_%llu\tmap\n",
            (unsigned long long)r->at_k);
    for (size_t c = 0; c < r->nclasses; c++) {
        const struct eval_class *k = &r->c[c];
        size_t b = k->best;
        fprintf(fp, "class\t%s\t%llu\t%.12g\t%.6f\t%.6f\t%.6f\t%.6f\t%.6f\n", k->label,
                (unsigned long long)k->queries, r->eps[b], k->precision[b], k->recall[b],
                k->f1[b], k->p_at_k, k->map);
    }
    size_t b = r->macro_best;
    fprintf(fp, "macro\tmacro\t%llu\t%.12g\t%.6f\t%.6f\t%.6f\t%.6f\t%.6f\n",
            (unsigned long long)r->queries, r->eps[b], r->macro_p[b], r->macro_r[b],
            r->macro_f1[b], r->macro_p_at_k, r->macro_map);
    fprintf(fp, "all\tall\t%llu\t-\t-\t-\t-\t%.6f\t%.6f\n", (unsigned long long)r->queries,
            r->all_p_at_k, r->all_map);
    fputs("\n\n", fp);
    write_hub(fp, r, ix);
}

/* The whole sweep, best and map sections, then the hubness line. */
void eval_write_sweep(FILE *fp, const struct eval_result *r, const struct index *ix)
{
    eval_write(fp, r);
    fputs("\n\n", fp);
    write_hub(fp, r, ix);
}

/* Parse one epsilon of a list or sweep: a number in [0, 1]. */
static int parse_one(const char *s, size_t len, const char *arg, double *v, struct diag *d)
{
    char buf[64], q[DIAG_QUOTE_MAX];
    if (len == 0 || len >= sizeof buf)
        return diag_set(d, 0, "-e takes FROM:TO:STEP or a comma list of numbers, not %s.",
                        diag_quote(q, arg, strlen(arg)));
    memcpy(buf, s, len);
    buf[len] = '\0';
    char *end;
    errno = 0;
    *v = strtod(buf, &end);
    if (*end || errno == ERANGE || !isfinite(*v))
        return diag_set(d, 0, "-e: %s is not a number.", diag_quote(q, buf, len));
    if (*v < 0 || *v > 1)
        return diag_set(d, 0, "-e: epsilon %s is outside [0, 1].", diag_quote(q, buf, len));
    return 0;
}

/* Epsilon sweep or list (see eval.h). */
int eval_parse_eps(const char *arg, double **eps, size_t *n, struct diag *d)
{
    const char *c1 = strchr(arg, ':');
    *eps = NULL;
    *n = 0;
    if (c1) {
        const char *c2 = strchr(c1 + 1, ':');
        double from, to, step;
        char q[DIAG_QUOTE_MAX];
        if (!c2 || strchr(c2 + 1, ':'))
            return diag_set(d, 0, "-e takes FROM:TO:STEP or a comma list of numbers, not %s.",
                            diag_quote(q, arg, strlen(arg)));
        if (parse_one(arg, (size_t)(c1 - arg), arg, &from, d) < 0 ||
            parse_one(c1 + 1, (size_t)(c2 - c1 - 1), arg, &to, d) < 0 ||
            parse_one(c2 + 1, strlen(c2 + 1), arg, &step, d) < 0)
            return -1;
        if (to < from)
            return diag_set(d, 0, "-e %s: TO is smaller than FROM.", diag_quote(q, arg, strlen(arg)));
        if (!(step > 0))
            return diag_set(d, 0, "-e %s: STEP must be greater than 0.", diag_quote(q, arg, strlen(arg)));
        double steps = floor((to - from) / step + 1e-9);
        if (steps + 1 > EVAL_MAX_EPS)
            return diag_set(d, 0, "-e %s gives more than %u epsilons.", diag_quote(q, arg, strlen(arg)),
                            EVAL_MAX_EPS);
        *n = (size_t)steps + 1;
        *eps = malloc(*n * sizeof **eps);
        if (!*eps)
            return diag_set(d, 0, "Out of memory for %zu epsilons.", *n);
        for (size_t i = 0; i < *n; i++) {
            char buf[32];
            snprintf(buf, sizeof buf, "%.12g", from + (double)i * step);
            (*eps)[i] = strtod(buf, NULL);
        }
        if ((*eps)[*n - 1] > 1)
            (*eps)[*n - 1] = 1;
        return 0;
    }
    size_t cnt = 1;
    for (const char *p = arg; *p; p++)
        cnt += *p == ',';
    if (cnt > EVAL_MAX_EPS)
        return diag_set(d, 0, "-e lists more than %u epsilons.", EVAL_MAX_EPS);
    *eps = malloc(cnt * sizeof **eps);
    if (!*eps)
        return diag_set(d, 0, "Out of memory for %zu epsilons.", cnt);
    const char *p = arg;
    for (size_t i = 0; i < cnt; i++) {
        const char *e = strchr(p, ',');
        size_t len = e ? (size_t)(e - p) : strlen(p);
        if (parse_one(p, len, arg, &(*eps)[i], d) < 0) {
            free(*eps);
            *eps = NULL;
            return -1;
        }
        p += len + 1;
    }
    *n = cnt;
    return 0;
}
