/* query.c - similarities between motions, and one-pass matching over the
 * vector block of a mapped index (idxquery, idxeval, tests). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "query.h"
#include "npy.h"
#include "stats.h"
#include "twocores.h"
#include "learn.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* Clamp a similarity into [0, 1] (rounding can push |cos| past 1). */
static inline double clamp01(double x)
{
    return x > 1.0 ? 1.0 : (x < 0.0 ? 0.0 : x);
}

/* Renormalise k raw variance shares to sum 1 into out; equal shares 1/k
 * when there are none (raw NULL) or they sum to zero.  For kwas and eros. */
static void normalise_shares(const double *raw, uint32_t k, double *out)
{
    double sum = 0;
    if (raw)
        for (uint32_t j = 0; j < k; j++)
            sum += raw[j];
    for (uint32_t j = 0; j < k; j++)
        out[j] = (raw && sum > 0) ? raw[j] / sum : 1.0 / k;
}

/* Row j of a motion at x whose rows are x_stride doubles apart (packed
 * at the layout's offsets when the index has blocks). */
static inline const double *row_of(const struct query_sim *s, const double *x, size_t x_stride,
                                   uint32_t j)
{
    return s->blocks ? x + s->rows.off[j] : x + j * x_stride;
}

/* Standardised norm of row j of a motion (the row's values at x): |z_j(x)|,
 * for the entries' cached norms and for query_similarity's other motion. */
static double znorm_row(const struct query_sim *s, uint32_t j, const double *x)
{
    size_t off = s->rows.off[j];
    const double *c = s->center + off, *w = s->inv_scale + off;
    double ss = 0;
    for (uint32_t i = 0; i < s->rows.len[j]; i++) {
        double z = (x[i] - c[i]) * w[i];
        ss += z * z;
    }
    return sqrt(ss);
}

/* qsort comparator for doubles, ascending (the median below). */
static int cmp_double(const void *pa, const void *pb)
{
    double a = *(const double *)pa, b = *(const double *)pb;
    return (a > b) - (a < b);
}

/* The robust scale of one row for zcos: the median of its n column
 * deviations sd[] that exceed ZCOS_MIN_SCALE (a constant column says
 * nothing about how much comparable columns vary), the mean of the two
 * middle values for an even count; 0 when every column is constant.
 * tmp holds n doubles. */
double zcos_median_scale(const double *sd, size_t n, double *tmp)
{
    size_t m = 0;
    for (size_t i = 0; i < n; i++)
        if (sd[i] >= ZCOS_MIN_SCALE)
            tmp[m++] = sd[i];
    if (m == 0)
        return 0.0;
    qsort(tmp, m, sizeof *tmp, cmp_double);
    return m % 2 ? tmp[m / 2] : 0.5 * (tmp[m / 2 - 1] + tmp[m / 2]);
}

/* Every entry's standardised row norms, once the statistics are set. */
static int zcos_norms(struct query_sim *s, const struct index *ix)
{
    size_t k = s->rows.n;
    double *buf = s->scratch;   /* values doubles: an entry of floats as doubles */
    for (uint64_t e = 0; e < ix->count; e++) {
        const double *v = index_entry(ix, e, buf);
        for (uint32_t j = 0; j < k; j++)
            s->znorm_buf[e * k + j] = znorm_row(s, j, v + s->rows.off[j]);
    }
    return 0;
}

/* zcos statistics of ix into s: per value of an entry (row j, column c)
 * the mean and 1/std over all entries (stats_columns: two passes, in entry
 * order, so reproducible and without the cancellation of a one-pass
 * variance; a constant column's mean is its value), the deviations shrunk
 * towards each row's median deviation, then every entry's standardised row
 * norms. */
