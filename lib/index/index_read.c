/* index_read.c - opening an index: header and section validation, the
 * mmap of a plain file, the inflation of a gzip one, standard input read
 * whole, and the check of the large vector block (its CRC and unit
 * lengths in one pass, on two cores, or piece by piece by a scan that
 * reads it anyway) (index.h). */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>
#include "index.h"
#include "index_format.h"
#include "twocores.h"
#include "io.h"
#include "matrix.h"


/* A fuzzer cannot forge CRCs, so a fuzzing build (tests/fuzz, make fuzz)
 * computes them but does not insist on them: the checks behind the CRCs
 * (bounds, counts, strings, norms) are what it must reach.  Never defined
 * in a normal build. */
#ifdef FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION
#define CRC_MISMATCH(got, want) ((got) != (want) && 0)
#else
#define CRC_MISMATCH(got, want) ((got) != (want))
#endif

/* One half of a block's CRC, computed on another core. */
struct crc_job {
    const unsigned char *data;
    uint64_t len;
    uint32_t crc;
};

/* The thread: the CRC of its half. */
static void *crc_worker(void *arg)
{
    struct crc_job *job = arg;
    job->crc = crc_of(job->data, job->len);
    return NULL;
}

/* CRC-32 of a block, on two cores when it is large and there are two:
 * the entries section of a 10M-entry index is 240 MB.  The halves' CRCs are joined with
 * zlib's crc32_combine, so the result is the plain CRC-32 of the block. */
static uint32_t crc_of_block(const void *data, uint64_t len)
{
    uint64_t half = len / 2;
    struct crc_job first = {data, half, 0};
    struct crc_job second = {(const unsigned char *)data + half, len - half, 0};
    if (!twocores_run(crc_worker, &second, &first, len >= ((uint64_t)8 << 20)))
        return crc_of(data, len);
    return (uint32_t)crc32_combine(first.crc, second.crc, (z_off_t)(len - half));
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
    h->ext_size = 0;
    h->ext_off = 0;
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
    if (h->flags & ~FLAGS_KNOWN)
        return diag_set(d, 0, "The header has unknown flags 0x%x; a later mocapidx may have "
                        "written it (this program reads format %u.%u).", h->flags & ~FLAGS_KNOWN,
                        VERSION_MAJOR, VERSION_MINOR);
    if ((h->flags & FLAG_EXTENSIONS) && (h->major < 2 || (h->major == 2 && h->minor < 1)))
        return diag_set(d, 0, "The header of a version %u.%u index has the extensions flag, "
                        "which version 2.1 introduced.", h->major, h->minor);
    if ((h->flags & FLAG_FLOAT32) && (h->major < 2 || (h->major == 2 && h->minor < 2)))
        return diag_set(d, 0, "The header of a version %u.%u index has the float32 flag, "
                        "which version 2.2 introduced.", h->major, h->minor);
    if (h->dim < 1 || h->dim > INDEX_MAX_DIM)
        return diag_set(d, 0, "The header says the vectors have %u values; the limit is 1 to %u.",
                        h->dim, INDEX_MAX_DIM);
    if (h->axes < 1 || h->axes > INDEX_MAX_AXES)
        return diag_set(d, 0, "The header says each entry has %u axes; the limit is 1 to %u.",
                        h->axes, INDEX_MAX_AXES);
    if (h->count < 1 || h->count > INDEX_MAX_ENTRIES)
        return diag_set(d, 0, "The header says the index holds %llu entries; the limit is 1 to %llu.",
                        (unsigned long long)h->count, (unsigned long long)INDEX_MAX_ENTRIES);
    if (h->sim >= INDEX_SIM_COUNT || !index_sim_names[h->sim])
        return diag_set(d, 0, "The header records an unknown similarity %u.", h->sim);
    for (int s = 0; s < NSEC; s++) {
        const unsigned char *q = p + H_SECTIONS + 24 * s;
        h->sec[s].off = get64(q);
        h->sec[s].size = get64(q + 8);
        h->sec[s].crc = get32(q + 16);
        uint32_t reserved = get32(q + 20);
        if (s == SEC_STRINGS && (h->flags & FLAG_EXTENSIONS))
            h->ext_size = reserved;
        else if (reserved != 0)
            return diag_set(d, 0, "The %s section's reserved field is not zero.", index_section_name[s]);
    }
    if ((h->flags & FLAG_EXTENSIONS) && (h->ext_size < EXT_HEAD || h->ext_size > EXT_MAX_SIZE ||
                                         h->ext_size % 8 != 0))
        return diag_set(d, 0, "The header says the extension records are %u bytes; they are a "
                        "multiple of 8 from %u to %u.", h->ext_size, EXT_HEAD, EXT_MAX_SIZE);
    /* Sizes the counts imply (no overflow: count <= 2^32, axes <= 2^6,
     * dim <= 2^16, so count * axes * dim * 8 < 2^57). */
    uint64_t expect[NSEC] = {
        h->count * ENTRY_SIZE,
        (h->flags & FLAG_SHARES) ? h->count * h->axes * 8 : 0,
        h->count * h->axes * h->dim * ((h->flags & FLAG_FLOAT32) ? 4 : 8),
        0,
    };
    for (int s = 0; s < SEC_STRINGS; s++)
        if (h->sec[s].size != expect[s])
            return diag_set(d, 0, "The header says the index holds %llu entries (k = %u, n = %u), "
                            "so the %s section should be %llu bytes%s, but it is %llu.",
                            (unsigned long long)h->count, h->axes, h->dim, index_section_name[s],
                            (unsigned long long)expect[s],
                            s == SEC_VECTORS && (h->flags & FLAG_FLOAT32) ? " (floats)" : "",
                            (unsigned long long)h->sec[s].size);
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
                            "(which ends at byte %llu).", index_section_name[s],
                            (unsigned long long)off, (unsigned long long)end);
        if (off % index_section_align[s] != 0)
            return diag_set(d, 0, "The %s section starts at byte %llu, which is not a multiple of %llu.",
                            index_section_name[s], (unsigned long long)off,
                            (unsigned long long)index_section_align[s]);
        if (off > ((uint64_t)1 << 62) || off - end >= 64)
            return diag_set(d, 0, "The %s section starts at byte %llu, %llu bytes after the "
                            "previous one ends; at most 63 bytes of padding are allowed.",
                            index_section_name[s], (unsigned long long)off,
                            (unsigned long long)(off - end));
        end = off + size;   /* off < 2^62, size < 2^58: no overflow */
    }
    if (h->flags & FLAG_EXTENSIONS) {
        h->ext_off = (end + 7) / 8 * 8;
        end = h->ext_off + h->ext_size;
    }
    *total = end;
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
    if (index_check_string(s, len, what, NULL, d) < 0) {
        char num[32], msg[sizeof d->msg];
        snprintf(num, sizeof num, "%llu", entry);
        index_check_string(s, len, what, num, d);     /* again, for the message naming the entry */
        snprintf(msg, sizeof msg, "%s", d->msg);
        msg[0] = 't';   /* "The ..." continues the sentence */
        return diag_set(d, 0, "The strings section is invalid: %s", msg);
    }
    return 0;
}

