/* text.h - matrices as whitespace-separated text, for awk, sort, gnuplot.
 *
 * The text form: one row per line, numbers separated by spaces or tabs,
 * "\n" or "\r\n" line ends.  A '#' starts a comment that runs to the end of
 * its line; lines that hold nothing but blanks and comments are skipped
 * (a blank line may also end an array, see text_read).  Every row must
 * hold as many numbers as the first; NaN and infinities are refused.
 * mat2txt and txt2mat are thin programs over these functions.
 */
#ifndef MOCAPIDX_TEXT_H
#define MOCAPIDX_TEXT_H

#include <stdio.h>
#include "diag.h"
#include "io.h"
#include "matrix.h"

/* Longest text line accepted (bytes, without its line end). */
#define TEXT_MAX_LINE ((size_t)1 << 24)

/* Default and largest number of significant digits text_write prints;
 * 17 digits make every double read back exactly. */
#define TEXT_DIGITS_DEFAULT 17
#define TEXT_DIGITS_MAX 17

/* Read the next matrix from text input into m (allocated here; free with
 * matrix_free).  With split == 0 every row up to the end of input belongs
 * to one matrix; with split != 0 a blank line (empty or only spaces and
 * tabs) after at least one row ends the matrix, so repeated calls read a
 * stream of matrices (as mat2txt prints them).  Returns 1 when a matrix
 * was read, 0 when no row remains (m is then 0 x 0), -1 on error with the
 * line number in d: a token that is not a number, NaN or infinity, a
 * number out of the range of doubles, a row whose length differs from the
 * first row's, a line longer than TEXT_MAX_LINE, or more elements than
 * MATRIX_MAX_ELEMENTS. */
int text_read(struct input *in, struct matrix *m, int split, struct diag *d);

/* Print m as text: one row per line, values formatted with "%.*g" at the
 * given number of significant digits (1..TEXT_DIGITS_MAX), separated by
 * the string sep.  A matrix without rows or columns prints nothing.
 * Returns 0, or -1 when a write fails (errno set). */
int text_write(FILE *fp, const struct matrix *m, int digits, const char *sep);

#endif
