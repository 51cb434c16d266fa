/* index.h - the motion index: names, labels and unit principal axes.
 *
 * On disk (mocapidx-index(5) is the full description): a fixed header with
 * magic, version, dimension n, axes per entry k, entry count and the offset,
 * size and CRC-32 of every section; a string section (names, labels); a
 * per-entry section (offsets of name and label, variance shares); and the
 * vector block: count * k * n little-endian doubles, 64-byte aligned, entry
 * i axis j at vectors + (i * k + j) * n.  An uncompressed index is mapped
 * with mmap and scanned in place; a gzip-compressed one (idxbuild -z) is
 * inflated into memory.  Everything is validated on open.
 */
#ifndef MOCAPIDX_INDEX_H
#define MOCAPIDX_INDEX_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include "diag.h"

/* Limits checked before anything is allocated. */
#define INDEX_MAX_DIM 65536u
#define INDEX_MAX_AXES 64u
#define INDEX_MAX_ENTRIES ((uint64_t)1 << 32)
#define INDEX_MAX_STRING 4096u      /* bytes in one name or label */
#define INDEX_MAX_BLOCKS 16u        /* arrays in one entry (a layout) */
#define INDEX_MAX_PIPELINE 256u     /* bytes in the name of the pipeline recorded */

/* Similarity an index was built for (recorded in its header; idxquery and
 * idxeval use it unless told otherwise). */
enum index_sim {
    INDEX_SIM_FIRST = 0,        /* |cos| of the first axes: the paper */
    INDEX_SIM_KWAS = 1,         /* eigenvalue-weighted sum over k axes */
    INDEX_SIM_EROS = 2,         /* Eros (Yang and Shahabi) */
    /* 3 is reserved: a header recording it is rejected as unknown. */
    INDEX_SIM_ZCOS = 4,         /* mean signed cos of rows standardised by the index's columns */
};
#define INDEX_SIM_COUNT 5

/* What kind of vector the entries are (recorded in the header since
 * format 2.0; mocapidx-index(5)). */
enum index_kind {
    INDEX_KIND_UNKNOWN = 0,     /* format 1: not recorded */
    INDEX_KIND_AXES = 1,        /* principal axes (pcavec): orthonormal rows */
    INDEX_KIND_SUMMARY = 2,     /* summary rows (pcavec --summary) */
};

/* The kind an index of similarity sim holds when none is recorded (and
 * idxbuild's default): summary for zcos, axes otherwise. */
enum index_kind index_kind_default(enum index_sim sim);

/* How an entry's values are laid out: blocks of summary rows of their own
 * widths (an entry made by several pipes: a vector file holds one array per
 * block), each block weighing block_weight[b] in zcos, split evenly over
 * its rows.  An index without a recorded layout has one block: its k x n
 * axes or rows, weight 1.  Since format 2.1 (mocapidx-index(5)). */
struct index_layout {
    uint32_t nblocks;
    uint32_t rows[INDEX_MAX_BLOCKS], cols[INDEX_MAX_BLOCKS];
    double weight[INDEX_MAX_BLOCKS];
};

/* The rows of an entry as the layout lays them out: row j is len[j]
 * doubles at offset off[j] of the entry, weighing w[j] (its block's
 * weight over the block's rows; 1 for every row of a one-block layout). */
struct index_rows {
    uint32_t n;                 /* rows per entry */
    uint32_t values;            /* doubles per entry */
    uint32_t off[INDEX_MAX_AXES], len[INDEX_MAX_AXES];
    double w[INDEX_MAX_AXES];
};

/* The one-block layout of k x n entries. */
void index_layout_single(struct index_layout *l, uint32_t k, uint32_t n);

/* Check a layout (1 to INDEX_MAX_BLOCKS blocks of 1 or more rows and
 * columns, at most INDEX_MAX_AXES rows and INDEX_MAX_DIM values in all,
 * finite positive weights) and compute its rows; -1 with d set when it
 * breaks a limit. */
int index_layout_rows(const struct index_layout *l, struct index_rows *r, struct diag *d);

/* 1 when two layouts are the same (blocks, sizes and weights). */
int index_layout_equal(const struct index_layout *a, const struct index_layout *b);

/* The layout as text for messages and --info: "3x120,1x8" (sizes) or,
 * with weights, "3x120:3,1x8:1"; buf of size bytes. */