/* The names and labels of entries first .. end - 1 (a thread's body, or
 * the caller's): rc -1 and d at the first bad one.  A label is often the
 * one before it again (the writer stores each label once), and is then
 * not checked twice. */
struct refs_job {
    const struct index *ix;
    uint64_t first, end;
    int rc;
    struct diag d;
};

/* Below this many entries the check stays on one core. */
#define REFS_SPLIT_MIN ((uint64_t)1 << 17)

static void *refs_job(void *arg)
{
    struct refs_job *job = arg;
    uint64_t last_off = 0;
    uint32_t last_len = 0;
    int have_last = 0;
    for (uint64_t i = job->first; i < job->end; i++) {
        const unsigned char *e = job->ix->entries + i * ENTRY_SIZE;
        uint64_t off = get64(e + 8);
        uint32_t len = get32(e + 20);
        if (check_ref(job->ix, i, get64(e), get32(e + 16), "name", &job->d) < 0 ||
            (!(have_last && off == last_off && len == last_len) &&
             check_ref(job->ix, i, off, len, "label", &job->d) < 0)) {
            job->rc = -1;
            break;
        }
        last_off = off;
        last_len = len;
        have_last = 1;
    }
    return NULL;
}

/* The layout record (index_format.h) into ix->layout, checked against the
 * header: several blocks of summary rows, their values the header's dim. */
