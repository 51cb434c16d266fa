/* index_inputs.c - the inputs of an index build and the build itself
 * (index_inputs.h): what idxbuild does between parsing its options and
 * writing the index. */
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include "index_inputs.h"
#include "npy.h"
#include "window.h"

/* Append path (copied) under label (borrowed: it must outlive s). */
static int index_inputs_add(struct index_inputs *s, const char *path, const char *label,
                            struct diag *d)
{
    if (s->n == s->cap) {
        size_t ncap = s->cap ? s->cap * 2 : 16;
        struct index_input *nv = realloc(s->v, ncap * sizeof *nv);
        if (!nv)
            return diag_set(d, 0, "Out of memory.");
        s->v = nv;
        s->cap = ncap;
    }
    if (!(s->v[s->n].path = strdup(path)))
        return diag_set(d, 0, "Out of memory.");
    s->v[s->n].name = NULL;
    s->v[s->n++].label = label;
    return 0;
}

/* 1 for the names a directory operand contributes: a vector file's
 * suffixes (index_stem strips them), no hidden files. */
static int is_vector_name(const char *name)
{
    static const char *const suffixes[] = {".vec", ".npy", ".vec.gz", ".npy.gz"};
    size_t len = strlen(name);
    if (name[0] == '.')
        return 0;
    for (int i = 0; i < 4; i++) {
        size_t sl = strlen(suffixes[i]);
        if (len > sl && strcmp(name + len - sl, suffixes[i]) == 0)
            return 1;
    }
    return 0;
}

