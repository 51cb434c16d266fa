/* test_learn.c - library-level checks of lib/index/learn.c, run by tests/learn.bats.
 *
 *   test_learn axis          Gaussian classes whose means differ along a known
 *                            direction: the first learned axis is that one
 *   test_learn ignored       unlabelled rows and a label with one entry do not
 *                            shape the fit
 *   test_learn errors        every error learn_fit and learn_loo_similarity report
 *   test_learn message       print the too-few-labels message of one case
 *   test_learn loo SEED      learn_loo_similarity against a refit per entry
 *   test_learn same SEED     two fits and two leave-one-outs are byte-identical
 *   test_learn dump SEED     the model and leave-one-out of a random case, in %a
 *   test_learn outlier       the out-of-distribution rule
 *   test_learn fit [P S A]   read "N DIM" and N lines "CLASS V1 .. VDIM" from
 *                            standard input; print the model and the
 *                            leave-one-out matrix (%.17g), for numpy
 *
 * Failed checks print "FAIL: ..." and exit 1; success prints "ok: ..." and
 * exits 0.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include "learn.h"
#include "check.h"

/* A labelled random case: x (n x dim) and cls (n). */
struct data {
    size_t n, dim;
    double *x;
    int32_t *cls;
};

static void data_free(struct data *t)
{
    free(t->x);
    free(t->cls);
}

/* Room for n rows of dim; out of memory exits 2. */
static void data_alloc(struct data *t, size_t n, size_t dim)
{
    t->n = n;
    t->dim = dim;
    t->x = calloc(n * dim, sizeof *t->x);
    t->cls = calloc(n, sizeof *t->cls);
    if (!t->x || !t->cls) {
        fprintf(stderr, "out of memory\n");
        exit(2);
    }
}

/* k classes of size[c] rows each, class c's mean mean[c] (dim values) and
 * noise of deviation sd[j] in column j, then `unlabelled` rows of noise
 * about 0 labelled -1.  Class c gets the id 10 * c + 3 (ids need not be
 * small or dense). */
static void gaussian(struct data *t, gsl_rng *r, size_t k, const size_t *size,
                     const double *mean, const double *sd, size_t dim, size_t unlabelled)
{
    size_t n = unlabelled;
    for (size_t c = 0; c < k; c++)
        n += size[c];
    data_alloc(t, n, dim);
    size_t i = 0;
    for (size_t c = 0; c <= k; c++) {
        size_t m = c < k ? size[c] : unlabelled;
        for (size_t e = 0; e < m; e++, i++) {
            t->cls[i] = c < k ? (int32_t)(10 * c + 3) : -1;
            for (size_t j = 0; j < dim; j++)
                t->x[i * dim + j] =
                    (c < k ? mean[c * dim + j] : 0) + sd[j] * gsl_ran_gaussian(r, 1);
        }
    }
}

/* The random case of loo, same and dump: 3 classes (14, 9 and 2 entries:
 * leaving out one of the last leaves it with one) with means at random in
 * dim 12, anisotropic noise, 5 unlabelled rows and one label with a
 * single entry. */
static void random_case(struct data *t, unsigned long seed)
{
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r, seed);
    size_t dim = 12, size[3] = {14, 9, 2};
    double mean[3 * 12], sd[12];
    for (size_t j = 0; j < dim; j++) {
        sd[j] = 0.3 + gsl_rng_uniform(r);
        for (size_t c = 0; c < 3; c++)
            mean[c * dim + j] = 2 * gsl_ran_gaussian(r, 1);
    }
    gaussian(t, r, 3, size, mean, sd, dim, 5);
    /* One more entry, alone with its label. */
    size_t n = t->n + 1;
    t->x = realloc(t->x, n * dim * sizeof *t->x);
    t->cls = realloc(t->cls, n * sizeof *t->cls);
    if (!t->x || !t->cls)
        exit(2);
    for (size_t j = 0; j < dim; j++)
        t->x[t->n * dim + j] = gsl_ran_gaussian(r, 1);
    t->cls[t->n] = 99;
    t->n = n;
    gsl_rng_free(r);
}