static int zcos_init(struct query_sim *s, const struct index *ix, struct diag *d)
{
    size_t kn = s->rows.values, k = s->rows.n;
    /* The scratch (values + rows doubles) also holds one row's sorted
     * deviations while the scales are computed. */
    s->center = calloc(kn, sizeof *s->center);
    s->inv_scale = calloc(kn, sizeof *s->inv_scale);
    s->scratch = calloc(kn + k, sizeof *s->scratch);
    if (!s->center || !s->inv_scale || !s->scratch)
        return diag_set(d, 0, "Out of memory for the column statistics.");
    if (ix->has_stats) {
        /* Stored at build time by this very computation. */
        memcpy(s->center, ix->stats.center, kn * sizeof *s->center);
        memcpy(s->inv_scale, ix->stats.inv_scale, kn * sizeof *s->inv_scale);
        s->znorm = ix->stats.znorm;
        return 0;
    }
    s->znorm = s->znorm_buf = calloc((size_t)ix->count * k, sizeof *s->znorm_buf);
    if (!s->znorm_buf)
        return diag_set(d, 0, "Out of memory for the column statistics of %llu entries.",
                        (unsigned long long)ix->count);
    if (ix->is_shard) {
        /* A shard ranks as the whole index it came from: its statistics. */
        memcpy(s->center, ix->shard.zcenter, kn * sizeof *s->center);
        memcpy(s->inv_scale, ix->shard.zinv, kn * sizeof *s->inv_scale);
        return zcos_norms(s, ix);
    }
    /* The entries as a count x values matrix: its column means and
     * deviations. */
    struct matrix all = {(size_t)ix->count, kn, (double *)(uintptr_t)ix->vectors};
    if (!ix->vectors) {
        /* Floats not widened (index_open_narrow) of an index without the
         * stats record: widened for this alone. */
        if (!(all.data = index_widened_copy(ix)))
            return diag_set(d, 0, "Out of memory for the column statistics of %llu entries.",
                            (unsigned long long)ix->count);
    }
    stats_columns(&all, s->center, s->inv_scale);
    if (!ix->vectors)
        free(all.data);
    /* Shrink each row's column variances towards the row's typical one:
     * s'^2 = s^2 + (m/2)^2 (query.h), m the median of the row's
     * non-constant column deviations.  The scratch holds the sorted copy. */
    for (uint32_t j = 0; j < k; j++) {
        double *sd = s->inv_scale + s->rows.off[j];
        double m = zcos_median_scale(sd, s->rows.len[j], s->scratch);
        for (uint32_t c = 0; c < s->rows.len[j]; c++) {
            double sh = sqrt(sd[c] * sd[c] + ZCOS_SHRINK * ZCOS_SHRINK * m * m);
            sd[c] = sh < ZCOS_MIN_SCALE ? 0.0 : 1.0 / sh;
        }
    }
    return zcos_norms(s, ix);
}

/* Prepare a similarity against ix: how many axes it compares and, for
 * eros, the data set's weight vector (mean of the entries' renormalised
 * shares, accumulated in entry order so it is reproducible); for zcos the
 * column statistics. */
int query_sim_init(struct query_sim *s, const struct index *ix, enum index_sim sim,
                   struct diag *d)
{
    memset(s, 0, sizeof *s);
    s->sim = sim;
    s->dim = ix->dim;
    s->k = (sim == INDEX_SIM_FIRST) ? 1 : ix->axes;
    s->stride = ix->axes * ix->dim;
    s->share_stride = ix->axes;
    s->entry_shares = ix->has_shares ? ix->shares : NULL;
    s->blocks = ix->layout.nblocks > 1;
    if (ix->layout.nblocks == 0) {
        /* An index put together in memory (tests) without a layout: k x n. */
        struct index_layout one;
        index_layout_single(&one, ix->axes, ix->dim);
        if (index_layout_rows(&one, &s->rows, d) < 0)
            return -1;
    } else {
        s->rows = ix->rows;
    }
    s->wsum = 0;
    for (uint32_t j = 0; j < s->rows.n; j++)
        s->wsum += s->rows.w[j];
    normalise_shares(NULL, s->k, s->weights);
    if (s->blocks && sim != INDEX_SIM_ZCOS)
        return diag_set(d, 0, "The index's entries are blocks of summary rows, which only zcos "
                        "compares, not %s.", index_sim_name(sim));
    if (sim == INDEX_SIM_ZCOS)
        return zcos_init(s, ix, d);
    if (sim == INDEX_SIM_EROS && ix->is_shard && ix->shard.axes == s->k) {
        memcpy(s->weights, ix->shard.weights, s->k * sizeof *s->weights);
    } else if (sim == INDEX_SIM_EROS && s->entry_shares && ix->count > 0) {
        double acc[INDEX_MAX_AXES] = {0}, w[INDEX_MAX_AXES];
        for (uint64_t i = 0; i < ix->count; i++) {
            normalise_shares(s->entry_shares + i * s->share_stride, s->k, w);
            for (uint32_t j = 0; j < s->k; j++)
                acc[j] += w[j];
        }
        for (uint32_t j = 0; j < s->k; j++)
            s->weights[j] = acc[j] / (double)ix->count;
    }
    return 0;
}

