/* index_write.c - building an index: the builder that collects and checks
 * entries, and the writer that lays them out, plain or through deflate
 * (index.h). */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>
#include "index.h"
#include "index_format.h"
#include "query.h"
#include "strmap.h"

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
        if (s == SEC_STRINGS)
            put32(q + 20, h->ext_size);
    }
    put32(p + H_CRC, crc_of(p, H_CRC));
}

/* ------------------------------------------------------------ builder */

struct index_builder {
    uint32_t dim, axes;         /* fixed by the first entry */
    struct index_layout layout; /* nblocks 0: one block, fixed by the first entry */
    struct index_rows rows;     /* the layout's rows (set with a layout) */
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
    int has_learned;            /* learned: the learned record, its arrays in learned_buf */
    struct index_learned learned;
    double *learned_buf;
    uint64_t learned_count;     /* entries when it was set */
    char pipeline[INDEX_MAX_PIPELINE + 1];  /* "" for none: the pipeline record */
    int has_shard;              /* a shard: the shard record, its arrays in shard_buf */
    struct index_shard shard;
    double *shard_buf;
    int float32;                /* write the vectors as floats (values rounded on adding) */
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
    free(b->learned_buf);
    free(b->shard_buf);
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
    /* Room doubles at 0 and at powers of 2, so n sources cost O(n). */
    if ((b->nsources & (b->nsources - 1)) == 0) {
        char **nl = realloc(b->source_list, (b->nsources ? 2 * b->nsources : 1) * sizeof *nl);
        if (!nl)
            return -1;
        b->source_list = nl;
    }
    if (!(b->source_list[b->nsources] = strdup(source)))
        return -1;
    b->source = b->source_list[b->nsources++];
    return 0;
}

/* Lay out the entries added next as l (index.h). */
int index_builder_set_layout(struct index_builder *b, const struct index_layout *l,
                             struct diag *d)
{
    if (b->count > 0)
        return diag_set(d, 0, "The layout is set before the first entry.");
    if (index_layout_rows(l, &b->rows, d) < 0)
        return -1;
    b->layout = l->nblocks > 1 ? *l : (struct index_layout){0};
    return 0;
}

/* Record a learned similarity (index.h): copy its arrays into one buffer. */
int index_builder_set_learned(struct index_builder *b, const struct index_learned *l,
                              struct diag *d)
{
    free(b->learned_buf);
    b->learned_buf = NULL;
    b->has_learned = 0;
    if (!l)
        return 0;
    size_t in = l->in_dim, out = l->out_dim, c = l->classes;
    size_t n = 3 * in + out * in + c * out + c + (size_t)b->count * out;
    double *buf = malloc(n * sizeof *buf);
    if (!buf)
        return diag_set(d, 0, "Out of memory for the learned similarity.");
    b->learned = *l;
    double *p = buf;
#define TAKE(field, len) do { memcpy(p, l->field, (len) * sizeof(double)); \
                              b->learned.field = (void *)p; p += (len); } while (0)
    TAKE(zcenter, in);
    TAKE(zinv, in);
    TAKE(center, in);
    TAKE(proj, out * in);
    TAKE(class_centre, c * out);
    TAKE(class_entry, c);
    TAKE(projected, (size_t)b->count * out);
#undef TAKE
    b->learned_buf = buf;
    b->learned_count = b->count;
    b->has_learned = 1;
    return 0;
}

/* Record the pipeline that made the entries (index.h). */
int index_builder_set_pipeline(struct index_builder *b, const char *name, struct diag *d)
{
    if (!name || !*name) {
        b->pipeline[0] = '\0';
        return 0;
    }
    if (index_check_pipeline(name, strlen(name), d) < 0)
        return -1;
    memcpy(b->pipeline, name, strlen(name) + 1);
    return 0;
}

/* The pipeline recorded so far ("" for none). */
const char *index_builder_pipeline(const struct index_builder *b)
{
    return b->pipeline;
}