/* Cosine of two vectors of n. */
static double cosine(const double *a, const double *b, size_t n)
{
    double ab = 0, aa = 0, bb = 0;
    for (size_t i = 0; i < n; i++) {
        ab += a[i] * b[i];
        aa += a[i] * a[i];
        bb += b[i] * b[i];
    }
    return ab / sqrt(aa * bb);
}

/* The first learned axis of Gaussian classes lies along the direction
 * their means differ in, also when the largest spread is elsewhere. */
static int axis(void)
{
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r, 1);
    struct diag d = {0, ""};
    struct learn_model m;

    /* Three classes along u = (1, 2, 2, 0) / 3, unit noise. */
    double u[4] = {1.0 / 3, 2.0 / 3, 2.0 / 3, 0}, mean[12], sd[4] = {1, 1, 1, 1};
    size_t size[3] = {60, 60, 60};
    for (size_t c = 0; c < 3; c++)
        for (size_t j = 0; j < 4; j++)
            mean[c * 4 + j] = 4.0 * ((double)c - 1) * u[j];
    struct data t;
    gaussian(&t, r, 3, size, mean, sd, 4, 0);
    if (learn_fit(t.x, t.n, t.dim, t.cls, NULL, &m, &d) < 0) {
        CHECK(0, "line: %s", d.msg);
    } else {
        CHECK(m.in_dim == 4 && m.out_dim == 2, "line: %u -> %u", m.in_dim, m.out_dim);
        CHECK(m.classes == 3 && m.class_id[0] == 3 && m.class_id[2] == 23,
              "line: %u classes", m.classes);
        double c0 = cosine(m.proj, u, 4);
        CHECK(c0 > 0.99, "line: first axis . u = %g", c0);
        learn_free(&m);
    }
    data_free(&t);

    /* Two classes apart along e1, the largest spread along e2 (sd 10): the
     * principal axis is e2, the learned one e1 (sign: largest positive). */
    double mean2[8] = {-2, 0, 0, 0, 2, 0, 0, 0}, sd2[4] = {1, 10, 1, 1};
    size_t size2[2] = {80, 80};
    gaussian(&t, r, 2, size2, mean2, sd2, 4, 0);
    if (learn_fit(t.x, t.n, t.dim, t.cls, NULL, &m, &d) < 0) {
        CHECK(0, "aniso: %s", d.msg);
    } else {
        CHECK(m.out_dim == 1, "aniso: %u axes", m.out_dim);
        double e1[4] = {1, 0, 0, 0};
        double c0 = cosine(m.proj, e1, 4);
        CHECK(c0 > 0.99, "aniso: axis . e1 = %g", c0);
        /* The projected class centres lie on either side of the origin
         * (the mean of the class means). */
        CHECK(m.class_centre[0] < 0 && m.class_centre[1] > 0, "aniso: centres %g %g",
              m.class_centre[0], m.class_centre[1]);
        CHECK(fabs(m.class_centre[0] + m.class_centre[1]) < 1e-9 * fabs(m.class_centre[0]),
              "aniso: centres not symmetric: %g %g", m.class_centre[0], m.class_centre[1]);
        learn_free(&m);
    }
    data_free(&t);
    gsl_rng_free(r);
    printf("ok: axis (%d checks)\n", checks);
    return failures ? 1 : 0;
}

/* The largest absolute difference between n values. */
static double maxdiff(const double *a, const double *b, size_t n)
{
    double e = 0;
    for (size_t i = 0; i < n; i++)
        if (fabs(a[i] - b[i]) > e)
            e = fabs(a[i] - b[i]);
    return e;
}

/* Compare two models' maps: proj and center to tol. */
static void same_map(const char *what, const struct learn_model *a, const struct learn_model *b,
                     double tol)
{
    CHECK(a->in_dim == b->in_dim && a->out_dim == b->out_dim, "%s: %u x %u vs %u x %u", what,
          a->out_dim, a->in_dim, b->out_dim, b->in_dim);
    if (a->in_dim != b->in_dim || a->out_dim != b->out_dim)
        return;
    double e = maxdiff(a->proj, b->proj, (size_t)a->out_dim * a->in_dim);
    CHECK(e <= tol, "%s: proj differs by %g", what, e);
    e = maxdiff(a->center, b->center, a->in_dim);
    CHECK(e <= tol, "%s: center differs by %g", what, e);
}

