/* index.c - the motion index file: building, writing, opening, validating.
 *
 * Layout (mocapidx-index(5) has the full table): a 144-byte header, then
 * the entries section (24 bytes per entry), the shares section (doubles),
 * the vectors section (doubles, 64-byte aligned) and the strings section
 * (NUL-terminated names and labels).  Every integer and double is little-
 * endian; every section carries a zlib CRC-32 in the header, and the header
 * carries its own.
 */
#include <errno.h>
#include <pthread.h>
#include <fcntl.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>
#include "crc32.h"
#include "index.h"
#include "io.h"

#define MAGIC "MOCAPIDX"
#define VERSION_MAJOR 2u      /* 2.0 records the kind of vector; 1.x opens */
#define VERSION_MINOR 0u
#define HEADER_SIZE 144u
#define ENTRY_SIZE 24u
#define FLAG_SHARES 1u
#define NORM_TOLERANCE 1e-6

/* Similarity names by enum value (index_sim_parse, index_sim_name, the
 * header check); NULL marks a reserved value. */
static const char *const sim_names[INDEX_SIM_COUNT] = {"first", "kwas", "eros", NULL, "zcos"};

enum { SEC_ENTRIES, SEC_SHARES, SEC_VECTORS, SEC_STRINGS, NSEC };
static const char *const section_name[NSEC] = {"entries", "shares", "vectors", "strings"};
static const uint64_t section_align[NSEC] = {8, 8, 64, 1};

#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
#define HOST_BIG_ENDIAN 1
#else
#define HOST_BIG_ENDIAN 0
#endif

/* ------------------------------------------------------------ byte order */

