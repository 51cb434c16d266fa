/* som_kernels.h - internal to som.c: the SOM's inner loops, squared
 * distance with early exit and the neighbourhood update, as SSE2 (two
 * doubles) and AVX2 (four doubles) kernels giving bit-identical results.
 * They are static inline so that each lands inside the caller's
 * target_clones copies (SOM_HOT); not a public header.
 */
#ifndef MOCAPIDX_SOM_KERNELS_H
#define MOCAPIDX_SOM_KERNELS_H

#include <math.h>
#include <stddef.h>
#include <string.h>

/* The hot functions are compiled twice on x86-64 with GCC or clang and
 * glibc: for AVX2 and for the baseline, the loader picking one per CPU
 * (target_clones; no -march needed).  AVX2 without FMA performs the very
 * same IEEE operations, lane by lane, as SSE2: results are identical. */
#if defined(__x86_64__) && defined(__GLIBC__) && !defined(SOM_NO_CLONES) && \
    ((defined(__clang__) && __clang_major__ >= 14) || (!defined(__clang__) && __GNUC__ >= 6))
#define SOM_CLONES 1
#define SOM_HOT __attribute__((target_clones("avx2", "default")))
#else
#define SOM_HOT
#endif

/* Two doubles in one value (GCC and clang vector extension): one SSE2
 * register.  Loads and stores go through memcpy, so rows need no
 * particular alignment. */
typedef double v2d __attribute__((vector_size(16)));
#define ALWAYS_INLINE __attribute__((always_inline))
#define LOAD2(v, p) memcpy(&(v), (p), sizeof(v2d))
#define STORE2(p, v) memcpy((p), &(v), sizeof(v2d))

/* The steps both kernel widths share, written once for a vector of V
 * doubles that LOAD / STORE move (LOAD2, STORE2 or LOAD4, STORE4): so the
 * two-double and four-double kernels perform the same operations in the
 * same order by construction.  They work on the caller's scratch vectors,
 * p0, p1, q0, q1 and w0, w1, q0, q1.
 *
 * ADD_SQUARES: (p - q)^2 over the 2 V values at p and q, the first V added
 * to A0, the next V to A1. */
#define ADD_SQUARES(LOAD, V, A0, A1, p, q) do { \
        LOAD(p0, (p)); \
        LOAD(p1, (p) + (V)); \
        LOAD(q0, (q)); \
        LOAD(q1, (q) + (V)); \
        p0 -= q0; \
        p1 -= q1; \
        (A0) += p0 * p0; \
        (A1) += p1 * p1; \
    } while (0)

/* MOVE: the V values of w at j moved toward x by hv (in w0) and stored. */
#define MOVE(LOAD, STORE, w, x, j, hv) do { \
        LOAD(w0, (w) + (j)); \
        LOAD(q0, (x) + (j)); \
        w0 += (hv) * (q0 - w0); \
        STORE((w) + (j), w0); \
    } while (0)

/* MOVE_AND_DIFF: the 2 V values of w at j moved toward x by hv (w0, w1)
 * and stored, and their differences from xn left in q0, q1. */
#define MOVE_AND_DIFF(LOAD, STORE, V, w, x, xn, j, hv) do { \
        LOAD(w0, (w) + (j)); \
        LOAD(w1, (w) + (j) + (V)); \
        LOAD(q0, (x) + (j)); \
        LOAD(q1, (x) + (j) + (V)); \
        w0 += (hv) * (q0 - w0); \
        w1 += (hv) * (q1 - w1); \
        STORE((w) + (j), w0); \
        STORE((w) + (j) + (V), w1); \
        LOAD(q0, (xn) + (j)); \
        LOAD(q1, (xn) + (j) + (V)); \
        q0 = w0 - q0; \
        q1 = w1 - q1; \
    } while (0)

/* Eight running sums of squares, lanes j % 8 of a row, in four pairs. */
struct sums {
    v2d s0, s1, s2, s3;
};

/* Add the squares of the differences of one block of 8 (or, with half,
 * 4) values to the sums. */