static int read_layout(struct index *ix, const struct header *h, const unsigned char *p,
                       uint64_t size, struct diag *d)
{
    struct index_layout *l = &ix->layout;
    char buf[64];
    if (size < 8 || get32(p + 4) != 0)
        return diag_set(d, 0, "The layout record is invalid: %llu bytes.", (unsigned long long)size);
    l->nblocks = get32(p);
    if (l->nblocks < 2 || l->nblocks > INDEX_MAX_BLOCKS || size != 8 + 16 * (uint64_t)l->nblocks)
        return diag_set(d, 0, "The layout record is invalid: %u blocks in %llu bytes (2 to %u "
                        "blocks of 16 bytes after 8).", l->nblocks, (unsigned long long)size,
                        INDEX_MAX_BLOCKS);
    for (uint32_t b = 0; b < l->nblocks; b++) {
        const unsigned char *q = p + 8 + 16 * b;
        uint64_t bits = get64(q + 8);
        l->rows[b] = get32(q);
        l->cols[b] = get32(q + 4);
        memcpy(&l->weight[b], &bits, sizeof bits);
    }
    if (index_layout_rows(l, &ix->rows, d) < 0) {
        char msg[sizeof d->msg];
        snprintf(msg, sizeof msg, "%s", d->msg);
        return diag_set(d, 0, "The layout record is invalid: %s", msg);
    }
    if (ix->rows.values != h->dim || h->axes != 1 || h->kind != INDEX_KIND_SUMMARY ||
        (h->flags & FLAG_SHARES))
        return diag_set(d, 0, "The layout record (%s, %u values) does not fit the header "
                        "(k = %u, n = %u, kind %u%s); a layout's entries are 1 x n summary "
                        "rows without shares.", index_layout_format(l, 0, buf, sizeof buf),
                        ix->rows.values, h->axes, h->dim, h->kind,
                        (h->flags & FLAG_SHARES) ? ", shares" : "");
    return 0;
}

/* The learned record (index_format.h) into ix->learn, checked against the
 * index: sizes that fit the payload and the entries, finite numbers, a
 * zcos index of summary rows (class_entries checks the class entries). */
static int read_learned(struct index *ix, const struct header *h, const unsigned char *p,
                        uint64_t size, struct diag *d)
{
    struct index_learned *l = &ix->learn;
    if (size < LEARNED_HEAD || get32(p + 20) != 0)
        return diag_set(d, 0, "The learned record is invalid: %llu bytes.", (unsigned long long)size);
    head_get(l, p, HEAD_FIELDS(learned_head));
    uint64_t in = l->in_dim, out = l->out_dim, c = l->classes;
    if (in != ix->rows.values || out < 1 || out > INDEX_MAX_DIM || c < 2 || c > h->count)
        return diag_set(d, 0, "The learned record is invalid: it maps %llu values to %llu for %llu "
                        "classes, but the entries have %u values and the index %llu entries.",
                        (unsigned long long)in, (unsigned long long)out, (unsigned long long)c,
                        ix->rows.values, (unsigned long long)h->count);
    uint64_t want = LEARNED_HEAD + 8 * (in * (3 + out) + c * (out + 1) + h->count * out);
    if (size != want)
        return diag_set(d, 0, "The learned record is %llu bytes; its sizes make it %llu.",
                        (unsigned long long)size, (unsigned long long)want);
    if (h->sim != INDEX_SIM_ZCOS || h->kind != INDEX_KIND_SUMMARY)
        return diag_set(d, 0, "The learned record is in an index that does not record zcos over "
                        "summary rows, from whose embedding it learned.");
    const double *v = (const double *)(const void *)(p + LEARNED_HEAD);
    l->zcenter = v;
    l->zinv = v + in;
    l->center = v + 2 * in;
    l->proj = v + 3 * in;
    l->class_centre = l->proj + out * in;
    l->class_entry = (const uint64_t *)(const void *)(l->class_centre + c * out);
    l->projected = (const double *)(const void *)(l->class_entry + c);
    uint64_t nd = in * (3 + out) + c * out;
    for (uint64_t i = 0; i < nd; i++)
        if (!isfinite(v[i]))
            return diag_set(d, 0, "The learned record holds %g.", v[i]);
    for (uint64_t i = 0; i < h->count * out; i++)
        if (!isfinite(l->projected[i]))
            return diag_set(d, 0, "The learned record holds %g.", l->projected[i]);
    if (!(isfinite(l->shrink) && l->shrink >= 0 && l->shrink <= 1 && isfinite(l->outlier_limit) &&
          l->outlier_limit >= 0))
        return diag_set(d, 0, "The learned record has shrink %g and outlier limit %g.",
                        l->shrink, l->outlier_limit);
    ix->learned = 1;
    return 0;
}

