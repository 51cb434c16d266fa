/* index_format.h - private to the index files (index.c, index_read.c,
 * index_write.c): the on-disk layout that reading and writing share.
 *
 * Layout (mocapidx-index(5) has the full table): a 144-byte header, then
 * the entries section (24 bytes per entry), the shares section (doubles),
 * the vectors section (doubles, 64-byte aligned) and the strings section
 * (NUL-terminated names and labels).  Every integer and double is little-
 * endian; every section carries a zlib CRC-32 in the header, and the header
 * carries its own.
 */
#ifndef MOCAPIDX_INDEX_FORMAT_H
#define MOCAPIDX_INDEX_FORMAT_H

#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include "crc32.h"
#include "diag.h"
#include "index.h"

#define MAGIC "MOCAPIDX"
#define VERSION_MAJOR 2u      /* 2.0 records the kind of vector; 1.x opens */
#define VERSION_MINOR 2u      /* 2.1 adds the extension records, 2.2 float32 vectors;
                               * each written only when used */
#define HEADER_SIZE 144u
#define ENTRY_SIZE 24u
#define FLAG_SHARES 1u
/* Since 2.1: extension records follow the strings section (8-aligned); the
 * strings slot's reserved field holds their size.  A 2.0 reader refuses
 * the unknown flag, so it never misreads an index it cannot understand. */
#define FLAG_EXTENSIONS 2u
/* Since 2.2: the vectors section holds floats (binary32), not doubles,
 * half the bytes to map and scan; a 2.1 reader refuses the unknown flag. */
#define FLAG_FLOAT32 4u
#define FLAGS_KNOWN (FLAG_SHARES | FLAG_EXTENSIONS | FLAG_FLOAT32)
/* The extension area: u32 CRC-32 of the rest of the area, u32 record
 * count; then each record: u32 tag, u32 zero, u64 payload size, the
 * payload, zeros to the next multiple of 8. */
#define EXT_HEAD 8u
#define EXT_RECORD_HEAD 16u
#define EXT_MAX_SIZE (1u << 30)
#define EXT_MAX_RECORDS 16u
/* Record tags.  Layout: u32 blocks, u32 zero, then per block u32 rows,
 * u32 columns, f64 weight. */
#define EXT_LAYOUT 1u
/* Learned: u32 in_dim, out_dim, classes, pca_dims, axes, zero; f64 shrink,
 * outlier limit; then f64 zcenter[in], zinv[in], center[in],
 * proj[out x in], class_centre[classes x out], u64 class_entry[classes],
 * f64 projected[count x out]. */
#define EXT_LEARNED 2u
#define LEARNED_HEAD 40u
/* Pipeline: the name of the pipeline that made the entries, 1 to
 * INDEX_MAX_PIPELINE bytes of printable ASCII, no NUL (the payload size is
 * its length). */
#define EXT_PIPELINE 3u
/* Shard: u32 shard, shards; u64 first, total; u32 values, axes; then
 * f64 zcenter[values], zinv[values], weights[axes] (struct index_shard). */
#define EXT_SHARD 4u
#define SHARD_HEAD 32u
/* Stats: what zcos computes over all entries before a query, stored at
 * build time so that a query reads the entries once: u32 values, u32 rows,
 * then f64 center[values], inv_scale[values], znorm[count x rows]
 * (struct index_stats); before a shard record. */
#define EXT_STATS 5u
#define STATS_HEAD 8u
#define NORM_TOLERANCE 1e-6

/* Similarity names by enum value (index_sim_parse, index_sim_name, the
 * header check); NULL marks a reserved value.  Defined in index.c. */
extern const char *const index_sim_names[INDEX_SIM_COUNT];

enum { SEC_ENTRIES, SEC_SHARES, SEC_VECTORS, SEC_STRINGS, NSEC };
/* Section names for messages and their alignments (index.c). */
extern const char *const index_section_name[NSEC];
extern const uint64_t index_section_align[NSEC];

#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
#define HOST_BIG_ENDIAN 1
#else
#define HOST_BIG_ENDIAN 0
#endif

