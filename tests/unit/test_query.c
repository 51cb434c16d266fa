/* test_query.c - drives lib/index/query.c and lib/index/eval.c for tests/idxquery.bats,
 * tests/idxeval.bats and tests/bench/idxquery.sh.
 *
 *   test_query check GROUP     hand-computed checks on in-memory indexes;
 *                              GROUP: first kwas eros zcos scan angle topk
 *                              ties list eval parse (prints "ok N")
 *   test_query npy OUT R C V...      write an R x C .npy matrix (OUT '-': stdout)
 *   test_query mkindex OUT SIM[/KIND] K N SH ENTRY...   write an index with
 *                              the builder (KIND axes or summary, default
 *                              that of SIM); SH 1: entries carry shares; each
 *                              ENTRY is NAME LABEL, K*N values, K shares if SH
 *   test_query random IDX NPY COUNT N SEED [Q]  COUNT random unit vectors
 *                              of dimension N as an index IDX and as a
 *                              COUNT x N .npy NPY (same numbers); with Q,
 *                              also one random query vector as .npy Q
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "eval.h"
#include "index.h"
#include "io.h"
#include "npy.h"
#include "query.h"
#include "index_learn.h"
#include "check.h"

static struct diag qd;         /* for calls that cannot fail here */


#define NEAR(a, b) CHECK_EXPR(fabs((a) - (b)) < 1e-12)

/* An index assembled by hand from arrays (the public fields query.c
 * scans); names and labels are not needed by the scan. */
static struct index hand_index(uint32_t dim, uint32_t axes, uint64_t count,
                               const double *v, const double *shares)
{
    struct index ix;
    memset(&ix, 0, sizeof ix);
    ix.dim = dim;
    ix.axes = axes;
    ix.count = count;
    ix.sim = INDEX_SIM_FIRST;
    ix.has_shares = shares != NULL;
    ix.vectors = v;
    ix.shares = shares;
    return ix;
}

/* first: |cos| of the first axes, sign ignored, other axes ignored. */
static void check_first(void)
{
    double v[] = {0.6, 0.8, 0, 0, 0, 1,      /* entry 0: axes (0.6,0.8,0), (0,0,1) */
                  -0.6, 0.8, 0, 1, 0, 0};    /* entry 1: sign flipped */
    double q[] = {1, 0, 0, 0, 1, 0};
    struct index ix = hand_index(3, 2, 2, v, NULL);
    struct query_sim s;
    CHECK_EXPR(query_sim_init(&s, &ix, INDEX_SIM_FIRST, &qd) == 0);
    CHECK_EXPR(s.k == 1);
    NEAR(query_similarity(&s, q, 3, NULL, v, 3, NULL), 0.6);
    NEAR(query_similarity(&s, q, 3, NULL, v + 6, 3, NULL), 0.6);
    /* rounding past 1 is clamped */
    double a[] = {1.0000000000000002, 0, 0};
    CHECK_EXPR(query_similarity(&s, a, 3, NULL, a, 3, NULL) == 1.0);
}

/* The two-axis pair of the kwas and eros checks: q = e1, e2; v with
 * |cos| 0.8 on the first pair and 0.5 on the second. */
static const double KQ[] = {1, 0, 0, 0, 1, 0};
static double KV[6];

/* Fill KV (sqrt is not a constant expression in C). */
static void make_kv(void)
{
    double v[6] = {0.8, 0.6, 0, 0, -0.5, sqrt(0.75)};
    memcpy(KV, v, sizeof v);
}

/* kwas: w_i = (qs_i + vs_i) / 2 of shares renormalised over the k axes. */
static void check_kwas(void)
{
    make_kv();
    double qs[] = {0.6, 0.2}, vs[] = {0.4, 0.1};
    struct index ix = hand_index(3, 2, 1, KV, vs);
    struct query_sim s;
    CHECK_EXPR(query_sim_init(&s, &ix, INDEX_SIM_KWAS, &qd) == 0);
    CHECK_EXPR(s.k == 2);
    /* qs -> (0.75, 0.25), vs -> (0.8, 0.2): w = (0.775, 0.225) */
    NEAR(query_similarity(&s, KQ, 3, qs, KV, 3, vs), 0.775 * 0.8 + 0.225 * 0.5);
    /* no query shares: q counts as (0.5, 0.5): w = (0.65, 0.35) */
    NEAR(query_similarity(&s, KQ, 3, NULL, KV, 3, vs), 0.65 * 0.8 + 0.35 * 0.5);
    /* no entry shares: w = (0.625, 0.375) */
    NEAR(query_similarity(&s, KQ, 3, qs, KV, 3, NULL), 0.625 * 0.8 + 0.375 * 0.5);
    /* none at all: the mean |cos| */
    NEAR(query_similarity(&s, KQ, 3, NULL, KV, 3, NULL), 0.65);
    /* symmetric, and 1 for a motion against itself */
    CHECK_EXPR(query_similarity(&s, KQ, 3, qs, KV, 3, vs) == query_similarity(&s, KV, 3, vs, KQ, 3, qs));
    NEAR(query_similarity(&s, KV, 3, vs, KV, 3, vs), 1.0);
    /* shares summing to zero count as equal shares */
    double z[] = {0, 0};
    NEAR(query_similarity(&s, KQ, 3, z, KV, 3, z), 0.65);
    /* the scan computes the same number */
    struct query q = {KQ, 2, qs};
    struct query_opts o = {0, 0, 0, 0, 0};
    struct query_result r = {NULL, 0, 0};
    CHECK_EXPR(query_scan(&s, &ix, &q, &o, &r, NULL) == 0);
    CHECK_EXPR(r.count == 1);
    NEAR(r.m[0].sim, 0.775 * 0.8 + 0.225 * 0.5);
    query_result_free(&r);
}

/* eros: weights = mean over the index entries of their renormalised
 * shares; the query's shares play no part. */