/* Unlabelled rows and labels with one entry do not shape the fit: with as
 * many principal axes as dimensions (so that centring and axes cannot
 * matter), the model is the one fitted without those rows; they also
 * never count as classes, and relabelling them changes nothing at all. */
static int ignored(void)
{
    struct data t;
    random_case(&t, 7);
    struct diag d = {0, ""};
    struct learn_model full, alone, relab;
    /* The labelled rows only: the first 14 + 9 + 2. */
    size_t nl = 25;
    if (learn_fit(t.x, t.n, t.dim, t.cls, NULL, &full, &d) < 0) {
        CHECK(0, "full: %s", d.msg);
        return 1;
    }
    CHECK(full.classes == 3, "%u classes, expected 3 (the single and -1 ignored)", full.classes);
    CHECK(full.class_count[0] == 14 && full.class_count[1] == 9 && full.class_count[2] == 2,
          "class counts %u %u %u", full.class_count[0], full.class_count[1], full.class_count[2]);
    CHECK(full.pca_dims == 12, "%u principal axes, expected 12", full.pca_dims);
    if (learn_fit(t.x, nl, t.dim, t.cls, NULL, &alone, &d) < 0) {
        CHECK(0, "alone: %s", d.msg);
        return 1;
    }
    same_map("without the unlabelled rows", &full, &alone, 1e-9);
    double e = maxdiff(full.class_centre, alone.class_centre, (size_t)full.classes * full.out_dim);
    CHECK(e <= 1e-9, "class centres differ by %g", e);
    /* Relabelling: the unlabelled rows get singleton labels of their own,
     * the single one becomes -1: bit for bit the same model. */
    int32_t *c2 = malloc(t.n * sizeof *c2);
    memcpy(c2, t.cls, t.n * sizeof *c2);
    for (size_t i = nl; i < t.n; i++)
        c2[i] = c2[i] == -1 ? (int32_t)(1000 + i) : -1;
    if (learn_fit(t.x, t.n, t.dim, c2, NULL, &relab, &d) < 0) {
        CHECK(0, "relabelled: %s", d.msg);
    } else {
        CHECK(memcmp(full.proj, relab.proj, full.out_dim * full.in_dim * sizeof(double)) == 0
                  && memcmp(full.center, relab.center, full.in_dim * sizeof(double)) == 0
                  && full.outlier_limit == relab.outlier_limit,
              "relabelling the rows outside the classes changed the model");
        learn_free(&relab);
    }
    free(c2);
    learn_free(&full);
    learn_free(&alone);
    data_free(&t);
    printf("ok: ignored (%d checks)\n", checks);
    return failures ? 1 : 0;
}

/* learn_fit on x with cls (n x dim) must fail with exactly msg. */
static void expect_fit_error(const char *what, const double *x, size_t n, size_t dim,
                             const int32_t *cls, const struct learn_opts *o, const char *msg)
{
    struct diag d = {0, ""};
    struct learn_model m;
    int rc = learn_fit(x, n, dim, cls, o, &m, &d);
    CHECK(rc == -1, "%s: learn_fit succeeded", what);
    CHECK(m.proj == NULL && m.center == NULL, "%s: the model is not empty", what);
    CHECK(strcmp(d.msg, msg) == 0, "%s: message\n  '%s', expected\n  '%s'", what, d.msg, msg);
    double sim[64];
    d.msg[0] = 0;
    rc = n <= 8 ? learn_loo_similarity(x, n, dim, cls, o, sim, &d) : -1;
    CHECK(rc == -1, "%s: learn_loo_similarity succeeded", what);
    CHECK(n > 8 || strcmp(d.msg, msg) == 0, "%s: loo message '%s'", what, d.msg);
}