/* The pipeline record (index_format.h) into ix->pipeline. */
static int read_pipeline(struct index *ix, const unsigned char *p, uint64_t size,
                         struct diag *d)
{
    char msg[sizeof d->msg];
    if (size < 1 || size > INDEX_MAX_PIPELINE)
        return diag_set(d, 0, "The pipeline record is invalid: %llu bytes (1 to %u).",
                        (unsigned long long)size, INDEX_MAX_PIPELINE);
    if (index_check_pipeline((const char *)p, (size_t)size, d) < 0) {
        snprintf(msg, sizeof msg, "%s", d->msg);
        return diag_set(d, 0, "The pipeline record is invalid: %s", msg);
    }
    memcpy(ix->pipeline, p, (size_t)size);
    ix->pipeline[size] = '\0';
    return 0;
}

/* A record's fixed head (head bytes of its size) decoded into s by its
 * field table f; what names the record when it is too short. */
static int read_head(void *s, const unsigned char *p, uint64_t size, uint32_t head,
                     const struct head_field *f, size_t n, const char *what, struct diag *d)
{
    if (size < head)
        return diag_set(d, 0, "The %s record is invalid: %llu bytes.", what,
                        (unsigned long long)size);
    head_get(s, p, f, n);
    return 0;
}

/* The doubles after a record's head at p: zcos's centre and inverse scale,
 * `values` each, then `tail` more (weights, norms), all finite and all but
 * the centre not negative; what names the record in the message. */
static int read_zstats(const unsigned char *p, uint32_t values, uint64_t tail, const char *what,
                       const double **center, const double **inv, const double **rest,
                       struct diag *d)
{
    const double *v = (const double *)(const void *)p;
    for (uint64_t i = 0; i < 2 * (uint64_t)values + tail; i++)
        if (!isfinite(v[i]) || (i >= values && v[i] < 0))
            return diag_set(d, 0, "The %s record holds %g.", what, v[i]);
    *center = v;
    *inv = v + values;
    *rest = v + 2 * (size_t)values;
    return 0;
}

/* The shard record (index_format.h) into ix->shard, checked against the
 * index: its entries within the whole's, statistics of the entries' size,
 * finite, deviations and weights not negative. */
static int read_shard(struct index *ix, const struct header *h, const unsigned char *p,
                      uint64_t size, struct diag *d)
{
    struct index_shard *sh = &ix->shard;
    if (read_head(sh, p, size, SHARD_HEAD, HEAD_FIELDS(shard_head), "shard", d) < 0)
        return -1;
    if (sh->shard < 1 || sh->shard > sh->shards || sh->total > INDEX_MAX_ENTRIES ||
        sh->first > sh->total || h->count > sh->total - sh->first)
        return diag_set(d, 0, "The shard record is invalid: shard %u of %u, entries %llu to %llu "
                        "of %llu.", sh->shard, sh->shards, (unsigned long long)sh->first + 1,
                        (unsigned long long)(sh->first + h->count), (unsigned long long)sh->total);
    if (sh->values != ix->rows.values || (sh->axes != 0 && sh->axes != h->axes) ||
        size != SHARD_HEAD + 8 * (2 * (uint64_t)sh->values + sh->axes))
        return diag_set(d, 0, "The shard record holds statistics of %u values and %u weights in "
                        "%llu bytes; the entries have %u values and %u axes.", sh->values,
                        sh->axes, (unsigned long long)size, ix->rows.values, h->axes);
    if (read_zstats(p + SHARD_HEAD, sh->values, sh->axes, "shard", &sh->zcenter, &sh->zinv,
                    &sh->weights, d) < 0)
        return -1;
    ix->is_shard = 1;
    return 0;
}

/* The learned record's class entries within the index, or within the whole
 * index of a shard (whose record keeps the whole index's numbers). */
static int class_entries(const struct index *ix, struct diag *d)
{
    uint64_t total = ix->is_shard ? ix->shard.total : ix->count;
    for (uint32_t i = 0; ix->learned && i < ix->learn.classes; i++)
        if (ix->learn.class_entry[i] >= total)
            return diag_set(d, 0, "The learned record names entry %llu for a class; the index "
                            "has %llu.", (unsigned long long)ix->learn.class_entry[i] + 1,
                            (unsigned long long)total);
    return 0;
}

/* The stats record (index_format.h) into ix->stats, checked against the
 * index: the entries' values and rows, finite numbers, deviations and
 * norms not negative. */