/* The learned similarity of ix (query.h). */
int query_sim_init_learned(struct query_sim *s, const struct index *ix, struct diag *d)
{
    const struct index_learned *l = &ix->learn;
    memset(s, 0, sizeof *s);
    s->sim = INDEX_SIM_ZCOS;
    s->dim = ix->dim;
    s->k = ix->axes;
    s->stride = ix->axes * ix->dim;
    s->rows = ix->rows;
    s->blocks = ix->layout.nblocks > 1;
    for (uint32_t j = 0; j < s->rows.n; j++)
        s->wsum += s->rows.w[j];
    size_t kn = s->rows.values;
    s->center = malloc(kn * sizeof *s->center);
    s->inv_scale = malloc(kn * sizeof *s->inv_scale);
    s->scratch = calloc(kn + s->rows.n + 2 * (size_t)l->out_dim + kn, sizeof *s->scratch);
    if (!s->center || !s->inv_scale || !s->scratch)
        return diag_set(d, 0, "Out of memory for the learned similarity.");
    memcpy(s->center, l->zcenter, kn * sizeof *s->center);
    memcpy(s->inv_scale, l->zinv, kn * sizeof *s->inv_scale);
    s->learn = l;
    return 0;
}

/* The zcos embedding (query.h). */
void query_embed(const struct query_sim *s, const double *x, double *e)
{
    for (uint32_t j = 0; j < s->rows.n; j++) {
        size_t off = s->rows.off[j], n = s->rows.len[j];
        double nrm = znorm_row(s, j, x + off), f = nrm > 0 ? sqrt(s->rows.w[j] / s->wsum) / nrm : 0;
        for (size_t i = 0; i < n; i++)
            e[off + i] = (x[off + i] - s->center[off + i]) * s->inv_scale[off + i] * f;
    }
}

/* The model of s's learned similarity as learn.h takes it (borrowed). */
static struct learn_model learned_view(const struct index_learned *l)
{
    struct learn_model m;
    memset(&m, 0, sizeof m);
    m.in_dim = l->in_dim;
    m.out_dim = l->out_dim;
    m.center = (double *)(uintptr_t)l->center;
    m.proj = (double *)(uintptr_t)l->proj;
    m.classes = l->classes;
    m.class_centre = (double *)(uintptr_t)l->class_centre;
    m.outlier_limit = l->outlier_limit;
    return m;
}

/* Embed and project query q into the scratch; returns its projection
 * (query.h). */
const double *query_learned_project(const struct query_sim *s, const double *q)
{
    size_t kn = s->rows.values;
    double *e = s->scratch + kn + s->rows.n + 2 * (size_t)s->learn->out_dim;
    double *y = s->scratch + kn + s->rows.n;
    struct learn_model m = learned_view(s->learn);
    query_embed(s, q, e);
    learn_project(&m, e, y);
    return y;
}

/* Is q unlike every learned label (query.h)? */
int query_learned_outlier(const struct query_sim *s, const struct query *q, double *dist,
                          uint64_t *entry)
{
    struct learn_model m = learned_view(s->learn);
    uint32_t nearest = 0;
    const double *y = query_learned_project(s, q->axes);
    *dist = learn_class_distance(&m, y, &nearest);
    *entry = s->learn->class_entry[nearest];
    return learn_is_outlier(&m, y);
}

/* Release what query_sim_init allocated (zcos). */
void query_sim_free(struct query_sim *s)
{
    free(s->center);
    free(s->inv_scale);
    free(s->znorm_buf);
    free(s->scratch);
    s->center = s->inv_scale = s->znorm_buf = s->scratch = NULL;
    s->znorm = NULL;
}

/* Prepare motion q (row j at row_of(s, q, q_stride, j)) for zcos: into
 * s->scratch, at row j's offset, a_j = u_j / s_j (u_j the unit
 * standardised q_j, or 0 when that is a zero vector), and
 * s->scratch[values + j] b_j = m_j . a_j, so that z_j(v) . u_j = v . a_j - b_j
 * for any row v. */
static void zcos_prepare(const struct query_sim *s, const double *q, size_t q_stride)
{
    for (uint32_t j = 0; j < s->rows.n; j++) {
        const double *x = row_of(s, q, q_stride, j);
        size_t off = s->rows.off[j], n = s->rows.len[j];
        const double *c = s->center + off, *w = s->inv_scale + off;
        double *a = s->scratch + off, nrm = znorm_row(s, j, x), b = 0;
        for (size_t i = 0; i < n; i++) {
            a[i] = nrm > 0 ? (x[i] - c[i]) * w[i] / nrm * w[i] : 0.0;
            b += c[i] * a[i];
        }
        s->scratch[s->rows.values + j] = b;
    }
}

/* zcos of the prepared query against entry v (its values packed as the
 * rows lay them out) whose standardised row norms are vn[0 .. rows-1]: the
 * rows' cosines, weighted (1 each without blocks: the plain mean). */
static inline double zcos_against(const struct query_sim *s, const double *v, const double *vn)
{
    const struct index_rows *r = &s->rows;
    double sum = 0;
    for (uint32_t j = 0; j < r->n; j++)
        if (vn[j] > 0)
            sum += r->w[j] * ((vec_dot(v + r->off[j], s->scratch + r->off[j], r->len[j]) -
                               s->scratch[r->values + j]) / vn[j]);
    sum /= s->wsum;
    return sum > 1.0 ? 1.0 : (sum < -1.0 ? -1.0 : sum);
}