static void check_eros(void)
{
    make_kv();
    double v[12];
    memcpy(v, KV, sizeof KV);
    memcpy(v + 6, KQ, sizeof KQ);
    double vs[] = {0.4, 0.1, 0.3, 0.3};          /* (0.8, 0.2) and (0.5, 0.5) */
    struct index ix = hand_index(3, 2, 2, v, vs);
    struct query_sim s;
    CHECK_EXPR(query_sim_init(&s, &ix, INDEX_SIM_EROS, &qd) == 0);
    NEAR(s.weights[0], 0.65);
    NEAR(s.weights[1], 0.35);
    double qs[] = {0.9, 0.01};
    NEAR(query_similarity(&s, KQ, 3, qs, v, 3, vs), 0.65 * 0.8 + 0.35 * 0.5);
    NEAR(query_similarity(&s, KQ, 3, NULL, v, 3, NULL), 0.65 * 0.8 + 0.35 * 0.5);
    /* without shares in the index: equal weights */
    struct index ix2 = hand_index(3, 2, 2, v, NULL);
    CHECK_EXPR(query_sim_init(&s, &ix2, INDEX_SIM_EROS, &qd) == 0);
    NEAR(s.weights[0], 0.5);
    NEAR(query_similarity(&s, KQ, 3, qs, v, 3, NULL), 0.65);
    /* one axis per entry: every similarity is |cos| */
    struct index ix1 = hand_index(3, 1, 2, v, vs);
    CHECK_EXPR(query_sim_init(&s, &ix1, INDEX_SIM_EROS, &qd) == 0);
    CHECK_EXPR(s.k == 1);
    NEAR(query_similarity(&s, KQ, 3, NULL, v, 3, NULL), 0.8);
}

/* Five 2-D entries at |cos| 1, 0.75, 0.5, 0.75, 0 from q = (1, 0). */
static double SV[10];
static const double SQ[] = {1, 0};

static struct index scan_index(void)
{
    double c[] = {1, -0.75, 0.5, 0.75, 0};
    for (int i = 0; i < 5; i++) {
        SV[2 * i] = c[i];
        SV[2 * i + 1] = sqrt(1 - c[i] * c[i]);
    }
    return hand_index(2, 1, 5, SV, NULL);
}

/* Small deterministic generator for the randomised checks and the bench. */
static uint64_t rng_state;
static double rng_uniform(void)
{
    rng_state = rng_state * 6364136223846793005ULL + 1442695040888963407ULL;
    return ((rng_state >> 11) + 0.5) / 9007199254740992.0;
}

/* Cosine of the 2-D vectors (x0 / a, x1 / b) and (y0 / a, y1 / b): zcos's
 * row cosine with column scales a and b and zero means. */
static double cos_scaled(const double *x, const double *y, double a, double b)
{
    double u0 = x[0] / a, u1 = x[1] / b, w0 = y[0] / a, w1 = y[1] / b;
    double nu = sqrt(u0 * u0 + u1 * u1), nw = sqrt(w0 * w0 + w1 * w1);
    return nu > 0 && nw > 0 ? (u0 * w0 + u1 * w1) / (nu * nw) : 0.0;
}

/* zcos on a four-entry, two-row index of dimension 2 whose column means
 * are 0: row 0 is (+-0.6, +-0.8), column stds 0.6 and 0.8, median 0.7, so
 * the shrunk scales are a = sqrt(0.6^2 + 0.35^2), b = sqrt(0.8^2 + 0.35^2);
 * row 1 is e1, e2, -e1, -e2, both stds sqrt(0.5), so its z is a multiple
 * of x and the cosines are the plain ones. */