const char *index_layout_format(const struct index_layout *l, int weights, char *buf,
                                size_t size);

/* A similarity learned from the index's labels (idxbuild --learn, format
 * 2.1's learned record; learn.h has the method): the zcos statistics it
 * was fitted with (the column means and 1/deviations that standardise a
 * motion into its zcos embedding), the map y = proj (e - center) into
 * out_dim dimensions, the class centres and the outlier limit there, and
 * every entry already projected.  Arrays of doubles (u64 for class_entry)
 * in the index's byte order. */
struct index_learned {
    uint32_t in_dim, out_dim, classes;
    uint32_t pca_dims, axes;    /* as asked (0: the defaults) */
    double shrink;              /* as asked (0: the default) */
    double outlier_limit;
    const double *zcenter, *zinv;       /* in_dim each */
    const double *center;               /* in_dim */
    const double *proj;                 /* out_dim x in_dim */
    const double *class_centre;         /* classes x out_dim */
    const uint64_t *class_entry;        /* classes: an entry of each (its label) */
    const double *projected;            /* count x out_dim */
};

/* A shard of a larger index (idxsplit; the shard record of format 2.1):
 * shard number shard (from 1) of shards, its entries the whole index's
 * first .. first + count - 1 (0-based) of total, and the whole index's
 * statistics that a similarity computes over all entries: zcos's column
 * means and 1/deviations (values each) and eros's weights (axes; 0 when
 * the entries are blocks, which eros does not compare).  Queries use them
 * instead of the shard's own, so a shard ranks its entries as the whole
 * index does. */
struct index_shard {
    uint32_t shard, shards;
    uint64_t first, total;
    uint32_t values, axes;
    const double *zcenter, *zinv;       /* values each */
    const double *weights;              /* axes */
};

/* zcos's statistics stored at build time (format 2.1's stats record):
 * the column means and 1/deviations (values each) and every entry's
 * standardised row norms (count x rows), which query_sim_init would
 * otherwise compute over all entries before each query. */
struct index_stats {
    uint32_t values, rows;
    const double *center, *inv_scale;   /* values each */
    const double *znorm;                /* count x rows */
};

/* An index opened for reading.  All pointers point into the mapping (or
 * the inflated copy) and stay valid until index_close. */
struct index {
    uint32_t dim;               /* n: vector dimension */
    uint32_t axes;              /* k: axes per entry */
    uint64_t count;             /* entries */
    enum index_sim sim;         /* recorded similarity */
    enum index_kind kind;       /* recorded kind, or index_kind_default(sim) */
    int kind_recorded;          /* 0 for a format 1 index */
    int has_shares;             /* entries carry variance shares */
    int compressed;             /* the file (or standard input) was gzip */
    /* The entries' values, count * axes * dim: doubles into the file, or,
     * for float32 storage (format 2.2), the floats vectors32 into the file
     * and vectors a widened copy of them, or NULL when the index was opened
     * with index_open_narrow (index_entry reads either). */
    const double *vectors;
    int float32;
    const float *vectors32;
    const double *shares;       /* count * axes variance shares (0 when !has_shares) */
    /* The entries' layout and rows.  With one block, rows = axes rows of
     * dim values; with several (recorded since format 2.1) the header's
     * axes is 1 and dim the values per entry, and rows say where each
     * block's rows lie. */
    struct index_layout layout;
    struct index_rows rows;
    int learned;                /* the index records a learned similarity */
    struct index_learned learn;
    /* The pipeline that made the entries (idxbuild --pipeline, format
     * 2.1's pipeline record), NUL-terminated; "" when none is recorded. */
    char pipeline[INDEX_MAX_PIPELINE + 1];
    int is_shard;               /* the index is a shard of a larger one */
    struct index_shard shard;
    int has_stats;              /* zcos's statistics are stored */
    struct index_stats stats;
    /* 1 after index_open_unchecked: the vectors section's CRC-32 and unit
     * lengths are still to be checked (index_check_vectors, or the scan's
     * pieces); vectors_crc is the header's CRC of that section. */
    int unchecked;
    uint32_t vectors_crc;
    /* private */
    const unsigned char *entries;
    const char *strings;
    uint64_t strings_size;
    void *base;
    size_t base_len;
    int mapped;
    double *widened;            /* vectors of a float32 index, owned */
};

/* Open and validate an index file (plain or gzip), or standard input for
 * path NULL or "-" (read whole into memory).  A wrong magic, version, CRC,
 * count, offset, string or vector norm is an error naming the section.
 * Whatever was opened, index_close releases it. */