static inline ALWAYS_INLINE void sums_add8(struct sums *a, const double *p, const double *q)
{
    v2d p0, p1, p2, p3, q0, q1, q2, q3;
    LOAD2(p0, p);
    LOAD2(p1, p + 2);
    LOAD2(p2, p + 4);
    LOAD2(p3, p + 6);
    LOAD2(q0, q);
    LOAD2(q1, q + 2);
    LOAD2(q2, q + 4);
    LOAD2(q3, q + 6);
    p0 -= q0;
    p1 -= q1;
    p2 -= q2;
    p3 -= q3;
    a->s0 += p0 * p0;
    a->s1 += p1 * p1;
    a->s2 += p2 * p2;
    a->s3 += p3 * p3;
}

static inline ALWAYS_INLINE void sums_add4(struct sums *a, const double *p, const double *q)
{
    v2d p0, p1, q0, q1;
    ADD_SQUARES(LOAD2, 2, a->s0, a->s1, p, q);
}

/* The one order in which every squared distance is summed: the eight
 * lanes folded pairwise, then the last < 4 terms. */
static inline ALWAYS_INLINE double fold(const struct sums *a, double tail)
{
    v2d u0 = a->s0 + a->s2, u1 = a->s1 + a->s3;
    return ((u0[0] + u0[1]) + (u1[0] + u1[1])) + tail;
}

/* Squared distance between w and x, or any value > limit as soon as the
 * partial sum exceeds limit (checked every 16 terms: partial sums of
 * non-negative terms only grow, so nothing below limit is cut short).
 * Eight independent sums keep the adders busy; the order of operations is
 * the same for every call, so equal inputs give equal results. */
static inline ALWAYS_INLINE double dist2_bounded2(const double *restrict w,
                                                 const double *restrict x,
                                                 size_t n, double limit)
{
    struct sums a = {{0, 0}, {0, 0}, {0, 0}, {0, 0}};
    size_t j = 0;
    while (j + 16 <= n) {
        sums_add8(&a, w + j, x + j);
        sums_add8(&a, w + j + 8, x + j + 8);
        j += 16;
        double p = fold(&a, 0.0);
        if (p > limit)
            return p;
    }
    if (j + 8 <= n) {
        sums_add8(&a, w + j, x + j);
        j += 8;
    }
    if (j + 4 <= n) {
        sums_add4(&a, w + j, x + j);
        j += 4;
    }
    double tail = 0;
    for (; j < n; j++) {
        double d0 = w[j] - x[j];
        tail += d0 * d0;
    }
    return fold(&a, tail);
}

/* w += h (x - w) over n values and, when xn is not NULL, return the squared
 * distance of the moved w to xn, summed exactly as dist2_bounded sums it
 * (so the BMU search may use it in place of a fresh computation). */
static inline ALWAYS_INLINE double move_toward2(double *restrict w, const double *restrict x,
                                               const double *restrict xn, size_t n, double h)
{
    v2d hv = {h, h}, w0, w1, q0, q1;
    size_t j = 0;
    if (!xn) {
        for (; j + 2 <= n; j += 2)
            MOVE(LOAD2, STORE2, w, x, j, hv);
        for (; j < n; j++)
            w[j] += h * (x[j] - w[j]);
        return 0.0;
    }
    struct sums a = {{0, 0}, {0, 0}, {0, 0}, {0, 0}};
    for (; j + 4 <= n; j += 4) {
        MOVE_AND_DIFF(LOAD2, STORE2, 2, w, x, xn, j, hv);
        /* lanes j % 8 < 4 go to s0, s1; the others to s2, s3 */
        if (j % 8 == 0) {
            a.s0 += q0 * q0;
            a.s1 += q1 * q1;
        } else {
            a.s2 += q0 * q0;
            a.s3 += q1 * q1;
        }
    }
    double tail = 0;
    for (; j < n; j++) {
        double v = w[j] + h * (x[j] - w[j]), d0 = v - xn[j];
        w[j] = v;
        tail += d0 * d0;
    }
    return fold(&a, tail);
}

/* The same kernels on four-double vectors, for the AVX2 clones (where
 * they are single registers; the SSE2 build would spill them).  They sum
 * in the very same order as the two-double ones: a0 holds lanes 0-3 of
 * each block of eight (s0, s1 above), a1 lanes 4-7 (s2, s3). */
typedef double v4d __attribute__((vector_size(32)));