static void check_zcos(void)
{
    static const double v[] = {0.6, 0.8, 1, 0,     0.6, -0.8, 0, 1,
                               -0.6, 0.8, -1, 0,   -0.6, -0.8, 0, -1};
    const double a = sqrt(0.36 + 0.35 * 0.35), b = sqrt(0.64 + 0.35 * 0.35);
    struct index ix = hand_index(2, 2, 4, v, NULL);
    struct query_sim s;
    CHECK_EXPR(query_sim_init(&s, &ix, INDEX_SIM_ZCOS, &qd) == 0);
    CHECK_EXPR(s.k == 2);
    NEAR(s.inv_scale[0], 1 / a);
    NEAR(s.inv_scale[1], 1 / b);
    NEAR(s.inv_scale[2], 1 / sqrt(0.5 + 0.125));
    NEAR(s.znorm[0], sqrt(0.36 / (a * a) + 0.64 / (b * b)));
    NEAR(s.znorm[1], 1 / sqrt(0.625));
    /* row 0 by the scales, row 1 plain */
    NEAR(query_similarity(&s, v, 2, NULL, v + 4, 2, NULL), (cos_scaled(v, v + 4, a, b) + 0) / 2);
    NEAR(query_similarity(&s, v, 2, NULL, v + 8, 2, NULL), (cos_scaled(v, v + 8, a, b) - 1) / 2);
    NEAR(query_similarity(&s, v, 2, NULL, v + 12, 2, NULL), (cos_scaled(v, v + 12, a, b) + 0) / 2);
    NEAR(query_similarity(&s, v, 2, NULL, v, 2, NULL), 1.0);
    /* rows given with a stride (the packed copy path) */
    double wide[] = {0.6, 0.8, 9, 1, 0, 9};
    NEAR(query_similarity(&s, v + 4, 2, NULL, wide, 3, NULL), query_similarity(&s, v + 4, 2, NULL, v, 2, NULL));
    /* a query: row 0 (1, 0), row 1 (0.6, 0.8) */
    double q[] = {1, 0, 0.6, 0.8};
    NEAR(query_similarity(&s, q, 2, NULL, v, 2, NULL), (cos_scaled(q, v, a, b) + 0.6) / 2);
    NEAR(query_similarity(&s, q, 2, NULL, v + 4, 2, NULL), (cos_scaled(q, v + 4, a, b) + 0.8) / 2);
    NEAR(query_similarity(&s, q, 2, NULL, v + 8, 2, NULL), -(cos_scaled(q, v, a, b) + 0.6) / 2);
    NEAR(query_similarity(&s, q, 2, NULL, v + 12, 2, NULL), -(cos_scaled(q, v + 4, a, b) + 0.8) / 2);
    /* the scan agrees bit for bit and ranks e1 e0 (eps 1: sim >= 0) */
    struct query qq = {q, 2, NULL};
    struct query_opts o = {1, 0, 1.0, 0, 0}, all = {0, 0, 0, 0, 0};
    struct query_result r = {NULL, 0, 0};
    CHECK_EXPR(query_scan(&s, &ix, &qq, &o, &r, NULL) == 0);
    CHECK_EXPR(r.count == 2 && r.m[0].entry == 1 && r.m[1].entry == 0);
    CHECK_EXPR(r.count == 2 && r.m[0].sim == query_similarity(&s, q, 2, NULL, v + 4, 2, NULL));
    CHECK_EXPR(query_scan(&s, &ix, &qq, &all, &r, NULL) == 0);
    CHECK_EXPR(r.count == 4 && r.m[2].entry == 2 && r.m[3].entry == 3);
    NEAR(query_angle_deg(r.m[3].sim), 180 - query_angle_deg(r.m[0].sim));
    /* a query row equal to the column means standardises to zero: cos 0 */
    double zq[] = {0, 0, 1, 0};
    NEAR(query_similarity(&s, zq, 2, NULL, v, 2, NULL), 0.5);
    query_result_free(&r);
    query_sim_free(&s);

    /* a constant column (the third is always 0) is scaled by half the
     * median deviation of the others, sqrt(0.5) / 2: it counts in the
     * query's norm but cannot reorder the entries */
    static const double c3[] = {1, 0, 0, 0, 1, 0, -1, 0, 0, 0, -1, 0};
    double q3[] = {0.6, 0, 0.8};
    struct index ix3 = hand_index(3, 1, 4, c3, NULL);
    CHECK_EXPR(query_sim_init(&s, &ix3, INDEX_SIM_ZCOS, &qd) == 0);
    NEAR(s.inv_scale[2], 2 / sqrt(0.5));
    double z0 = 0.6 / sqrt(0.625), z2 = 0.8 * 2 / sqrt(0.5), c = z0 / sqrt(z0 * z0 + z2 * z2);
    NEAR(query_similarity(&s, q3, 3, NULL, c3, 3, NULL), c);
    NEAR(query_similarity(&s, q3, 3, NULL, c3 + 3, 3, NULL), 0.0);
    NEAR(query_similarity(&s, q3, 3, NULL, c3 + 6, 3, NULL), -c);
    query_sim_free(&s);

    /* one entry: nothing varies, every z is zero, every zcos 0 */
    struct index ix1 = hand_index(3, 1, 1, c3, NULL);
    CHECK_EXPR(query_sim_init(&s, &ix1, INDEX_SIM_ZCOS, &qd) == 0);
    CHECK_EXPR(query_similarity(&s, c3, 3, NULL, c3, 3, NULL) == 0.0);
    query_sim_free(&s);

    /* the robust scale: the median of the non-constant deviations */
    double sd[] = {0.3, 0, 0.1, 1e-13, 0.2, 5}, tmp[6];
    NEAR(zcos_median_scale(sd, 6, tmp), 0.25);
    NEAR(zcos_median_scale(sd, 5, tmp), 0.2);
    CHECK_EXPR(zcos_median_scale(sd + 1, 1, tmp) == 0.0);
}

/* A hijack by a near-constant column: twelve entries of dimension 6
 * whose last column barely varies (spread 1e-8, like a joint that never
 * moves in the library).  Queries from outside equal an entry except in that column.
 * With each column scaled by its own spread the column's z-score (about
 * 10^6 here) swamps the rest and one entry becomes every query's top hit;
 * shrunk towards the median spread, each query finds the entry it comes
 * from. */
static void check_zcos_hijack(void)
{
    enum { N = 12, D = 6 };
    double v[N * D], q[D];
    rng_state = 7;
    for (int i = 0; i < N; i++) {
        double *x = v + i * D;
        for (int c = 0; c < D - 1; c++)
            x[c] = rng_uniform() - 0.5;
        x[D - 1] = 0.3 + 1e-8 * (rng_uniform() - 0.5);
    }
    struct index ix = hand_index(D, 1, N, v, NULL);
    struct query_sim s;
    struct query_opts top1 = {0, 0, 0, 0, 1};
    struct query_result r = {NULL, 0, 0};
    CHECK_EXPR(query_sim_init(&s, &ix, INDEX_SIM_ZCOS, &qd) == 0);
    /* the near-constant column's weight is at most 2 / median, not 1e8 */
    CHECK_EXPR(s.inv_scale[D - 1] < 100);
    int own = 0;
    uint64_t first = N;
    int same = 1;
    for (int i = 0; i < N; i++) {
        memcpy(q, v + i * D, sizeof q);
        q[D - 1] += 0.05;
        struct query qq = {q, 1, NULL};
        CHECK_EXPR(query_scan(&s, &ix, &qq, &top1, &r, NULL) == 0);
        own += r.count == 1 && r.m[0].entry == (uint64_t)i;
        if (first == N)
            first = r.m[0].entry;
        same &= r.m[0].entry == first;
    }
    CHECK_EXPR(own == N);
    CHECK_EXPR(!same);
    query_result_free(&r);
    query_sim_free(&s);
}

/* Run one scan of the five-entry index; returns entries as a string. */
static const char *scan5(struct query_opts o)
{
    static char buf[64];
    struct index ix = scan_index();
    struct query_sim s;
    struct query q = {SQ, 1, NULL};
    struct query_result r = {NULL, 0, 0};
    CHECK_EXPR(query_sim_init(&s, &ix, INDEX_SIM_FIRST, &qd) == 0);
    CHECK_EXPR(query_scan(&s, &ix, &q, &o, &r, NULL) == 0);
    buf[0] = '\0';
    for (size_t i = 0; i < r.count; i++)
        snprintf(buf + strlen(buf), sizeof buf - strlen(buf), "%s%llu", i ? " " : "",
                 (unsigned long long)r.m[i].entry);
    query_result_free(&r);
    return buf;
}

