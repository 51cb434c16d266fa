/* io.h - input that may be gzip-compressed, and output that is atomic.
 *
 * struct input reads a file, standard input or a memory buffer; gzip data
 * (seen by its first two bytes, 1f 8b) is inflated with zlib, one member
 * after another, and plain data is read with read() straight into the
 * caller's memory.
 * It offers block reads (for .npy) and line reads (for BVH and text).
 *
 * struct output writes standard output or, for -o FILE, a temporary file
 * beside FILE that output_commit() flushes, fsyncs and renames over FILE:
 * a failed or interrupted program never leaves a partial FILE.  The
 * programs' cli_fail() and signal handlers (prog/cli.c) remove every
 * temporary file still open through output_abort_all().
 */
#ifndef MOCAPIDX_IO_H
#define MOCAPIDX_IO_H

#include <stdio.h>
#include <sys/types.h>
#include <zlib.h>
#include "diag.h"

struct input {
    const char *name;           /* for messages */
    int fd;                     /* -1 for memory input */
    int fd_owned;               /* 1 when we opened (or dup'ed) fd */
    int mode;                   /* plain, gzip, memory or not yet seen */
    int fd_eof;                 /* read() returned 0 */
    unsigned char peek[2];      /* plain bytes read to tell gzip from plain */
    size_t npeek;
    z_stream *z;                /* gzip: the inflater, else NULL */
    unsigned char *zbuf;        /* gzip: compressed bytes read ahead */
    int member_done;            /* gzip: a member ended; another may follow */
    const unsigned char *mem;   /* memory input */
    size_t mem_len;
    unsigned char *buf;         /* read buffer */
    size_t buf_start, buf_end, buf_cap;
    int eof;                    /* no more bytes after the buffer */
    long line;                  /* lines returned so far by input_getline */
};

/* Open path for reading ("-" or NULL: standard input).  A file that does
 * not exist or cannot be read is an error naming it and the reason. */
int input_open(struct input *in, const char *path, struct diag *d);

/* Read from a memory buffer (tests, fuzz harnesses).  name is used in
 * messages.  Data is not copied and must outlive the input. */
void input_open_memory(struct input *in, const void *data, size_t len, const char *name);

/* Read exactly n bytes unless the input ends first.  Returns the count read
 * (less than n only at end of input) or -1 on a read or gzip error. */
ssize_t input_read(struct input *in, void *dst, size_t n, struct diag *d);

/* 1 when no byte remains, 0 when more follows, -1 on a read error. */
int input_at_eof(struct input *in, struct diag *d);

/* Read one line.  *line points into the input's buffer (valid until the
 * next call) and is NUL-terminated, without its "\n" or "\r\n"; *len is its
 * length.  Returns 1 for a line, 0 at end of input, -1 on an error: a read
 * error, or a line longer than max_len bytes (reported with its number
 * without reading the rest of it into memory).  A NUL byte inside a line is
 * an error too, since text formats never hold one. */
int input_getline(struct input *in, char **line, size_t *len, size_t max_len,
                  struct diag *d);

/* For parsers that scan the buffer in place (the BVH frame reader): read
 * until the unread bytes buf[buf_start..buf_end) hold a whole line (a '\n',
 * or the input's last bytes), growing the buffer for a long line.  The
 * byte at buf[buf_end] is always a NUL sentinel once anything was read.
 * The caller consumes by advancing buf_start (and counts its own lines).
 * Returns 1 when bytes are unread, 0 at end of input, -1 on a read error
 * or a line longer than max_len bytes. */
int input_fill_line(struct input *in, size_t max_len, struct diag *d);

/* Close the input (never closes standard input's descriptor). */
void input_close(struct input *in);

struct output {
    FILE *fp;                   /* write here */
    char *path;                 /* final path, NULL for standard output */
    char *tmp_path;             /* temporary file beside path */
    int direct;                 /* a device or FIFO, written in place */
};

/* Open path for writing (NULL or "-": standard output).  An existing
 * device or FIFO (/dev/null, /dev/full, a named pipe) is written in place. */
int output_open(struct output *out, const char *path, struct diag *d);

/* Finish: flush, check for write errors (disk full, closed pipe), fsync and
 * rename a file into place.  On error the temporary file is removed. */
int output_commit(struct output *out, struct diag *d);

/* Give up: close and remove the temporary file (no-op for stdout), for a
 * program that writes several outputs and fails in the middle (idxsplit). */
void output_abort(struct output *out);

/* Remove every temporary file of outputs not yet committed or aborted;
 * async-signal-safe (uses unlink only), for cli_fail and the programs'
 * signal handlers. */
void output_abort_all(void);

#endif