static int read_stats(struct index *ix, const struct header *h, const unsigned char *p,
                      uint64_t size, struct diag *d)
{
    struct index_stats *st = &ix->stats;
    if (read_head(st, p, size, STATS_HEAD, HEAD_FIELDS(stats_head), "stats", d) < 0)
        return -1;
    uint64_t want = STATS_HEAD + 8 * (2 * (uint64_t)st->values + h->count * st->rows);
    if (st->values != ix->rows.values || st->rows != ix->rows.n || size != want)
        return diag_set(d, 0, "The stats record holds statistics of %u values and %u rows in "
                        "%llu bytes; the entries have %u values in %u rows.", st->values,
                        st->rows, (unsigned long long)size, ix->rows.values, ix->rows.n);
    if (read_zstats(p + STATS_HEAD, st->values, h->count * st->rows, "stats", &st->center,
                    &st->inv_scale, &st->znorm, d) < 0)
        return -1;
    ix->has_stats = 1;
    return 0;
}

/* The extension records after the strings section (index_format.h): their
 * CRC, then each record in turn; a tag this version does not know is an
 * error, since skipping it could misread the entries. */
static int read_extensions(struct index *ix, const struct header *h, const unsigned char *p,
                           struct diag *d)
{
    uint32_t crc = crc_of(p + 4, h->ext_size - 4), want = get32(p);
    if (CRC_MISMATCH(crc, want))
        return diag_set(d, 0, "The extension records are corrupt: their CRC-32 is %08x, the "
                        "area says %08x.", crc, want);
    uint32_t count = get32(p + 4);
    if (count < 1 || count > EXT_MAX_RECORDS)
        return diag_set(d, 0, "The extension area holds %u records; 1 to %u are allowed.", count,
                        EXT_MAX_RECORDS);
    uint64_t at = EXT_HEAD;
    int seen_layout = 0, seen_learned = 0, seen_pipeline = 0, seen_shard = 0, seen_stats = 0;
    for (uint32_t r = 0; r < count; r++) {
        if (h->ext_size - at < EXT_RECORD_HEAD)
            return diag_set(d, 0, "The extension area ends inside record %u.", r + 1);
        const unsigned char *q = p + at;
        uint32_t tag = get32(q);
        uint64_t size = get64(q + 8), padded = (size + 7) / 8 * 8;
        if (get32(q + 4) != 0 || size > h->ext_size || padded > h->ext_size - at - EXT_RECORD_HEAD)
            return diag_set(d, 0, "Extension record %u (tag %u) claims %llu bytes; the area has "
                            "%llu left.", r + 1, tag, (unsigned long long)size,
                            (unsigned long long)(h->ext_size - at - EXT_RECORD_HEAD));
        if (tag == EXT_LAYOUT && !seen_layout && !seen_learned) {
            if (read_layout(ix, h, q + EXT_RECORD_HEAD, size, d) < 0)
                return -1;
            seen_layout = 1;
        } else if (tag == EXT_LEARNED && !seen_learned) {
            if (!seen_layout && index_layout_rows(&ix->layout, &ix->rows, d) < 0)
                return -1;
            if (read_learned(ix, h, q + EXT_RECORD_HEAD, size, d) < 0)
                return -1;
            seen_learned = 1;
        } else if (tag == EXT_PIPELINE && !seen_pipeline) {
            if (read_pipeline(ix, q + EXT_RECORD_HEAD, size, d) < 0)
                return -1;
            seen_pipeline = 1;
        } else if (tag == EXT_STATS && !seen_stats && !seen_shard) {
            if (!seen_layout && !seen_learned && index_layout_rows(&ix->layout, &ix->rows, d) < 0)
                return -1;
            if (read_stats(ix, h, q + EXT_RECORD_HEAD, size, d) < 0)
                return -1;
            seen_layout = seen_learned = seen_stats = 1;    /* they come before it */
        } else if (tag == EXT_SHARD && !seen_shard) {
            if (!seen_layout && !seen_learned && index_layout_rows(&ix->layout, &ix->rows, d) < 0)
                return -1;
            if (read_shard(ix, h, q + EXT_RECORD_HEAD, size, d) < 0)
                return -1;
            seen_layout = seen_learned = seen_pipeline = seen_shard = seen_stats = 1; /* the last */
        } else {
            return diag_set(d, 0, "Extension record %u has tag %u, %s.", r + 1, tag,
                            tag == EXT_LAYOUT || tag == EXT_LEARNED || tag == EXT_PIPELINE ||
                            tag == EXT_SHARD || tag == EXT_STATS
                                ? "out of order or given twice"
                                : "unknown to this version (a later mocapidx may have written "
                                  "the index)");
        }
        at += EXT_RECORD_HEAD + padded;
    }
    if (at != h->ext_size)
        return diag_set(d, 0, "The extension area has %llu bytes after its last record.",
                        (unsigned long long)(h->ext_size - at));
    /* Without a layout or learned record (a pipeline record alone), the
     * rows are the header's one block. */
    if (!seen_layout && !seen_learned && index_layout_rows(&ix->layout, &ix->rows, d) < 0)
        return -1;
    return class_entries(ix, d);
}