/* Epsilon matching, at and just inside the boundary (1 - 0.75 = 0.25 and
 * 1 - 0.5 = 0.5 are exact in binary). */
static void check_scan(void)
{
    struct query_opts o = {1, 0, 0.25, 0, 0};
    CHECK_EXPR(!strcmp(scan5(o), "0 1 3"));
    o.eps = 0.2499999999;
    CHECK_EXPR(!strcmp(scan5(o), "0"));
    o.eps = 0.5;
    CHECK_EXPR(!strcmp(scan5(o), "0 1 3 2"));
    o.eps = 0;
    CHECK_EXPR(!strcmp(scan5(o), "0"));
    o.eps = 1;
    CHECK_EXPR(!strcmp(scan5(o), "0 1 3 2 4"));
    /* no threshold, no K: everything, best first */
    struct query_opts all = {0, 0, 0, 0, 0};
    CHECK_EXPR(!strcmp(scan5(all), "0 1 3 2 4"));
}

/* Angle matching: acos(0.75) = 41.409622109270863 degrees, acos(0) = 90. */
static void check_angle(void)
{
    struct query_opts o = {1, 1, 0, 41.40962210927087, 0};
    CHECK_EXPR(!strcmp(scan5(o), "0 1 3"));
    o.angle_deg = 41.4096221092708;
    CHECK_EXPR(!strcmp(scan5(o), "0"));
    o.angle_deg = 90;
    CHECK_EXPR(!strcmp(scan5(o), "0 1 3 2 4"));
    o.angle_deg = 89.9999;
    CHECK_EXPR(!strcmp(scan5(o), "0 1 3 2"));
    o.angle_deg = 0;
    CHECK_EXPR(!strcmp(scan5(o), "0"));
    NEAR(query_angle_deg(0.5), 60.0);
    CHECK_EXPR(query_angle_deg(1.0) == 0.0);
    CHECK_EXPR(query_angle_deg(0.0) == 90.0);
}

/* Top K alone and combined with a threshold. */
static void check_topk(void)
{
    struct query_opts o = {0, 0, 0, 0, 2};
    CHECK_EXPR(!strcmp(scan5(o), "0 1"));
    o.top_k = 1;
    CHECK_EXPR(!strcmp(scan5(o), "0"));
    o.top_k = 5;
    CHECK_EXPR(!strcmp(scan5(o), "0 1 3 2 4"));
    o.top_k = 100;
    CHECK_EXPR(!strcmp(scan5(o), "0 1 3 2 4"));
    struct query_opts oe = {1, 0, 0.25, 0, 2};
    CHECK_EXPR(!strcmp(scan5(oe), "0 1"));
    oe.top_k = 10;
    CHECK_EXPR(!strcmp(scan5(oe), "0 1 3"));
    oe.eps = 0.1;
    CHECK_EXPR(!strcmp(scan5(oe), "0"));
}


/* Ties and the heap: many equal similarities; the top K must equal the
 * first K of the full sort (higher sim first, then entry order), for
 * every K. */
static void check_ties(void)
{
    enum { N = 500 };
    static double v[2 * N];
    rng_state = 7;
    for (int i = 0; i < N; i++) {
        double c = floor(rng_uniform() * 8) / 8;    /* 8 distinct values */
        v[2 * i] = c;
        v[2 * i + 1] = sqrt(1 - c * c);
    }
    struct index ix = hand_index(2, 1, N, v, NULL);
    struct query_sim s;
    struct query q = {SQ, 1, NULL};
    struct query_result all = {NULL, 0, 0}, top = {NULL, 0, 0};
    CHECK_EXPR(query_sim_init(&s, &ix, INDEX_SIM_FIRST, &qd) == 0);
    struct query_opts o = {0, 0, 0, 0, 0};
    CHECK_EXPR(query_scan(&s, &ix, &q, &o, &all, NULL) == 0);
    CHECK_EXPR(all.count == N);
    int ordered = 1;
    for (size_t i = 1; i < all.count; i++)
        if (all.m[i - 1].sim < all.m[i].sim ||
            (all.m[i - 1].sim == all.m[i].sim && all.m[i - 1].entry >= all.m[i].entry))
            ordered = 0;
    CHECK_EXPR(ordered);
    int same = 1;
    for (uint64_t k = 1; k <= N + 3; k += 7) {
        o.top_k = k;
        CHECK_EXPR(query_scan(&s, &ix, &q, &o, &top, NULL) == 0);
        if (top.count != (k < N ? k : N))
            same = 0;
        for (size_t i = 0; i < top.count; i++)
            if (top.m[i].entry != all.m[i].entry || top.m[i].sim != all.m[i].sim)
                same = 0;
    }
    CHECK_EXPR(same);
    query_result_free(&all);
    query_result_free(&top);
}

/* Append one .npy array to a memory stream. */
static void put_npy(FILE *fp, size_t r, size_t c, const double *v)
{
    if (npy_write_data(fp, r, c, v) != 0) {
        perror("npy_write_data");
        exit(2);
    }
}

/* Read a stream built by build() as queries; returns the rc. */
static int read_list_kind(const char *buf, size_t len, uint32_t dim, uint32_t axes,
                          uint32_t need, enum index_kind kind, struct query_list *ql,
                          struct diag *d)
{
    struct input in;
    input_open_memory(&in, buf, len, "mem");
    int rc = query_list_read(ql, &in, dim, axes, need, kind, d);
    input_close(&in);
    return rc;
}

/* read_list_kind for an index of principal axes. */
static int read_list(const char *buf, size_t len, uint32_t dim, uint32_t axes, uint32_t need,
                     struct query_list *ql, struct diag *d)
{
    struct input in;
    input_open_memory(&in, buf, len, "mem");
    int rc = query_list_read(ql, &in, dim, axes, need, INDEX_KIND_AXES, d);
    input_close(&in);
    return rc;
}