/* The similarity of motion a (axes at a, a + a_stride, ...; its shares
 * already renormalised into aw) and motion b (raw shares bs or NULL).
 * Shared by the scan and by query_similarity so both compute the same
 * numbers in the same order. */
static inline double sim_core(const struct query_sim *s, const double *a, size_t a_stride,
                              const double *aw, const double *b, size_t b_stride,
                              const double *bs)
{
    size_t n = s->dim;
    if (s->sim == INDEX_SIM_FIRST || s->k == 1)
        return clamp01(fabs(vec_dot(a, b, n)));
    double sum = 0;
    if (s->sim == INDEX_SIM_EROS) {
        for (uint32_t j = 0; j < s->k; j++)
            sum += s->weights[j] * fabs(vec_dot(a + j * a_stride, b + j * b_stride, n));
        return clamp01(sum);
    }
    double bw[INDEX_MAX_AXES];
    normalise_shares(bs, s->k, bw);
    for (uint32_t j = 0; j < s->k; j++)
        sum += 0.5 * (aw[j] + bw[j]) * fabs(vec_dot(a + j * a_stride, b + j * b_stride, n));
    return clamp01(sum);
}

/* Similarity of two motions for idxeval and tests (see query.h). */
double query_similarity(const struct query_sim *s, const double *a, size_t a_stride,
                        const double *as, const double *b, size_t b_stride,
                        const double *bs)
{
    double aw[INDEX_MAX_AXES];
    if (s->sim == INDEX_SIM_ZCOS) {
        /* b's rows packed as an entry's, so zcos_against sees what the
         * scan sees: the same numbers in the same order. */
        double bn[INDEX_MAX_AXES], sim;
        zcos_prepare(s, a, a_stride);
        for (uint32_t j = 0; j < s->rows.n; j++)
            bn[j] = znorm_row(s, j, row_of(s, b, b_stride, j));
        if (s->blocks || b_stride == s->dim)
            return zcos_against(s, b, bn);
        double *packed = malloc((size_t)s->rows.values * sizeof *packed);
        if (!packed)
            return 0.0;     /* only tests pass strided b; they have memory */
        for (uint32_t j = 0; j < s->rows.n; j++)
            memcpy(packed + s->rows.off[j], b + j * b_stride, s->rows.len[j] * sizeof *packed);
        sim = zcos_against(s, packed, bn);
        free(packed);
        return sim;
    }
    normalise_shares(as, s->k, aw);
    return sim_core(s, a, a_stride, aw, b, b_stride, bs);
}

/* acos(sim) in degrees: the angle_deg column and what -a compares. */
double query_angle_deg(double sim)
{
    return acos(sim > 1.0 ? 1.0 : (sim < -1.0 ? -1.0 : sim)) * (180.0 / M_PI);
}

/* Order of results: 1 when x ranks before y (higher sim, then the lower
 * entry number, so ties keep index order). */
static inline int ranks_before(const struct query_match *x, const struct query_match *y)
{
    return x->sim > y->sim || (x->sim == y->sim && x->entry < y->entry);
}

/* qsort comparator for best-first order. */
static int cmp_match(const void *pa, const void *pb)
{
    const struct query_match *a = pa, *b = pb;
    if (ranks_before(a, b))
        return -1;
    return ranks_before(b, a) ? 1 : 0;
}

/* Grow r to hold at least need matches. */
static int result_reserve(struct query_result *r, size_t need, struct diag *d)
{
    if (need <= r->cap)
        return 0;
    size_t cap = r->cap ? r->cap : 64;
    while (cap < need)
        cap *= 2;
    struct query_match *m = realloc(r->m, cap * sizeof *m);
    if (!m)
        return diag_set(d, 0, "Out of memory keeping %zu matches.", need);
    r->m = m;
    r->cap = cap;
    return 0;
}

/* Restore the heap order (worst match at the root) below slot i. */
static void heap_down(struct query_match *h, size_t n, size_t i)
{
    for (;;) {
        size_t l = 2 * i + 1, r = l + 1, w = i;
        if (l < n && ranks_before(&h[w], &h[l]))
            w = l;
        if (r < n && ranks_before(&h[w], &h[r]))
            w = r;
        if (w == i)
            return;
        struct query_match t = h[i];
        h[i] = h[w];
        h[w] = t;
        i = w;
    }
}

/* Restore the heap order above slot i after an insertion. */
static void heap_up(struct query_match *h, size_t i)
{
    while (i > 0) {
        size_t p = (i - 1) / 2;
        if (!ranks_before(&h[p], &h[i]))
            return;
        struct query_match t = h[i];
        h[i] = h[p];
        h[p] = t;
        i = p;
    }
}

