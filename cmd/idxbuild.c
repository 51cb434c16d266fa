/* idxbuild - vector files and indexes in, one index file out. */
#include <dirent.h>
#include <errno.h>
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include "cli.h"
#include "index.h"
#include "io.h"
#include "npy.h"
#include "window.h"

#define DEFAULT_LABEL "-"
#define MAX_LIST_LINE 8192

/* Full help on stdout for --help (status 0), the hint otherwise. */
static void usage(int status)
{
    if (status != 0) {
        cli_try_help();
        exit(status);
    }
    printf("Usage: %s -o INDEX [OPTION]... [-l LABEL] FILE|DIR... [-l LABEL FILE...]\n"
           "   or: %s --list INDEX\n"
           "   or: %s --info INDEX\n"
           "Build one index from vector files (a k x n .npy matrix of unit axes, such\n"
           "as pcavec writes, optionally followed by its 1 x k variance shares; gzip\n"
           "read transparently) and from other indexes (merged entry by entry, with\n"
           "their own names and labels).  A file is recognised as an index by its\n"
           "content, not its name.  A directory stands for its vector files: the names\n"
           "ending in .vec, .npy, .vec.gz or .npy.gz, not starting with '.', in byte\n"
           "order.  Entries keep the order of the command line.\n"
           "\n"
           "  -o, --output=INDEX  the index to write (required), atomically: a\n"
           "                      failed or killed build leaves any old INDEX as it was\n"
           "  -l, --label=LABEL   label the vector files that follow (default '-')\n"
           "  -f, --files=LIST    read 'FILE<TAB>LABEL' lines from LIST ('-': standard\n"
           "                      input); blank lines and lines starting with # are skipped\n"
           "  -a, --append        start from the entries of INDEX (if it exists)\n"
           "      --replace       a name already present is replaced in place instead\n"
           "                      of being an error\n"
           "  -s, --sim=SIM       record the similarity queries default to: first\n"
           "                      (default), kwas, eros or zcos; without -s, the similarity\n"
           "                      recorded in the first index read is kept\n"
           "  -k, --kind=KIND     what the vectors are: axes (principal axes, pcavec) or\n"
           "                      summary (pcavec --summary); default summary with -s\n"
           "                      zcos, axes otherwise, or the first index read's kind\n"
           "  -W, --windows       the vector files are window files (examples/windows):\n"
           "                      N window vectors, then their N x 2 [start, end)\n"
           "                      frames; window i becomes the entry NAME@START-END\n"
           "  -z, --gzip          write the index gzip-compressed\n"
           "      --list          print each entry of INDEX: name, label, shares (TSV)\n"
           "      --info          print INDEX's entry count, sizes, similarity, kind and,\n"
           "                      if any, its window entries (NAME@START-END) and takes\n"
           "  -h, --help          show this help and exit\n"
           "      --version       show the version and exit\n"
           "\n"
           "An entry is named after its file, without directory and without .gz, .vec\n"
           "and .npy suffixes (walk01.vec.gz: walk01).\n"
           "\n"
           "Exit status: 0 success, 1 bad input or failed write, 2 usage error.\n",
           cli_program, cli_program, cli_program);
    exit(0);
}

/* One input named on the command line or in a list. */
struct source {
    char *path;
    const char *label;
};

struct sources {
    struct source *v;
    size_t n, cap;
};

/* What the program holds while it runs.  File scope, so that memory is
 * still reachable (and freed by the system) when an error exits early. */
static struct {
    struct sources srcs;
    char **list_labels;
    size_t nlist_labels;
    struct index_builder *builder;
    struct input in;            /* the vector file or list being read */
    struct matrix axes, shares, extra;
    char *name;
    struct index ix;            /* the index being merged or shown */
} st;

/* Release everything in st (at the normal end of main). */
static void release(void)
{
    index_builder_free(st.builder);
    for (size_t i = 0; i < st.srcs.n; i++)
        free(st.srcs.v[i].path);
    free(st.srcs.v);
    for (size_t i = 0; i < st.nlist_labels; i++)
        free(st.list_labels[i]);
    free(st.list_labels);
}