/* Every error. */
static int errors(void)
{
    double x[16] = {0, 1, 1, 0, 2, 2, 3, 1, 5, 4, 4, 1, 2, 7, 1, 3};
    int32_t none[8] = {-1, -1, -1, -1, -1, -1, -1, -1};
    int32_t one[8] = {4, 4, 4, 4, 4, 7, 8, -1};
    int32_t singles[8] = {1, 2, 3, -1, -1, -1, -1, -1};
    int32_t two[8] = {1, 1, 1, 2, 2, 2, 3, -1};
    int32_t two2[8] = {1, 1, 1, 1, 1, 1, 2, 2};
    expect_fit_error("unlabelled", x, 8, 2, none, NULL,
                     "Learning needs at least 2 labels with 2 or more entries each; the index "
                     "has none, 0 labels with one entry and 8 unlabelled entries.");
    expect_fit_error("one label", x, 8, 2, one, NULL,
                     "Learning needs at least 2 labels with 2 or more entries each; the index "
                     "has 1 (label 4: 5 entries), 2 labels with one entry and 1 unlabelled "
                     "entry.");
    expect_fit_error("singles", x, 8, 2, singles, NULL,
                     "Learning needs at least 2 labels with 2 or more entries each; the index "
                     "has none, 3 labels with one entry and 5 unlabelled entries.");
    expect_fit_error("empty", x, 0, 2, two, NULL,
                     "Learning needs at least 2 labels with 2 or more entries each; the index "
                     "has none, 0 labels with one entry and 0 unlabelled entries.");
    int32_t bad[8] = {1, 1, 1, 2, -2, 2, 3, -1};
    expect_fit_error("class -2", x, 8, 2, bad, NULL,
                     "Entry 4 has class -2; a class is -1 (unlabelled) or at least 0.");
    struct learn_opts o = {0, 1.5, 0};
    expect_fit_error("shrink 1.5", x, 8, 2, two, &o,
                     "The shrinkage is 1.5; it must lie in [0, 1] (0: the default 0.2).");
    o.shrink = -0.1;
    expect_fit_error("shrink -0.1", x, 8, 2, two, &o,
                     "The shrinkage is -0.1; it must lie in [0, 1] (0: the default 0.2).");
    o.shrink = NAN;
    expect_fit_error("shrink nan", x, 8, 2, two, &o,
                     "The shrinkage is nan; it must lie in [0, 1] (0: the default 0.2).");
    expect_fit_error("dim 0", x, 8, 0, two, NULL,
                     "Learning needs vectors of 1 to 4294967295 values, not 0.");
    double xn[16];
    memcpy(xn, x, sizeof xn);
    xn[11] = INFINITY;
    expect_fit_error("infinity", xn, 8, 2, two, NULL,
                     "Entry 5, value 1 is inf; learning needs finite values.");
    double flat[16];
    for (int i = 0; i < 16; i++)
        flat[i] = 0.5;
    expect_fit_error("equal rows", flat, 8, 2, two, NULL,
                     "All 8 entries are equal; with no variance there is nothing to learn.");
    /* Entries equal within each class: no within-class spread. */
    double cl[16] = {1, 0, 1, 0, 1, 0, 0, 1, 0, 1, 0, 1, 5, 5, 7, 7};
    expect_fit_error("no spread", cl, 8, 2, two, NULL,
                     "The 6 labelled entries do not vary within their labels; there is no "
                     "within-label spread to learn from.");
    /* Class means equal, spreads different. */
    double eq[16] = {1, 0, -1, 0, 0, 0, 2, 0, -2, 0, 0, 0, 9, 9, 3, 3};
    expect_fit_error("equal means", eq, 8, 2, two, NULL,
                     "The 2 labels have the same mean; there is nothing to learn.");
    /* Leave-one-out only: leaving out one of label 2's two entries leaves
     * one class.  learn_fit itself succeeds. */
    struct diag d = {0, ""};
    struct learn_model m;
    CHECK(learn_fit(x, 8, 2, two2, NULL, &m, &d) == 0, "two2 fit: %s", d.msg);
    learn_free(&m);
    double sim[64];
    CHECK(learn_loo_similarity(x, 8, 2, two2, NULL, sim, &d) == -1, "two2 loo succeeded");
    CHECK(strcmp(d.msg, "Leaving out entry 6 leaves 1 label with 2 or more entries; learning "
                        "needs at least 2.") == 0, "two2 loo: '%s'", d.msg);
    /* learn_free on an emptied model is harmless. */
    learn_free(&m);
    printf("ok: errors (%d checks)\n", checks);
    return failures ? 1 : 0;
}