/* Offer one (entry, sim) to the result: appended, or kept in the top-K
 * heap when o->top_k is set.  Entries arrive in increasing order, so a
 * newcomer tying the worst kept match ranks after it and is dropped. */
static inline int offer(struct query_result *r, const struct query_opts *o, uint64_t entry,
                        double sim, struct diag *d)
{
    if (o->top_k && r->count == o->top_k) {
        if (!(sim > r->m[0].sim))
            return 0;
        r->m[0].entry = entry;
        r->m[0].sim = sim;
        heap_down(r->m, r->count, 0);
        return 0;
    }
    if (r->count == r->cap && result_reserve(r, r->count + 1, d) < 0)
        return -1;
    r->m[r->count].entry = entry;
    r->m[r->count].sim = sim;
    r->count++;
    if (o->top_k)
        heap_up(r->m, r->count - 1);
    return 0;
}

/* One part of a scan: entries first .. end - 1 into r (appended, or its
 * top-K heap), with the query prepared in s (read only, so two parts run
 * at once). */
struct scan_part {
    const struct query_sim *s;
    const struct index *ix;
    const struct query *q;
    const struct query_opts *o;
    const double *qw, *y;
    double lo;
    uint64_t first, end;
    struct query_result *r;
    struct diag *d;
    int rc;
    struct index_check_part *check;     /* NULL, or the vectors checked as they are read */
};

/* Scan one part in storage order (the thread's body, or the caller's);
 * with p->check, a piece of entries at a time is checked (index.h) and
 * then scored while it is in cache. */
static void *scan_part(void *arg)
{
    struct scan_part *p = arg;
    const struct query_sim *s = p->s;
    const struct index *ix = p->ix;
    const struct query_opts *o = p->o;
    const double *vs = s->entry_shares, *proj = s->learn ? s->learn->projected : NULL;
    size_t n = s->dim, out = s->learn ? s->learn->out_dim : 0;
    double *buf = NULL;
    p->rc = 0;
    /* Floats not widened are read an entry at a time into buf, as the
     * doubles they are, so both storages rank alike. */
    if (!ix->vectors && !p->y && !(buf = malloc((size_t)s->stride * sizeof *buf))) {
        p->rc = diag_set(p->d, 0, "Out of memory.");
        return NULL;
    }
    for (uint64_t i = p->first; i < p->end; i++) {
        double sim;
        if (p->check && i == p->check->next)
            index_check_piece(ix, p->check, p->end, buf);
        const double *v = p->y ? NULL : index_entry(ix, i, buf);
        if (p->y)
            sim = learn_cosine(p->y, proj + i * out, out);
        else if (s->sim == INDEX_SIM_ZCOS)
            sim = zcos_against(s, v, s->znorm + i * s->rows.n);
        else if (s->k == 1)
            sim = clamp01(fabs(vec_dot(p->q->axes, v, n)));
        else
            sim = sim_core(s, p->q->axes, n, p->qw, v, n, vs ? vs + i * s->share_stride : NULL);
        if (o->threshold) {
            if (o->by_angle) {
                if (sim < p->lo || query_angle_deg(sim) > o->angle_deg)
                    continue;
            } else if (1.0 - sim > o->eps) {
                continue;
            }
        }
        if (offer(p->r, o, i, sim, p->d) < 0) {
            p->rc = -1;
            break;
        }
    }
    free(buf);
    return NULL;
}

/* Below this many entries a scan stays on one core (a thread costs more
 * than it saves). */
#define SCAN_SPLIT_MIN ((uint64_t)1 << 17)

/* Scan every entry once, keeping what o asks for; then sort only the kept
 * matches, best first.  A large index is scanned in two halves on two
 * cores, each keeping its own matches (its K best), merged and sorted by
 * the same total order (similarity, then entry), so the result is the
 * one-core result exactly.  With checking (ix itself, opened unchecked),
 * the vectors are checked as they are read, and the verdict is had before
 * the matches are merged or sorted: a bad entry's score (NaN, say) never
 * reaches the sort. */
static int scan(const struct query_sim *s, const struct index *ix, const struct query *q,
                const struct query_opts *o, struct query_result *r, struct diag *d,
                struct index *checking)
{
    struct index_check_part parts[2], *check = checking ? parts : NULL;
    size_t nparts = 2;
    double qw[INDEX_MAX_AXES];
    /* With an angle limit, a cheap cosine bound rejects most entries
     * before the exact acos test; the bound is loosened by a micro-degree
     * so rounding in cos() never rejects an entry the exact test keeps. */
    double lo = 0;
    if (o->threshold && o->by_angle)
        lo = o->angle_deg >= 90.0 ? 0.0 : cos((o->angle_deg + 1e-6) * (M_PI / 180.0));