#define LOAD4(v, p) memcpy(&(v), (p), sizeof(v4d))
#define STORE4(p, v) memcpy((p), &(v), sizeof(v4d))

/* The one order in which every squared distance is summed: eight lanes
 * (two accumulators of four), folded pairwise, then the last < 4 terms. */
static inline ALWAYS_INLINE double fold4(const v4d *a0, const v4d *a1, double tail)
{
    v4d t = *a0 + *a1;
    return ((t[0] + t[1]) + (t[2] + t[3])) + tail;
}

/* Squared distance between w and x, or any value > limit as soon as the
 * partial sum exceeds limit (checked every 16 terms: partial sums of
 * non-negative terms only grow, so nothing below limit is cut short).
 * Eight independent sums keep the adder busy; the order of operations is
 * the same for every call, so equal inputs give equal results. */
static inline ALWAYS_INLINE double dist2_bounded4(const double *restrict w,
                                                 const double *restrict x,
                                                 size_t n, double limit)
{
    v4d a0 = {0, 0, 0, 0}, a1 = a0, p0, p1, q0, q1;
    size_t j = 0;
    while (j + 16 <= n) {
        for (size_t e = j + 16; j < e; j += 8)
            ADD_SQUARES(LOAD4, 4, a0, a1, w + j, x + j);
        double p = fold4(&a0, &a1, 0.0);
        if (p > limit)
            return p;
    }
    for (; j + 8 <= n; j += 8)
        ADD_SQUARES(LOAD4, 4, a0, a1, w + j, x + j);
    if (j + 4 <= n) {
        LOAD4(p0, w + j);
        LOAD4(q0, x + j);
        p0 -= q0;
        a0 += p0 * p0;
        j += 4;
    }
    double tail = 0;
    for (; j < n; j++) {
        double d0 = w[j] - x[j];
        tail += d0 * d0;
    }
    return fold4(&a0, &a1, tail);
}

static inline ALWAYS_INLINE double move_toward4(double *restrict w, const double *restrict x,
                                               const double *restrict xn, size_t n, double h)
{
    v4d hv = {h, h, h, h}, a0 = {0, 0, 0, 0}, a1 = a0, w0, w1, q0, q1;
    size_t j = 0;
    if (!xn) {
        for (; j + 4 <= n; j += 4)
            MOVE(LOAD4, STORE4, w, x, j, hv);
        for (; j < n; j++)
            w[j] += h * (x[j] - w[j]);
        return 0;
    }
    for (; j + 8 <= n; j += 8) {
        MOVE_AND_DIFF(LOAD4, STORE4, 4, w, x, xn, j, hv);
        a0 += q0 * q0;
        a1 += q1 * q1;
    }
    if (j + 4 <= n) {
        LOAD4(w0, w + j);
        LOAD4(q0, x + j);
        w0 += hv * (q0 - w0);
        STORE4(w + j, w0);
        LOAD4(q0, xn + j);
        q0 = w0 - q0;
        a0 += q0 * q0;
        j += 4;
    }
    double tail = 0;
    for (; j < n; j++) {
        double v = w[j] + h * (x[j] - w[j]), d0 = v - xn[j];
        w[j] = v;
        tail += d0 * d0;
    }
    return fold4(&a0, &a1, tail);
}

/* Pick the kernel for this CPU: the AVX2 clones run on CPUs with AVX2
 * and use the four-double kernels; both give bit-identical results. */
#ifdef SOM_CLONES
#define SOM_WIDE() __builtin_cpu_supports("avx2")
#else
#define SOM_WIDE() 0
#endif

/* Squared distance of w to x, cut short above limit (dist2_bounded2). */
static inline ALWAYS_INLINE double dist2_bounded(const double *restrict w,
                                                 const double *restrict x,
                                                 size_t n, double limit)
{
    return SOM_WIDE() ? dist2_bounded4(w, x, n, limit) : dist2_bounded2(w, x, n, limit);
}

/* Move w toward x by h, measure it against xn (move_toward2). */
static inline ALWAYS_INLINE double move_toward(double *restrict w, const double *restrict x,
                                               const double *restrict xn, size_t n, double h)
{
    return SOM_WIDE() ? move_toward4(w, x, xn, n, h) : move_toward2(w, x, xn, n, h);
}

#endif
