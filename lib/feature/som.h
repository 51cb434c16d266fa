/* som.h - the self-organizing map of somtrain: the paper's online SOM,
 * its batch variant, initialisations, input normalisations and the two
 * quality measures.
 *
 * The map is an a x b rectangular grid; node (x, y) has index y * a + x and
 * its weight vector is row y * a + x of an (a * b) x n matrix.  The paper's
 * schedule (t = 0 .. t_m - 1 presentations):
 *   learning rate  alpha(t) = 0.5 exp(-2 t / t_m)
 *   radius         sigma(t) = 2 r exp(-4 t / t_m),  r = 0.5 sqrt((a-1)^2 + (b-1)^2)
 *   neighbourhood  h = alpha(t) exp(-(x_i-x_c)^2 / 2 sigma^2) exp(-(y_i-y_c)^2 / 2 sigma^2)
 * around the best-matching unit c (lowest node index on ties).  When
 * sigma is 0 (only a 1 x 1 map has r = 0) the neighbourhood is the BMU
 * alone: h = alpha(t) there, 0 elsewhere.
 */
#ifndef MOCAPIDX_SOM_H
#define MOCAPIDX_SOM_H

#include <stddef.h>
#include <stdint.h>
#include "diag.h"
#include "matrix.h"

/* Defaults of somtrain (one constant each, so they are easy to retune). */
#define SOM_DEFAULT_A 10
#define SOM_DEFAULT_B 10
#define SOM_DEFAULT_EPOCHS 10
#define SOM_DEFAULT_MIN_STEPS 20000     /* default t_m: 10 epochs, at least this */
#define SOM_DEFAULT_SEED 1UL
#define SOM_DEFAULT_NORM SOM_NORM_ZSCORE
#define SOM_DEFAULT_ORDER SOM_ORDER_SHUFFLED

/* Limits: nodes in a map, epochs, steps (t_m stays exact as a double). */
#define SOM_MAX_NODES 65536u
#define SOM_MAX_EPOCHS 1000000u
#define SOM_MAX_STEPS ((uint64_t)1 << 53)

/* A neighbourhood factor exp(..)exp(..) below this is treated as 0: the
 * node is not visited.  Its update h (x - w) would be at most 1e-12 times
 * its distance to the input: nothing the quantization error or the
 * principal axes of the map could show. */
#define SOM_H_MIN 1e-12

enum som_init { SOM_INIT_MIDPOINT, SOM_INIT_RANDOM, SOM_INIT_LINEAR };
enum som_norm { SOM_NORM_NONE, SOM_NORM_ZSCORE, SOM_NORM_RANGE, SOM_NORM_UNIT };
enum som_order { SOM_ORDER_SEQUENTIAL, SOM_ORDER_SHUFFLED };

struct som_options {
    unsigned a, b;              /* grid: a columns (x), b rows (y) */
    enum som_init init;
    enum som_order order;
    unsigned long seed;         /* GSL mt19937 seed (random init, shuffling) */
    int batch;                  /* 1: batch SOM, 0: online (the paper's) */
    int use_steps;              /* 1: t_m = steps, 0: t_m = epochs * rows */
    uint64_t epochs, steps;
    uint64_t min_steps;         /* online, !use_steps: t_m at least this */
};

/* What som_train measured (-v). */
struct som_report {
    double qe0, te0;            /* quantization, topographic error before training */
    double qe, te;              /* after */
    uint64_t tm;                /* presentations (online) or epochs (batch) */
};

/* Fill opts with the defaults above. */
void som_options_default(struct som_options *opts);

/* The schedule, exactly as above (for somtrain and its tests). */
double som_grid_radius(unsigned a, unsigned b);
double som_alpha(double t, double tm);
double som_sigma(double t, double tm, double r);

/* Name <-> enum for the options; -1 for an unknown name. */
int som_init_parse(const char *s);
int som_norm_parse(const char *s);
int som_order_parse(const char *s);
const char *som_norm_name(enum som_norm norm);

/* Normalise x in place, per column (zscore: (v - mean) / sd with the
 * population sd; range: (v - min) / (max - min)) or per row (unit: divide
 * by the Euclidean length).  A constant column becomes 0; a zero row stays
 * 0.  Never fails. */
void som_normalize(struct matrix *x, enum som_norm norm);

/* Initialise the (a * b) x n weights w (allocated here) from the rows of x
 * (at least one).  random draws from rng (a gsl_rng *, may be NULL for
 * the other inits).  Fails only on allocation or, for linear, when GSL's
 * eigensolver cannot run. */
int som_init(const struct matrix *x, unsigned a, unsigned b, enum som_init init,
             void *rng, struct matrix *w, struct diag *d);

/* Index of the node whose weights are nearest x (squared Euclidean; the
 * lowest index on ties).  hint is a node to try first (it only speeds the
 * search up; the answer does not depend on it). */
size_t som_bmu(const double *w, size_t nodes, size_t n, const double *x, size_t hint);

/* Mean distance of the rows of x to their BMUs, and the share of rows whose
 * best and second-best nodes are not grid neighbours (4-neighbourhood;
 * 0 for a 1-node map). */
void som_errors(const struct matrix *x, const struct matrix *w, unsigned a, unsigned b,
                double *qe, double *te);

/* Train w (initialised) on the rows of x, online or batch per opts.
 * rng is a gsl_rng * for shuffled order. */
int som_train_online(const struct matrix *x, struct matrix *w, unsigned a, unsigned b,
                     uint64_t tm, enum som_order order, void *rng, struct diag *d);
int som_train_batch(const struct matrix *x, struct matrix *w, unsigned a, unsigned b,
                    uint64_t epochs, struct diag *d);

/* The whole of somtrain after reading: checks, initialisation, training,
 * errors into rep (may be NULL).  x must already be normalised.  w is
 * allocated here. */
int som_train(const struct matrix *x, const struct som_options *opts, struct matrix *w,
              struct som_report *rep, struct diag *d);

#endif