    r->count = 0;
    if (o->top_k && result_reserve(r, o->top_k < ix->count ? o->top_k : ix->count, d) < 0)
        return -1;
    normalise_shares(q->shares, s->k, qw);
    const double *y = NULL;
    if (s->learn)
        y = query_learned_project(s, q->axes);
    else if (s->sim == INDEX_SIM_ZCOS)
        zcos_prepare(s, q->axes, s->dim);
    struct query_result r2 = {NULL, 0, 0};
    struct diag d2 = {0, ""};
    uint64_t half = ix->count / 2;
    struct scan_part one = {s, ix, q, o, qw, y, lo, 0, half, r, d, 0, check};
    struct scan_part two = {s, ix, q, o, qw, y, lo, half, ix->count, &r2, &d2, 0,
                            check ? check + 1 : NULL};
    parts[0] = index_check_part_at(0);
    parts[1] = index_check_part_at(half);
    if (!twocores_run(scan_part, &one, &two, ix->count >= SCAN_SPLIT_MIN)) {
        one.end = ix->count;    /* one core */
        scan_part(&one);
        nparts = 1;
    }
    int rc = one.rc;
    if (rc == 0 && two.rc < 0) {
        *d = d2;
        rc = -1;
    }
    if (rc == 0 && checking)
        rc = index_check_verdict(checking, parts, nparts, d);
    if (rc == 0 && r2.count && result_reserve(r, r->count + r2.count, d) < 0)
        rc = -1;
    if (rc == 0 && r2.count) {
        memcpy(r->m + r->count, r2.m, r2.count * sizeof *r->m);
        r->count += r2.count;
    }
    query_result_free(&r2);
    if (rc == 0 && r->count > 1)
        qsort(r->m, r->count, sizeof *r->m, cmp_match);
    if (rc == 0 && o->top_k && r->count > o->top_k)
        r->count = o->top_k;
    return rc;
}

/* Scan every entry once (query.h). */
int query_scan(const struct query_sim *s, const struct index *ix, const struct query *q,
               const struct query_opts *o, struct query_result *r, struct diag *d)
{
    return scan(s, ix, q, o, r, d, NULL);
}

/* Scan, checking the vectors of an index opened unchecked (query.h). */
int query_scan_checking(const struct query_sim *s, struct index *ix, const struct query *q,
                        const struct query_opts *o, struct query_result *r, struct diag *d)
{
    /* The learned scan reads the entries' projections, not the vectors. */
    if (!ix->unchecked || s->learn) {
        if (ix->unchecked && index_check_vectors(ix, d) < 0)
            return -1;
        return query_scan(s, ix, q, o, r, d);
    }
    return scan(s, ix, q, o, r, d, ix);
}

/* Does query_sim_init compute from the entries' values (query.h)? */
int query_sim_init_reads_vectors(const struct index *ix, enum index_sim sim)
{
    return sim == INDEX_SIM_ZCOS && !ix->has_stats;
}

/* Release a result's storage. */
void query_result_free(struct query_result *r)
{
    free(r->m);
    r->m = NULL;
    r->count = r->cap = 0;
}

/* Append one query to the list, growing it. */
static int list_push(struct query_list *ql, const double *axes, uint32_t naxes,
                     const double *shares, struct diag *d)
{
    if (ql->count == ql->cap) {
        size_t cap = ql->cap ? 2 * ql->cap : 16;
        struct query *q = realloc(ql->q, cap * sizeof *q);
        if (!q)
            return diag_set(d, 0, "Out of memory reading %zu queries.", ql->count + 1);
        ql->q = q;
        ql->cap = cap;
    }
    ql->q[ql->count].axes = axes;
    ql->q[ql->count].naxes = naxes;
    ql->q[ql->count].shares = shares;
    ql->count++;
    return 0;
}

/* Keep a matrix alive in the list (moves m's data; m is left empty). */
static int list_keep(struct query_list *ql, struct matrix *m, struct diag *d)
{
    if (ql->nmats == ql->mats_cap) {
        size_t cap = ql->mats_cap ? 2 * ql->mats_cap : 16;
        struct matrix *mm = realloc(ql->mats, cap * sizeof *mm);
        if (!mm) {
            matrix_free(m);
            return diag_set(d, 0, "Out of memory reading %zu query arrays.", ql->nmats + 1);
        }
        ql->mats = mm;
        ql->mats_cap = cap;
    }
    ql->mats[ql->nmats++] = *m;
    m->rows = m->cols = 0;
    m->data = NULL;
    return 0;
}

/* Check that array arr (m) is the kind of vector the index holds
 * (idxquery(1), QUERIES): k summary rows, exactly, for a summary index;
 * pairwise orthogonal rows (principal axes of one motion) for an axes
 * index.  A frames or map-weights matrix fails both. */