/* How query streams turn into queries (idxquery(1), QUERIES). */
static void check_list(void)
{
    char *buf;
    size_t len;
    struct query_list ql;
    struct diag d = {0, ""};
    double m3[] = {3, 4, 0, 0, 0, 2, 4, -3, 0};     /* orthogonal rows: axes */
    double sh[] = {0.7, 0.2, 0.1}, neg[] = {0.5, -0.1};

    /* one axis per entry: every row a query, normalised */
    FILE *fp = open_memstream(&buf, &len);
    put_npy(fp, 3, 3, m3);
    put_npy(fp, 1, 3, m3);
    fclose(fp);
    CHECK_EXPR(read_list(buf, len, 3, 1, 1, &ql, &d) == 0);
    CHECK_EXPR(ql.count == 4);
    NEAR(ql.q[0].axes[0], 0.6);
    NEAR(ql.q[0].axes[1], 0.8);
    NEAR(ql.q[1].axes[2], 1.0);
    CHECK_EXPR(ql.q[2].naxes == 1 && ql.q[3].shares == NULL);
    query_list_free(&ql);
    free(buf);

    /* a matrix followed by its shares is one motion, one query */
    fp = open_memstream(&buf, &len);
    put_npy(fp, 3, 3, m3);
    put_npy(fp, 1, 3, sh);          /* 3 columns = dim: read as a query */
    put_npy(fp, 2, 3, m3);
    put_npy(fp, 1, 2, sh);          /* shares of the 2 x 3 */
    fclose(fp);
    CHECK_EXPR(read_list(buf, len, 3, 1, 1, &ql, &d) == 0);
    CHECK_EXPR(ql.count == 5);
    CHECK_EXPR(ql.q[4].shares != NULL && ql.q[4].naxes == 2);
    query_list_free(&ql);
    /* k = 2 and first: each matrix is one query, one axis needed */
    CHECK_EXPR(read_list(buf, len, 3, 2, 1, &ql, &d) == 0);
    CHECK_EXPR(ql.count == 3);
    CHECK_EXPR(ql.q[0].naxes == 3 && ql.q[0].shares == NULL);
    CHECK_EXPR(ql.q[1].naxes == 1 && ql.q[1].shares == NULL);
    CHECK_EXPR(ql.q[2].naxes == 2 && ql.q[2].shares[0] == 0.7);
    query_list_free(&ql);
    /* k = 2 with kwas: the 1 x 3 motion has too few axes */
    CHECK_EXPR(read_list(buf, len, 3, 2, 2, &ql, &d) < 0);
    CHECK_EXPR(strstr(d.msg, "Query array 2 has 1 axis, but the similarity compares 2") != NULL);
    query_list_free(&ql);
    free(buf);

    /* errors: width, zero row, negative share, empty */
    fp = open_memstream(&buf, &len);
    put_npy(fp, 1, 4, m3);
    fclose(fp);
    CHECK_EXPR(read_list(buf, len, 3, 1, 1, &ql, &d) < 0);
    CHECK_EXPR(strstr(d.msg, "Query array 1 is 1 x 4: a query must have 3 columns") != NULL);
    query_list_free(&ql);
    free(buf);
    fp = open_memstream(&buf, &len);
    put_npy(fp, 2, 3, m3 + 3);
    put_npy(fp, 2, 2, m3);
    fclose(fp);
    CHECK_EXPR(read_list(buf, len, 3, 1, 1, &ql, &d) < 0);
    CHECK_EXPR(strstr(d.msg, "or be the 1 x 2 variance shares") != NULL);
    query_list_free(&ql);
    free(buf);
    double zero[] = {1, 0, 0, 0, 0, 0};
    fp = open_memstream(&buf, &len);
    put_npy(fp, 2, 3, zero);
    fclose(fp);
    CHECK_EXPR(read_list(buf, len, 3, 1, 1, &ql, &d) < 0);
    CHECK_EXPR(strstr(d.msg, "row 2, is a zero vector") != NULL);
    query_list_free(&ql);
    free(buf);
    fp = open_memstream(&buf, &len);
    put_npy(fp, 2, 3, m3);
    put_npy(fp, 1, 2, neg);
    fclose(fp);
    CHECK_EXPR(read_list(buf, len, 3, 2, 2, &ql, &d) < 0);
    CHECK_EXPR(strstr(d.msg, "negative variance share, -0.1") != NULL);
    query_list_free(&ql);
    free(buf);
    CHECK_EXPR(read_list("", 0, 3, 1, 1, &ql, &d) < 0);
    CHECK_EXPR(strstr(d.msg, "The query input is empty") != NULL);
    query_list_free(&ql);

    /* kinds: an axes index wants orthogonal rows, so a frames-like
     * matrix (rows not orthogonal) is refused, and so are far more rows
     * than any motion's axes */
    double frames[] = {1, 2, 3, 1, 2, 4, 1, 3, 3};
    fp = open_memstream(&buf, &len);
    put_npy(fp, 3, 3, frames);
    fclose(fp);
    CHECK_EXPR(read_list(buf, len, 3, 1, 1, &ql, &d) < 0);
    CHECK_EXPR(strstr(d.msg, "Query array 1 is 3 x 3 and its rows are not orthogonal") != NULL);
    CHECK_EXPR(strstr(d.msg, "same pipeline and skeleton as the index") != NULL);
    query_list_free(&ql);
    /* a summary index of 2 rows takes exactly 2 rows, not orthogonal */
    CHECK_EXPR(read_list_kind(buf, len, 3, 2, 2, INDEX_KIND_SUMMARY, &ql, &d) < 0);
    CHECK_EXPR(strstr(d.msg, "Query array 1 is 3 x 3, but the index holds 2 x 3 summary vectors") != NULL);
    query_list_free(&ql);
    free(buf);
    fp = open_memstream(&buf, &len);
    put_npy(fp, 2, 3, frames);
    put_npy(fp, 2, 3, m3);
    fclose(fp);
    CHECK_EXPR(read_list_kind(buf, len, 3, 2, 2, INDEX_KIND_SUMMARY, &ql, &d) < 0);
    CHECK_EXPR(strstr(d.msg, "Query array 2 has orthogonal rows, principal axes (pcavec), but the index "
                        "holds summary rows") != NULL);
    query_list_free(&ql);
    free(buf);
    /* a one-row summary index: one 1 x n query per array, not every row */
    fp = open_memstream(&buf, &len);
    put_npy(fp, 1, 3, frames);
    put_npy(fp, 1, 3, m3);
    fclose(fp);
    CHECK_EXPR(read_list_kind(buf, len, 3, 1, 1, INDEX_KIND_SUMMARY, &ql, &d) == 0);
    CHECK_EXPR(ql.count == 2 && ql.q[0].naxes == 1);
    query_list_free(&ql);
    free(buf);
    /* 300 rows: frames, whatever they hold */
    double *big = calloc(300 * 3, sizeof *big);
    for (int i = 0; i < 300; i++)
        big[3 * i + i % 3] = 1;
    fp = open_memstream(&buf, &len);
    put_npy(fp, 300, 3, big);
    fclose(fp);
    CHECK_EXPR(read_list(buf, len, 3, 1, 1, &ql, &d) < 0);
    CHECK_EXPR(strstr(d.msg, "Query array 1 is 300 x 3: far more rows than an index entry has (1)") != NULL);
    query_list_free(&ql);
    free(buf);
    free(big);
}