/* Append an input (path copied; label borrowed from argv or a copy). */
static void add_source(struct sources *s, const char *path, const char *label)
{
    if (s->n == s->cap) {
        s->cap = s->cap ? s->cap * 2 : 16;
        s->v = realloc(s->v, s->cap * sizeof *s->v);
        if (!s->v)
            cli_die(NULL, 0, "Out of memory.");
    }
    s->v[s->n].path = strdup(path);
    s->v[s->n].label = label;
    if (!s->v[s->n].path)
        cli_die(NULL, 0, "Out of memory.");
    s->n++;
}

/* 1 for the names a directory operand contributes: a vector file's
 * suffixes (entry_name strips them), no hidden files. */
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

/* Add the vector files of directory dir, sorted, under label; a directory
 * without any is an error that says how else to name the inputs. */
static void add_dir(struct sources *s, const char *dir, const char *label)
{
    DIR *dp = opendir(dir);
    if (!dp)
        cli_die(dir, 0, "Cannot read the directory: %s.", strerror(errno));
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
                cli_die(NULL, 0, "Out of memory.");
            names = nn;
        }
        if (!(names[n++] = strdup(de->d_name)))
            cli_die(NULL, 0, "Out of memory.");
    }
    closedir(dp);
    if (n == 0)
        cli_die(dir, 0, "The directory holds no vector files (names ending in .vec, .npy, "
                ".vec.gz or .npy.gz); name the files, or list them with -f LIST.");
    qsort(names, n, sizeof *names, cmp_name);
    size_t dl = strlen(dir);
    for (size_t i = 0; i < n; i++) {
        char *path = malloc(dl + strlen(names[i]) + 2);
        if (!path)
            cli_die(NULL, 0, "Out of memory.");
        sprintf(path, "%s%s%s", dir, dl && dir[dl - 1] == '/' ? "" : "/", names[i]);
        add_source(s, path, label);
        free(path);
        free(names[i]);
    }
    free(names);
}

/* Read -f LIST: FILE<TAB>LABEL lines.  Labels are kept in *labels so they
 * can be freed at the end. */
static void read_list(struct sources *s, const char *list, char ***labels, size_t *nlabels)
{
    struct input *inp = &st.in;
    struct diag d = {0, ""};
    const char *name = cli_input_name(list);
    char *line, q[DIAG_QUOTE_MAX];
    size_t len;
    int rc;
    if (input_open(inp, list, &d) < 0)
        cli_fail(name, &d);
    while ((rc = input_getline(inp, &line, &len, MAX_LIST_LINE, &d)) > 0) {
        if (len == 0 || line[0] == '#')
            continue;
        char *tab = strchr(line, '\t');
        if (!tab)
            cli_die(name, inp->line, "The line %s has no tab; expected FILE<TAB>LABEL.",
                    diag_quote(q, line, len));
        *tab = '\0';
        const char *label = tab + 1;
        if (tab == line)
            cli_die(name, inp->line, "The line has an empty FILE before its tab.");
        if (!*label || strchr(label, '\t'))
            cli_die(name, inp->line, "The label %s is empty or holds a tab; expected one LABEL "
                    "after the tab.", diag_quote(q, label, strlen(label)));
        char **nl = realloc(*labels, (*nlabels + 1) * sizeof *nl);
        if (!nl || !(nl[*nlabels] = strdup(label)))
            cli_die(name, inp->line, "Out of memory.");
        *labels = nl;
        add_source(s, line, nl[(*nlabels)++]);
    }
    if (rc < 0)
        cli_fail(name, &d);
    input_close(inp);
}

/* The entry name for a vector file: base name minus .gz, then .vec/.npy. */
static char *entry_name(const char *path)
{
    char *name = index_stem(path);
    if (!name)
        cli_die(NULL, 0, "Out of memory.");
    return name;
}

/* What a file holds, judged by its first bytes (after gzip inflation). */
enum kind { KIND_INDEX, KIND_NPY };