static int check_kind(const struct matrix *m, size_t arr, uint32_t axes, enum index_kind kind,
                      struct diag *d)
{
    const char *same = "make the query with the same pipeline and skeleton as the index";
    if (kind == INDEX_KIND_SUMMARY && m->rows != axes)
        return diag_set(d, 0, "Query array %zu is %zu x %zu, but the index holds %u x %zu summary "
                        "vectors (one motion each, not frames or map weights); %s.",
                        arr, m->rows, m->cols, axes, m->cols, same);
    if (m->rows < 2 || m->rows > INDEX_MAX_AXES * 4u)
        return m->rows <= 1 ? 0 : diag_set(d, 0, "Query array %zu is %zu x %zu: far more rows than "
                                           "an index entry has (%u), so frames or map weights, "
                                           "not index vectors; %s.", arr, m->rows, m->cols, axes,
                                           same);
    int ortho = index_rows_orthogonal(m->data, (uint32_t)m->rows, (uint32_t)m->cols);
    if (kind == INDEX_KIND_SUMMARY && ortho)
        return diag_set(d, 0, "Query array %zu has orthogonal rows, principal axes (pcavec), but the "
                        "index holds summary rows (matstat); %s.", arr, same);
    if (kind != INDEX_KIND_SUMMARY && !ortho)
        return diag_set(d, 0, "Query array %zu is %zu x %zu and its rows are not orthogonal, so they "
                        "are not the principal axes the index holds (frames, map weights or "
                        "summary rows?); %s.", arr, m->rows, m->cols, same);
    return 0;
}

/* Turn motion matrix number arr (kept as ql->mats[mi]) and its shares (or
 * NULL) into queries: with one axis per index entry and no shares, every
 * row is a query; otherwise the matrix is one motion, one query. */
static int list_motion(struct query_list *ql, size_t mi, const double *shares, size_t arr,
                       uint32_t axes, uint32_t need_axes, enum index_kind kind, struct diag *d)
{
    struct matrix *m = &ql->mats[mi];
    if (check_kind(m, arr, axes, kind, d) < 0)
        return -1;
    for (size_t i = 0; i < m->rows; i++) {
        double *row = MATRIX_ROW(m, i);
        double norm = sqrt(vec_dot(row, row, m->cols));
        if (!(norm > 0))
            return diag_set(d, 0, "Query array %zu, row %zu, is a zero vector; a query axis needs a direction.",
                            arr, i + 1);
        for (size_t j = 0; j < m->cols; j++)
            row[j] /= norm;
    }
    if (axes == 1 && !shares && kind != INDEX_KIND_SUMMARY) {
        for (size_t i = 0; i < m->rows; i++)
            if (list_push(ql, MATRIX_ROW(m, i), 1, NULL, d) < 0)
                return -1;
        return 0;
    }
    if (m->rows < need_axes)
        return diag_set(d, 0, "Query array %zu has %zu %s, but the similarity compares %u axes per entry.",
                        arr, m->rows, m->rows == 1 ? "axis" : "axes", need_axes);
    return list_push(ql, m->data, m->rows > INDEX_MAX_AXES ? INDEX_MAX_AXES : (uint32_t)m->rows,
                     shares, d);
}

/* Read the query stream (see query.h and idxquery(1)): arrays of dim
 * columns are motions; a 1 x r array right after an r-row motion (r other
 * than dim) holds that motion's variance shares. */
int query_list_read(struct query_list *ql, struct input *in, uint32_t dim, uint32_t axes,
                    uint32_t need_axes, enum index_kind kind, struct diag *d)
{
    struct matrix m = {0, 0, NULL};
    size_t arr = 0;
    int pending = 0;            /* ql->mats[nmats-1] is a motion awaiting its shares */
    memset(ql, 0, sizeof *ql);
    for (;;) {
        int rc = npy_read(in, &m, d);
        if (rc < 0)
            return -1;
        if (rc == 0)
            break;
        arr++;
        if (m.cols == dim) {
            if (pending && list_motion(ql, ql->nmats - 1, NULL, arr - 1, axes, need_axes, kind, d) < 0)
                goto fail;
            if (list_keep(ql, &m, d) < 0)
                return -1;
            pending = 1;
            continue;
        }
        if (pending && m.rows == 1 && m.cols == ql->mats[ql->nmats - 1].rows) {
            for (size_t j = 0; j < m.cols; j++) {
                if (m.data[j] < 0) {
                    diag_set(d, 0, "Query array %zu holds a negative variance share, %g.",
                             arr, m.data[j]);
                    goto fail;
                }
            }
            if (list_keep(ql, &m, d) < 0)
                return -1;
            if (list_motion(ql, ql->nmats - 2, ql->mats[ql->nmats - 1].data, arr - 1, axes,
                            need_axes, kind, d) < 0)
                return -1;
            pending = 0;
            continue;
        }
        if (pending)
            diag_set(d, 0, "Query array %zu is %zu x %zu: a query must have %u columns (the index dimension), "
                     "or be the 1 x %zu variance shares of the query before it.",
                     arr, m.rows, m.cols, dim, ql->mats[ql->nmats - 1].rows);
        else
            diag_set(d, 0, "Query array %zu is %zu x %zu: a query must have %u columns (the index dimension), not %zu; "
                     "the index and the query must come from the same pipeline and skeleton.",
                     arr, m.rows, m.cols, dim, m.cols);
        goto fail;
    }
    if (pending && list_motion(ql, ql->nmats - 1, NULL, arr, axes, need_axes, kind, d) < 0)
        return -1;
    if (arr == 0)
        return diag_set(d, 0, "The query input is empty; a .npy matrix of query vectors was expected.");
    return 0;
fail:
    matrix_free(&m);
    return -1;
}

