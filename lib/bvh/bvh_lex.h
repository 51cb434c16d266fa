/* bvh_lex.h - internal to the BVH parser (bvh.c, bvh_frames.c, bvh_lex.c):
 * the character classes, the exact decimal number parser and the line
 * reader that the hierarchy and the frame parsers share.  Not a public
 * header: programs include bvh.h.
 *
 * The number parser takes Clinger's fast path (a mantissa below 2^53 times
 * or divided by an exact power of ten up to 10^22 is one correctly rounded
 * IEEE operation) and hands every other token to strtod, so results equal
 * strtod bit for bit.  It is inline here because the frame scanner calls it
 * once per number of a multi-megabyte file.
 */
#ifndef MOCAPIDX_BVH_LEX_H
#define MOCAPIDX_BVH_LEX_H

#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include "bvh.h"

/* ------------------------------------------------------------ numbers */

static const double pow10_exact[23] = {
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11,
    1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22
};

/* Character classes for the tokenizers.  C_SPACE: a separator in a line
 * the line reader has cut (a CR may be left there by the header parser's
 * lone-CR split); C_END: a byte that ends a number; C_BLANK: a separator
 * for the frame scanner that reads the input buffer in place, where CR,
 * LF and the buffer's NUL sentinel end the line. */
enum { C_SPACE = 1, C_END = 2, C_BLANK = 4 };
static const unsigned char cclass[256] = {
    ['\0'] = C_END, [' '] = C_SPACE | C_END | C_BLANK, ['\t'] = C_SPACE | C_END | C_BLANK,
    ['\v'] = C_SPACE | C_END | C_BLANK, ['\f'] = C_SPACE | C_END | C_BLANK,
    ['\r'] = C_SPACE | C_END, ['\n'] = C_END,
};

/* A separator between tokens. */
static inline int is_space(unsigned char c)
{
    return cclass[c] & C_SPACE;
}

static inline int is_digit(unsigned char c)
{
    return (unsigned)(c - '0') < 10;
}

/* Add the run of decimal digits at p to the mantissa *m, two digits a
 * step (half the branches of a digit loop); returns the end of the run.
 * p[1] is read only after a digit, so never beyond the terminating NUL.
 * *m wraps beyond 19 digits, where the caller stops trusting it. */
static inline const char *digit_run(const char *p, uint64_t *mp)
{
    uint64_t m = *mp;
    for (;;) {
        unsigned a = (unsigned)((unsigned char)p[0] - '0');
        if (a >= 10)
            break;
        unsigned b = (unsigned)((unsigned char)p[1] - '0');
        if (b >= 10) {
            m = m * 10 + a;
            p++;
            break;
        }
        m = m * 100 + a * 10 + b;
        p += 2;
    }
    *mp = m;
    return p;
}

/* Parse the decimal number that starts at p for the frame and OFFSET
 * parsers.  It must end at a separator or the NUL ending the line.  Returns
 * the end of the token, or NULL when the token is not a decimal number
 * ([+-] digits [. digits] [e [+-] digits], at least one digit, no hex,
 * infinity or NaN) or overflows a double; *v gets the value strtod gives. */
static inline __attribute__((always_inline))
const char *parse_number(const char *p, double *v)
{
    const char *start = p;
    int neg = *p == '-';
    p += *p == '-' || *p == '+';
    uint64_t m = 0;
    const char *d0 = p;
    p = digit_run(p, &m);
    size_t nd = (size_t)(p - d0);
    long e = 0;
    if (*p == '.') {
        const char *f0 = ++p;
        p = digit_run(p, &m);
        e = -(long)(p - f0);
        nd += (size_t)(p - f0);
    }
    if (nd == 0)
        return NULL;
    if (*p == 'e' || *p == 'E') {
        p++;
        int eneg = *p == '-';
        p += *p == '-' || *p == '+';
        if (!is_digit((unsigned char)*p))
            return NULL;
        long x = 0;
        for (; is_digit((unsigned char)*p); p++)
            if (x < 1000000)
                x = x * 10 + (*p - '0');
        e += eneg ? -x : x;
    }
    if (!(cclass[(unsigned char)*p] & C_END))
        return NULL;
    /* Clinger's fast path: with at most 19 digits m is exact; when it is at
     * most 2^53 and |e| <= 22 both m and 10^|e| are exact doubles and one
     * IEEE multiply or divide rounds the true value correctly.  It needs
     * double arithmetic without excess precision (FLT_EVAL_METHOD 0). */
#if FLT_EVAL_METHOD == 0
    if (nd <= 19 && m <= ((uint64_t)1 << 53) && e >= -22 && e <= 22) {
        double x = (double)m;
        x = e >= 0 ? x * pow10_exact[e] : x / pow10_exact[-e];
        *v = neg ? -x : x;
        return p;
    }
#endif
    char *end;
    errno = 0;
    double x = strtod(start, &end);
    if (end != p || (errno == ERANGE && isinf(x)))
        return NULL;
    *v = x;
    return p;
}

/* Skip separators. */
static inline char *skip_space(char *p)
{
    while (is_space((unsigned char)*p))
        p++;
    return p;
}


/* Give the parser its next line: input_getline splits at LF (dropping a CR
 * before it); this splits further at lone CRs and keeps the line count
 * that every message uses.  Returns 1, 0 at end of input, -1 on error. */
int bvh_next_line(struct input *in, struct bvh *b, char **s, size_t *len,
                  struct diag *d);

/* Output columns per joint for a representation (0: as many as it has);
 * rot.c defines it, bvh_names.c names that many columns. */
size_t bvh_repr_width(int repr);

#endif