static enum kind file_kind(const char *path)
{
    struct input in;
    struct diag d = {0, ""};
    unsigned char head[8];
    char q[DIAG_QUOTE_MAX];
    if (input_open(&in, path, &d) < 0)
        cli_fail(path, &d);
    ssize_t got = input_read(&in, head, sizeof head, &d);
    input_close(&in);
    if (got < 0)
        cli_fail(path, &d);
    if (got == 0)
        cli_die(path, 0, "The file is empty; expected a .npy vector file or an index.");
    if (index_is_magic(head, (size_t)got))
        return KIND_INDEX;
    if (got >= 6 && memcmp(head, "\x93NUMPY", 6) == 0)
        return KIND_NPY;
    cli_die(path, 0, "The file is neither a .npy vector file nor a mocapidx index (it starts "
            "with %s).", diag_quote(q, (const char *)head, (size_t)got));
}

/* The kind of vector the build holds: from --kind, from -s, or decided by
 * the first input read (an index's recorded kind; axes for a vector file);
 * from says which, for messages. */
struct build_kind {
    int kind;                   /* -1 until decided */
    char from[300];
};

/* Decide the kind if nothing has yet. */
static void decide_kind(struct build_kind *bk, enum index_kind kind, const char *from,
                        const char *path)
{
    if (bk->kind >= 0)
        return;
    bk->kind = kind;
    snprintf(bk->from, sizeof bk->from, "%s%s", from, path ? path : "");
}

/* The k x n rows at v of src must be of the build's kind (deciding it
 * when nothing has): orthogonal for axes, not for summary rows. */
static void check_kind(const struct source *src, const double *v, size_t k, size_t n,
                       struct build_kind *bk)
{
    decide_kind(bk, INDEX_KIND_AXES, "the default without -s or --kind", NULL);
    int kind = bk->kind;
    if (k >= 2 && index_rows_orthogonal(v, (uint32_t)k, (uint32_t)n) != (kind == INDEX_KIND_AXES))
        cli_die(src->path, 0, kind == INDEX_KIND_AXES
                ? "The %zu rows are not orthogonal, so they are summary rows (pcavec --summary), "
                  "not principal axes; build with --kind summary (or -s zcos)."
                : "The %zu rows are orthogonal: they are principal axes (pcavec), not summary "
                  "rows; build with --kind axes and -s first, kwas or eros.", k);
}

/* Add one vector file: a k x n array, optionally a 1 x k shares array. */
static void add_vector_file(struct index_builder *b, const struct source *src, int replace,
                            struct build_kind *bk)
{
    struct diag d = {0, ""};
    if (input_open(&st.in, src->path, &d) < 0 || npy_read(&st.in, &st.axes, &d) < 0)
        cli_fail(src->path, &d);
    size_t k = st.axes.rows, n = st.axes.cols;
    int more = npy_read(&st.in, &st.shares, &d);
    if (more < 0)
        cli_fail(src->path, &d);
    if (more && (st.shares.rows != 1 || st.shares.cols != k))
        cli_die(src->path, 0, "The second array is %zu x %zu; after %zu axes it must be the "
                "1 x %zu variance shares.", st.shares.rows, st.shares.cols, k, k);
    int third = more ? npy_read(&st.in, &st.extra, &d) : 0;
    if (third < 0)
        cli_fail(src->path, &d);
    if (third)
        cli_die(src->path, 0, "The file holds a third array; a vector file is one k x n "
                "array and, optionally, its 1 x k variance shares.");
    input_close(&st.in);
    if (k > INDEX_MAX_AXES || n > INDEX_MAX_DIM)
        cli_die(src->path, 0, "The vectors are %zu x %zu; an index allows at most %u axes "
                "of %u values.", k, n, INDEX_MAX_AXES, INDEX_MAX_DIM);
    check_kind(src, st.axes.data, k, n, bk);
    st.name = entry_name(src->path);
    if (index_builder_set_source(b, src->path) < 0)
        cli_die(NULL, 0, "Out of memory.");
    if (index_builder_add(b, st.name, src->label, st.axes.data, more ? st.shares.data : NULL,
                          (uint32_t)k, (uint32_t)n, replace, &d) < 0)
        cli_fail(src->path, &d);
    free(st.name);
    st.name = NULL;
    matrix_free(&st.axes);
    matrix_free(&st.shares);
}