/* qsort comparator: byte order of names, whatever the locale. */
static int cmp_name(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

/* Free the n names of a directory listing. */
static void free_names(char **names, size_t n)
{
    for (size_t i = 0; i < n; i++)
        free(names[i]);
    free(names);
}

/* Append the vector files of directory dir (names ending in .vec, .npy,
 * .vec.gz or .npy.gz, not hidden), in byte order of their names; a
 * directory without any is an error saying how else to name the inputs. */
static int index_inputs_add_dir(struct index_inputs *s, const char *dir, const char *label,
                                struct diag *d)
{
    DIR *dp = opendir(dir);
    if (!dp)
        return diag_set(d, 0, "Cannot read the directory: %s.", strerror(errno));
    char **names = NULL;
    size_t n = 0, cap = 0;
    struct dirent *de;
    while ((de = readdir(dp)) != NULL) {
        if (!is_vector_name(de->d_name))
            continue;
        if (n == cap) {
            cap = cap ? 2 * cap : 64;
            char **nn = realloc(names, cap * sizeof *nn);
            if (!nn)
                break;
            names = nn;
        }
        if (!(names[n] = strdup(de->d_name)))
            break;
        n++;
    }
    int oom = de != NULL;
    closedir(dp);
    if (oom) {
        free_names(names, n);
        return diag_set(d, 0, "Out of memory.");
    }
    if (n == 0)
        return diag_set(d, 0, "The directory holds no vector files (names ending in .vec, .npy, "
                        ".vec.gz or .npy.gz); name the files, or list them with -f LIST.");
    qsort(names, n, sizeof *names, cmp_name);
    size_t dl = strlen(dir);
    int rc = 0;
    for (size_t i = 0; i < n && rc == 0; i++) {
        char *path = malloc(dl + strlen(names[i]) + 2);
        if (!path) {
            rc = diag_set(d, 0, "Out of memory.");
            break;
        }
        sprintf(path, "%s%s%s", dir, dl && dir[dl - 1] == '/' ? "" : "/", names[i]);
        rc = index_inputs_add(s, path, label, d);
        free(path);
    }
    free_names(names, n);
    return rc;
}

/* An operand: a directory stands for its vector files (index_inputs.h). */
int index_inputs_add_operand(struct index_inputs *s, const char *path, const char *label,
                             struct diag *d)
{
    struct stat sb;
    if (stat(path, &sb) == 0 && S_ISDIR(sb.st_mode))
        return index_inputs_add_dir(s, path, label, d);
    return index_inputs_add(s, path, label, d);
}

/* Copy str into s->labels (the strings read from lists); NULL when out of
 * memory. */
static const char *keep_string(struct index_inputs *s, const char *str)
{
    /* Room doubles when the count reaches 0 or a power of 2: a list of
     * n lines costs O(n) copying, not O(n^2). */
    if ((s->nlabels & (s->nlabels - 1)) == 0) {
        char **nl = realloc(s->labels, (s->nlabels ? 2 * s->nlabels : 1) * sizeof *nl);
        if (!nl)
            return NULL;
        s->labels = nl;
    }
    if (!(s->labels[s->nlabels] = strdup(str)))
        return NULL;
    return s->labels[s->nlabels++];
}

/* Read FILE<TAB>LABEL[<TAB>NAME] lines; labels and names are copied into
 * s->labels. */
int index_inputs_read_list(struct index_inputs *s, struct input *in, struct diag *d)
{
    char *line, q[DIAG_QUOTE_MAX];
    size_t len;
    int rc;
    while ((rc = input_getline(in, &line, &len, INDEX_LIST_MAX_LINE, d)) > 0) {
        if (len == 0 || line[0] == '#')
            continue;
        char *tab = strchr(line, '\t');
        if (!tab)
            return diag_set(d, in->line, "The line %s has no tab; expected FILE<TAB>LABEL.",
                            diag_quote(q, line, len));
        *tab = '\0';
        const char *label = tab + 1, *name = NULL;
        if (tab == line)
            return diag_set(d, in->line, "The line has an empty FILE before its tab.");
        char *tab2 = strchr(label, '\t');
        if (tab2) {
            *tab2 = '\0';
            name = tab2 + 1;
            if (!*name || strchr(name, '\t'))
                return diag_set(d, in->line, "The name %s is empty or holds a tab; expected "
                                "FILE<TAB>LABEL or FILE<TAB>LABEL<TAB>NAME.",
                                diag_quote(q, name, strlen(name)));
        }
        if (!*label)
            return diag_set(d, in->line, "The label %s is empty or holds a tab; expected one "
                            "LABEL after the tab.", diag_quote(q, label, 0));
        if (!(label = keep_string(s, label)) || (name && !(name = keep_string(s, name))) ||
            index_inputs_add(s, line, label, d) < 0)
            return diag_set(d, in->line, "Out of memory.");
        s->v[s->n - 1].name = name;
    }
    return rc < 0 ? -1 : 0;
}

/* Release the inputs and the labels copied from lists. */
void index_inputs_free(struct index_inputs *s)
{
    for (size_t i = 0; i < s->n; i++)
        free(s->v[i].path);
    free(s->v);
    for (size_t i = 0; i < s->nlabels; i++)
        free(s->labels[i]);
    free(s->labels);
    memset(s, 0, sizeof *s);
}

/* ------------------------------------------------------------ the build */

/* Decide the kind if nothing has yet; from + path say what decided it. */
static void decide_kind(struct index_build *bd, enum index_kind kind, const char *from,
                        const char *path)
{
    if (bd->kind >= 0)
        return;
    bd->kind = (int)kind;
    snprintf(bd->kind_from, sizeof bd->kind_from, "%s%s", from, path ? path : "");
}

/* Start a build (index_inputs.h). */
int index_build_init(struct index_build *bd, int sim, int kind, const char *sim_arg,
                     int replace, int windows, struct diag *d)
{
    memset(bd, 0, sizeof *bd);
    bd->replace = replace;
    bd->windows = windows;
    bd->sim_given = sim >= 0;
    bd->kind = kind;
    if (kind >= 0)
        snprintf(bd->kind_from, sizeof bd->kind_from, "--kind");
    else if (sim >= 0)
        decide_kind(bd, index_kind_default((enum index_sim)sim), "the default of -s ", sim_arg);
    if (!(bd->b = index_builder_new()))
        return diag_set(d, 0, "Out of memory.");
    if (sim >= 0)
        index_builder_set_sim(bd->b, (enum index_sim)sim);
    return 0;
}

/* --pipeline (index_inputs.h). */
int index_build_set_pipeline(struct index_build *bd, const char *name, struct diag *d)
{
    if (index_builder_set_pipeline(bd->b, name, d) < 0)
        return -1;
    bd->pipeline_from = "--pipeline";
    return 0;
}

/* What a file holds, judged by its first bytes (after gzip inflation):
 * 1 for an index, 0 for a .npy file, -1 (an error) for anything else. */
static int is_index_file(const char *path, struct diag *d)
{
    struct input in;
    unsigned char head[8];
    char q[DIAG_QUOTE_MAX];
    if (input_open(&in, path, d) < 0)
        return -1;
    ssize_t got = input_read(&in, head, sizeof head, d);
    input_close(&in);
    if (got < 0)
        return -1;
    if (got == 0)
        return diag_set(d, 0, "The file is empty; expected a .npy vector file or an index.");
    if (index_is_magic(head, (size_t)got))
        return 1;
    if (got >= 6 && memcmp(head, "\x93NUMPY", 6) == 0)
        return 0;
    return diag_set(d, 0, "The file is neither a .npy vector file nor a mocapidx index (it "
                    "starts with %s).", diag_quote(q, (const char *)head, (size_t)got));
}

/* The k x n rows at v must be of the build's kind (deciding it when
 * nothing has): orthogonal for axes, not for summary rows. */
static int check_kind(struct index_build *bd, const double *v, size_t k, size_t n,
                      struct diag *d)
{
    decide_kind(bd, INDEX_KIND_AXES, "the default without -s or --kind", NULL);
    if (k >= 2 && index_rows_orthogonal(v, (uint32_t)k, (uint32_t)n) !=
                      (bd->kind == INDEX_KIND_AXES))
        return diag_set(d, 0, bd->kind == INDEX_KIND_AXES
                        ? "The %zu rows are not orthogonal, so they are summary rows "
                          "(matstat), not principal axes; build with --kind summary (or -s zcos)."
                        : "The %zu rows are orthogonal: they are principal axes (pcavec), not "
                          "summary rows; build with --kind axes and -s first, kwas or eros.", k);
    return 0;
}

/* "W1,W2,...": the weights of --blocks. */
int index_parse_weights(const char *s, double *w, uint32_t *n, struct diag *d)
{
    char q[DIAG_QUOTE_MAX];
    const char *p = s;
    *n = 0;
    for (;;) {
        char *end;
        errno = 0;
        double v = strtod(p, &end);
        if (end == p || errno || !isfinite(v) || v <= 0 || (*end && *end != ','))
            return diag_set(d, 0, "The block weights %s are not a comma-separated list of "
                            "positive numbers.", diag_quote(q, s, strlen(s)));
        if (*n == INDEX_MAX_BLOCKS)
            return diag_set(d, 0, "The block weights %s name more than %u blocks.",
                            diag_quote(q, s, strlen(s)), INDEX_MAX_BLOCKS);
        w[(*n)++] = v;
        if (!*end)
            return 0;
        p = end + 1;
    }
}

/* --blocks: n arrays per vector file, their weights (index_inputs.h). */
int index_build_set_blocks(struct index_build *bd, const double *w, uint32_t n,
                           struct diag *d)
{
    if (bd->sim_given && index_builder_sim(bd->b) != INDEX_SIM_ZCOS)
        return diag_set(d, 0, "Entries of several blocks are compared by zcos only, not %s; "
                        "leave -s out or give -s zcos.", index_sim_name(index_builder_sim(bd->b)));
    if (bd->kind == INDEX_KIND_AXES)
        return diag_set(d, 0, "Blocks are summary rows (matstat), not principal axes "
                        "(--kind axes).");
    memset(&bd->layout, 0, sizeof bd->layout);
    if (n > 1) {
        bd->layout.nblocks = n;
        memcpy(bd->layout.weight, w, n * sizeof *w);
    }
    decide_kind(bd, INDEX_KIND_SUMMARY, "--blocks", NULL);
    if (!bd->sim_given) {
        index_builder_set_sim(bd->b, INDEX_SIM_ZCOS);
        bd->sim_given = 1;
    }
    return 0;
}

/* --blocks: the layout is known (bd->layout's sizes): give it to the
 * builder and make room for one packed entry; on failure the sizes are
 * forgotten again. */
static int read_blocks_layout(struct index_build *bd, struct diag *d)
{
    struct index_rows r;
    d->msg[0] = '\0';
    if (index_layout_rows(&bd->layout, &r, d) < 0 || index_builder_set_layout(bd->b, &bd->layout, d) < 0 ||
        !(bd->packed = malloc((size_t)r.values * sizeof *bd->packed))) {
        memset(bd->layout.rows, 0, sizeof bd->layout.rows);
        return d->msg[0] ? -1 : diag_set(d, 0, "Out of memory.");
    }
    return 0;
}

/* --blocks: one entry's blocks (bd->blk), the first entry fixing their
 * sizes, checked and packed into bd->packed, block after block. */
static int pack_blocks(struct index_build *bd, struct diag *d)
{
    struct index_layout *l = &bd->layout;
    char lay[256];
    int first = l->rows[0] == 0;
    for (uint32_t b = 0; b < l->nblocks; b++) {
        const struct matrix *m = &bd->blk[b];
        if (first) {
            l->rows[b] = (uint32_t)(m->rows > UINT32_MAX ? UINT32_MAX : m->rows);
            l->cols[b] = (uint32_t)(m->cols > UINT32_MAX ? UINT32_MAX : m->cols);
        } else if (m->rows != l->rows[b] || m->cols != l->cols[b]) {
            return diag_set(d, 0, "Block %u is %zu x %zu, but the entries' blocks are %s; an "
                            "index holds one layout: its vectors must come from the same "
                            "pipeline.", b + 1, m->rows, m->cols,
                            index_layout_format(l, 0, lay, sizeof lay));
        }
    }
    if (first && read_blocks_layout(bd, d) < 0)
        return -1;
    double *p = bd->packed;
    for (uint32_t b = 0; b < l->nblocks; b++) {
        size_t len = bd->blk[b].rows * bd->blk[b].cols;
        memcpy(p, bd->blk[b].data, len * sizeof *p);
        p += len;
    }
    return 0;
}

/* --blocks: the rest of a vector file after its first array (bd->blk[0]):
 * one array per block; then the blocks packed (pack_blocks). */
static int read_blocks(struct index_build *bd, struct diag *d)
{
    const struct index_layout *l = &bd->layout;
    for (uint32_t b = 1; b <= l->nblocks; b++) {
        int got = npy_read(&bd->in, b < l->nblocks ? &bd->blk[b] : &bd->extra, d);
        if (got < 0)
            return -1;
        if (b == l->nblocks ? got : !got)
            return diag_set(d, 0, "The file holds %s arrays; with --blocks every vector file "
                            "holds %u, one per block.", got ? "more than these" : "fewer",
                            l->nblocks);
    }
    return pack_blocks(bd, d);
}

/* --blocks: check the summary kind of every block of bd->blk; the message
 * names the block. */
static int check_blocks_kind(struct index_build *bd, struct diag *d)
{
    for (uint32_t b = 0; b < bd->layout.nblocks; b++)
        if (check_kind(bd, bd->blk[b].data, bd->blk[b].rows, bd->blk[b].cols, d) < 0) {
            char msg[sizeof d->msg];
            snprintf(msg, sizeof msg, "%s", d->msg);
            return diag_set(d, 0, "Block %u: %s", b + 1, msg);
        }
    return 0;
}

/* Name the entry of the open vector file after it and add values (k x n)
 * with shares (or NULL) to the build. */
static int add_file_entry(struct index_build *bd, const struct index_input *src,
                          const double *values, const double *shares, size_t k, size_t n,
                          struct diag *d)
{
    input_close(&bd->in);
    bd->in_open = 0;
    bd->name = src->name ? strdup(src->name) : index_stem(src->path);
    if (!bd->name || index_builder_set_source(bd->b, src->path) < 0)
        return diag_set(d, 0, "Out of memory.");
    if (index_builder_add(bd->b, bd->name, src->label, values, shares, (uint32_t)k,
                          (uint32_t)n, bd->replace, d) < 0)
        return -1;
    free(bd->name);
    bd->name = NULL;
    return 0;
}

/* --blocks: a vector file of one array per block (index_build_set_blocks),
 * each of summary rows. */
static int add_blocks_file(struct index_build *bd, const struct index_input *src,
                           struct diag *d)
{
    int got = npy_read(&bd->in, &bd->blk[0], d);
    if (got <= 0)
        return got < 0 ? -1 : diag_set(d, 0, "The file holds no array.");
    if (read_blocks(bd, d) < 0 || check_blocks_kind(bd, d) < 0)
        return -1;
    for (uint32_t b = 0; b < bd->layout.nblocks; b++)
        matrix_free(&bd->blk[b]);
    struct index_rows r;
    index_layout_rows(&bd->layout, &r, d);      /* checked by read_blocks */
    return add_file_entry(bd, src, bd->packed, NULL, 1, r.values, d);
}

/* Read a vector file: a k x n array, optionally a 1 x k shares array. */
static int add_vector_file(struct index_build *bd, const struct index_input *src,
                           struct diag *d)
{
    if (input_open(&bd->in, src->path, d) < 0)
        return -1;
    bd->in_open = 1;
    if (bd->layout.nblocks > 1)
        return add_blocks_file(bd, src, d);
    if (npy_read(&bd->in, &bd->axes, d) < 0)
        return -1;
    size_t k = bd->axes.rows, n = bd->axes.cols;
    int more = npy_read(&bd->in, &bd->shares, d);
    if (more < 0)
        return -1;
    if (more && (bd->shares.rows != 1 || bd->shares.cols != k))
        return diag_set(d, 0, "The second array is %zu x %zu; after %zu axes it must be the "
                        "1 x %zu variance shares.", bd->shares.rows, bd->shares.cols, k, k);
    int third = more ? npy_read(&bd->in, &bd->extra, d) : 0;
    if (third < 0)
        return -1;
    if (third)
        return diag_set(d, 0, "The file holds a third array; a vector file is one k x n "
                        "array and, optionally, its 1 x k variance shares.");
    if (k > INDEX_MAX_AXES || n > INDEX_MAX_DIM)
        return diag_set(d, 0, "The vectors are %zu x %zu; an index allows at most %u axes "
                        "of %u values.", k, n, INDEX_MAX_AXES, INDEX_MAX_DIM);
    if (check_kind(bd, bd->axes.data, k, n, d) < 0)
        return -1;
    if (add_file_entry(bd, src, bd->axes.data, more ? bd->shares.data : NULL, k, n, d) < 0)
        return -1;
    matrix_free(&bd->axes);
    matrix_free(&bd->shares);
    return 0;
}

/* -W: the windows of a window file become entries NAME@START-END. */
static int add_window_file(struct index_build *bd, const struct index_input *src,
                           struct diag *d)
{
    if (input_open(&bd->in, src->path, d) < 0)
        return -1;
    bd->in_open = 1;
    uint32_t nblocks = bd->layout.nblocks > 1 ? bd->layout.nblocks : 1;
    size_t nwin;
    if (window_read_file(&bd->in, nblocks, &bd->wvecs, &nwin, &bd->extra, d) < 0)
        return -1;
    bd->nwvecs = nwin * nblocks;        /* the arrays to free */
    input_close(&bd->in);
    bd->in_open = 0;
    const struct matrix *v = bd->wvecs;
    if (nblocks == 1 && (v[0].rows > INDEX_MAX_AXES || v[0].cols > INDEX_MAX_DIM))
        return diag_set(d, 0, "The window vectors are %zu x %zu; an index allows at most %u "
                        "axes of %u values.", v[0].rows, v[0].cols, INDEX_MAX_AXES, INDEX_MAX_DIM);
    char *base = src->name ? strdup(src->name) : index_stem(src->path);
    if (!base || index_builder_set_source(bd->b, src->path) < 0) {
        free(base);
        return diag_set(d, 0, "Out of memory.");
    }
    int rc = 0;
    for (size_t i = 0; i < nwin && rc == 0; i++) {
        const double *values = v[i].data;
        uint32_t k = (uint32_t)v[i].rows, n = (uint32_t)v[i].cols;
        if (nblocks > 1) {
            /* Window i's blocks, borrowed from bd->wvecs (not freed here). */
            for (uint32_t b = 0; b < nblocks; b++)
                bd->blk[b] = v[(size_t)b * nwin + i];
            struct index_rows r;
            rc = pack_blocks(bd, d) < 0 || check_blocks_kind(bd, d) < 0 ? -1 : 0;
            memset(bd->blk, 0, sizeof bd->blk);
            if (rc < 0) {
                char msg[sizeof d->msg];
                snprintf(msg, sizeof msg, "%s", d->msg);
                rc = diag_set(d, 0, "Window %zu: %s", i + 1, msg);
                break;
            }
            index_layout_rows(&bd->layout, &r, d);      /* checked by pack_blocks */
            values = bd->packed;
            k = 1;
            n = r.values;
        } else if ((rc = check_kind(bd, v[i].data, v[i].rows, v[i].cols, d)) < 0) {
            break;
        }
        char *name = window_entry_name(base, (uint64_t)MATRIX_AT(&bd->extra, i, 0),
                                       (uint64_t)MATRIX_AT(&bd->extra, i, 1));
        rc = name ? index_builder_add(bd->b, name, src->label, values, NULL, k, n,
                                      bd->replace, d)
                  : diag_set(d, 0, "Out of memory.");
        free(name);
    }
    free(base);
    window_vectors_free(bd->wvecs, bd->nwvecs);
    bd->wvecs = NULL;
    bd->nwvecs = 0;
    matrix_free(&bd->extra);
    return rc;
}

/* Add every entry of an index; the first index read decides the recorded
 * similarity unless -s gave one.  where is its name in messages. */
static int add_index(struct index_build *bd, const char *path, const char *where,
                     struct diag *d)
{
    struct index *ix = &bd->ix;
    if (index_open(ix, path, d) < 0)
        return -1;
    bd->ix_open = 1;
    if (!bd->sim_given) {
        if (!bd->sim_from) {
            index_builder_set_sim(bd->b, ix->sim);
            bd->sim_from = where;
        } else if (ix->sim != index_builder_sim(bd->b)) {
            return diag_set(d, 0, "The index records similarity %s, but %s records %s; choose "
                            "one with -s.", index_sim_name(ix->sim), bd->sim_from,
                            index_sim_name(index_builder_sim(bd->b)));
        }
    }
    const char *pipeline = index_builder_pipeline(bd->b);
    if (ix->pipeline[0] && !pipeline[0]) {
        if (index_builder_set_pipeline(bd->b, ix->pipeline, d) < 0)
            return -1;
        bd->pipeline_from = where;
    } else if (ix->pipeline[0] && strcmp(ix->pipeline, pipeline) != 0) {
        return diag_set(d, 0, "The index records pipeline '%s', but this build's is '%s' (from "
                        "%s); an index holds the vectors of one pipeline.", ix->pipeline,
                        pipeline, bd->pipeline_from);
    }
    decide_kind(bd, ix->kind, "the kind of ", where);
    if (ix->kind != (enum index_kind)bd->kind)
        return diag_set(d, 0, "The index holds %s vectors, but this build holds %s (%s); an "
                        "index holds one kind: its vectors must come from the same pipeline.",
                        index_kind_name(ix->kind), index_kind_name((enum index_kind)bd->kind),
                        bd->kind_from);
    /* Floats cannot give back the digits they lost, so one float32 index
     * makes the whole build float32 (mocapidx-index(5)). */
    if (ix->float32)
        index_builder_set_float32(bd->b);
    if (index_builder_set_source(bd->b, where) < 0)
        return diag_set(d, 0, "Out of memory.");
    /* --blocks and an index before any vector file: the index's block
     * sizes with --blocks's weights, which the builder then compares. */
    struct index_layout *l = &bd->layout;
    if (l->nblocks > 1 && l->rows[0] == 0 && ix->layout.nblocks == l->nblocks) {
        memcpy(l->rows, ix->layout.rows, sizeof l->rows);
        memcpy(l->cols, ix->layout.cols, sizeof l->cols);
        if (read_blocks_layout(bd, d) < 0)
            return -1;
    }
    if (index_builder_add_index(bd->b, ix, bd->replace, d) < 0)
        return -1;
    index_close(ix);
    bd->ix_open = 0;
    return 0;
}

/* The name standard input goes by in messages (as cli_input_name). */
#define STDIN_NAME "(standard input)"

/* Add one input; bd->where names it after a failure. */
int index_build_add(struct index_build *bd, const struct index_input *src, struct diag *d)
{
    if (strcmp(src->path, "-") == 0) {
        bd->where = STDIN_NAME;
        return add_index(bd, NULL, STDIN_NAME, d);
    }
    bd->where = src->path;
    int is_index = is_index_file(src->path, d);
    if (is_index < 0)
        return -1;
    if (is_index)
        return add_index(bd, src->path, src->path, d);
    return bd->windows ? add_window_file(bd, src, d) : add_vector_file(bd, src, d);
}

/* -a: the entries of the index being appended to. */
int index_build_append(struct index_build *bd, const char *path, struct diag *d)
{
    struct stat sb;
    bd->where = path;
    if (stat(path, &sb) != 0) {
        if (errno == ENOENT)
            return 0;
        return diag_set(d, 0, "Cannot read the index to append to: %s.", strerror(errno));
    }
    return add_index(bd, path, path, d);
}

/* The last check, then the kind is recorded. */
int index_build_finish(struct index_build *bd, struct diag *d)
{
    bd->where = bd->sim_from;
    if (index_builder_sim(bd->b) == INDEX_SIM_ZCOS && bd->kind == INDEX_KIND_AXES)
        return diag_set(d, 0, "The index records similarity zcos, which compares summary rows, "
                        "but this build holds principal axes (%s); choose first, kwas or eros "
                        "with -s.", bd->kind_from);
    bd->where = NULL;
    index_builder_set_kind(bd->b, (enum index_kind)bd->kind);
    return 0;
}

/* Release everything the build holds. */
void index_build_free(struct index_build *bd)
{
    if (bd->in_open)
        input_close(&bd->in);
    if (bd->ix_open)
        index_close(&bd->ix);
    matrix_free(&bd->axes);
    matrix_free(&bd->shares);
    matrix_free(&bd->extra);
    for (uint32_t b = 0; b < INDEX_MAX_BLOCKS; b++)
        matrix_free(&bd->blk[b]);
    free(bd->packed);
    if (bd->wvecs)
        window_vectors_free(bd->wvecs, bd->nwvecs);
    free(bd->name);
    index_builder_free(bd->b);
    memset(bd, 0, sizeof *bd);
}