/* Record the shard (index.h): copy its statistics into one buffer. */
int index_builder_set_shard(struct index_builder *b, const struct index_shard *sh,
                            struct diag *d)
{
    size_t n = 2 * (size_t)sh->values + sh->axes;
    double *buf = malloc((n ? n : 1) * sizeof *buf);
    if (!buf)
        return diag_set(d, 0, "Out of memory for the shard's statistics.");
    memcpy(buf, sh->zcenter, sh->values * sizeof *buf);
    memcpy(buf + sh->values, sh->zinv, sh->values * sizeof *buf);
    memcpy(buf + 2 * (size_t)sh->values, sh->weights, sh->axes * sizeof *buf);
    free(b->shard_buf);
    b->shard_buf = buf;
    b->shard = *sh;
    b->shard.zcenter = buf;
    b->shard.zinv = buf + sh->values;
    b->shard.weights = buf + 2 * (size_t)sh->values;
    b->has_shard = 1;
    return 0;
}

/* Store floats (index.h): round what is there, and what comes. */
void index_builder_set_float32(struct index_builder *b)
{
    size_t n = (size_t)b->count * b->axes * b->dim;
    for (size_t i = 0; i < n; i++)
        b->vectors[i] = (float)b->vectors[i];
    b->float32 = 1;
}

/* The entries so far as an in-memory index (index.h). */
void index_builder_view(const struct index_builder *b, struct index *ix)
{
    memset(ix, 0, sizeof *ix);
    ix->count = b->count;
    ix->axes = b->axes;
    ix->dim = b->dim;
    ix->sim = b->sim;
    ix->kind = INDEX_KIND_SUMMARY;
    ix->vectors = b->vectors;
    if (b->layout.nblocks > 1) {
        ix->layout = b->layout;
        ix->rows = b->rows;
    } else {
        struct diag d;
        index_layout_single(&ix->layout, b->axes, b->dim);
        index_layout_rows(&ix->layout, &ix->rows, &d);  /* the entries passed it */
    }
}

/* Entry i's label. */
const char *index_builder_label(const struct index_builder *b, uint64_t i)
{
    return b->labels[i];
}

/* Record the similarity queries default to (idxbuild -s). */
void index_builder_set_sim(struct index_builder *b, enum index_sim sim)
{
    b->sim = sim;
}

/* Record the kind of vector the entries are (idxbuild --kind). */
void index_builder_set_kind(struct index_builder *b, enum index_kind kind)
{
    b->kind = kind;
}

/* The similarity recorded so far. */
enum index_sim index_builder_sim(const struct index_builder *b)
{
    return b->sim;
}

