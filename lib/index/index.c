/* index.c - the small shared parts of the index: the similarity and kind
 * names, the string check that reading and building share, the entry stem
 * of a path, the orthogonality test and the magic (index.h).  Reading is in
 * index_read.c, building and writing in index_write.c. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "index.h"
#include "index_format.h"

const char *const index_sim_names[INDEX_SIM_COUNT] = {"first", "kwas", "eros", NULL, "zcos"};
const char *const index_section_name[NSEC] = {"entries", "shares", "vectors", "strings"};
const uint64_t index_section_align[NSEC] = {8, 8, 64, 1};

/* Check a name or label: printable, 1..INDEX_MAX_STRING bytes, no tab or
 * newline (they would break TSV output).  what is "name" or "label". */
int index_check_string(const char *s, size_t len, const char *what, const char *entry,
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

/* Check the name of a pipeline (index.h). */
int index_check_pipeline(const char *s, size_t len, struct diag *d)
{
    char q[DIAG_QUOTE_MAX];
    if (len == 0 || len > INDEX_MAX_PIPELINE)
        return diag_set(d, 0, "The pipeline name %s is %zu bytes long; it is 1 to %u.",
                        diag_quote(q, s, len), len, INDEX_MAX_PIPELINE);
    for (size_t i = 0; i < len; i++)
        if ((unsigned char)s[i] < 0x20 || (unsigned char)s[i] > 0x7e)
            return diag_set(d, 0, "The pipeline name %s holds a byte that is not printable "
                            "ASCII.", diag_quote(q, s, len));
    return 0;
}

/* A similarity's name to the enum (-s of idxbuild, idxquery, idxeval);
 * -1 for an unknown name or the reserved value. */
int index_sim_parse(const char *s)
{
    for (int i = 0; i < INDEX_SIM_COUNT; i++)
        if (index_sim_names[i] && strcmp(s, index_sim_names[i]) == 0)
            return i;
    return -1;
}

/* The name of a similarity, for messages, --info and the TSV outputs. */
const char *index_sim_name(enum index_sim sim)
{
    return (unsigned)sim < INDEX_SIM_COUNT && index_sim_names[sim] ? index_sim_names[sim] : "unknown";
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

/* The one-block layout of k x n entries (every index before format 2.1). */
void index_layout_single(struct index_layout *l, uint32_t k, uint32_t n)
{
    memset(l, 0, sizeof *l);
    l->nblocks = 1;
    l->rows[0] = k;
    l->cols[0] = n;
    l->weight[0] = 1.0;
}

/* Check a layout against the limits and lay out its rows (index.h).  With
 * one block every row weighs 1, so zcos's weighted mean is the plain mean
 * of the rows, bit for bit as before layouts existed. */
int index_layout_rows(const struct index_layout *l, struct index_rows *r, struct diag *d)
{
    uint64_t values = 0;
    uint32_t n = 0;
    memset(r, 0, sizeof *r);
    if (l->nblocks < 1 || l->nblocks > INDEX_MAX_BLOCKS)
        return diag_set(d, 0, "An entry of %u blocks; the limit is 1 to %u.", l->nblocks,
                        INDEX_MAX_BLOCKS);
    for (uint32_t b = 0; b < l->nblocks; b++) {
        if (l->rows[b] < 1 || l->cols[b] < 1 || l->rows[b] > INDEX_MAX_AXES ||
            l->cols[b] > INDEX_MAX_DIM)
            return diag_set(d, 0, "Block %u is %u x %u; a block has 1 to %u rows of 1 to %u "
                            "values.", b + 1, l->rows[b], l->cols[b], INDEX_MAX_AXES,
                            INDEX_MAX_DIM);
        if (!(isfinite(l->weight[b]) && l->weight[b] > 0))
            return diag_set(d, 0, "Block %u has weight %g; a weight is a positive number.",
                            b + 1, l->weight[b]);
        if (n + l->rows[b] > INDEX_MAX_AXES)
            return diag_set(d, 0, "The blocks hold more than %u rows in all.", INDEX_MAX_AXES);
        for (uint32_t j = 0; j < l->rows[b]; j++, n++) {
            r->off[n] = (uint32_t)values;
            r->len[n] = l->cols[b];
            r->w[n] = l->nblocks == 1 ? 1.0 : l->weight[b] / l->rows[b];
            values += l->cols[b];
        }
        if (values > INDEX_MAX_DIM)
            return diag_set(d, 0, "The blocks hold more than %u values in all.", INDEX_MAX_DIM);
    }
    r->n = n;
    r->values = (uint32_t)values;
    return 0;
}

/* Two layouts are equal when their blocks, sizes and weights are. */
int index_layout_equal(const struct index_layout *a, const struct index_layout *b)
{
    if (a->nblocks != b->nblocks)
        return 0;
    for (uint32_t i = 0; i < a->nblocks; i++)
        if (a->rows[i] != b->rows[i] || a->cols[i] != b->cols[i] ||
            (a->nblocks > 1 && a->weight[i] != b->weight[i]))
            return 0;
    return 1;
}

/* "3x120,1x8", or with weights "3x120:3,1x8:1" (index.h). */
const char *index_layout_format(const struct index_layout *l, int weights, char *buf,
                                size_t size)
{
    size_t used = 0;
    buf[0] = '\0';
    for (uint32_t i = 0; i < l->nblocks && used < size; i++) {
        int w = weights ? snprintf(buf + used, size - used, "%s%ux%u:%g", i ? "," : "",
                                   l->rows[i], l->cols[i], l->weight[i])
                        : snprintf(buf + used, size - used, "%s%ux%u", i ? "," : "",
                                   l->rows[i], l->cols[i]);
        if (w < 0)
            break;
        used += (size_t)w;
    }
    return buf;
}