/* Bytes of entries checked at a time (index_check_piece). */
#define VECTORS_PIECE ((size_t)64 << 10)

/* Below this many bytes of vectors the whole check stays on one core. */
#define VECTORS_SPLIT_MIN ((uint64_t)8 << 20)

/* Bytes of one entry's values as stored. */
static size_t entry_bytes(const struct index *ix)
{
    return (size_t)ix->rows.values * (ix->float32 ? sizeof(float) : sizeof(double));
}

/* A new part (index.h). */
struct index_check_part index_check_part_at(uint64_t first)
{
    return (struct index_check_part){first, first, 0, 0, 0, 0, 0};
}

/* CRC the piece's bytes, then check its rows' lengths while they are in
 * cache (index.h). */
void index_check_piece(const struct index *ix, struct index_check_part *p, uint64_t end,
                       double *buf)
{
    const struct index_rows *r = &ix->rows;
    size_t bytes = entry_bytes(ix);
    uint64_t piece = bytes < VECTORS_PIECE ? VECTORS_PIECE / bytes : 1;
    if (end - p->next > piece)
        end = p->next + piece;
    const unsigned char *base = ix->float32 ? (const void *)ix->vectors32 : (const void *)ix->vectors;
    p->crc = crc32_fast(p->crc, base + p->next * bytes, (end - p->next) * bytes);
    for (uint64_t i = p->next; i < end && !p->bad; i++) {
        const double *e = index_entry(ix, i, buf);
        for (uint32_t j = 0; j < r->n; j++) {
            const double *v = e + r->off[j];    /* SIMD-friendly: every open runs it */
            double norm = sqrt(vec_dot(v, v, r->len[j]));
            if (!(fabs(norm - 1.0) <= NORM_TOLERANCE)) {
                p->bad = 1;
                p->entry = i;
                p->row = j;
                p->norm = norm;
                break;
            }
        }
    }
    p->next = end;
}

/* The verdict (index.h). */
int index_check_verdict(struct index *ix, const struct index_check_part *parts, size_t n,
                        struct diag *d)
{
    uint32_t crc = 0;
    uint64_t at = 0;
    const struct index_check_part *bad = NULL;
    for (size_t k = 0; k < n; k++) {
        if (parts[k].first != at)
            return diag_set(d, 0, "Internal error: the vectors' check parts do not follow "
                            "each other.");
        crc = (uint32_t)crc32_combine(crc, parts[k].crc,
                                      (z_off_t)((parts[k].next - at) * entry_bytes(ix)));
        at = parts[k].next;
        if (!bad && parts[k].bad)
            bad = &parts[k];
    }
    if (at != ix->count)
        return diag_set(d, 0, "Internal error: the vectors' check stops at entry %llu of %llu.",
                        (unsigned long long)at, (unsigned long long)ix->count);
    if (CRC_MISMATCH(crc, ix->vectors_crc))
        return diag_set(d, 0, "The %s section is corrupt: its CRC-32 is %08x, the header says %08x.",
                        index_section_name[SEC_VECTORS], crc, ix->vectors_crc);
    if (bad)
        return diag_set(d, 0, "The vectors section is invalid: entry %s's %s %u has "
                        "length %.9g, not 1.", index_name(ix, bad->entry),
                        ix->layout.nblocks > 1 ? "row" : "axis", bad->row + 1, bad->norm);
    ix->unchecked = 0;
    return 0;
}

/* One part of the whole check (a thread's body, or the caller's). */
struct check_job {
    const struct index *ix;
    struct index_check_part part;
    uint64_t end;
    int rc;
};

static void *check_job(void *arg)
{
    struct check_job *job = arg;
    double *buf = NULL;
    if (job->ix->float32 && !(buf = malloc((size_t)job->ix->rows.values * sizeof *buf))) {
        job->rc = -1;
        return NULL;
    }
    while (job->part.next < job->end)
        index_check_piece(job->ix, &job->part, job->end, buf);
    free(buf);
    return NULL;
}