/* Little-endian field access for the header and entries (any host). */
static inline uint32_t get32(const unsigned char *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

/* A 64-bit little-endian field. */
static inline uint64_t get64(const unsigned char *p)
{
    return (uint64_t)get32(p) | (uint64_t)get32(p + 4) << 32;
}

/* Store a 32-bit field little-endian (the writer). */
static inline void put32(unsigned char *p, uint32_t v)
{
    for (int i = 0; i < 4; i++)
        p[i] = (unsigned char)(v >> (8 * i));
}

/* Store a 64-bit field little-endian. */
static inline void put64(unsigned char *p, uint64_t v)
{
    put32(p, (uint32_t)v);
    put32(p + 4, (uint32_t)(v >> 32));
}

/* The fixed head of a record as a table, one description for the reader
 * and the writer: the field at byte at of the head, 4 or 8 bytes little-
 * endian, is the struct member of that size at byte member (a double as
 * its bits).  Bytes no field names are zero.  HEAD_FIELDS(table) is a
 * table and its length, for head_get and head_put. */
struct head_field {
    unsigned short at, size, member;
};
#define HEAD_FIELD(type, name, at) {(at), sizeof ((type *)0)->name, offsetof(type, name)}
#define HEAD_FIELDS(table) (table), sizeof (table) / sizeof *(table)

static const struct head_field learned_head[] = {
    HEAD_FIELD(struct index_learned, in_dim, 0),
    HEAD_FIELD(struct index_learned, out_dim, 4),
    HEAD_FIELD(struct index_learned, classes, 8),
    HEAD_FIELD(struct index_learned, pca_dims, 12),
    HEAD_FIELD(struct index_learned, axes, 16),
    HEAD_FIELD(struct index_learned, shrink, 24),
    HEAD_FIELD(struct index_learned, outlier_limit, 32),
};
static const struct head_field shard_head[] = {
    HEAD_FIELD(struct index_shard, shard, 0),
    HEAD_FIELD(struct index_shard, shards, 4),
    HEAD_FIELD(struct index_shard, first, 8),
    HEAD_FIELD(struct index_shard, total, 16),
    HEAD_FIELD(struct index_shard, values, 24),
    HEAD_FIELD(struct index_shard, axes, 28),
};
static const struct head_field stats_head[] = {
    HEAD_FIELD(struct index_stats, values, 0),
    HEAD_FIELD(struct index_stats, rows, 4),
};

/* Decode the n fields f of head p into the struct at s (the reader). */
static inline void head_get(void *s, const unsigned char *p, const struct head_field *f, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        uint64_t v64 = f[i].size == 8 ? get64(p + f[i].at) : 0;
        uint32_t v32 = f[i].size == 8 ? 0 : get32(p + f[i].at);
        memcpy((unsigned char *)s + f[i].member, f[i].size == 8 ? (void *)&v64 : &v32, f[i].size);
    }
}

/* Encode the n fields f of the struct at s into head p (the writer). */
static inline void head_put(unsigned char *p, const void *s, const struct head_field *f, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        uint64_t v64 = 0;
        uint32_t v32 = 0;
        memcpy(f[i].size == 8 ? (void *)&v64 : &v32, (const unsigned char *)s + f[i].member,
               f[i].size);
        if (f[i].size == 8)
            put64(p + f[i].at, v64);
        else
            put32(p + f[i].at, v32);
    }
}

/* zlib's CRC-32 of a buffer of any size (lib/base/crc32.c: the same value,
 * computed by carry-less multiplication where the CPU has it). */
static inline uint32_t crc_of(const void *data, uint64_t len)
{
    return crc32_fast(0, data, len);
}

struct section {
    uint64_t off, size;
    uint32_t crc;
};

/* The header decoded (index_read.c) or to encode (index_write.c). */
struct header {
    uint32_t major, minor, dim, axes, sim, flags, kind;
    uint64_t count;
    struct section sec[NSEC];
    uint32_t ext_size;          /* bytes of extension records (FLAG_EXTENSIONS) */
    uint64_t ext_off;           /* where they start: the strings' end, 8-aligned */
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

/* Check a name or label: printable, 1..INDEX_MAX_STRING bytes, no tab or
 * newline (they would break TSV output).  what is "name" or "label";
 * entry names the entry for the message, or NULL.  For the reader (each
 * string of a file) and the builder (each entry added); in index.c. */
int index_check_string(const char *s, size_t len, const char *what, const char *entry,
                       struct diag *d);

#endif