int index_open(struct index *ix, const char *path, struct diag *d);

/* The same, but a float32 index keeps its entries as floats alone
 * (vectors NULL): for the scan of idxquery, which reads them one entry at
 * a time through index_entry and so needs half the memory of a copy. */
int index_open_narrow(struct index *ix, const char *path, struct diag *d);

/* index_open_narrow, all but the vectors section's check: its CRC-32
 * and unit lengths are left (ix->unchecked) to the one pass that reads the
 * vectors anyway, so that a query of a large index reads them from memory
 * once (idxquery's first scan, query_scan_checking).  Nothing may be
 * printed from the vectors before that check passes. */
int index_open_unchecked(struct index *ix, const char *path, struct diag *d);

/* The check of the vectors section, a part of the entries at a time: a
 * part starts at an entry (index_check_part_at) and grows by
 * index_check_piece over the entries that follow, in order; the parts, in
 * order and covering every entry, give index_check_verdict the section's
 * CRC and its first entry whose row is not of unit length. */
struct index_check_part {
    uint64_t first, next;       /* entries first .. next - 1 checked */
    uint32_t crc;               /* their bytes' CRC-32 */
    int bad;                    /* 1: entry's row (0-based) has length norm */
    uint64_t entry;
    uint32_t row;
    double norm;
};

/* A part starting at entry first, nothing checked yet. */
struct index_check_part index_check_part_at(uint64_t first);

/* Check the next piece of the part, entries p->next onwards but not end
 * or beyond: a few dozen kilobytes, so that a caller checking a piece and
 * then computing over it reads the piece from cache (buf: axes * dim
 * doubles, for a float32 index's entries). */
void index_check_piece(const struct index *ix, struct index_check_part *p, uint64_t end,
                       double *buf);

/* The verdict over parts[0 .. n-1]: 0 and ix->unchecked cleared, or -1
 * with index_open's message (the CRC first, then the first bad length). */
int index_check_verdict(struct index *ix, const struct index_check_part *parts, size_t n,
                        struct diag *d);

/* The whole check at once (on two cores for a large index). */
int index_check_vectors(struct index *ix, struct diag *d);

/* A float32 index's entries widened to doubles, in a new 64-byte aligned
 * buffer (free it), or NULL when out of memory. */
double *index_widened_copy(const struct index *ix);

/* Validate an index image already in memory (the fuzz harness; index_open
 * uses it).  The buffer must stay alive; it is not freed by index_close. */
int index_open_memory(struct index *ix, const void *data, size_t len, struct diag *d);

void index_close(struct index *ix);

/* Entry i's name, label (NUL-terminated), first axis (its axes follow
 * contiguously: axis j at index_vector(ix, i) + j * dim). */
const char *index_name(const struct index *ix, uint64_t i);
const char *index_label(const struct index *ix, uint64_t i);
static inline const double *index_vector(const struct index *ix, uint64_t i)
{
    return ix->vectors + (size_t)i * ix->axes * ix->dim;  /* axes 1, dim the values with blocks */
}

/* Entry i's values as doubles whatever the storage: a pointer into the
 * index, or, for floats not widened, buf (axes * dim doubles) filled
 * with them (exactly: every float is a double). */
static inline const double *index_entry(const struct index *ix, uint64_t i,
                                        double *restrict buf)
{
    size_t n = (size_t)ix->axes * ix->dim, j = 0;
    if (ix->vectors)
        return ix->vectors + (size_t)i * n;
    const float *restrict f = ix->vectors32 + (size_t)i * n;
    /* Eight at a time, which the compiler turns into SIMD conversions at
     * -O2: this runs over every value of every query's scan. */
    for (; j + 8 <= n; j += 8)
        for (size_t k = 0; k < 8; k++)
            buf[j + k] = f[j + k];
    for (; j < n; j++)
        buf[j] = f[j];
    return buf;
}

/* Building an index: collect entries in memory, then write. */
struct index_builder;

struct index_builder *index_builder_new(void);
void index_builder_free(struct index_builder *b);

/* Add one entry: k axes of dimension n (row-major k x n), optional shares
 * (NULL: none).  The first entry fixes n and k; a later mismatch is an
 * error naming both sizes.  A name already present is an error unless
 * replace is set, in which case the new entry takes the old one's place. */