/* The whole check (index.h): in two halves on two cores when large. */
int index_check_vectors(struct index *ix, struct diag *d)
{
    uint64_t half = ix->count / 2;
    struct check_job lo = {ix, index_check_part_at(0), half, 0};
    struct check_job hi = {ix, index_check_part_at(half), ix->count, 0};
    int threaded = twocores_run(check_job, &lo, &hi,
                                ix->count * entry_bytes(ix) >= VECTORS_SPLIT_MIN);
    if (!threaded) {
        lo.end = ix->count;
        check_job(&lo);
    }
    if (lo.rc < 0 || (threaded && hi.rc < 0))
        return diag_set(d, 0, "Out of memory.");
    struct index_check_part parts[2] = {lo.part, hi.part};
    return index_check_verdict(ix, parts, threaded ? 2 : 1, d);
}

/* A float32 index's entries as doubles (index.h). */
double *index_widened_copy(const struct index *ix)
{
    size_t n = (size_t)ix->count * ix->axes * ix->dim;
    void *w;
    if (posix_memalign(&w, 64, n * sizeof(double)) != 0)
        return NULL;
    double *v = w;
    for (size_t i = 0; i < n; i++)
        v[i] = ix->vectors32[i];
    return v;
}

/* A float32 index's entries widened to doubles (ix->widened, released by
 * index_close), for the programs that compute over them as doubles. */
static int widen(struct index *ix, struct diag *d)
{
    if (!(ix->widened = index_widened_copy(ix)))
        return diag_set(d, 0, "Out of memory for the %zu values of the float32 index as "
                        "doubles.", (size_t)ix->count * ix->axes * ix->dim);
    ix->vectors = ix->widened;
    return 0;
}

/* How an index is opened: a float32 index's entries widened to doubles,
 * or left as floats, or that and the vectors' check left to the caller. */
enum open_mode { OPEN_WIDE, OPEN_NARROW, OPEN_UNCHECKED };

