/* bvh_lex.c - the BVH lexer's out-of-line parts: the line reader the
 * hierarchy and frame parsers share, and the number parser's public entry. */
#include <string.h>
#include "bvh_lex.h"

/* Public entry to the number parser for tests and other readers: the token
 * is copied so it need not be NUL-terminated. */
int bvh_parse_number(const char *s, size_t len, double *v)
{
    char buf[512];
    char *tmp = len < sizeof buf ? buf : malloc(len + 1);
    if (!tmp)
        return -1;
    memcpy(tmp, s, len);
    tmp[len] = '\0';
    int ok = len > 0 && !is_space((unsigned char)tmp[0]) && parse_number(tmp, v) == tmp + len;
    if (tmp != buf)
        free(tmp);
    return ok ? 0 : -1;
}

/* ------------------------------------------------------------ lines */

/* Give the parser its next line: input_getline splits at LF (dropping a CR
 * before it); this splits further at lone CRs and keeps the line count
 * that every message uses.  Returns 1, 0 at end of input, -1 on error. */
int bvh_next_line(struct input *in, struct bvh *b, char **s, size_t *len,
                  struct diag *d)
{
    char *p;
    size_t n;
    if (b->rest) {
        p = b->rest;
        n = b->rest_len;
    } else {
        int r = input_getline(in, &p, &n, BVH_MAX_LINE, d);
        if (r <= 0) {
            if (r < 0 && d)
                d->line = b->line + 1;
            return r;
        }
    }
    char *cr = memchr(p, '\r', n);
    if (cr) {
        *cr = '\0';
        b->rest = cr + 1;
        b->rest_len = n - (size_t)(cr - p) - 1;
        n = (size_t)(cr - p);
    } else {
        b->rest = NULL;
    }
    b->line++;
    *s = p;
    *len = n;
    return 1;
}