int index_builder_add(struct index_builder *b, const char *name, const char *label,
                      const double *axes, const double *shares, uint32_t k, uint32_t n,
                      int replace, struct diag *d);

/* Entries of several blocks: each entry added next is laid out as l (its
 * values packed block after block, rows normalised one by one), and
 * index_builder_add takes them as 1 x values.  Before the first entry; l
 * must pass index_layout_rows.  A layout of one block changes nothing. */
int index_builder_set_layout(struct index_builder *b, const struct index_layout *l,
                             struct diag *d);

/* Record a learned similarity (copied; NULL: none) for the entries added
 * so far, written as the learned record.  Entries added afterwards make
 * it stale, so index_builder_write refuses that. */
int index_builder_set_learned(struct index_builder *b, const struct index_learned *l,
                              struct diag *d);

/* Record the pipeline that made the entries (index_check_pipeline's
 * rules; copied; NULL or "": none), written as the pipeline record, and
 * the one recorded so far ("" for none). */
int index_builder_set_pipeline(struct index_builder *b, const char *name, struct diag *d);
const char *index_builder_pipeline(const struct index_builder *b);

/* Check the name of a pipeline: 1 to INDEX_MAX_PIPELINE bytes of printable
 * ASCII (space to tilde), so that --info and scripts can print it on one
 * line; -1 with d set, quoting it, otherwise. */
int index_check_pipeline(const char *s, size_t len, struct diag *d);
/* Record that the entries are a shard of a larger index (copied; see
 * struct index_shard), written as the shard record. */
int index_builder_set_shard(struct index_builder *b, const struct index_shard *sh,
                            struct diag *d);

/* Add entries first .. first + n - 1 of an opened index (a shard of it). */
int index_builder_add_range(struct index_builder *b, const struct index *ix, uint64_t first,
                            uint64_t n, struct diag *d);

/* The entries added so far as an index in memory (count, sizes, layout,
 * vectors; no names, labels or shares) for computing over them, and entry
 * i's label.  Valid until the next change to b. */
void index_builder_view(const struct index_builder *b, struct index *ix);
const char *index_builder_label(const struct index_builder *b, uint64_t i);

/* Store the entries as floats (format 2.2): every value added so far and
 * from now on is rounded to the nearest float, so that what is computed
 * over the builder (learning, statistics) sees what the file will hold. */
void index_builder_set_float32(struct index_builder *b);

/* Add every entry of an opened index (merge, append). */
int index_builder_add_index(struct index_builder *b, const struct index *ix, int replace,
                            struct diag *d);

void index_builder_set_sim(struct index_builder *b, enum index_sim sim);
/* The kind recorded (default: index_kind_default of the similarity). */
void index_builder_set_kind(struct index_builder *b, enum index_kind kind);
enum index_sim index_builder_sim(const struct index_builder *b);
uint64_t index_builder_count(const struct index_builder *b);

/* Name the file that the entries added next come from (copied; NULL for
 * none), so that a duplicate name or a size mismatch names both files.
 * Returns -1 when out of memory. */
int index_builder_set_source(struct index_builder *b, const char *source);

/* Write the index to fp; gzip compresses the whole file. */
int index_builder_write(struct index_builder *b, FILE *fp, int gzip, struct diag *d);

/* "first", "kwas", "eros", "zcos" <-> enum; -1 for an unknown name (and 3). */
int index_sim_parse(const char *s);
const char *index_sim_name(enum index_sim sim);
/* 1 when the k x n rows are pairwise orthogonal within
 * INDEX_ORTHO_TOLERANCE (|cos|): principal axes are, summary rows are not. */
#define INDEX_ORTHO_TOLERANCE 1e-6
int index_rows_orthogonal(const double *rows, uint32_t k, uint32_t n);

/* "axes", "summary" <-> enum; -1 for an unknown name. */
int index_kind_parse(const char *s);
const char *index_kind_name(enum index_kind kind);

/* An entry's default name from its file's path: the base name without
 * .gz, then without .vec or .npy (walk01.vec.gz: walk01).  malloc'ed;
 * NULL when out of memory. */
char *index_stem(const char *path);

/* 1 when data (len bytes, the start of a file after any gzip is inflated)
 * begins with the index magic "MOCAPIDX": how idxbuild tells an index from
 * a vector file by content, not by name. */
int index_is_magic(const void *data, size_t len);

#endif