/* Little-endian field access for the header and entries (any host). */
static uint32_t get32(const unsigned char *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static uint64_t get64(const unsigned char *p)
{
    return (uint64_t)get32(p) | (uint64_t)get32(p + 4) << 32;
}

static void put32(unsigned char *p, uint32_t v)
{
    for (int i = 0; i < 4; i++)
        p[i] = (unsigned char)(v >> (8 * i));
}

static void put64(unsigned char *p, uint64_t v)
{
    put32(p, (uint32_t)v);
    put32(p + 4, (uint32_t)(v >> 32));
}

/* A fuzzer cannot forge CRCs, so a fuzzing build (tests/fuzz, make fuzz)
 * computes them but does not insist on them: the checks behind the CRCs
 * (bounds, counts, strings, norms) are what it must reach.  Never defined
 * in a normal build. */
#ifdef FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION
#define CRC_MISMATCH(got, want) ((got) != (want) && 0)
#else
#define CRC_MISMATCH(got, want) ((got) != (want))
#endif

/* zlib's CRC-32 of a buffer of any size (lib/crc32.c: the same value,
 * computed by carry-less multiplication where the CPU has it). */
static uint32_t crc_of(const void *data, uint64_t len)
{
    return crc32_fast(0, data, len);
}

/* One half of a block's CRC, computed on another core. */
struct crc_job {
    const unsigned char *data;
    uint64_t len;
    uint32_t crc;
};

static void *crc_worker(void *arg)
{
    struct crc_job *job = arg;
    job->crc = crc_of(job->data, job->len);
    return NULL;
}

/* CRC-32 of a block, on two cores when it is large and there are two:
 * the vector block of a 100,000-entry index is 74 MB, and checking it is
 * most of what opening the index costs.  The halves' CRCs are joined with
 * zlib's crc32_combine, so the result is the plain CRC-32 of the block. */
static uint32_t crc_of_block(const void *data, uint64_t len)
{
    if (len < ((uint64_t)8 << 20) || sysconf(_SC_NPROCESSORS_ONLN) < 2)
        return crc_of(data, len);
    uint64_t half = len / 2;
    struct crc_job job = {data, half, 0};
    pthread_t thread;
    if (pthread_create(&thread, NULL, crc_worker, &job) != 0)
        return crc_of(data, len);
    uint32_t second = crc_of((const unsigned char *)data + half, len - half);
    pthread_join(thread, NULL);
    return (uint32_t)crc32_combine(job.crc, second, (z_off_t)(len - half));
}

/* ------------------------------------------------------------ the header */

struct section {
    uint64_t off, size;
    uint32_t crc;
};

struct header {
    uint32_t major, minor, dim, axes, sim, flags, kind;
    uint64_t count;
    struct section sec[NSEC];
};

/* Where header fields sit: offsets within the 144 bytes. */
#define H_MAGIC 0
#define H_MAJOR 8
#define H_MINOR 10
#define H_SIZE 12
#define H_DIM 16
#define H_AXES 20
#define H_COUNT 24
#define H_SIM 32
#define H_FLAGS 36
#define H_SECTIONS 40   /* NSEC x (offset u64, size u64, crc u32, zero u32) */
#define H_KIND 136      /* reserved (zero) in format 1 */
#define H_CRC 140

/* Encode a header into its 144 bytes, CRC included (for the writer). */
static void header_encode(const struct header *h, unsigned char *p)
{
    memset(p, 0, HEADER_SIZE);
    memcpy(p + H_MAGIC, MAGIC, 8);
    p[H_MAJOR] = (unsigned char)h->major;
    p[H_MAJOR + 1] = (unsigned char)(h->major >> 8);
    p[H_MINOR] = (unsigned char)h->minor;
    p[H_MINOR + 1] = (unsigned char)(h->minor >> 8);
    put32(p + H_SIZE, HEADER_SIZE);
    put32(p + H_DIM, h->dim);
    put32(p + H_AXES, h->axes);
    put64(p + H_COUNT, h->count);
    put32(p + H_SIM, h->sim);
    put32(p + H_FLAGS, h->flags);
    put32(p + H_KIND, h->kind);
    for (int s = 0; s < NSEC; s++) {
        unsigned char *q = p + H_SECTIONS + 24 * s;
        put64(q, h->sec[s].off);
        put64(q + 8, h->sec[s].size);
        put32(q + 16, h->sec[s].crc);
    }
    put32(p + H_CRC, crc_of(p, H_CRC));
}

/* Decode and check the header bytes alone: magic, version, CRC, limits,
 * section sizes against the counts, order and alignment.  On success *total
 * is the file size the header implies (the end of the last section).  Used
 * by index_open_memory and, before anything is inflated, by the gzip path. */
static int header_decode(struct header *h, const unsigned char *p, uint64_t *total,
                         struct diag *d)
{
    if (memcmp(p + H_MAGIC, MAGIC, 8) != 0)
        return diag_set(d, 0, "This is not a mocapidx index: it does not start with \"MOCAPIDX\".");
    h->major = (uint32_t)p[H_MAJOR] | (uint32_t)p[H_MAJOR + 1] << 8;
    h->minor = (uint32_t)p[H_MINOR] | (uint32_t)p[H_MINOR + 1] << 8;
    if (h->major != 1 && h->major != VERSION_MAJOR)
        return diag_set(d, 0, "The index has format version %u.%u; this program reads versions 1.x "
                        "and %u.x.", h->major, h->minor, VERSION_MAJOR);
    uint32_t want = get32(p + H_CRC), got = crc_of(p, H_CRC);
    if (CRC_MISMATCH(got, want))
        return diag_set(d, 0, "The header is corrupt: its CRC-32 is %08x, the header says %08x.",
                        got, want);
    uint32_t hsize = get32(p + H_SIZE);
    if (hsize != HEADER_SIZE)
        return diag_set(d, 0, "The header says it is %u bytes long; version 1 and 2 headers are %u.",
                        hsize, HEADER_SIZE);
    h->dim = get32(p + H_DIM);
    h->axes = get32(p + H_AXES);
    h->count = get64(p + H_COUNT);
    h->sim = get32(p + H_SIM);
    h->flags = get32(p + H_FLAGS);
    h->kind = get32(p + H_KIND);
    if (h->major == 1 && h->kind != 0)
        return diag_set(d, 0, "The header's reserved field is not zero.");
    if (h->major > 1 && h->kind != INDEX_KIND_AXES && h->kind != INDEX_KIND_SUMMARY)
        return diag_set(d, 0, "The header records an unknown kind of vector %u; 1 (axes) and "
                        "2 (summary) are known.", h->kind);
    if (h->flags & ~FLAG_SHARES)
        return diag_set(d, 0, "The header has unknown flags 0x%x.", h->flags & ~FLAG_SHARES);
    if (h->dim < 1 || h->dim > INDEX_MAX_DIM)
        return diag_set(d, 0, "The header says the vectors have %u values; the limit is 1 to %u.",
                        h->dim, INDEX_MAX_DIM);
    if (h->axes < 1 || h->axes > INDEX_MAX_AXES)
        return diag_set(d, 0, "The header says each entry has %u axes; the limit is 1 to %u.",
                        h->axes, INDEX_MAX_AXES);
    if (h->count < 1 || h->count > INDEX_MAX_ENTRIES)
        return diag_set(d, 0, "The header says the index holds %llu entries; the limit is 1 to %llu.",
                        (unsigned long long)h->count, (unsigned long long)INDEX_MAX_ENTRIES);
    if (h->sim >= INDEX_SIM_COUNT || !sim_names[h->sim])
        return diag_set(d, 0, "The header records an unknown similarity %u.", h->sim);
    for (int s = 0; s < NSEC; s++) {
        const unsigned char *q = p + H_SECTIONS + 24 * s;
        h->sec[s].off = get64(q);
        h->sec[s].size = get64(q + 8);
        h->sec[s].crc = get32(q + 16);
        if (get32(q + 20) != 0)
            return diag_set(d, 0, "The %s section's reserved field is not zero.", section_name[s]);
    }
    /* Sizes the counts imply (no overflow: count <= 2^32, axes <= 2^6,
     * dim <= 2^16, so count * axes * dim * 8 < 2^57). */
    uint64_t expect[NSEC] = {
        h->count * ENTRY_SIZE,
        (h->flags & FLAG_SHARES) ? h->count * h->axes * 8 : 0,
        h->count * h->axes * h->dim * 8,
        0,
    };
    for (int s = 0; s < SEC_STRINGS; s++)
        if (h->sec[s].size != expect[s])
            return diag_set(d, 0, "The header says the index holds %llu entries (k = %u, n = %u), "
                            "so the %s section should be %llu bytes, but it is %llu.",
                            (unsigned long long)h->count, h->axes, h->dim, section_name[s],
                            (unsigned long long)expect[s], (unsigned long long)h->sec[s].size);
    uint64_t max_strings = h->count * 2 * (INDEX_MAX_STRING + 1);
    if (h->sec[SEC_STRINGS].size < 4 || h->sec[SEC_STRINGS].size > max_strings)
        return diag_set(d, 0, "The strings section is %llu bytes; %llu entries need 4 to %llu.",
                        (unsigned long long)h->sec[SEC_STRINGS].size, (unsigned long long)h->count,
                        (unsigned long long)max_strings);
    uint64_t end = HEADER_SIZE;
    for (int s = 0; s < NSEC; s++) {
        uint64_t off = h->sec[s].off, size = h->sec[s].size;
        if (off < end)
            return diag_set(d, 0, "The %s section starts at byte %llu, inside what comes before it "
                            "(which ends at byte %llu).", section_name[s],
                            (unsigned long long)off, (unsigned long long)end);
        if (off % section_align[s] != 0)
            return diag_set(d, 0, "The %s section starts at byte %llu, which is not a multiple of %llu.",
                            section_name[s], (unsigned long long)off,
                            (unsigned long long)section_align[s]);
        if (off > ((uint64_t)1 << 62) || off - end >= 64)
            return diag_set(d, 0, "The %s section starts at byte %llu, %llu bytes after the "
                            "previous one ends; at most 63 bytes of padding are allowed.",
                            section_name[s], (unsigned long long)off,
                            (unsigned long long)(off - end));
        end = off + size;   /* off < 2^62, size < 2^58: no overflow */
    }
    *total = end;
    return 0;
}

/* ------------------------------------------------------------ validation */

/* Check a name or label: printable, 1..INDEX_MAX_STRING bytes, no tab or
 * newline (they would break TSV output).  what is "name" or "label". */
static int check_string(const char *s, size_t len, const char *what, const char *entry,
                        struct diag *d)
{
    char q[DIAG_QUOTE_MAX];
    if (len == 0)
        return entry ? diag_set(d, 0, "The %s of entry %s is empty.", what, entry)
                     : diag_set(d, 0, "An entry's %s is empty.", what);
    if (len > INDEX_MAX_STRING)
        return diag_set(d, 0, "The %s %s is %zu bytes long; the limit is %u.", what,
                        diag_quote(q, s, len), len, INDEX_MAX_STRING);
    for (size_t i = 0; i < len; i++)
        if ((unsigned char)s[i] < 0x20 || s[i] == 0x7f)
            return diag_set(d, 0, "The %s %s holds a control character (tab, newline ...), "
                            "which would break TSV output.", what, diag_quote(q, s, len));
    return 0;
}

/* Check one string reference of entry i against the strings section. */
static int check_ref(const struct index *ix, uint64_t i, uint64_t off, uint32_t len,
                     const char *what, struct diag *d)
{
    /* Entries are numbered from 1 in messages; formatted only on error,
     * since this runs for every entry of every index opened. */
    unsigned long long entry = (unsigned long long)i + 1;
    if (len > INDEX_MAX_STRING)
        return diag_set(d, 0, "The entries section is invalid: entry %llu's %s is %u bytes long; "
                        "the limit is %u.", entry, what, len, INDEX_MAX_STRING);
    if (off >= ix->strings_size || len >= ix->strings_size - off)
        return diag_set(d, 0, "The entries section is invalid: entry %llu's %s (offset %llu, "
                        "length %u) lies outside the strings section (%llu bytes).", entry, what,
                        (unsigned long long)off, len, (unsigned long long)ix->strings_size);
    const char *s = ix->strings + off;
    if (s[len] != '\0' || memchr(s, '\0', len))
        return diag_set(d, 0, "The strings section is invalid: entry %llu's %s at offset %llu is "
                        "not a %u-byte NUL-terminated string.", entry, what,
                        (unsigned long long)off, len);
    if (check_string(s, len, what, NULL, d) < 0) {
        char num[32], msg[sizeof d->msg];
        snprintf(num, sizeof num, "%llu", entry);
        check_string(s, len, what, num, d);     /* again, for the message naming the entry */
        snprintf(msg, sizeof msg, "%s", d->msg);
        msg[0] = 't';   /* "The ..." continues the sentence */
        return diag_set(d, 0, "The strings section is invalid: %s", msg);
    }
    return 0;
}

/* Sum of squares of n doubles, four partial sums at a time: the norm check
 * runs over every vector of an index each time one is opened. */
static double sum_squares(const double *v, uint32_t n)
{
    double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
    uint32_t j = 0;
    for (; j + 4 <= n; j += 4) {
        s0 += v[j] * v[j];
        s1 += v[j + 1] * v[j + 1];
        s2 += v[j + 2] * v[j + 2];
        s3 += v[j + 3] * v[j + 3];
    }
    for (; j < n; j++)
        s0 += v[j] * v[j];
    return (s0 + s1) + (s2 + s3);
}

/* Validate an index image: everything index.h promises. */
int index_open_memory(struct index *ix, const void *data, size_t len, struct diag *d)
{
    const unsigned char *p = data;
    struct header h;
    uint64_t total;
    memset(ix, 0, sizeof *ix);
    if (HOST_BIG_ENDIAN)
        return diag_set(d, 0, "Indexes are little-endian and are mapped in place; this big-endian "
                        "host cannot read them.");
    if (len < HEADER_SIZE) {
        if (memcmp(p, MAGIC, len < 8 ? len : 8) != 0)
            return diag_set(d, 0, "This is not a mocapidx index: it does not start with \"MOCAPIDX\".");
        return diag_set(d, 0, "The index is truncated: it is %zu bytes long, the header alone is %u.",
                        len, HEADER_SIZE);
    }
    if (header_decode(&h, p, &total, d) < 0)
        return -1;
    for (int s = 0; s < NSEC; s++)
        if (h.sec[s].off + h.sec[s].size > len)
            return diag_set(d, 0, "The index is truncated: the %s section ends at byte %llu, "
                            "but the file has %zu bytes.", section_name[s],
                            (unsigned long long)(h.sec[s].off + h.sec[s].size), len);
    if (total < len)
        return diag_set(d, 0, "The index has %llu bytes of junk after its last section.",
                        (unsigned long long)(len - total));
    if ((uintptr_t)(p + h.sec[SEC_VECTORS].off) % sizeof(double) != 0)
        return diag_set(d, 0, "The index image is not aligned in memory for its vectors.");
    for (int s = 0; s < NSEC; s++) {
        uint32_t crc = crc_of_block(p + h.sec[s].off, h.sec[s].size);
        if (CRC_MISMATCH(crc, h.sec[s].crc))
            return diag_set(d, 0, "The %s section is corrupt: its CRC-32 is %08x, the header says %08x.",
                            section_name[s], crc, h.sec[s].crc);
    }
    ix->dim = h.dim;
    ix->axes = h.axes;
    ix->count = h.count;
    ix->sim = (enum index_sim)h.sim;
    ix->kind_recorded = h.kind != INDEX_KIND_UNKNOWN;
    ix->kind = ix->kind_recorded ? (enum index_kind)h.kind : index_kind_default(ix->sim);
    ix->has_shares = (h.flags & FLAG_SHARES) != 0;
    ix->entries = p + h.sec[SEC_ENTRIES].off;
    ix->strings = (const char *)p + h.sec[SEC_STRINGS].off;
    ix->strings_size = h.sec[SEC_STRINGS].size;
    ix->vectors = (const double *)(const void *)(p + h.sec[SEC_VECTORS].off);
    ix->shares = ix->has_shares ? (const double *)(const void *)(p + h.sec[SEC_SHARES].off) : NULL;

    for (uint64_t i = 0; i < h.count; i++) {
        const unsigned char *e = ix->entries + i * ENTRY_SIZE;
        if (check_ref(ix, i, get64(e), get32(e + 16), "name", d) < 0 ||
            check_ref(ix, i, get64(e + 8), get32(e + 20), "label", d) < 0)
            return -1;
    }
    if (ix->has_shares)
        for (uint64_t i = 0; i < h.count * h.axes; i++) {
            double s = ix->shares[i];
            if (!(s >= 0.0 && s <= 1.0))
                return diag_set(d, 0, "The shares section is invalid: entry %s's axis %llu has "
                                "variance share %g, outside [0, 1].", index_name(ix, i / h.axes),
                                (unsigned long long)(i % h.axes) + 1, s);
        }
    for (uint64_t i = 0; i < h.count * h.axes; i++) {
        double norm = sqrt(sum_squares(ix->vectors + i * h.dim, h.dim));
        if (!(fabs(norm - 1.0) <= NORM_TOLERANCE))
            return diag_set(d, 0, "The vectors section is invalid: entry %s's axis %llu has "
                            "length %.9g, not 1.", index_name(ix, i / h.axes),
                            (unsigned long long)(i % h.axes) + 1, norm);
    }
    return 0;
}

/* Inflate a gzip-compressed index into a 64-byte aligned buffer.  The
 * header is read and checked first; the buffer then grows as data arrives,
 * never beyond the size the header implies. */
static int inflate_file(const char *path, unsigned char **out, size_t *out_len, struct diag *d)
{
    struct input in;
    unsigned char hdr[HEADER_SIZE];
    struct header h;
    uint64_t total;
    unsigned char *buf = NULL;
    int rc = -1;
    if (input_open(&in, path, d) < 0)
        return -1;
    ssize_t got = input_read(&in, hdr, HEADER_SIZE, d);
    if (got < 0)
        goto done;
    if ((size_t)got < HEADER_SIZE) {
        if (memcmp(hdr, MAGIC, got < 8 ? (size_t)got : 8) != 0)
            diag_set(d, 0, "This is not a mocapidx index: it does not start with \"MOCAPIDX\".");
        else
            diag_set(d, 0, "The index is truncated: it inflates to %zd bytes, the header alone is %u.",
                     got, HEADER_SIZE);
        goto done;
    }
    if (header_decode(&h, hdr, &total, d) < 0)
        goto done;
    if (total > SIZE_MAX / 2) {
        diag_set(d, 0, "The index claims %llu bytes, more than this host can address.",
                 (unsigned long long)total);
        goto done;
    }
    size_t cap = total < (1u << 20) ? (size_t)total : (1u << 20), len = HEADER_SIZE;
    buf = malloc(cap);
    if (!buf) {
        diag_set(d, 0, "Out of memory for the index.");
        goto done;
    }
    memcpy(buf, hdr, HEADER_SIZE);
    while (len < total) {
        if (len == cap) {
            size_t ncap = cap * 2 < total ? cap * 2 : (size_t)total;
            unsigned char *nb = realloc(buf, ncap);
            if (!nb) {
                diag_set(d, 0, "Out of memory for the index (%zu bytes).", ncap);
                goto done;
            }
            buf = nb;
            cap = ncap;
        }
        got = input_read(&in, buf + len, cap - len, d);
        if (got < 0)
            goto done;
        len += (size_t)got;
        if ((size_t)got < cap - (len - (size_t)got))
            break;  /* the data ends before the claimed size: reported below */
    }
    if (len == total) {
        int eof = input_at_eof(&in, d);
        if (eof < 0)
            goto done;
        if (!eof) {
            diag_set(d, 0, "The index has junk after its last section.");
            goto done;
        }
    }
    /* Vectors want 64-byte alignment; realloc gives only malloc's. */
    void *aligned;
    if (posix_memalign(&aligned, 64, len ? len : 1) != 0) {
        diag_set(d, 0, "Out of memory for the index (%zu bytes).", len);
        goto done;
    }
    memcpy(aligned, buf, len);
    *out = aligned;
    *out_len = len;
    rc = 0;
done:
    free(buf);
    input_close(&in);
    return rc;
}

/* Open an index: map a plain file, inflate a gzip one, then validate. */
int index_open(struct index *ix, const char *path, struct diag *d)
{
    unsigned char magic[2] = {0, 0};
    memset(ix, 0, sizeof *ix);
    int fd = open(path, O_RDONLY);
    if (fd < 0)
        return diag_set(d, 0, "Cannot open the index: %s.", strerror(errno));
    struct stat st;
    if (fstat(fd, &st) != 0) {
        int e = errno;
        close(fd);
        return diag_set(d, 0, "Cannot read the index: %s.", strerror(e));
    }
    if (!S_ISREG(st.st_mode)) {
        close(fd);
        return diag_set(d, 0, "Cannot read the index: it is not a regular file.");
    }
    ssize_t got = pread(fd, magic, 2, 0);
    if (got == 2 && magic[0] == 0x1f && magic[1] == 0x8b) {
        close(fd);
        unsigned char *buf;
        size_t len;
        if (inflate_file(path, &buf, &len, d) < 0)
            return -1;
        if (index_open_memory(ix, buf, len, d) < 0) {
            free(buf);
            return -1;
        }
        ix->base = buf;
        ix->base_len = len;
        ix->mapped = 0;
        return 0;
    }
    if ((uint64_t)st.st_size < HEADER_SIZE) {
        unsigned char hdr[HEADER_SIZE];
        got = pread(fd, hdr, (size_t)st.st_size, 0);
        close(fd);
        return index_open_memory(ix, hdr, got > 0 ? (size_t)got : 0, d);
    }
    size_t len = (size_t)st.st_size;
    void *map = mmap(NULL, len, PROT_READ, MAP_PRIVATE, fd, 0);
    int e = errno;
    close(fd);
    if (map == MAP_FAILED)
        return diag_set(d, 0, "Cannot map the index into memory: %s.", strerror(e));
    if (index_open_memory(ix, map, len, d) < 0) {
        munmap(map, len);
        return -1;
    }
    ix->base = map;
    ix->base_len = len;
    ix->mapped = 1;
    return 0;
}

/* Release what index_open mapped or inflated. */
void index_close(struct index *ix)
{
    if (ix->base) {
        if (ix->mapped)
            munmap(ix->base, ix->base_len);
        else
            free(ix->base);
    }
    memset(ix, 0, sizeof *ix);
}

/* Entry i's name: a string the open validated. */
const char *index_name(const struct index *ix, uint64_t i)
{
    return ix->strings + get64(ix->entries + i * ENTRY_SIZE);
}

/* Entry i's label. */
const char *index_label(const struct index *ix, uint64_t i)
{
    return ix->strings + get64(ix->entries + i * ENTRY_SIZE + 8);
}

/* ------------------------------------------------------------ string map */

/* Open-addressing hash map from a string to a number, for duplicate names
 * (builder) and shared labels (writer).  Keys are borrowed, not copied. */
struct strmap {
    size_t cap, used;
    const char **keys;
    uint64_t *vals;
};

static uint64_t hash_str(const char *s)
{
    uint64_t h = 1469598103934665603ull;
    for (; *s; s++)
        h = (h ^ (unsigned char)*s) * 1099511628211ull;
    return h;
}

/* Slot of key: where it is, or the empty slot where it would go. */
static size_t strmap_slot(const struct strmap *m, const char *key)
{
    size_t i = (size_t)hash_str(key) & (m->cap - 1);
    while (m->keys[i] && strcmp(m->keys[i], key) != 0)
        i = (i + 1) & (m->cap - 1);
    return i;
}

/* Find key; returns 1 and sets *val when present. */
static int strmap_get(const struct strmap *m, const char *key, uint64_t *val)
{
    if (!m->cap)
        return 0;
    size_t i = strmap_slot(m, key);
    if (!m->keys[i])
        return 0;
    *val = m->vals[i];
    return 1;
}

/* Insert or overwrite key; -1 when out of memory. */
static int strmap_put(struct strmap *m, const char *key, uint64_t val)
{
    if ((m->used + 1) * 2 > m->cap) {
        size_t ncap = m->cap ? m->cap * 2 : 64;
        struct strmap n = {ncap, 0, calloc(ncap, sizeof *n.keys), calloc(ncap, sizeof *n.vals)};
        if (!n.keys || !n.vals) {
            free(n.keys);
            free(n.vals);
            return -1;
        }
        for (size_t i = 0; i < m->cap; i++)
            if (m->keys[i]) {
                size_t j = strmap_slot(&n, m->keys[i]);
                n.keys[j] = m->keys[i];
                n.vals[j] = m->vals[i];
                n.used++;
            }
        free(m->keys);
        free(m->vals);
        *m = n;
    }
    size_t i = strmap_slot(m, key);
    if (!m->keys[i])
        m->used++;
    m->keys[i] = key;
    m->vals[i] = val;
    return 0;
}

static void strmap_free(struct strmap *m)
{
    free(m->keys);
    free(m->vals);
    memset(m, 0, sizeof *m);
}

/* ------------------------------------------------------------ builder */

struct index_builder {
    uint32_t dim, axes;         /* fixed by the first entry */
    int shares_mode;            /* -1 undecided, 0 none, 1 every entry */
    enum index_sim sim;
    enum index_kind kind;       /* INDEX_KIND_UNKNOWN: the default of sim */
    uint64_t count, cap;
    char **names, **labels;
    const char **sources;       /* per entry, interned in source_list */
    double *vectors;            /* count * axes * dim */
    double *shares;             /* count * axes when shares_mode == 1 */
    struct strmap by_name;
    char **source_list;
    size_t nsources;
    const char *source;         /* source of entries added next */
};

/* A new, empty builder (similarity "first"); NULL when out of memory. */
struct index_builder *index_builder_new(void)
{
    struct index_builder *b = calloc(1, sizeof *b);
    if (b)
        b->shares_mode = -1;
    return b;
}

/* Free a builder and everything it copied. */
void index_builder_free(struct index_builder *b)
{
    if (!b)
        return;
    for (uint64_t i = 0; i < b->count; i++) {
        free(b->names[i]);
        free(b->labels[i]);
    }
    for (size_t i = 0; i < b->nsources; i++)
        free(b->source_list[i]);
    free(b->names);
    free(b->labels);
    free(b->sources);
    free(b->vectors);
    free(b->shares);
    free(b->source_list);
    strmap_free(&b->by_name);
    free(b);
}

/* Name the file entries added next come from, for messages that name both
 * files of a conflict (NULL: no name). */
int index_builder_set_source(struct index_builder *b, const char *source)
{
    if (!source) {
        b->source = NULL;
        return 0;
    }
    char **nl = realloc(b->source_list, (b->nsources + 1) * sizeof *nl);
    if (!nl)
        return -1;
    b->source_list = nl;
    if (!(nl[b->nsources] = strdup(source)))
        return -1;
    b->source = nl[b->nsources++];
    return 0;
}

void index_builder_set_sim(struct index_builder *b, enum index_sim sim)
{
    b->sim = sim;
}

/* Record the kind of vector the entries are (idxbuild --kind). */
void index_builder_set_kind(struct index_builder *b, enum index_kind kind)
{
    b->kind = kind;
}

enum index_sim index_builder_sim(const struct index_builder *b)
{
    return b->sim;
}

uint64_t index_builder_count(const struct index_builder *b)
{
    return b->count;
}

/* " from FILE" for messages, or nothing when the source is unknown. */
static const char *from(const char *source, char *buf, size_t size)
{
    if (!source)
        return "";
    snprintf(buf, size, " from %s", source);
    return buf;
}

/* Make room for one more entry. */
static int builder_grow(struct index_builder *b, struct diag *d)
{
    if (b->count < b->cap)
        return 0;
    uint64_t ncap = b->cap ? b->cap * 2 : 16;
    size_t per = (size_t)b->axes * b->dim;
    if (ncap > INDEX_MAX_ENTRIES)
        ncap = INDEX_MAX_ENTRIES;
    if (b->count >= ncap || ncap > SIZE_MAX / sizeof(double) / per)
        return diag_set(d, 0, "The index cannot hold more than %llu entries.",
                        (unsigned long long)b->count);
    char **nn = realloc(b->names, ncap * sizeof *nn);
    if (nn)
        b->names = nn;
    char **nl = realloc(b->labels, ncap * sizeof *nl);
    if (nl)
        b->labels = nl;
    const char **ns = realloc(b->sources, ncap * sizeof *ns);
    if (ns)
        b->sources = ns;
    double *nv = realloc(b->vectors, ncap * per * sizeof *nv);
    if (nv)
        b->vectors = nv;
    int shares_ok = 1;
    if (b->shares_mode == 1) {
        double *nsh = realloc(b->shares, ncap * b->axes * sizeof *nsh);
        if (nsh)
            b->shares = nsh;
        shares_ok = nsh != NULL;
    }
    if (!nn || !nl || !ns || !nv || !shares_ok)
        return diag_set(d, 0, "Out of memory for %llu index entries.", (unsigned long long)ncap);
    b->cap = ncap;
    return 0;
}

/* Add one entry; normalise is 0 for axes taken from an index, which are
 * unit already and are copied bit for bit, so merges reproduce bytes. */
static int builder_add(struct index_builder *b, const char *name, const char *label,
                       const double *axes, const double *shares, uint32_t k, uint32_t n,
                       int replace, int normalise, struct diag *d)
{
    char fa[256], fb[256];
    if (check_string(name, strlen(name), "name", NULL, d) < 0 ||
        check_string(label, strlen(label), "label", name, d) < 0)
        return -1;
    if (k < 1 || k > INDEX_MAX_AXES)
        return diag_set(d, 0, "Entry %s has %u axes; the limit is 1 to %u.", name, k, INDEX_MAX_AXES);
    if (n < 1 || n > INDEX_MAX_DIM)
        return diag_set(d, 0, "Entry %s has vectors of %u values; the limit is 1 to %u.", name, n,
                        INDEX_MAX_DIM);
    if (b->count > 0 && (k != b->axes || n != b->dim))
        return diag_set(d, 0, "Entry %s has %u x %u axes (k x n), but entry %s%s has %u x %u; "
                        "an index holds one size: its vectors must come from the same "
                        "pipeline and skeleton.", name, k, n, b->names[0],
                        from(b->sources[0], fa, sizeof fa), b->axes, b->dim);
    if (b->count > 0 && (shares != NULL) != (b->shares_mode == 1))
        return diag_set(d, 0, "Entry %s %s variance shares, but entry %s%s %s; give every entry "
                        "shares (pcavec -s) or none.", name, shares ? "has" : "has no",
                        b->names[0], from(b->sources[0], fa, sizeof fa),
                        b->shares_mode == 1 ? "has" : "has none");
    for (uint32_t j = 0; shares && j < k; j++)
        if (!(shares[j] >= 0.0 && shares[j] <= 1.0))
            return diag_set(d, 0, "Entry %s's axis %u has variance share %g, outside [0, 1].",
                            name, j + 1, shares[j]);
    /* Normalise into a scratch copy first so a bad axis changes nothing. */
    for (uint32_t j = 0; j < k; j++) {
        double ss = 0.0;
        for (uint32_t c = 0; c < n; c++) {
            double v = axes[(size_t)j * n + c];
            if (!isfinite(v))
                return diag_set(d, 0, "Entry %s's axis %u holds %g.", name, j + 1, v);
            ss += v * v;
        }
        if (ss == 0.0)
            return diag_set(d, 0, "Entry %s's axis %u is a zero vector; it has no direction.",
                            name, j + 1);
    }
    uint64_t slot;
    int exists = strmap_get(&b->by_name, name, &slot);
    if (exists && !replace)
        return diag_set(d, 0, "The name %s%s is already taken by the entry%s; rename a file or "
                        "use --replace.", name, from(b->source, fb, sizeof fb),
                        from(b->sources[slot], fa, sizeof fa));
    char *lab = strdup(label);
    char *nam = exists ? NULL : strdup(name);
    if (!lab || (!exists && !nam)) {
        free(lab);
        free(nam);
        return diag_set(d, 0, "Out of memory.");
    }
    if (b->count == 0) {
        b->axes = k;
        b->dim = n;
        b->shares_mode = shares != NULL;
    }
    if (!exists) {
        if (builder_grow(b, d) < 0 ||
            (strmap_put(&b->by_name, nam, b->count) < 0 && diag_set(d, 0, "Out of memory."))) {
            free(lab);
            free(nam);
            if (b->count == 0)
                b->shares_mode = -1;
            return -1;
        }
        slot = b->count++;
        b->names[slot] = nam;
    } else {
        free(b->labels[slot]);
    }
    b->labels[slot] = lab;
    b->sources[slot] = b->source;
    double *dst = b->vectors + (size_t)slot * k * n;
    for (uint32_t j = 0; j < k; j++) {
        const double *src = axes + (size_t)j * n;
        double ss = 0.0;
        for (uint32_t c = 0; c < n; c++)
            ss += src[c] * src[c];
        double norm = normalise ? sqrt(ss) : 1.0;   /* divide: correctly rounded */
        for (uint32_t c = 0; c < n; c++)
            dst[(size_t)j * n + c] = src[c] / norm;
    }
    if (shares)
        memcpy(b->shares + (size_t)slot * k, shares, k * sizeof *shares);
    return 0;
}

/* Add one entry, its axes normalised to unit length; see index.h. */
int index_builder_add(struct index_builder *b, const char *name, const char *label,
                      const double *axes, const double *shares, uint32_t k, uint32_t n,
                      int replace, struct diag *d)
{
    return builder_add(b, name, label, axes, shares, k, n, replace, 1, d);
}

/* Add every entry of an opened index, in its order. */
int index_builder_add_index(struct index_builder *b, const struct index *ix, int replace,
                            struct diag *d)
{
    for (uint64_t i = 0; i < ix->count; i++)
        if (builder_add(b, index_name(ix, i), index_label(ix, i), index_vector(ix, i),
                        ix->has_shares ? ix->shares + i * ix->axes : NULL, ix->axes, ix->dim,
                        replace, 0, d) < 0)
            return -1;
    return 0;
}

/* ------------------------------------------------------------ writer */

/* Where the writer's bytes go: the file itself, or a deflate stream. */
struct sink {
    FILE *fp;
    int gzip;
    z_stream z;
    uint64_t written;
    unsigned char buf[1u << 16];
};

/* Pass len bytes on; -1 on a write error. */
static int sink_write(struct sink *s, const void *data, uint64_t len, int finish)
{
    s->written += len;
    if (!s->gzip)
        return len && fwrite(data, 1, (size_t)len, s->fp) != (size_t)len ? -1 : 0;
    const unsigned char *p = data;
    do {
        uInt n = len > (1u << 30) ? (1u << 30) : (uInt)len;
        s->z.next_in = (unsigned char *)p;
        s->z.avail_in = n;
        p += n;
        len -= n;
        int flush = finish && len == 0 ? Z_FINISH : Z_NO_FLUSH;
        int zr;
        do {
            s->z.next_out = s->buf;
            s->z.avail_out = sizeof s->buf;
            zr = deflate(&s->z, flush);
            if (zr == Z_STREAM_ERROR)
                return -1;
            size_t out = sizeof s->buf - s->z.avail_out;
            if (out && fwrite(s->buf, 1, out, s->fp) != out)
                return -1;
        } while (s->z.avail_out == 0 || (flush == Z_FINISH && zr != Z_STREAM_END));
    } while (len > 0);
    return 0;
}

/* Zero bytes up to the next multiple of align. */
static int sink_pad(struct sink *s, uint64_t align)
{
    static const unsigned char zeros[64];
    uint64_t pad = (align - s->written % align) % align;
    return sink_write(s, zeros, pad, 0);
}

/* Write the index; see index.h.  Output bytes depend only on the entries,
 * their order and the similarity (the gzip header has no time or name). */
int index_builder_write(struct index_builder *b, FILE *fp, int gzip, struct diag *d)
{
    if (b->count == 0)
        return diag_set(d, 0, "The index would be empty.");
    if (HOST_BIG_ENDIAN)
        return diag_set(d, 0, "Indexes are little-endian; this big-endian host cannot write them.");
    int rc = -1;
    unsigned char *entries = NULL;
    char *strings = NULL;
    struct strmap labels = {0, 0, NULL, NULL};
    struct sink *s = calloc(1, sizeof *s);
    uint64_t ssize = 0, scap = 0;

    entries = malloc((size_t)b->count * ENTRY_SIZE);
    if (!s || !entries)
        goto oom;
    /* String table: every name once, every distinct label once. */
    for (uint64_t i = 0; i < b->count; i++) {
        for (int which = 0; which < 2; which++) {
            const char *str = which ? b->labels[i] : b->names[i];
            uint64_t off;
            size_t len = strlen(str);
            if (!which || !strmap_get(&labels, str, &off)) {
                if (ssize + len + 1 > scap) {
                    uint64_t ncap = scap ? scap * 2 : 4096;
                    while (ncap < ssize + len + 1)
                        ncap *= 2;
                    char *ns = realloc(strings, (size_t)ncap);
                    if (!ns)
                        goto oom;
                    strings = ns;
                    scap = ncap;
                }
                off = ssize;
                memcpy(strings + ssize, str, len + 1);
                ssize += len + 1;
                if (which && strmap_put(&labels, b->labels[i], off) < 0)
                    goto oom;
            }
            unsigned char *e = entries + i * ENTRY_SIZE;
            put64(e + 8 * which, off);
            put32(e + 16 + 4 * which, (uint32_t)len);
        }
    }
    struct header h;
    memset(&h, 0, sizeof h);
    h.major = VERSION_MAJOR;
    h.minor = VERSION_MINOR;
    h.dim = b->dim;
    h.axes = b->axes;
    h.count = b->count;
    h.sim = b->sim;
    h.flags = b->shares_mode == 1 ? FLAG_SHARES : 0;
    h.kind = b->kind != INDEX_KIND_UNKNOWN ? b->kind : index_kind_default(b->sim);
    const void *data[NSEC] = {entries, b->shares, b->vectors, strings};
    uint64_t size[NSEC] = {
        b->count * ENTRY_SIZE,
        b->shares_mode == 1 ? b->count * b->axes * 8 : 0,
        b->count * b->axes * b->dim * 8,
        ssize,
    };
    uint64_t off = HEADER_SIZE;
    for (int i = 0; i < NSEC; i++) {
        off = (off + section_align[i] - 1) / section_align[i] * section_align[i];
        h.sec[i].off = off;
        h.sec[i].size = size[i];
        h.sec[i].crc = crc_of(data[i], size[i]);
        off += size[i];
    }
    unsigned char hdr[HEADER_SIZE];
    header_encode(&h, hdr);

    s->fp = fp;
    s->gzip = gzip;
    if (gzip && deflateInit2(&s->z, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
        goto oom;
    int bad = sink_write(s, hdr, HEADER_SIZE, 0) < 0;
    for (int i = 0; i < NSEC && !bad; i++)
        bad = sink_pad(s, section_align[i]) < 0 ||
              sink_write(s, data[i], size[i], i == NSEC - 1) < 0;
    if (gzip)
        deflateEnd(&s->z);
    if (bad || ferror(fp)) {
        diag_set(d, 0, "Cannot write the index: %s.", strerror(errno ? errno : EIO));
        goto done;
    }
    rc = 0;
    goto done;
oom:
    diag_set(d, 0, "Out of memory while writing the index.");
done:
    strmap_free(&labels);
    free(entries);
    free(strings);
    free(s);
    return rc;
}

/* ------------------------------------------------------------ names */


int index_sim_parse(const char *s)
{
    for (int i = 0; i < INDEX_SIM_COUNT; i++)
        if (sim_names[i] && strcmp(s, sim_names[i]) == 0)
            return i;
    return -1;
}

const char *index_sim_name(enum index_sim sim)
{
    return (unsigned)sim < INDEX_SIM_COUNT && sim_names[sim] ? sim_names[sim] : "unknown";
}

/* The name idxbuild gives the entry of a vector file, and idxquery a
 * query file: the base name without .gz and then .vec or .npy. */
char *index_stem(const char *path)
{
    const char *slash = strrchr(path, '/');
    const char *base = slash ? slash + 1 : path;
    size_t len = strlen(base);
    static const char *const suffixes[] = {".gz", ".vec", ".npy"};
    for (int i = 0; i < 3; i++) {
        size_t sl = strlen(suffixes[i]);
        if (len > sl && memcmp(base + len - sl, suffixes[i], sl) == 0) {
            len -= sl;
            if (i == 0)
                continue;   /* a .gz may hide one of the others */
            break;
        }
    }
    return strndup(base, len);
}

/* Summary rows for zcos, principal axes for the others (index.h). */
enum index_kind index_kind_default(enum index_sim sim)
{
    return sim == INDEX_SIM_ZCOS ? INDEX_KIND_SUMMARY : INDEX_KIND_AXES;
}

/* 1 when the k rows of n doubles at rows are pairwise orthogonal (|cos| <=
 * INDEX_ORTHO_TOLERANCE), as principal axes are and summary rows (means,
 * deviations) are not: how idxbuild and idxquery tell the two kinds apart
 * when k >= 2.  A zero row counts as orthogonal to everything. */
int index_rows_orthogonal(const double *rows, uint32_t k, uint32_t n)
{
    for (uint32_t a = 0; a < k; a++)
        for (uint32_t b = a + 1; b < k; b++) {
            const double *x = rows + (size_t)a * n, *y = rows + (size_t)b * n;
            double xy = 0, xx = 0, yy = 0;
            for (uint32_t c = 0; c < n; c++) {
                xy += x[c] * y[c];
                xx += x[c] * x[c];
                yy += y[c] * y[c];
            }
            if (xx > 0 && yy > 0 && fabs(xy) > INDEX_ORTHO_TOLERANCE * sqrt(xx) * sqrt(yy))
                return 0;
        }
    return 1;
}

/* "axes" and "summary" to the enum (idxbuild --kind); -1 otherwise. */
int index_kind_parse(const char *s)
{
    if (strcmp(s, "axes") == 0)
        return INDEX_KIND_AXES;
    return strcmp(s, "summary") == 0 ? INDEX_KIND_SUMMARY : -1;
}

/* The name of a kind, for messages and idxbuild --info. */
const char *index_kind_name(enum index_kind kind)
{
    return kind == INDEX_KIND_AXES ? "axes" : kind == INDEX_KIND_SUMMARY ? "summary" : "unknown";
}

/* 1 when the first bytes look like an index (plain), for programs that
 * tell indexes from vector files by content. */
int index_is_magic(const void *data, size_t len)
{
    return len >= 8 && memcmp(data, MAGIC, 8) == 0;
}
