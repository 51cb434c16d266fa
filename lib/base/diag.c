/* diag.c - error reports handed from library code to programs. */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include "diag.h"

/* Record a formatted message and a line number in d; returns -1. */
int diag_set(struct diag *d, long line, const char *fmt, ...)
{
    if (d) {
        va_list ap;
        va_start(ap, fmt);
        d->line = line;
        vsnprintf(d->msg, sizeof d->msg, fmt, ap);
        va_end(ap);
    }
    return -1;
}

/* Quote up to 40 bytes of a token for a message, escaping what a terminal
 * should not see, so a bad value is shown as it is without garbling. */
const char *diag_quote(char *buf, const char *s, size_t len)
{
    size_t o = 0, i, shown = len > 40 ? 40 : len;
    buf[o++] = '\'';
    for (i = 0; i < shown; i++) {
        unsigned char c = (unsigned char)s[i];
        if (c == '\'' || c == '\\') {
            buf[o++] = '\\';
            buf[o++] = (char)c;
        } else if (c >= 0x20 && c < 0x7f) {
            buf[o++] = (char)c;
        } else if (c == '\t') {
            buf[o++] = '\\';
            buf[o++] = 't';
        } else {
            o += (size_t)snprintf(buf + o, 5, "\\x%02x", c);
        }
    }
    if (len > shown) {
        memcpy(buf + o, "...", 3);
        o += 3;
    }
    buf[o++] = '\'';
    buf[o] = '\0';
    return buf;
}