/* Pack the blocks blk[0 .. nblocks-1] of one query (checked, rows
 * normalised) into one kept 1 x values matrix and push it as a query. */
static int blocks_push(struct query_list *ql, struct matrix *blk, const struct index_layout *l,
                       uint32_t values, size_t first_arr, struct diag *d)
{
    struct matrix packed;
    if (matrix_alloc(&packed, 1, values, d) < 0)
        return -1;
    double *p = packed.data;
    for (uint32_t b = 0; b < l->nblocks; b++) {
        for (size_t i = 0; i < blk[b].rows; i++, p += blk[b].cols) {
            const double *row = MATRIX_ROW(&blk[b], i);
            double norm = sqrt(vec_dot(row, row, blk[b].cols));
            if (!(norm > 0)) {
                matrix_free(&packed);
                return diag_set(d, 0, "Query array %zu, row %zu, is a zero vector; a summary row "
                                "needs a direction.", first_arr + b, i + 1);
            }
            for (size_t j = 0; j < blk[b].cols; j++)
                p[j] = row[j] / norm;
        }
    }
    if (list_keep(ql, &packed, d) < 0)
        return -1;
    return list_push(ql, ql->mats[ql->nmats - 1].data, 1, NULL, d);
}

/* Read the queries of an index whose entries are blocks (query.h): every
 * query is l->nblocks arrays in a row, each exactly its block's size. */
int query_list_read_blocks(struct query_list *ql, struct input *in, const struct index_layout *l,
                           struct diag *d)
{
    struct matrix blk[INDEX_MAX_BLOCKS];
    struct index_rows rows;
    char lay[256];
    size_t arr = 0;
    uint32_t have = 0;
    int rc = -1;
    memset(ql, 0, sizeof *ql);
    memset(blk, 0, sizeof blk);
    if (index_layout_rows(l, &rows, d) < 0)
        return -1;
    index_layout_format(l, 0, lay, sizeof lay);
    for (;;) {
        int got = npy_read(in, &blk[have], d);
        if (got < 0)
            goto done;
        if (got == 0)
            break;
        arr++;
        if (blk[have].rows != l->rows[have] || blk[have].cols != l->cols[have]) {
            diag_set(d, 0, "Query array %zu is %zu x %zu, but block %u of the index's entries is "
                     "%u x %u (the index's blocks: %s); make the query with the same pipeline as "
                     "the index.", arr, blk[have].rows, blk[have].cols, have + 1,
                     l->rows[have], l->cols[have], lay);
            goto done;
        }
        if (++have == l->nblocks) {
            if (blocks_push(ql, blk, l, rows.values, arr - have + 1, d) < 0)
                goto done;
            for (uint32_t b = 0; b < have; b++)
                matrix_free(&blk[b]);
            have = 0;
        }
    }
    if (have)
        diag_set(d, 0, "The query input ends after array %zu, inside a query: the index's entries "
                 "are %u blocks (%s), so every query is %u arrays.", arr, l->nblocks, lay,
                 l->nblocks);
    else if (arr == 0)
        diag_set(d, 0, "The query input is empty; %u .npy arrays per query (the blocks %s) "
                 "were expected.", l->nblocks, lay);
    else
        rc = 0;
done:
    for (uint32_t b = 0; b < l->nblocks; b++)
        matrix_free(&blk[b]);
    return rc;
}

/* Release the queries and the matrices they point into. */
void query_list_free(struct query_list *ql)
{
    for (size_t i = 0; i < ql->nmats; i++)
        matrix_free(&ql->mats[i]);
    free(ql->mats);
    free(ql->q);
    memset(ql, 0, sizeof *ql);
}
