/* summary.c - summary rows of a matrix's rows (summary.h says which). */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "dirhist.h"
#include "pca.h"
#include "stats.h"
#include "summary.h"

static const char *const row_names[SUMMARY_KINDS] = {"mean", "std", "drms", "dirhist"};

/* True when s lists row r. */
static int summary_has(const struct summary_spec *s, enum summary_row r)
{
    for (size_t i = 0; i < s->nrows; i++)
        if (s->row[i] == r)
            return 1;
    return 0;
}

/* Parse the comma list (see summary.h). */
int summary_parse(const char *list, const char *extra, size_t *extra_at,
                  struct summary_spec *s, struct diag *d)
{
    int seen[SUMMARY_KINDS + 1] = {0};    /* the last: extra */
    size_t items = 0;
    s->nrows = 0;
    if (extra_at)
        *extra_at = SIZE_MAX;
    for (const char *p = list;; p++) {
        size_t len = strcspn(p, ",");
        int r = -1;
        for (int i = 0; i <= SUMMARY_KINDS; i++) {
            const char *name = i < SUMMARY_KINDS ? row_names[i] : extra;
            if (name && strlen(name) == len && strncmp(p, name, len) == 0)
                r = i;
        }
        if (r < 0)
            return diag_set(d, 0, " takes a comma list of %s%smean, std and drms, or dirhist "
                            "alone, not '%s'.", extra ? extra : "", extra ? ", " : "", list);
        if (seen[r])
            return diag_set(d, 0, " lists '%s' twice in '%s'.",
                            r < SUMMARY_KINDS ? row_names[r] : extra, list);
        seen[r] = 1;
        items++;
        if (r == SUMMARY_KINDS)
            *extra_at = s->nrows;
        else
            s->row[s->nrows++] = (enum summary_row)r;
        p += len;
        if (!*p)
            break;
    }
    if (seen[SUMMARY_DIRHIST] && items > 1)
        return diag_set(d, 0, "=dirhist writes a row of another width than the other "
                        "summaries; it must be alone.");
    return 0;
}

/* Check s's parameters and fill in the defaults (see summary.h). */
int summary_check(struct summary_spec *s, const char *list_option, const char *time_option,
                  struct diag *d)
{
    if ((s->bins || s->kappa > 0) && !summary_has(s, SUMMARY_DIRHIST))
        return diag_set(d, 0, "--%s sets dirhist's histogram; it needs %s=dirhist.",
                        s->bins ? "bins" : "kappa", list_option);
    if (s->anchor > 0 && summary_has(s, SUMMARY_DIRHIST))
        return diag_set(d, 0, "--anchor adds a column to the mean, std and drms rows; "
                        "%s=dirhist has none.", list_option);
    if (s->frame_time > 0 && !summary_has(s, SUMMARY_DRMS))
        return diag_set(d, 0, "%s scales the drms row; it needs drms in %s.", time_option,
                        list_option);
    if (!s->bins)
        s->bins = SUMMARY_DEFAULT_BINS;
    if (!(s->kappa > 0))
        s->kappa = SUMMARY_DEFAULT_KAPPA;
    return 0;
}

/* Fail unless the summary row src (mean, std or drms of x's columns) has a
 * direction to index: a zero row cannot be normalised.  Only a single row
 * or equal rows give a zero std or drms row. */
static int check_row(const double *src, enum summary_row r, const struct matrix *x,
                     struct diag *d)
{
    for (size_t j = 0; j < x->cols; j++)
        if (src[j] != 0)
            return 0;
    if (r == SUMMARY_MEAN)
        return diag_set(d, 0, "Every column mean of the %zu x %zu input is 0; a zero mean "
                        "row has no direction to index.", x->rows, x->cols);
    if (x->rows == 1)
        return diag_set(d, 0, "The input has a single row, so its spread is a zero row, "
                        "which has no direction to index.");
    return diag_set(d, 0, "All %zu rows of the input are equal; their %s is a zero row, "
                    "which has no direction to index.", x->rows,
                    r == SUMMARY_DRMS ? "change from row to row" : "spread");
}

/* The mean, std and drms rows of x, as s asks, into out. */
static int column_rows(const struct matrix *x, const struct summary_spec *s,
                       struct matrix *out, struct diag *d)
{
    size_t n = x->cols;
    if (x->rows == 0 || n == 0)
        return diag_set(d, 0, "The input is a %zu x %zu matrix; a summary needs rows and "
                        "columns.", x->rows, n);
    int want_drms = summary_has(s, SUMMARY_DRMS);
    if (want_drms && x->rows < 2)
        return diag_set(d, 0, "The input has a single row; drms, the size of the "
                        "differences between successive rows, needs two or more.");
    struct matrix stats;        /* rows: mean, std, drms */
    if (matrix_alloc(&stats, 3, n, d) < 0)
        return -1;
    double *mean = MATRIX_ROW(&stats, 0), *sd = MATRIX_ROW(&stats, 1);
    double *drms = MATRIX_ROW(&stats, 2);
    pca_column_stats(x, mean, sd);
    if (want_drms) {
        stats_columns_diff_rms(x, drms);
        if (s->frame_time > 0)
            for (size_t j = 0; j < n; j++)
                drms[j] /= s->frame_time;
    }
    int anchored = s->anchor > 0;
    int rc = matrix_alloc(out, s->nrows, n + (size_t)anchored, d);
    for (size_t i = 0; rc == 0 && i < s->nrows; i++) {
        const double *src = MATRIX_ROW(&stats, (size_t)s->row[i]);
        double *dst = MATRIX_ROW(out, i);
        if (!anchored)
            rc = check_row(src, s->row[i], x, d);
        memcpy(dst, src, n * sizeof *src);
        if (anchored)
            dst[n] = s->anchor;
    }
    matrix_free(&stats);
    if (rc < 0)
        matrix_free(out);
    return rc;
}

/* x's summary rows in s's order (see summary.h). */
int summary_rows(const struct matrix *x, const struct summary_spec *s, struct matrix *out,
                 struct diag *d)
{
    *out = (struct matrix){0, 0, NULL};
    if (s->nrows == 1 && s->row[0] == SUMMARY_DIRHIST)
        return dirhist_summary(x, s->bins, s->kappa, out, d);
    return column_rows(x, s, out, d);
}