/* -W: add the windows of a window file as entries NAME@START-END. */
static void add_window_file(struct index_builder *b, const struct source *src, int replace,
                            struct build_kind *bk)
{
    struct diag d = {0, ""};
    struct matrix *v;
    size_t n;
    if (input_open(&st.in, src->path, &d) < 0 ||
        window_read_file(&st.in, &v, &n, &st.extra, &d) < 0)
        cli_fail(src->path, &d);
    input_close(&st.in);
    if (v[0].rows > INDEX_MAX_AXES || v[0].cols > INDEX_MAX_DIM)
        cli_die(src->path, 0, "The window vectors are %zu x %zu; an index allows at most %u "
                "axes of %u values.", v[0].rows, v[0].cols, INDEX_MAX_AXES, INDEX_MAX_DIM);
    char *base = entry_name(src->path);
    if (index_builder_set_source(b, src->path) < 0)
        cli_die(NULL, 0, "Out of memory.");
    for (size_t i = 0; i < n; i++) {
        check_kind(src, v[i].data, v[i].rows, v[i].cols, bk);
        st.name = window_entry_name(base, (uint64_t)MATRIX_AT(&st.extra, i, 0),
                                    (uint64_t)MATRIX_AT(&st.extra, i, 1));
        if (!st.name)
            cli_die(NULL, 0, "Out of memory.");
        if (index_builder_add(b, st.name, src->label, v[i].data, NULL, (uint32_t)v[i].rows,
                              (uint32_t)v[i].cols, replace, &d) < 0)
            cli_fail(src->path, &d);
        free(st.name);
        st.name = NULL;
    }
    free(base);
    window_vectors_free(v, n);
    matrix_free(&st.extra);
}

/* The name of entry i of the index ctx, for window_table_init. */
static const char *ix_name(const void *ctx, uint64_t i)
{
    return index_name(ctx, i);
}

/* Add every entry of an index; the first index read decides the recorded
 * similarity unless -s gave one. */
static void add_index_file(struct index_builder *b, const char *path, int replace,
                           int sim_given, const char **sim_from, struct build_kind *bk)
{
    struct index *ix = &st.ix;
    struct diag d = {0, ""};
    cli_index_open(ix, path);
    path = cli_input_name(path);
    if (!sim_given) {
        if (!*sim_from) {
            index_builder_set_sim(b, ix->sim);
            *sim_from = path;
        } else if (ix->sim != index_builder_sim(b)) {
            cli_die(path, 0, "The index records similarity %s, but %s records %s; choose one "
                    "with -s.", index_sim_name(ix->sim), *sim_from,
                    index_sim_name(index_builder_sim(b)));
        }
    }
    decide_kind(bk, ix->kind, "the kind of ", path);
    if (ix->kind != (enum index_kind)bk->kind)
        cli_die(path, 0, "The index holds %s vectors, but this build holds %s (%s); an index "
                "holds one kind: its vectors must come from the same pipeline.",
                index_kind_name(ix->kind), index_kind_name((enum index_kind)bk->kind), bk->from);
    if (index_builder_set_source(b, path) < 0)
        cli_die(NULL, 0, "Out of memory.");
    if (index_builder_add_index(b, ix, replace, &d) < 0)
        cli_fail(path, &d);
    index_close(ix);
}

/* 1 when path names a directory (a directory operand stands for its
 * vector files). */
static int is_directory(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0 && S_ISDIR(sb.st_mode);
}

/* Standard input can be read once: as one index operand ('-', on the
 * command line or in a list) or as the list of -f -; a second use is a
 * usage error (list_stdin: the number of -f - given). */
