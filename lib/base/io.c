/* io.c - gzip-transparent input and atomic output for every program. */
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include "io.h"

/* The line buffer: 64 KiB.  Buffer size trades page faults against
 * system calls: the first touch of each page costs a fault (about 15
 * microseconds on the development VM), each read() about 1.  Measured on
 * the CMU files, 16 KiB saved 12 faults per file but lost more in read()
 * calls on large files than it gained on small ones; bulk reads
 * (input_read) bypass the buffer anyway.  The compressed bytes of gzip
 * input go through 16 KiB, which inflate to about three times that. */
#define INPUT_CHUNK (1u << 16)
#define ZBUF_SIZE (1u << 14)

enum { MODE_UNKNOWN, MODE_PLAIN, MODE_GZIP, MODE_MEMORY };

/* Open a file or standard input; whether it is gzip is seen on first read. */
int input_open(struct input *in, const char *path, struct diag *d)
{
    memset(in, 0, sizeof *in);
    int fd;
    if (!path || strcmp(path, "-") == 0) {
        in->name = "(standard input)";
        fd = dup(STDIN_FILENO);
        if (fd < 0)
            return diag_set(d, 0, "Cannot read standard input: %s.", strerror(errno));
    } else {
        in->name = path;
        fd = open(path, O_RDONLY);
        if (fd < 0)
            return diag_set(d, 0, "Cannot open the file: %s.", strerror(errno));
        struct stat st;
        if (fstat(fd, &st) == 0 && S_ISDIR(st.st_mode)) {
            close(fd);
            return diag_set(d, 0, "Cannot read the file: it is a directory.");
        }
    }
    in->fd = fd;
    in->fd_owned = 1;
    in->mode = MODE_UNKNOWN;
    return 0;
}

/* Read from memory: used by tests and fuzz harnesses. */
void input_open_memory(struct input *in, const void *data, size_t len, const char *name)
{
    memset(in, 0, sizeof *in);
    in->name = name;
    in->fd = -1;
    in->mode = MODE_MEMORY;
    in->mem = data;
    in->mem_len = len;
}

/* read() retried after a signal; bytes read, 0 at end, -1 with errno. */
static ssize_t read_fd(int fd, void *dst, size_t n)
{
    if (n > (1u << 30))
        n = 1u << 30;
    for (;;) {
        ssize_t r = read(fd, dst, n);
        if (r >= 0 || errno != EINTR)
            return r;
    }
}

/* Report a failed read() (errno still set). */
static int read_error(struct diag *d)
{
    return diag_set(d, 0, "Read error: %s.", strerror(errno));
}

/* The first read of a descriptor: its first two bytes say gzip (1f 8b, as
 * zlib's gzread decides) or plain.  Plain bytes wait in in->peek for the
 * caller; gzip bytes start the inflater's input. */
static int detect(struct input *in, struct diag *d)
{
    while (in->npeek < 2 && !in->fd_eof) {
        ssize_t r = read_fd(in->fd, in->peek + in->npeek, 2 - in->npeek);
        if (r < 0)
            return read_error(d);
        if (r == 0)
            in->fd_eof = 1;
        in->npeek += (size_t)r;
    }
    if (in->npeek < 2 || in->peek[0] != 0x1f || in->peek[1] != 0x8b) {
        in->mode = MODE_PLAIN;
        return 0;
    }
    in->z = calloc(1, sizeof *in->z);
    in->zbuf = malloc(ZBUF_SIZE);
    if (!in->z || !in->zbuf || inflateInit2(in->z, 15 + 16) != Z_OK) {
        free(in->z);
        in->z = NULL;
        return diag_set(d, 0, "Out of memory for the gzip inflater.");
    }
    memcpy(in->zbuf, in->peek, 2);
    in->z->next_in = in->zbuf;
    in->z->avail_in = 2;
    in->npeek = 0;
    in->mode = MODE_GZIP;
    return 0;
}

/* Plain input: the peeked bytes, then read() straight into dst until n
 * bytes or the end. */
static ssize_t plain_read(struct input *in, unsigned char *dst, size_t n, struct diag *d)
{
    size_t total = 0;
    if (in->npeek) {
        total = in->npeek < n ? in->npeek : n;
        memcpy(dst, in->peek, total);
        memmove(in->peek, in->peek + total, in->npeek - total);
        in->npeek -= total;
    }
    while (total < n && !in->fd_eof) {
        ssize_t r = read_fd(in->fd, dst + total, n - total);
        if (r < 0)
            return read_error(d);
        if (r == 0)
            in->fd_eof = 1;
        total += (size_t)r;
    }
    if (in->fd_eof && in->npeek == 0)
        in->eof = 1;
    return (ssize_t)total;
}