/* Print the message of a fit with one label of 5 entries, 3 labels with
 * one entry and 2 unlabelled. */
static int message(void)
{
    double x[20] = {0};
    for (int i = 0; i < 20; i++)
        x[i] = (double)(i * i % 7);
    int32_t cls[10] = {5, 5, 5, 5, 5, 1, 2, 3, -1, -1};
    struct diag d = {0, ""};
    struct learn_model m;
    if (learn_fit(x, 10, 2, cls, NULL, &m, &d) == 0) {
        learn_free(&m);
        return 1;
    }
    puts(d.msg);
    return 0;
}

/* learn_loo_similarity row i against learn_fit with entry i unlabelled. */
static int loo(unsigned long seed)
{
    struct data t;
    random_case(&t, seed);
    size_t n = t.n;
    double *sim = malloc(n * n * sizeof *sim), *y = malloc(n * 16 * sizeof *y);
    int32_t *c2 = malloc(n * sizeof *c2);
    struct diag d = {0, ""};
    struct learn_opts o = {5, 0.3, 0};
    double worst = 0;
    for (int round = 0; round < 2; round++) {
        /* Round 0: 5 principal axes of 12, shrink 0.3; round 1: defaults. */
        const struct learn_opts *op = round == 0 ? &o : NULL;
        if (learn_loo_similarity(t.x, n, t.dim, t.cls, op, sim, &d) < 0) {
            CHECK(0, "loo: %s", d.msg);
            break;
        }
        for (size_t i = 0; i < n; i++) {
            memcpy(c2, t.cls, n * sizeof *c2);
            c2[i] = -1;
            struct learn_model m;
            if (learn_fit(t.x, n, t.dim, c2, op, &m, &d) < 0) {
                CHECK(0, "refit %zu: %s", i, d.msg);
                continue;
            }
            for (size_t j = 0; j < n; j++)
                learn_project(&m, t.x + j * t.dim, y + j * m.out_dim);
            for (size_t j = 0; j < n; j++) {
                double s = learn_cosine(y + i * m.out_dim, y + j * m.out_dim, m.out_dim);
                double e = fabs(s - sim[i * n + j]);
                if (e > worst)
                    worst = e;
            }
            learn_free(&m);
        }
    }
    CHECK(worst <= 1e-9, "leave-one-out and refit differ by %g", worst);
    free(sim);
    free(y);
    free(c2);
    data_free(&t);
    printf("ok: loo seed %lu, %zu entries, largest difference %.1e (%d checks)\n", seed, n, worst,
           checks);
    return failures ? 1 : 0;
}

/* Two fits and two leave-one-outs give the same bytes. */
static int same(unsigned long seed)
{
    struct data t;
    random_case(&t, seed);
    size_t n = t.n;
    struct diag d = {0, ""};
    struct learn_model a, b;
    double *s1 = malloc(n * n * sizeof *s1), *s2 = malloc(n * n * sizeof *s2);
    if (learn_fit(t.x, n, t.dim, t.cls, NULL, &a, &d) < 0
        || learn_fit(t.x, n, t.dim, t.cls, NULL, &b, &d) < 0
        || learn_loo_similarity(t.x, n, t.dim, t.cls, NULL, s1, &d) < 0
        || learn_loo_similarity(t.x, n, t.dim, t.cls, NULL, s2, &d) < 0) {
        CHECK(0, "same: %s", d.msg);
        return 1;
    }
    size_t pn = (size_t)a.out_dim * a.in_dim;
    CHECK(a.out_dim == b.out_dim && memcmp(a.proj, b.proj, pn * sizeof(double)) == 0
              && memcmp(a.center, b.center, a.in_dim * sizeof(double)) == 0
              && memcmp(a.class_centre, b.class_centre,
                        (size_t)a.classes * a.out_dim * sizeof(double)) == 0
              && a.outlier_limit == b.outlier_limit,
          "two fits differ");
    CHECK(memcmp(s1, s2, n * n * sizeof *s1) == 0, "two leave-one-outs differ");
    learn_free(&a);
    learn_free(&b);
    free(s1);
    free(s2);
    data_free(&t);
    printf("ok: same (%d checks)\n", checks);
    return failures ? 1 : 0;
}