/* Validate an index image (index_open_memory) as mode says. */
static int open_memory(struct index *ix, const void *data, size_t len, enum open_mode mode,
                       struct diag *d)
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
                            "but the file has %zu bytes.", index_section_name[s],
                            (unsigned long long)(h.sec[s].off + h.sec[s].size), len);
    if (total > len)
        return diag_set(d, 0, "The index is truncated: its extension records end at byte %llu, "
                        "but the file has %zu bytes.", (unsigned long long)total, len);
    if (total < len)
        return diag_set(d, 0, "The index has %llu bytes of junk after its last section.",
                        (unsigned long long)(len - total));
    if ((uintptr_t)(p + h.sec[SEC_VECTORS].off) % sizeof(double) != 0)
        return diag_set(d, 0, "The index image is not aligned in memory for its vectors.");
    for (int s = 0; s < NSEC; s++) {
        if (s == SEC_VECTORS)
            continue;   /* checked with the unit lengths, below */
        uint32_t crc = crc_of_block(p + h.sec[s].off, h.sec[s].size);
        if (CRC_MISMATCH(crc, h.sec[s].crc))
            return diag_set(d, 0, "The %s section is corrupt: its CRC-32 is %08x, the header says %08x.",
                            index_section_name[s], crc, h.sec[s].crc);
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
    ix->float32 = (h.flags & FLAG_FLOAT32) != 0;
    if (ix->float32)
        ix->vectors32 = (const float *)(const void *)(p + h.sec[SEC_VECTORS].off);
    else
        ix->vectors = (const double *)(const void *)(p + h.sec[SEC_VECTORS].off);
    ix->shares = ix->has_shares ? (const double *)(const void *)(p + h.sec[SEC_SHARES].off) : NULL;
    index_layout_single(&ix->layout, h.axes, h.dim);
    if (h.flags & FLAG_EXTENSIONS) {
        if (read_extensions(ix, &h, p + h.ext_off, d) < 0)
            return -1;
    } else if (index_layout_rows(&ix->layout, &ix->rows, d) < 0) {
        return -1;      /* cannot happen: the header's limits are the layout's */
    }

    /* Every name and label: on two cores for a large index, the first bad
     * entry of either half reported (the lower). */
    struct refs_job lo = {ix, 0, h.count / 2, 0, {0, ""}};
    struct refs_job hi = {ix, h.count / 2, h.count, 0, {0, ""}};
    int threaded = twocores_run(refs_job, &lo, &hi, h.count >= REFS_SPLIT_MIN);
    if (!threaded) {
        lo.end = h.count;
        refs_job(&lo);
    }
    if (lo.rc < 0 || (threaded && hi.rc < 0)) {
        *d = lo.rc < 0 ? lo.d : hi.d;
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
    ix->vectors_crc = h.sec[SEC_VECTORS].crc;
    ix->unchecked = 1;
    if (mode != OPEN_UNCHECKED && index_check_vectors(ix, d) < 0)
        return -1;
    if (ix->float32 && mode == OPEN_WIDE && widen(ix, d) < 0)
        return -1;
    return 0;
}

/* Validate an index image: everything index.h promises. */
int index_open_memory(struct index *ix, const void *data, size_t len, struct diag *d)
{
    return open_memory(ix, data, len, OPEN_WIDE, d);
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

/* Read standard input (plain or gzip) whole into a 64-byte aligned buffer
 * that grows as data arrives, and validate it: index_open's way for "-",
 * since a pipe can be neither mapped nor read twice. */
static int open_stdin(struct index *ix, enum open_mode mode, struct diag *d)
{
    struct input in;
    if (input_open(&in, NULL, d) < 0)
        return -1;
    size_t len = 0, cap = 0;
    unsigned char *data = NULL;
    for (;;) {
        if (len == cap) {
            size_t ncap = cap ? 2 * cap : (size_t)1 << 16;
            void *nd;
            if (ncap < cap || posix_memalign(&nd, 64, ncap) != 0) {
                free(data);
                input_close(&in);
                return diag_set(d, 0, "Out of memory reading an index of more than %zu bytes.", len);
            }
            if (len)
                memcpy(nd, data, len);
            free(data);
            data = nd;
            cap = ncap;
        }
        size_t want = cap - len;
        ssize_t got = input_read(&in, data + len, want, d);
        if (got < 0) {
            free(data);
            input_close(&in);
            return -1;
        }
        len += (size_t)got;
        if ((size_t)got < want)
            break;              /* input_read is short only at the end */
    }
    int gzip = in.z != NULL;
    input_close(&in);
    if (open_memory(ix, data, len, mode, d) < 0) {
        free(data);
        return -1;
    }
    ix->compressed = gzip;
    ix->base = data;
    ix->base_len = len;
    ix->mapped = 0;
    return 0;
}

/* Open an index: map a plain file, inflate a gzip one, read standard input
 * (path NULL or "-") whole; then validate.  index_close releases any of
 * them. */
static int open_path(struct index *ix, const char *path, enum open_mode mode, struct diag *d)
{
    unsigned char magic[2] = {0, 0};
    memset(ix, 0, sizeof *ix);
    if (!path || strcmp(path, "-") == 0)
        return open_stdin(ix, mode, d);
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
        if (open_memory(ix, buf, len, mode, d) < 0) {
            free(buf);
            return -1;
        }
        ix->base = buf;
        ix->base_len = len;
        ix->mapped = 0;
        ix->compressed = 1;
        return 0;
    }
    if ((uint64_t)st.st_size < HEADER_SIZE) {
        unsigned char hdr[HEADER_SIZE];
        got = pread(fd, hdr, (size_t)st.st_size, 0);
        close(fd);
        return index_open_memory(ix, hdr, got > 0 ? (size_t)got : 0, d);
    }
    size_t len = (size_t)st.st_size;
    /* Populated at once: the open reads every page (the CRCs), and
     * faulting them in one by one costs more than the reading. */
    void *map = mmap(NULL, len, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
    int e = errno;
    close(fd);
    if (map == MAP_FAILED)
        return diag_set(d, 0, "Cannot map the index into memory: %s.", strerror(e));
    if (open_memory(ix, map, len, mode, d) < 0) {
        munmap(map, len);
        return -1;
    }
    ix->base = map;
    ix->base_len = len;
    ix->mapped = 1;
    return 0;
}

/* Open an index, widening float32 entries (index.h). */
int index_open(struct index *ix, const char *path, struct diag *d)
{
    return open_path(ix, path, OPEN_WIDE, d);
}

/* Open an index, a float32 one's entries left as floats (index.h). */
int index_open_narrow(struct index *ix, const char *path, struct diag *d)
{
    return open_path(ix, path, OPEN_NARROW, d);
}

/* Open an index, its vectors' check left to the caller (index.h). */
int index_open_unchecked(struct index *ix, const char *path, struct diag *d)
{
    return open_path(ix, path, OPEN_UNCHECKED, d);
}

/* Release what index_open mapped, inflated or widened. */
void index_close(struct index *ix)
{
    free(ix->widened);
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