/* Read more compressed bytes after the unread ones; 0 at end, -1 on error. */
static ssize_t refill_compressed(struct input *in, struct diag *d)
{
    z_stream *z = in->z;
    if (z->avail_in && z->next_in != in->zbuf)
        memmove(in->zbuf, z->next_in, z->avail_in);
    z->next_in = in->zbuf;
    ssize_t r = read_fd(in->fd, in->zbuf + z->avail_in, ZBUF_SIZE - z->avail_in);
    if (r < 0)
        return read_error(d);
    if (r == 0)
        in->fd_eof = 1;
    z->avail_in += (uInt)r;
    return r;
}

/* Gzip input: inflate into dst until n bytes or the end of the data.
 * Members follow one another as in gzip -dc; anything else after a member
 * is an error (gzread would ignore it, a silent guess).  A stream that
 * stops before its trailer is "truncated"; a bad one, "corrupt", with
 * zlib's reason. */
static ssize_t gzip_read(struct input *in, unsigned char *dst, size_t n, struct diag *d)
{
    z_stream *z = in->z;
    size_t total = 0;
    while (total < n && !in->eof) {
        if (z->avail_in == 0 && !in->fd_eof && refill_compressed(in, d) < 0)
            return -1;
        if (in->member_done) {
            /* What follows a member: the end, or the magic of another. */
            if (z->avail_in < 2 && !in->fd_eof) {
                if (refill_compressed(in, d) < 0)
                    return -1;
                continue;
            }
            if (z->avail_in == 0) {
                in->eof = 1;
                break;
            }
            if (z->avail_in < 2 || z->next_in[0] != 0x1f || z->next_in[1] != 0x8b)
                return diag_set(d, 0, "The gzip data is followed by bytes that are not gzip data.");
            inflateReset(z);
            in->member_done = 0;
        }
        size_t want = n - total > (1u << 30) ? (1u << 30) : n - total;
        z->next_out = dst + total;
        z->avail_out = (uInt)want;
        int ret = inflate(z, Z_NO_FLUSH);
        total += want - z->avail_out;
        if (ret == Z_STREAM_END) {
            in->member_done = 1;
            continue;
        }
        if (ret == Z_OK || ret == Z_BUF_ERROR) {
            if (z->avail_in == 0 && in->fd_eof && z->avail_out > 0)
                return diag_set(d, 0, "The gzip data is truncated (unexpected end of file).");
            continue;
        }
        if (ret == Z_MEM_ERROR)
            return diag_set(d, 0, "Out of memory for the gzip inflater.");
        return diag_set(d, 0, "The gzip data is corrupt: %s.",
                        ret == Z_NEED_DICT ? "it needs a preset dictionary"
                        : z->msg ? z->msg : "invalid data");
    }
    return (ssize_t)total;
}

/* Read up to n bytes from the underlying source (not the buffer).  Returns
 * the count, less than n only at the end, or -1 on error. */
static ssize_t source_read(struct input *in, unsigned char *dst, size_t n, struct diag *d)
{
    if (in->eof || n == 0)
        return 0;
    if (in->mode == MODE_MEMORY) {
        size_t k = in->mem_len < n ? in->mem_len : n;
        memcpy(dst, in->mem, k);
        in->mem += k;
        in->mem_len -= k;
        if (in->mem_len == 0)
            in->eof = 1;
        return (ssize_t)k;
    }
    if (in->mode == MODE_UNKNOWN && detect(in, d) < 0)
        return -1;
    return in->mode == MODE_GZIP ? gzip_read(in, dst, n, d) : plain_read(in, dst, n, d);
}

/* Top up the buffer after compacting it; returns bytes added, -1 on error. */
static ssize_t fill(struct input *in, struct diag *d)
{
    if (in->buf_start > 0) {
        memmove(in->buf, in->buf + in->buf_start, in->buf_end - in->buf_start);
        in->buf_end -= in->buf_start;
        in->buf_start = 0;
    }
    if (!in->buf) {
        in->buf = malloc(INPUT_CHUNK);
        if (!in->buf)
            return diag_set(d, 0, "Out of memory.");
        in->buf_cap = INPUT_CHUNK;
    }
    /* Keep one byte free for the NUL that input_getline adds. */
    ssize_t got = source_read(in, in->buf + in->buf_end, in->buf_cap - 1 - in->buf_end, d);
    if (got > 0)
        in->buf_end += (size_t)got;
    in->buf[in->buf_end] = '\0';       /* the sentinel input_fill_line promises */
    return got;
}