/* Leave-one-out on six 2-D entries whose rankings are known by hand:
 *   a1 (1,0)  a2 (cos 10deg)  a3 (cos 80deg)   class a
 *   b1 (0,1)  b2 (cos 85deg)                   class b
 *   c1 (cos 45deg)                             class c (one member)
 * (angles from the x axis; |cos| between two = |cos(difference)|). */
static void check_eval(void)
{
    static const double deg[] = {0, 10, 80, 90, 85, 45};
    static const char *const lab[] = {"a", "a", "a", "b", "b", "c"};
    double v[12];
    for (int i = 0; i < 6; i++) {
        v[2 * i] = cos(deg[i] * M_PI / 180);
        v[2 * i + 1] = sin(deg[i] * M_PI / 180);
    }
    struct index ix = hand_index(2, 1, 6, v, NULL);
    /* eps 0.02: 1 - cos(10deg) = 0.0152 and 1 - cos(5deg) = 0.0038 are
     * in, 1 - cos(35deg) = 0.18 out.  Retrieved sets:
     *   a1 {a2}  a2 {a1}  a3 {b1 (10deg), b2 (5deg)}  b1 {b2, a3}  b2 {b1, a3}
     * a: P = (1 + 1 + 0) / 3, R = (1/2 + 1/2 + 0) / 3;
     * b: P = (1/2 + 1/2) / 2, R = 1. */
    double eps[] = {0.02, 0};
    struct eval_opts o = {INDEX_SIM_FIRST, 0, eps, 2, 2, 5, NULL, NULL};
    struct eval_result r;
    struct diag d = {0, ""};
    CHECK_EXPR(eval_run(&ix, lab, &o, &r, &d) == 0);
    CHECK_EXPR(r.nclasses == 2 && r.excluded_classes == 1 && r.queries == 5);
    CHECK_EXPR(!strcmp(r.c[0].label, "a") && !strcmp(r.c[1].label, "b"));
    NEAR(r.c[0].precision[0], 2.0 / 3);
    NEAR(r.c[0].recall[0], 1.0 / 3);
    NEAR(r.c[0].f1[0], 2 * (2.0 / 3) * (1.0 / 3) / (1.0));
    NEAR(r.c[1].precision[0], 0.5);
    NEAR(r.c[1].recall[0], 1.0);
    NEAR(r.c[1].f1[0], 2 * 0.5 / 1.5);
    /* eps 0: nothing retrieved, precision 0 by definition */
    NEAR(r.c[0].precision[1], 0);
    NEAR(r.c[1].recall[1], 0);
    NEAR(r.macro_p[0], (2.0 / 3 + 0.5) / 2);
    NEAR(r.macro_f1[0], (r.c[0].f1[0] + r.c[1].f1[0]) / 2);
    CHECK_EXPR(r.c[0].best == 0 && r.macro_best == 0);
    /* Rankings (by angle difference):
     *   a1: a2(10) c1(45) a3(80) b2(85) b1(90)      AP = (1/1 + 2/3) / 2
     *   a2: a1(10) c1(35) a3(70) b2(75) b1(80)      AP = (1 + 2/3) / 2
     *   a3: b1(10) b2(5)->b2 first: b2(5) b1(10) c1(35) a2(70) a1(80)
     *                                               AP = (1/4 + 2/5) / 2
     *   b1: b2(5) a3(10) c1(45) a2(80) a1(90)       AP = 1
     *   b2: b1(5) a3(5, tie: a3 is entry 2 < b1's 3) -> a3 b1 ...
     *                                               AP = 1/2 */
    double ap_a = ((1 + 2.0 / 3) / 2 * 2 + (0.25 + 0.4) / 2) / 3, ap_b = (1 + 0.5) / 2;
    /* the b2 tie: cos(5deg) from 85-80 and 90-85 may differ in the last
     * bit; take whichever order the numbers give */
    struct query_sim s;
    CHECK_EXPR(query_sim_init(&s, &ix, INDEX_SIM_FIRST, &qd) == 0);
    double s_a3 = query_similarity(&s, v + 4, 2, NULL, v + 8, 2, NULL);
    double s_b1 = query_similarity(&s, v + 6, 2, NULL, v + 8, 2, NULL);
    if (s_b1 > s_a3)
        ap_b = (1 + 1) / 2.0;
    NEAR(r.c[0].map, ap_a);
    NEAR(r.c[1].map, ap_b);
    NEAR(r.macro_map, (ap_a + ap_b) / 2);
    NEAR(r.all_map, (ap_a * 3 + ap_b * 2) / 5);
    eval_result_free(&r);

    /* min_class 3 keeps class a only; 4 keeps none: an error */
    o.min_class = 3;
    CHECK_EXPR(eval_run(&ix, lab, &o, &r, &d) == 0);
    CHECK_EXPR(r.nclasses == 1 && r.excluded_classes == 2);
    eval_result_free(&r);
    o.min_class = 4;
    CHECK_EXPR(eval_run(&ix, lab, &o, &r, &d) < 0);
    CHECK_EXPR(strstr(d.msg, "No label has at least 4 entries") != NULL);
    /* unlabelled entries ("" or "-") never query */
    static const char *const lab2[] = {"a", "a", "-", "", "b", "b"};
    o.min_class = 2;
    CHECK_EXPR(eval_run(&ix, lab2, &o, &r, &d) == 0);
    CHECK_EXPR(r.nclasses == 2 && r.queries == 4 && r.excluded_classes == 0);
    eval_result_free(&r);
    struct index one = hand_index(2, 1, 1, v, NULL);
    CHECK_EXPR(eval_run(&one, lab, &o, &r, &d) < 0);
    CHECK_EXPR(strstr(d.msg, "leave-one-out needs at least 2") != NULL);
}

