/* summary.h - summary rows of a matrix's rows (matstat): what a motion's
 * frames do on average, how far they spread, how fast they change, and
 * where on the sphere they put each direction.
 *
 * Every row but dirhist is 1 x n for an r x n input: mean (the column
 * means), std (the column standard deviations, divisor r) and drms (the
 * root mean square of each column's change from one row to the next,
 * divided by the frame time when one is given, so per second).  dirhist is
 * the 1 x n/3*bins soft histogram of the x y z direction triples
 * (dirhist.h); its width differs from the others', so it stands alone.  A
 * summary row that is zero has no direction to index, so it is an error,
 * unless an anchor is given: then every mean, std and drms row gets one
 * more column of the anchor's value, so that a row far smaller than the
 * anchor (a take standing still) points along that column whatever its
 * noise, and a row's cosine with another sees its size against the
 * anchor's as well as its direction.
 */
#ifndef MOCAPIDX_SUMMARY_H
#define MOCAPIDX_SUMMARY_H

#include <stddef.h>
#include "diag.h"
#include "matrix.h"

enum summary_row { SUMMARY_MEAN, SUMMARY_STD, SUMMARY_DRMS, SUMMARY_DIRHIST, SUMMARY_KINDS };

#define SUMMARY_DEFAULT_BINS 64
#define SUMMARY_DEFAULT_KAPPA 25.0
#define SUMMARY_MAX_BINS 4096

/* Which rows, in output order, and their parameters. */
struct summary_spec {
    size_t nrows;
    enum summary_row row[SUMMARY_KINDS];
    double frame_time;          /* > 0: drms per second; 0: per row */
    size_t bins;                /* dirhist's lattice points */
    double kappa;               /* dirhist's kernel concentration */
    double anchor;              /* > 0: one more column of this value; 0: none */
};

/* Parse a comma list of row names into s->row and s->nrows (the other
 * fields untouched).  extra, unless NULL, is one more name the caller
 * writes itself (pcavec's axes): *extra_at gets the number of rows listed
 * before it, or SIZE_MAX when the list lacks it.  An unknown name, an
 * empty item, a repeat, or dirhist beside another name is an error
 * whose message completes "--OPTION" (the first two quote the list).
 * Returns 0 or -1. */
int summary_parse(const char *list, const char *extra, size_t *extra_at,
                  struct summary_spec *s, struct diag *d);

/* Check the parameters the program set in s against its rows, then give
 * those not set (0) their defaults: a frame time without drms, bins or
 * kappa without dirhist, or an anchor with dirhist, is an error naming the
 * option (time_option, e.g. "--frame-time", "--bins", "--kappa" or
 * "--anchor") and list_option, the option that lists the rows.  Returns 0
 * or -1. */
int summary_check(struct summary_spec *s, const char *list_option, const char *time_option,
                  struct diag *d);

/* The s->nrows x width matrix of x's summary rows in s's order into out
 * (allocated here; free with matrix_free): width n, or n + 1 with an
 * anchor.  An input without rows or columns, drms of a single row, or a
 * zero summary row without an anchor is an error saying why.  Returns 0,
 * or -1 with d set and out empty. */
int summary_rows(const struct matrix *x, const struct summary_spec *s, struct matrix *out,
                 struct diag *d);

#endif