static void check_stdin(const struct sources *s, int list_stdin)
{
    int n = list_stdin;
    for (size_t i = 0; i < s->n; i++)
        n += strcmp(s->v[i].path, "-") == 0;
    if (n > 1)
        cli_usage_error("Standard input can be read only once; give '-' once, as an index or "
                        "as the list of -f.");
}

/* --list and --info: print what an index holds. */
static void show(const char *path, int list)
{
    struct index ix;
    struct diag d = {0, ""};
    cli_index_open(&st.ix, path);
    ix = st.ix;
    if (list) {
        for (uint64_t i = 0; i < ix.count; i++) {
            printf("%s\t%s\t", index_name(&ix, i), index_label(&ix, i));
            if (!ix.has_shares)
                fputs("-", stdout);
            for (uint32_t j = 0; ix.has_shares && j < ix.axes; j++)
                printf("%s%.6g", j ? "," : "", ix.shares[i * ix.axes + j]);
            putchar('\n');
        }
    } else {
        printf("entries\t%llu\naxes\t%u\ndim\t%u\nsim\t%s\nshares\t%s\ncompressed\t%s\n"
               "kind\t%s%s\n",
               (unsigned long long)ix.count, ix.axes, ix.dim, index_sim_name(ix.sim),
               ix.has_shares ? "yes" : "no", ix.compressed ? "yes" : "no", index_kind_name(ix.kind),
               ix.kind_recorded ? "" : " (not recorded: format 1)");
        struct window_table t;
        uint64_t windows = 0;
        if (window_table_init(&t, ix.count, ix_name, &st.ix, &d) < 0)
            cli_fail(path, &d);
        for (uint64_t i = 0; i < ix.count; i++)
            windows += t.take[i] >= 0;
        if (windows)
            printf("windows\t%llu\ntakes\t%zu\n", (unsigned long long)windows, t.ntakes);
        window_table_free(&t);
    }
    index_close(&st.ix);
    if (fflush(stdout) != 0 || ferror(stdout))
        cli_die(NULL, 0, "Cannot write to standard output: %s.", strerror(errno));
}