/* Epsilon sweeps and lists. */
static void check_parse(void)
{
    double *e;
    size_t n;
    struct diag d = {0, ""};
    CHECK_EXPR(eval_parse_eps("0:0.3:0.1", &e, &n, &d) == 0);
    CHECK_EXPR(n == 4 && e[0] == 0 && e[1] == 0.1 && e[2] == 0.2 && e[3] == 0.3);
    free(e);
    CHECK_EXPR(eval_parse_eps("0.01:0.02:0.005", &e, &n, &d) == 0);
    CHECK_EXPR(n == 3 && e[2] == 0.02);
    free(e);
    CHECK_EXPR(eval_parse_eps("0.05", &e, &n, &d) == 0);
    CHECK_EXPR(n == 1 && e[0] == 0.05);
    free(e);
    CHECK_EXPR(eval_parse_eps("0.01,0.2,0.1", &e, &n, &d) == 0);
    CHECK_EXPR(n == 3 && e[1] == 0.2 && e[2] == 0.1);
    free(e);
    static const char *const bad[][2] = {
        {"0.1:0.2", "FROM:TO:STEP"}, {"0.3:0.2:0.1", "TO is smaller"},
        {"0:0.2:0", "STEP must be greater"}, {"x", "'x' is not a number"},
        {"0.1,,0.2", "FROM:TO:STEP or a comma list"}, {"1.5", "outside [0, 1]"},
        {"0:1:0.000001", "more than 100000"}, {"0:1:2:3", "FROM:TO:STEP"},
        {"", "FROM:TO:STEP or a comma list"}, {"-0.1", "outside"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        d.msg[0] = '\0';
        int rc = eval_parse_eps(bad[i][0], &e, &n, &d);
        CHECK_EXPR(rc < 0 && strstr(d.msg, bad[i][1]) != NULL);
        if (rc < 0 && !strstr(d.msg, bad[i][1]))
            fprintf(stderr, "  %s -> %s\n", bad[i][0], d.msg);
    }
}

/* Parse a number from the command line or die. */
static double num(const char *s)
{
    char *end;
    double v = strtod(s, &end);
    if (end == s || *end) {
        fprintf(stderr, "test_query: bad number '%s'\n", s);
        exit(2);
    }
    return v;
}

/* Open OUT ("-": stdout) for writing or die. */
static FILE *open_out(const char *path)
{
    if (!strcmp(path, "-"))
        return stdout;
    FILE *fp = fopen(path, "wb");
    if (!fp) {
        perror(path);
        exit(2);
    }
    return fp;
}

/* Write the builder to path or die with its message. */
static void write_index(struct index_builder *b, const char *path)
{
    struct diag d = {0, ""};
    FILE *fp = open_out(path);
    if (index_builder_write(b, fp, 0, &d) < 0 || fclose(fp) != 0) {
        fprintf(stderr, "test_query: %s: %s\n", path, d.msg);
        exit(1);
    }
}

/* test_query mkindex OUT SIM K N SH ENTRY... */
static int cmd_mkindex(int argc, char **argv)
{
    if (argc < 7)
        return 2;
    uint32_t k = (uint32_t)num(argv[4]), n = (uint32_t)num(argv[5]);
    int sh = (int)num(argv[6]);
    size_t per = 2 + (size_t)k * n + (sh ? k : 0);
    struct index_builder *b = index_builder_new();
    struct diag d = {0, ""};
    double axes[256], shares[16];
    if (!b || k * n > 256 || k > 16 || (argc - 7) % per)
        return 2;
    char *slash = strchr(argv[3], '/');
    if (slash) {
        *slash = '\0';
        index_builder_set_kind(b, (enum index_kind)index_kind_parse(slash + 1));
    }
    index_builder_set_sim(b, (enum index_sim)index_sim_parse(argv[3]));
    for (int a = 7; a < argc; a += (int)per) {
        for (size_t j = 0; j < (size_t)k * n; j++)
            axes[j] = num(argv[a + 2 + j]);
        for (size_t j = 0; sh && j < k; j++)
            shares[j] = num(argv[a + 2 + k * n + j]);
        if (index_builder_add(b, argv[a], argv[a + 1], axes, sh ? shares : NULL, k, n, 0, &d) < 0) {
            fprintf(stderr, "test_query: %s\n", d.msg);
            return 1;
        }
    }
    write_index(b, argv[2]);
    index_builder_free(b);
    return 0;
}

/* test_query random IDX NPY COUNT N SEED [Q]: the bench's data. */
static int cmd_random(int argc, char **argv)
{
    if (argc < 7)
        return 2;
    size_t count = (size_t)num(argv[4]), n = (size_t)num(argv[5]);
    rng_state = (uint64_t)num(argv[6]);
    double *v = malloc(count * n * sizeof *v);
    struct index_builder *b = index_builder_new();
    struct diag d = {0, ""};
    if (!v || !b)
        return 1;
    for (size_t i = 0; i < count; i++) {
        double *x = v + i * n, ss = 0;
        for (size_t j = 0; j < n; j++) {
            /* Box-Muller: Gaussian components give uniform directions */
            double u1 = rng_uniform(), u2 = rng_uniform();
            x[j] = sqrt(-2 * log(u1)) * cos(2 * M_PI * u2);
            ss += x[j] * x[j];
        }
        for (size_t j = 0; j < n; j++)
            x[j] /= sqrt(ss);
        char name[32];
        snprintf(name, sizeof name, "m%07zu", i);
        if (index_builder_add(b, name, i % 2 ? "odd" : "even", x, NULL, 1, (uint32_t)n, 0, &d) < 0) {
            fprintf(stderr, "test_query: %s\n", d.msg);
            return 1;
        }
    }
    write_index(b, argv[2]);
    FILE *fp = open_out(argv[3]);
    if (npy_write_data(fp, count, n, v) != 0 || fclose(fp) != 0)
        return 1;
    if (argc > 7) {
        /* the query: entry 0 slightly perturbed, so some entries match */
        for (size_t j = 0; j < n; j++)
            v[j] += 0.01 * (rng_uniform() - 0.5);
        fp = open_out(argv[7]);
        if (npy_write_data(fp, 1, n, v) != 0 || fclose(fp) != 0)
            return 1;
    }
    index_builder_free(b);
    free(v);
    return 0;
}

/* random-labelled OUT.idx COUNT N SEED LABELS [learn]: a zcos index of
 * COUNT 1 x N summary rows, entry i labelled L(i % LABELS), each label's
 * rows around a random centre of its own (unit Gaussian noise about a
 * centre of norm 3), learned from the labels with "learn" (the bench of
 * idxbuild --learn, idxeval's leave-one-out and the learned query). */
static int cmd_random_labelled(int argc, char **argv)
{
    if (argc < 7)
        return 2;
    size_t count = (size_t)num(argv[3]), n = (size_t)num(argv[4]), labels = (size_t)num(argv[6]);
    rng_state = (uint64_t)num(argv[5]);
    double *c = malloc(labels * n * sizeof *c), *x = malloc(n * sizeof *x);
    struct index_builder *b = index_builder_new();
    struct diag d = {0, ""};
    if (!c || !x || !b || labels < 1)
        return 1;
    for (size_t i = 0; i < labels * n; i++)
        c[i] = 3 * sqrt(-2 * log(rng_uniform())) * cos(2 * M_PI * rng_uniform()) / sqrt((double)n);
    index_builder_set_sim(b, INDEX_SIM_ZCOS);
    index_builder_set_kind(b, INDEX_KIND_SUMMARY);
    for (size_t i = 0; i < count; i++) {
        for (size_t j = 0; j < n; j++)
            x[j] = c[(i % labels) * n + j] +
                   sqrt(-2 * log(rng_uniform())) * cos(2 * M_PI * rng_uniform()) / sqrt((double)n);
        char name[32], label[32];
        snprintf(name, sizeof name, "m%07zu", i);
        snprintf(label, sizeof label, "L%zu", i % labels);
        if (index_builder_add(b, name, label, x, NULL, 1, (uint32_t)n, 0, &d) < 0) {
            fprintf(stderr, "test_query: %s\n", d.msg);
            return 1;
        }
    }
    struct learn_opts lo;
    learn_defaults(&lo);
    lo.pca_dims = lo.axes = 0;
    lo.shrink = 0;
    if (argc > 7 && !strcmp(argv[7], "learn") && index_learn(b, &lo, &d) < 0) {
        fprintf(stderr, "test_query: %s\n", d.msg);
        return 1;
    }
    write_index(b, argv[2]);
    index_builder_free(b);
    free(c);
    free(x);
    return 0;
}

/* Dispatch. */
int main(int argc, char **argv)
{
    if (argc >= 3 && !strcmp(argv[1], "check")) {
        static const struct {
            const char *name;
            void (*fn)(void);
        } groups[] = {
            {"first", check_first}, {"kwas", check_kwas}, {"eros", check_eros}, {"zcos", check_zcos},
            {"scan", check_scan}, {"angle", check_angle}, {"topk", check_topk},
            {"ties", check_ties}, {"list", check_list}, {"eval", check_eval},
            {"zcos-hijack", check_zcos_hijack},
            {"parse", check_parse},
        };
        for (size_t i = 0; i < sizeof groups / sizeof groups[0]; i++) {
            if (!strcmp(argv[2], groups[i].name)) {
                groups[i].fn();
                if (failures) {
                    fprintf(stderr, "%d of %d checks failed\n", failures, checks);
                    return 1;
                }
                printf("ok %d\n", checks);
                return 0;
            }
        }
        fprintf(stderr, "test_query: unknown group '%s'\n", argv[2]);
        return 2;
    }
    if (argc >= 5 && !strcmp(argv[1], "npy")) {
        size_t r = (size_t)num(argv[3]), c = (size_t)num(argv[4]);
        if ((size_t)argc != 5 + r * c)
            return 2;
        double *v = malloc((r * c > 0 ? r * c : 1) * sizeof *v);
        for (size_t i = 0; i < r * c; i++)
            v[i] = num(argv[5 + i]);
        FILE *fp = open_out(argv[2]);
        int rc = npy_write_data(fp, r, c, v) != 0 || fclose(fp) != 0;
        free(v);
        return rc;
    }
    if (argc >= 2 && !strcmp(argv[1], "mkindex"))
        return cmd_mkindex(argc, argv);
    if (argc >= 2 && !strcmp(argv[1], "random"))
        return cmd_random(argc, argv);
    if (argc >= 2 && !strcmp(argv[1], "random-labelled"))
        return cmd_random_labelled(argc, argv);
    fprintf(stderr, "usage: test_query check GROUP | npy OUT R C V... | mkindex ... | random ...\n");
    return 2;
}
