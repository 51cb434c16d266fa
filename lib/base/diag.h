/* diag.h - error reports that library functions hand back to programs.
 *
 * Library code never prints or exits: it fills a struct diag and returns -1,
 * so that programs, tests and fuzz harnesses decide what to do.  Programs
 * turn a diag into "PROGRAM: FILE:LINE: message" with cli_fail().
 */
#ifndef MOCAPIDX_DIAG_H
#define MOCAPIDX_DIAG_H


struct diag {
    long line;          /* 1-based line of the input; 0 when it has no lines */
    char msg[512];      /* one sentence, no trailing newline */
};

/* Record a message (printf-style) and a line number; returns -1 so callers
 * can write "return diag_set(d, line, ...);".  d may be NULL. */
int diag_set(struct diag *d, long line, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* Quote at most 40 bytes of s (for messages that name a bad token): control
 * characters and non-ASCII bytes are escaped, a longer token is cut with
 * "...".  Returns buf, which must hold at least DIAG_QUOTE_MAX bytes. */
#define DIAG_QUOTE_MAX 200
const char *diag_quote(char *buf, const char *s, size_t len);

#endif