int main(int argc, char **argv)
{
    enum { OPT_REPLACE = 256, OPT_LIST, OPT_INFO, OPT_VERSION };
    static const struct option longopts[] = {
        {"output", required_argument, NULL, 'o'},
        {"label", required_argument, NULL, 'l'},
        {"files", required_argument, NULL, 'f'},
        {"append", no_argument, NULL, 'a'},
        {"replace", no_argument, NULL, OPT_REPLACE},
        {"sim", required_argument, NULL, 's'},
        {"kind", required_argument, NULL, 'k'},
        {"gzip", no_argument, NULL, 'z'},
        {"windows", no_argument, NULL, 'W'},
        {"list", no_argument, NULL, OPT_LIST},
        {"info", no_argument, NULL, OPT_INFO},
        {"help", no_argument, NULL, 'h'},
        {"version", no_argument, NULL, OPT_VERSION},
        {NULL, 0, NULL, 0},
    };
    const char *out_path = NULL, *label = DEFAULT_LABEL, *optarg_sim = NULL;
    int gzip = 0, append = 0, replace = 0, windows = 0, sim = -1, kind = -1, mode = 0;
    int list_stdin = 0, c;
    struct sources *srcs = &st.srcs;

    cli_init(argc, argv);
    /* A leading '-' keeps operands in place among the options, so that
     * -l applies to the files after it. */
    while ((c = getopt_long(argc, argv, "-o:l:f:as:k:zWh", longopts, NULL)) != -1) {
        switch (c) {
        case 1:
            if (is_directory(optarg))
                add_dir(srcs, optarg, label);
            else
                add_source(srcs, optarg, label);
            break;
        case 'o':
            out_path = optarg;
            break;
        case 'l':
            if (!*optarg)
                cli_usage_error("The label given to -l is empty.");
            label = optarg;
            break;
        case 'f':
            list_stdin += strcmp(optarg, "-") == 0;
            read_list(srcs, optarg, &st.list_labels, &st.nlist_labels);
            break;
        case 'a':
            append = 1;
            break;
        case OPT_REPLACE:
            replace = 1;
            break;
        case 's':
            optarg_sim = optarg;
            sim = cli_parse_sim(optarg);
            break;
        case 'k':
            if ((kind = index_kind_parse(optarg)) < 0)
                cli_usage_error("Unknown kind '%s' for --kind; use axes or summary.", optarg);
            break;
        case 'z':
            gzip = 1;
            break;
        case 'W':
            windows = 1;
            break;
        case OPT_LIST:
        case OPT_INFO:
            if (mode && mode != c)
                cli_usage_error("Give --list or --info, not both.");
            mode = c;
            break;
        case 'h':
            usage(0);
            break;
        case OPT_VERSION:
            cli_version();
        default:
            usage(EXIT_USAGE);
        }
    }
    if (mode) {
        if (out_path || append || replace || gzip || windows || sim >= 0 || kind >= 0 || st.nlist_labels)
            cli_usage_error("--%s takes one INDEX and no other option.",
                            mode == OPT_LIST ? "list" : "info");
        if (srcs->n != 1)
            cli_usage_error("--%s takes exactly one INDEX.", mode == OPT_LIST ? "list" : "info");
        show(srcs->v[0].path, mode == OPT_LIST);
        release();
        return 0;
    }
    if (!out_path)
        cli_usage_error("No output given; name the index to write with -o INDEX.");
    if (strcmp(out_path, "-") == 0)
        cli_usage_error("The index must be a file (-o INDEX), not standard output.");
    if (srcs->n == 0)
        cli_usage_error("No input files; give vector files or indexes to build from.");
    check_stdin(srcs, list_stdin);

    if (sim == INDEX_SIM_ZCOS && kind == INDEX_KIND_AXES)
        cli_usage_error("-s zcos compares summary rows by their signed, standardised values; "
                        "principal axes have no meaningful sign, so --kind axes takes first, "
                        "kwas or eros.");
    struct build_kind bk = {kind, ""};
    if (kind >= 0)
        snprintf(bk.from, sizeof bk.from, "--kind");
    else if (sim >= 0)
        decide_kind(&bk, index_kind_default((enum index_sim)sim), "the default of -s ", optarg_sim);

    struct diag d = {0, ""};
    struct index_builder *b = st.builder = index_builder_new();
    const char *sim_from = NULL;
    if (!b)
        cli_die(NULL, 0, "Out of memory.");
    if (sim >= 0)
        index_builder_set_sim(b, (enum index_sim)sim);

    /* The temporary file exists from here on; any failure removes it. */
    struct output out;
    if (output_open(&out, out_path, &d) < 0)
        cli_fail(out_path, &d);
    struct stat sb;
    if (append && stat(out_path, &sb) == 0)
        add_index_file(b, out_path, replace, sim >= 0, &sim_from, &bk);
    else if (append && errno != ENOENT)
        cli_die(out_path, 0, "Cannot read the index to append to: %s.", strerror(errno));
    for (size_t i = 0; i < srcs->n; i++) {
        if (strcmp(srcs->v[i].path, "-") == 0 || file_kind(srcs->v[i].path) == KIND_INDEX)
            add_index_file(b, srcs->v[i].path, replace, sim >= 0, &sim_from, &bk);
        else
            (windows ? add_window_file : add_vector_file)(b, &srcs->v[i], replace, &bk);
    }
    if (index_builder_sim(b) == INDEX_SIM_ZCOS && bk.kind == INDEX_KIND_AXES)
        cli_die(sim_from, 0, "The index records similarity zcos, which compares summary rows, but "
                "this build holds principal axes (%s); choose first, kwas or eros with -s.",
                bk.from);
    index_builder_set_kind(b, (enum index_kind)bk.kind);
    if (index_builder_write(b, out.fp, gzip, &d) < 0)
        cli_fail(out_path, &d);
    if (output_commit(&out, &d) < 0)
        cli_fail(out_path, &d);

    release();
    return 0;
}
