/* text.c - matrices as whitespace-separated text (mat2txt, txt2mat). */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "text.h"

/* Whether c separates numbers on a line. */
static int is_blank(char c)
{
    return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

/* Parse the number that starts at p (not a blank), for text_read.  Sets
 * *v and returns the end of the token, or NULL with d filled: the token is
 * not a decimal number, is NaN or infinite, or overflows a double.  field
 * is the 1-based position of the token on its line. */
static const char *parse_number(const char *p, double *v, long line, size_t field,
                                struct diag *d)
{
    const char *tok_end = p;
    while (*tok_end && !is_blank(*tok_end) && *tok_end != '#')
        tok_end++;
    size_t tok_len = (size_t)(tok_end - p);
    char q[DIAG_QUOTE_MAX];
    const char *digits = p + (*p == '+' || *p == '-');
    char *end;
    errno = 0;
    double x = strtod(p, &end);
    if (end != tok_end || (digits[0] == '0' && (digits[1] == 'x' || digits[1] == 'X')))
        return diag_set(d, line, "Field %zu, %s, is not a number.", field,
                        diag_quote(q, p, tok_len)), NULL;
    if (!isfinite(x) && errno != ERANGE)
        return diag_set(d, line, "Field %zu, %s, is not a finite number; NaN and infinities "
                        "are not accepted.", field, diag_quote(q, p, tok_len)), NULL;
    if (errno == ERANGE && fabs(x) > 1.0)
        return diag_set(d, line, "Field %zu, %s, is out of the range of double-precision "
                        "numbers.", field, diag_quote(q, p, tok_len)), NULL;
    *v = x;
    return tok_end;
}

/* Append a value to the growing buffer of text_read, refusing more than
 * MATRIX_MAX_ELEMENTS values. */
static int push(double **data, size_t *len, size_t *cap, double v, long line, struct diag *d)
{
    if (*len == *cap) {
        if (*cap >= MATRIX_MAX_ELEMENTS)
            return diag_set(d, line, "The matrix exceeds the limit of %zu elements.",
                            MATRIX_MAX_ELEMENTS);
        size_t ncap = *cap ? *cap * 2 : 1024;
        if (ncap > MATRIX_MAX_ELEMENTS)
            ncap = MATRIX_MAX_ELEMENTS;
        double *nd = realloc(*data, ncap * sizeof *nd);
        if (!nd)
            return diag_set(d, line, "Out of memory after %zu numbers.", *len);
        *data = nd;
        *cap = ncap;
    }
    (*data)[(*len)++] = v;
    return 0;
}

/* Read one matrix of text rows; see text.h. */
int text_read(struct input *in, struct matrix *m, int split, struct diag *d)
{
    double *data = NULL;
    size_t len = 0, cap = 0, rows = 0, cols = 0;
    long first_line = 0;
    char *line;
    size_t line_len;
    int rc;

    m->rows = m->cols = 0;
    m->data = NULL;
    while ((rc = input_getline(in, &line, &line_len, TEXT_MAX_LINE, d)) == 1) {
        long ln = in->line;
        const char *p = line;
        size_t before = len;
        for (;;) {
            while (is_blank(*p))
                p++;
            if (*p == '\0' || *p == '#')
                break;
            double v;
            p = parse_number(p, &v, ln, len - before + 1, d);
            if (!p || push(&data, &len, &cap, v, ln, d) < 0)
                goto fail;
        }
        size_t n = len - before;
        if (n == 0) {
            /* A blank line ends the matrix in split mode; comments never do. */
            if (split && rows > 0 && *p != '#')
                break;
            continue;
        }
        if (rows == 0) {
            cols = n;
            first_line = ln;
        } else if (n != cols) {
            diag_set(d, ln, "This row has %zu number%s, but the first row (line %ld) has %zu.",
                     n, n == 1 ? "" : "s", first_line, cols);
            goto fail;
        }
        rows++;
    }
    if (rc < 0)
        goto fail;
    if (rows == 0) {
        free(data);
        return 0;
    }
    m->rows = rows;
    m->cols = cols;
    m->data = data;
    return 1;
fail:
    free(data);
    return -1;
}

/* Print a matrix as text rows; see text.h. */
int text_write(FILE *fp, const struct matrix *m, int digits, const char *sep)
{
    if (m->cols == 0)
        return 0;   /* no values, no text (whatever the row count claims) */
    for (size_t i = 0; i < m->rows; i++) {
        const double *row = MATRIX_ROW(m, i);
        for (size_t j = 0; j < m->cols; j++) {
            if (j > 0)
                fputs(sep, fp);
            fprintf(fp, "%.*g", digits, row[j]);
        }
        if (putc('\n', fp) == EOF)
            return -1;
    }
    return ferror(fp) ? -1 : 0;
}