/* Read exactly n bytes unless the input ends first. */
ssize_t input_read(struct input *in, void *dst, size_t n, struct diag *d)
{
    unsigned char *out = dst;
    size_t have = in->buf_end - in->buf_start;
    size_t k = have < n ? have : n;
    if (k) {
        memcpy(out, in->buf + in->buf_start, k);
        in->buf_start += k;
    }
    if (k == n)
        return (ssize_t)n;
    ssize_t got = source_read(in, out + k, n - k, d);
    if (got < 0)
        return -1;
    return (ssize_t)(k + (size_t)got);
}

/* Whether the input has no byte left. */
int input_at_eof(struct input *in, struct diag *d)
{
    if (in->buf_end > in->buf_start)
        return 0;
    if (in->eof)
        return 1;
    if (fill(in, d) < 0)
        return -1;
    return in->buf_end == in->buf_start;
}

/* Read until the unread bytes hold a whole line (a '\n', or the rest of
 * the input), growing the buffer up to max_len; for input_getline and the
 * in-place parsers of input_fill_line.  Returns 1 when a byte is unread, 0
 * at end of input, -1 on error.  *nl gets the '\n' or NULL. */
static int ensure_line(struct input *in, size_t max_len, unsigned char **nl,
                       struct diag *d)
{
    size_t scanned = 0;
    for (;;) {
        if (in->buf) {
            unsigned char *start = in->buf + in->buf_start;
            size_t avail = in->buf_end - in->buf_start;
            *nl = avail > scanned ? memchr(start + scanned, '\n', avail - scanned) : NULL;
            if (*nl || in->eof)
                return avail > 0;
            if (avail > max_len)
                return diag_set(d, in->line + 1, "The line is longer than %zu bytes.", max_len);
            scanned = avail;
            if (in->buf_start == 0 && in->buf_end + 1 >= in->buf_cap) {
                size_t cap = in->buf_cap * 2;
                if (cap > max_len + 2 + INPUT_CHUNK)
                    cap = max_len + 2 + INPUT_CHUNK;
                unsigned char *nb = realloc(in->buf, cap);
                if (!nb)
                    return diag_set(d, in->line + 1, "Out of memory for a long line.");
                in->buf = nb;
                in->buf_cap = cap;
            }
        } else if (in->eof) {
            /* Nothing read yet: allocate and fill before pointing anywhere. */
            *nl = NULL;
            return 0;
        }
        if (fill(in, d) < 0) {
            d->line = in->line + 1;
            return -1;
        }
    }
}

/* Make the unread bytes hold at least one whole line, for parsers that scan
 * the buffer in place. */
int input_fill_line(struct input *in, size_t max_len, struct diag *d)
{
    unsigned char *nl;
    return ensure_line(in, max_len, &nl, d);
}

/* Read one line into the buffer, bounded by max_len. */
int input_getline(struct input *in, char **line, size_t *len, size_t max_len,
                  struct diag *d)
{
    unsigned char *nl;
    int r = ensure_line(in, max_len, &nl, d);
    if (r <= 0)
        return r;
    unsigned char *start = in->buf + in->buf_start;
    size_t n;
    if (nl) {
        n = (size_t)(nl - start);
        in->buf_start += n + 1;
    } else {
        n = in->buf_end - in->buf_start;
        in->buf_start = in->buf_end;
    }
    in->line++;
    if (n > max_len)
        return diag_set(d, in->line, "The line is longer than %zu bytes.", max_len);
    if (n > 0 && start[n - 1] == '\r')
        n--;
    start[n] = '\0';
    if (memchr(start, '\0', n))
        return diag_set(d, in->line, "The line holds a NUL byte; this is not a text file.");
    *line = (char *)start;
    *len = n;
    return 1;
}

/* Release the input; standard input's own descriptor stays open. */
void input_close(struct input *in)
{
    if (in->z) {
        inflateEnd(in->z);
        free(in->z);
    }
    free(in->zbuf);
    if (in->fd_owned)
        close(in->fd);
    free(in->buf);
    memset(in, 0, sizeof *in);
}

/* ------------------------------------------------------------------ output */

#define MAX_OPEN_OUTPUTS 8
static char *pending_tmp[MAX_OPEN_OUTPUTS];

/* Remember a temporary path so a failure or a signal can remove it (the
 * programs' signal handlers, installed by cli_init, call output_abort_all). */
static void track(char *tmp)
{
    for (int i = 0; i < MAX_OPEN_OUTPUTS; i++)
        if (!pending_tmp[i]) {
            pending_tmp[i] = tmp;
            break;
        }
}