/* The number of entries added so far. */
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
    if (index_check_string(name, strlen(name), "name", NULL, d) < 0 ||
        index_check_string(label, strlen(label), "label", name, d) < 0)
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
    if (b->layout.nblocks > 1 && (k != 1 || n != b->rows.values || shares))
        return diag_set(d, 0, "Entry %s is %u x %u%s, but the index's blocks (%s) hold 1 x %u "
                        "values without shares.", name, k, n, shares ? " with shares" : "",
                        index_layout_format(&b->layout, 0, fb, sizeof fb), b->rows.values);
    if (b->count > 0 && (shares != NULL) != (b->shares_mode == 1))
        return diag_set(d, 0, "Entry %s %s variance shares, but entry %s%s %s; give every entry "
                        "shares (pcavec -s) or none.", name, shares ? "has" : "has no",
                        b->names[0], from(b->sources[0], fa, sizeof fa),
                        b->shares_mode == 1 ? "has" : "has none");
    for (uint32_t j = 0; shares && j < k; j++)
        if (!(shares[j] >= 0.0 && shares[j] <= 1.0))
            return diag_set(d, 0, "Entry %s's axis %u has variance share %g, outside [0, 1].",
                            name, j + 1, shares[j]);
    /* Each row is normalised on its own: the k rows of n values, or the
     * layout's rows.  Check them all first so a bad row changes nothing. */
    struct index_rows one, *rows = &b->rows;
    if (b->layout.nblocks <= 1) {
        struct index_layout l;
        index_layout_single(&l, k, n);
        if (index_layout_rows(&l, &one, d) < 0)
            return -1;
        rows = &one;
    }
    const char *what = b->layout.nblocks > 1 ? "row" : "axis";
    for (uint32_t j = 0; j < rows->n; j++) {
        double ss = 0.0;
        for (uint32_t c = 0; c < rows->len[j]; c++) {
            double v = axes[rows->off[j] + c];
            if (!isfinite(v))
                return diag_set(d, 0, "Entry %s's %s %u holds %g.", name, what, j + 1, v);
            ss += v * v;
        }
        if (ss == 0.0)
            return diag_set(d, 0, "Entry %s's %s %u is a zero vector; it has no direction.",
                            name, what, j + 1);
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
    for (uint32_t j = 0; j < rows->n; j++) {
        const double *src = axes + rows->off[j];
        double ss = 0.0;
        for (uint32_t c = 0; c < rows->len[j]; c++)
            ss += src[c] * src[c];
        double norm = normalise ? sqrt(ss) : 1.0;   /* divide: correctly rounded */
        for (uint32_t c = 0; c < rows->len[j]; c++)
            dst[rows->off[j] + c] = b->float32 ? (double)(float)(src[c] / norm) : src[c] / norm;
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
    char la[64], lb[64];
    if (b->count == 0 && !b->layout.nblocks && ix->layout.nblocks > 1 &&
        index_builder_set_layout(b, &ix->layout, d) < 0)
        return -1;
    struct index_layout mine;
    if (b->layout.nblocks > 1)
        mine = b->layout;
    else
        index_layout_single(&mine, b->count ? b->axes : ix->axes, b->count ? b->dim : ix->dim);
    if ((ix->layout.nblocks > 1 || b->layout.nblocks > 1) && !index_layout_equal(&mine, &ix->layout))
        return diag_set(d, 0, "The index's entries are laid out as %s, but this build's as %s; "
                        "an index holds one layout: its vectors must come from the same pipeline.",
                        index_layout_format(&ix->layout, 1, la, sizeof la),
                        index_layout_format(&mine, 1, lb, sizeof lb));
    for (uint64_t i = 0; i < ix->count; i++)
        if (builder_add(b, index_name(ix, i), index_label(ix, i), index_vector(ix, i),
                        ix->has_shares ? ix->shares + i * ix->axes : NULL, ix->axes, ix->dim,
                        replace, 0, d) < 0)
            return -1;
    return 0;
}

/* Add a range of an index's entries (index.h): an index in memory of
 * those entries alone, added whole. */
int index_builder_add_range(struct index_builder *b, const struct index *ix, uint64_t first,
                            uint64_t n, struct diag *d)
{
    struct index part = *ix;
    part.count = n;
    part.vectors = index_vector(ix, first);
    part.shares = ix->has_shares ? ix->shares + first * ix->axes : NULL;
    part.entries = ix->entries + first * ENTRY_SIZE;
    return index_builder_add_index(b, &part, 0, d);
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

/* n doubles as floats, a buffer at a time: into the CRC *crc (s NULL) or
 * the sink (finish with the last). */
static int floats_out(struct sink *s, const double *v, uint64_t n, int finish, uint32_t *crc)
{
    /* Large writes: the page cache then holds the file in large pages,
     * which a query maps and reads at twice the speed of small ones. */
    enum { CHUNK = 1 << 22 };
    float *buf = malloc(CHUNK * sizeof *buf);
    uint64_t done = 0;
    if (!buf)
        return -1;
    while (done < n) {
        size_t m = n - done < CHUNK ? (size_t)(n - done) : CHUNK;
        for (size_t i = 0; i < m; i++)
            buf[i] = (float)v[done + i];
        done += m;
        if (!s)
            *crc = crc32_fast(*crc, buf, m * sizeof *buf);
        else if (sink_write(s, buf, m * sizeof *buf, finish && done == n) < 0)
            break;
    }
    free(buf);
    return done < n ? -1 : 0;
}

/* Append n doubles (or u64s, as bits) little-endian at *p. */
static void put_doubles(unsigned char **p, const void *v, size_t n)
{
    const unsigned char *src = v;
    for (size_t i = 0; i < n; i++, *p += 8) {
        uint64_t bits;
        memcpy(&bits, src + 8 * i, 8);
        put64(*p, bits);
    }
}

/* The shard record, tag to statistics, at *q (size bytes of payload). */
static void put_shard(unsigned char **q, const struct index_shard *sh, uint64_t size)
{
    unsigned char *p = *q;
    put32(p, EXT_SHARD);
    put64(p + 8, size);
    p += EXT_RECORD_HEAD;
    head_put(p, sh, HEAD_FIELDS(shard_head));
    p += SHARD_HEAD;
    put_doubles(&p, sh->zcenter, sh->values);
    put_doubles(&p, sh->zinv, sh->values);
    put_doubles(&p, sh->weights, sh->axes);
    *q = p;
}

/* The extension area (index_format.h) of b into *out (malloc'ed; *size 0
 * and *out NULL when there is nothing to record). */
static int ext_build(const struct index_builder *b, const struct query_sim *zs,
                     unsigned char **out, uint32_t *size, struct diag *d)
{
    const struct index_layout *l = &b->layout;
    const struct index_learned *m = &b->learned;
    uint64_t lay = l->nblocks > 1 ? 8 + 16 * (uint64_t)l->nblocks : 0, learn = 0;
    if (b->has_learned)
        learn = LEARNED_HEAD + 8 * ((uint64_t)m->in_dim * (3 + m->out_dim) +
                                    (uint64_t)m->classes * (m->out_dim + 1) +
                                    b->count * m->out_dim);
    uint64_t pipe = strlen(b->pipeline);
    uint64_t shard = b->has_shard ? SHARD_HEAD + 8 * (2 * (uint64_t)b->shard.values +
                                                      b->shard.axes) : 0;
    uint64_t total = EXT_HEAD + (lay ? EXT_RECORD_HEAD + lay : 0) + (learn ? EXT_RECORD_HEAD + learn : 0) +
                     (pipe ? EXT_RECORD_HEAD + (pipe + 7) / 8 * 8 : 0);
    total += shard ? EXT_RECORD_HEAD + shard : 0;
    /* zcos's statistics, unless they would not fit: queries then compute
     * them as before the record existed. */
    uint64_t stats = zs ? STATS_HEAD + 8 * (2 * (uint64_t)zs->rows.values +
                                            b->count * zs->rows.n) : 0;
    if (stats && total + EXT_RECORD_HEAD + stats <= EXT_MAX_SIZE)
        total += EXT_RECORD_HEAD + stats;
    else
        stats = 0;
    *out = NULL;
    *size = 0;
    if (!lay && !learn && !pipe && !shard && !stats)
        return 0;
    if (total > EXT_MAX_SIZE)
        return diag_set(d, 0, "The learned similarity needs %llu bytes, more than an index "
                        "records (%u).", (unsigned long long)total, EXT_MAX_SIZE);
    unsigned char *p = calloc(1, (size_t)total), *q;
    if (!p)
        return diag_set(d, 0, "Out of memory for the index's extension records.");
    put32(p + 4, (lay != 0) + (learn != 0) + (pipe != 0) + (stats != 0) + (shard != 0));
    q = p + EXT_HEAD;
    if (lay) {
        put32(q, EXT_LAYOUT);
        put64(q + 8, lay);
        q += EXT_RECORD_HEAD;
        put32(q, l->nblocks);
        q += 8;
        for (uint32_t i = 0; i < l->nblocks; i++) {
            put32(q, l->rows[i]);
            put32(q + 4, l->cols[i]);
            q += 8;
            put_doubles(&q, &l->weight[i], 1);
        }
    }
    if (learn) {
        put32(q, EXT_LEARNED);
        put64(q + 8, learn);
        q += EXT_RECORD_HEAD;
        head_put(q, m, HEAD_FIELDS(learned_head));
        q += LEARNED_HEAD;
        put_doubles(&q, m->zcenter, m->in_dim);
        put_doubles(&q, m->zinv, m->in_dim);
        put_doubles(&q, m->center, m->in_dim);
        put_doubles(&q, m->proj, (size_t)m->out_dim * m->in_dim);
        put_doubles(&q, m->class_centre, (size_t)m->classes * m->out_dim);
        put_doubles(&q, m->class_entry, m->classes);
        put_doubles(&q, m->projected, (size_t)b->count * m->out_dim);
    }
    if (pipe) {     /* the name, then zeros (calloc) to the next multiple of 8 */
        put32(q, EXT_PIPELINE);
        put64(q + 8, pipe);
        memcpy(q + EXT_RECORD_HEAD, b->pipeline, (size_t)pipe);
        q += EXT_RECORD_HEAD + (pipe + 7) / 8 * 8;
    }
    if (stats) {
        put32(q, EXT_STATS);
        put64(q + 8, stats);
        q += EXT_RECORD_HEAD;
        put32(q, zs->rows.values);
        put32(q + 4, zs->rows.n);
        q += STATS_HEAD;
        put_doubles(&q, zs->center, zs->rows.values);
        put_doubles(&q, zs->inv_scale, zs->rows.values);
        put_doubles(&q, zs->znorm, (size_t)b->count * zs->rows.n);
    }
    if (shard)
        put_shard(&q, &b->shard, shard);
    put32(p, crc_of(p + 4, total - 4));
    *out = p;
    *size = (uint32_t)total;
    return 0;
}

/* Write the index; see index.h.  Output bytes depend only on the entries,
 * their order and the similarity (the gzip header has no time or name). */
int index_builder_write(struct index_builder *b, FILE *fp, int gzip, struct diag *d)
{
    if (b->count == 0)
        return diag_set(d, 0, "The index would be empty.");
    if (b->has_learned && b->learned_count != b->count)
        return diag_set(d, 0, "Entries were added after the similarity was learned.");
    if (HOST_BIG_ENDIAN)
        return diag_set(d, 0, "Indexes are little-endian; this big-endian host cannot write them.");
    int rc = -1;
    unsigned char *entries = NULL, *ext = NULL;
    uint32_t ext_size = 0;
    char *strings = NULL;
    struct strmap labels = {0, 0, NULL, NULL};
    struct sink *s = calloc(1, sizeof *s);
    uint64_t ssize = 0, scap = 0;
    struct query_sim zs;
    memset(&zs, 0, sizeof zs);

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
    h.minor = 0;        /* 2.0 unless the extensions below are written */
    h.dim = b->dim;
    h.axes = b->axes;
    h.count = b->count;
    h.sim = b->sim;
    h.flags = (b->shares_mode == 1 ? FLAG_SHARES : 0) | (b->float32 ? FLAG_FLOAT32 : 0);
    h.kind = b->kind != INDEX_KIND_UNKNOWN ? b->kind : index_kind_default(b->sim);
    const void *data[NSEC] = {entries, b->shares, b->vectors, strings};
    uint64_t size[NSEC] = {
        b->count * ENTRY_SIZE,
        b->shares_mode == 1 ? b->count * b->axes * 8 : 0,
        b->count * b->axes * b->dim * (b->float32 ? 4 : 8),
        ssize,
    };
    uint64_t off = HEADER_SIZE, nvalues = b->count * b->axes * b->dim;
    for (int i = 0; i < NSEC; i++) {
        off = (off + index_section_align[i] - 1) / index_section_align[i] * index_section_align[i];
        h.sec[i].off = off;
        h.sec[i].size = size[i];
        if (i == SEC_VECTORS && b->float32) {
            if (floats_out(NULL, b->vectors, nvalues, 0, &h.sec[i].crc) < 0)
                goto oom;
        } else
            h.sec[i].crc = crc_of(data[i], size[i]);
        off += size[i];
    }
    /* zcos's statistics, computed as a query of the index would (the
     * whole index's, for a shard), so that queries need not; not with a
     * learned similarity, which queries use instead. */
    int stats = b->sim == INDEX_SIM_ZCOS && !b->has_learned;
    if (stats) {
        struct index view;
        index_builder_view(b, &view);
        if (b->has_shard) {
            view.is_shard = 1;
            view.shard = b->shard;
        }
        if (query_sim_init(&zs, &view, INDEX_SIM_ZCOS, d) < 0)
            goto done;
    }
    /* Extension records (format 2.1): the layout, when there are blocks,
     * the learned similarity, the pipeline, the statistics, the shard. */
    if (ext_build(b, stats ? &zs : NULL, &ext, &ext_size, d) < 0)
        goto done;
    if (ext_size) {
        h.minor = 1;
        h.flags |= FLAG_EXTENSIONS;
        h.ext_size = ext_size;
    }
    if (b->float32)
        h.minor = VERSION_MINOR;
    unsigned char hdr[HEADER_SIZE];
    header_encode(&h, hdr);

    s->fp = fp;
    s->gzip = gzip;
    if (gzip && deflateInit2(&s->z, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
        goto oom;
    int bad = sink_write(s, hdr, HEADER_SIZE, 0) < 0;
    for (int i = 0; i < NSEC && !bad; i++)
        bad = sink_pad(s, index_section_align[i]) < 0 ||
              (i == SEC_VECTORS && b->float32
                   ? floats_out(s, b->vectors, nvalues, 0, NULL)
                   : sink_write(s, data[i], size[i], i == NSEC - 1 && !ext_size)) < 0;
    if (ext_size && !bad)
        bad = sink_pad(s, 8) < 0 || sink_write(s, ext, ext_size, 1) < 0;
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
    query_sim_free(&zs);
    strmap_free(&labels);
    free(entries);
    free(strings);
    free(s);
    free(ext);
    return rc;
}