/* Print model m: dimensions, proj, center, centres, limit, in fmt. */
static void print_model(const struct learn_model *m, const char *fmt)
{
    printf("dims %u %u %u %u\n", m->in_dim, m->out_dim, m->pca_dims, m->classes);
    for (uint32_t k = 0; k < m->out_dim; k++) {
        printf("proj");
        for (uint32_t j = 0; j < m->in_dim; j++) {
            putchar(' ');
            printf(fmt, m->proj[(size_t)k * m->in_dim + j]);
        }
        putchar('\n');
    }
    printf("center");
    for (uint32_t j = 0; j < m->in_dim; j++) {
        putchar(' ');
        printf(fmt, m->center[j]);
    }
    putchar('\n');
    for (uint32_t q = 0; q < m->classes; q++) {
        printf("class %ld %u", (long)m->class_id[q], m->class_count[q]);
        for (uint32_t k = 0; k < m->out_dim; k++) {
            putchar(' ');
            printf(fmt, m->class_centre[(size_t)q * m->out_dim + k]);
        }
        putchar('\n');
    }
    printf("limit ");
    printf(fmt, m->outlier_limit);
    putchar('\n');
}

/* Fit and leave one out on t, print both in fmt; 1 on failure. */
static int print_case(const struct data *t, const struct learn_opts *o, const char *fmt)
{
    struct diag d = {0, ""};
    struct learn_model m;
    size_t n = t->n;
    double *sim = malloc((n ? n * n : 1) * sizeof *sim);
    if (!sim || learn_fit(t->x, n, t->dim, t->cls, o, &m, &d) < 0) {
        printf("error: %s\n", d.msg);
        free(sim);
        return 1;
    }
    print_model(&m, fmt);
    learn_free(&m);
    if (learn_loo_similarity(t->x, n, t->dim, t->cls, o, sim, &d) < 0) {
        printf("error: %s\n", d.msg);
        free(sim);
        return 1;
    }
    for (size_t i = 0; i < n; i++) {
        printf("loo");
        for (size_t j = 0; j < n; j++) {
            putchar(' ');
            printf(fmt, sim[i * n + j]);
        }
        putchar('\n');
    }
    free(sim);
    return 0;
}

/* The out-of-distribution rule: three classes at the corners of a
 * triangle in the plane of e1, e2 (of 4 dimensions). */