static void untrack(const char *tmp)
{
    for (int i = 0; i < MAX_OPEN_OUTPUTS; i++)
        if (pending_tmp[i] == tmp)
            pending_tmp[i] = NULL;
}

void output_abort_all(void)
{
    for (int i = 0; i < MAX_OPEN_OUTPUTS; i++)
        if (pending_tmp[i]) {
            unlink(pending_tmp[i]);
            pending_tmp[i] = NULL;
        }
}

/* Open standard output or a temporary file beside path. */
int output_open(struct output *out, const char *path, struct diag *d)
{
    memset(out, 0, sizeof *out);
    if (!path || strcmp(path, "-") == 0) {
        out->fp = stdout;
        return 0;
    }
    /* A device, FIFO or other non-regular file (/dev/null, /dev/full, a
     * named pipe) is written in place: renaming over it would replace it. */
    struct stat st;
    if (stat(path, &st) == 0 && !S_ISREG(st.st_mode)) {
        if (S_ISDIR(st.st_mode))
            return diag_set(d, 0, "Cannot write the output: it is a directory.");
        out->fp = fopen(path, "wb");
        if (!out->fp)
            return diag_set(d, 0, "Cannot open the output: %s.", strerror(errno));
        out->direct = 1;
        return 0;
    }
    const char *slash = strrchr(path, '/');
    size_t dirlen = slash ? (size_t)(slash - path) + 1 : 0;
    size_t len = strlen(path);
    out->path = strdup(path);
    out->tmp_path = malloc(len + 16);
    if (!out->path || !out->tmp_path) {
        free(out->path);
        free(out->tmp_path);
        return diag_set(d, 0, "Out of memory.");
    }
    /* ".NAME.XXXXXX" in the same directory, so rename() is atomic. */
    memcpy(out->tmp_path, path, dirlen);
    snprintf(out->tmp_path + dirlen, len + 16 - dirlen, ".%s.XXXXXX", path + dirlen);
    int fd = mkstemp(out->tmp_path);
    if (fd < 0) {
        int e = errno;
        free(out->path);
        free(out->tmp_path);
        memset(out, 0, sizeof *out);
        return diag_set(d, 0, "Cannot create a file beside the output: %s.", strerror(e));
    }
    mode_t mask = umask(0);
    umask(mask);
    fchmod(fd, 0666 & ~mask);
    out->fp = fdopen(fd, "wb");
    if (!out->fp) {
        close(fd);
        unlink(out->tmp_path);
        free(out->path);
        free(out->tmp_path);
        memset(out, 0, sizeof *out);
        return diag_set(d, 0, "Out of memory.");
    }
    track(out->tmp_path);
    return 0;
}

/* Flush, check, sync and rename into place. */
int output_commit(struct output *out, struct diag *d)
{
    if (out->direct) {
        int err = 0;
        if (fflush(out->fp) != 0 || ferror(out->fp))
            err = errno ? errno : EIO;
        if (fclose(out->fp) != 0 && !err)
            err = errno ? errno : EIO;
        memset(out, 0, sizeof *out);
        return err ? diag_set(d, 0, "Cannot write the output: %s.", strerror(err)) : 0;
    }
    if (!out->path) {
        /* A failed fwrite left its errno (EPIPE, ENOSPC): library calls
         * never reset errno, so it still names the cause here unless the
         * final flush fails with a fresher one. */
        int err = errno;
        if (fflush(out->fp) != 0)
            err = errno;
        else if (!ferror(out->fp))
            return 0;
        return diag_set(d, 0, "Cannot write to standard output: %s.", strerror(err ? err : EIO));
    }
    int err = 0;
    if (fflush(out->fp) != 0 || ferror(out->fp))
        err = errno ? errno : EIO;
    else if (fsync(fileno(out->fp)) != 0 && errno != EINVAL)
        err = errno;
    if (fclose(out->fp) != 0 && !err)
        err = errno ? errno : EIO;
    out->fp = NULL;
    if (!err && rename(out->tmp_path, out->path) != 0)
        err = errno;
    if (err) {
        unlink(out->tmp_path);
        diag_set(d, 0, "Cannot write the file: %s.", strerror(err));
    }
    untrack(out->tmp_path);
    free(out->tmp_path);
    free(out->path);
    memset(out, 0, sizeof *out);
    return err ? -1 : 0;
}

/* Discard an output that will not be completed. */
void output_abort(struct output *out)
{
    if (out->direct)
        fclose(out->fp);
    else if (out->path) {
        if (out->fp)
            fclose(out->fp);
        unlink(out->tmp_path);
        untrack(out->tmp_path);
        free(out->tmp_path);
        free(out->path);
    }
    memset(out, 0, sizeof *out);
}