static int outlier(void)
{
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r, 3);
    double mean[12] = {6, 0, 0, 0, -3, 5.196, 0, 0, -3, -5.196, 0, 0}, sd[4] = {1, 1, 1, 1};
    size_t size[3] = {40, 40, 40};
    struct data t;
    gaussian(&t, r, 3, size, mean, sd, 4, 0);
    struct diag d = {0, ""};
    struct learn_model m;
    if (learn_fit(t.x, t.n, t.dim, t.cls, NULL, &m, &d) < 0) {
        CHECK(0, "fit: %s", d.msg);
        return 1;
    }
    CHECK(m.out_dim == 2, "%u axes", m.out_dim);
    CHECK(m.outlier_limit > 0 && m.outlier_limit < 0.3, "limit %g", m.outlier_limit);
    double y[2];
    uint32_t near = 9;
    /* Each class mean is near its own centre: no outlier. */
    for (uint32_t c = 0; c < 3; c++) {
        learn_project(&m, mean + c * 4, y);
        double dist = learn_class_distance(&m, y, &near);
        CHECK(near == c && dist < m.outlier_limit && !learn_is_outlier(&m, y),
              "class %u mean: nearest %u at %g, limit %g", c, near, dist, m.outlier_limit);
    }
    /* Far out along -e1, opposite the first class, between the others:
     * 60 degrees from their centres. */
    double far[4] = {-40, 0, 0, 0};
    learn_project(&m, far, y);
    double dist = learn_class_distance(&m, y, &near);
    CHECK(dist > 0.4 && learn_is_outlier(&m, y), "far point: distance %g, limit %g", dist,
          m.outlier_limit);
    /* The limit is the 99th percentile of the left-out distances: just
     * under 2% of the class entries (at most 2 of the 120, their distances
     * in the model itself smaller still) lie beyond it. */
    size_t beyond = 0;
    for (size_t i = 0; i < t.n; i++) {
        learn_project(&m, t.x + i * 4, y);
        beyond += learn_class_distance(&m, y, NULL) > m.outlier_limit;
    }
    CHECK(beyond <= 2, "%zu class entries beyond the limit", beyond);
    /* The zero vector: no cosine with anything, distance 1. */
    y[0] = y[1] = 0;
    CHECK(learn_class_distance(&m, y, NULL) == 1.0 && learn_is_outlier(&m, y),
          "zero vector: distance %g", learn_class_distance(&m, y, NULL));
    learn_free(&m);
    data_free(&t);
    gsl_rng_free(r);
    printf("ok: outlier (%d checks)\n", checks);
    return failures ? 1 : 0;
}

/* Read "N DIM" and N rows "CLASS V..." from standard input. */
static int read_case(struct data *t)
{
    size_t n, dim;
    if (scanf("%zu %zu", &n, &dim) != 2 || n > 100000 || dim > 100000)
        return -1;
    data_alloc(t, n, dim);
    for (size_t i = 0; i < n; i++) {
        long c;
        if (scanf("%ld", &c) != 1)
            return -1;
        t->cls[i] = (int32_t)c;
        for (size_t j = 0; j < dim; j++)
            if (scanf("%lf", &t->x[i * dim + j]) != 1)
                return -1;
    }
    return 0;
}

/* Run the command named by argv[1]; see the comment above. */
int main(int argc, char **argv)
{
    if (argc == 2 && strcmp(argv[1], "axis") == 0)
        return axis();
    if (argc == 2 && strcmp(argv[1], "ignored") == 0)
        return ignored();
    if (argc == 2 && strcmp(argv[1], "errors") == 0)
        return errors();
    if (argc == 2 && strcmp(argv[1], "message") == 0)
        return message();
    if (argc == 3 && strcmp(argv[1], "loo") == 0)
        return loo(strtoul(argv[2], NULL, 10));
    if (argc == 3 && strcmp(argv[1], "same") == 0)
        return same(strtoul(argv[2], NULL, 10));
    if (argc == 3 && strcmp(argv[1], "dump") == 0) {
        struct data t;
        random_case(&t, strtoul(argv[2], NULL, 10));
        int rc = print_case(&t, NULL, "%a");
        data_free(&t);
        return rc;
    }
    if (argc == 2 && strcmp(argv[1], "outlier") == 0)
        return outlier();
    if ((argc == 2 || argc == 5) && strcmp(argv[1], "fit") == 0) {
        struct learn_opts o = {0, 0, 0};
        if (argc == 5) {
            o.pca_dims = (uint32_t)strtoul(argv[2], NULL, 10);
            o.shrink = strtod(argv[3], NULL);
            o.axes = (uint32_t)strtoul(argv[4], NULL, 10);
        }
        struct data t;
        if (read_case(&t) < 0) {
            fprintf(stderr, "test_learn fit: bad input\n");
            return 2;
        }
        int rc = print_case(&t, &o, "%.17g");
        data_free(&t);
        return rc;
    }
    fprintf(stderr, "usage: test_learn axis|ignored|errors|message|outlier, loo|same|dump SEED, "
                    "fit [P S A]\n");
    return 2;
}
