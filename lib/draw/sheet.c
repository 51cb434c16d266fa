/* sheet.c - the HTML contact sheet of query results (see sheet.h). */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include "sheet.h"
#include "stickfig.h"

#define SHEET_MAX_LINE 65536
#define TSV_HEADER "query\trank\tname\tlabel\tcos\tangle_deg"

/* A copy of len bytes of s, NUL-terminated; NULL when out of memory. */
static char *dup_n(const char *s, size_t len)
{
    char *p = malloc(len + 1);
    if (p) {
        memcpy(p, s, len);
        p[len] = '\0';
    }
    return p;
}

/* Free the matches read by sheet_read_tsv. */
void sheet_free_matches(struct sheet_match *rows, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        free(rows[i].query);
        free(rows[i].name);
        free(rows[i].label);
    }
    free(rows);
}

/* Split line at tabs into at most max fields; returns the field count
 * (max + 1 when there are more). */
static int split_tabs(char *line, char **field, int max)
{
    int n = 0;
    for (char *p = line;; p++) {
        if (n > max)
            return n;
        field[n < max ? n : max] = p;
        n++;
        p = strchr(p, '\t');
        if (!p)
            return n;
        *p = '\0';
    }
}

/* Parse one data line of idxquery's TSV into r. */
static int parse_match(char *line, long lineno, struct sheet_match *r, struct diag *d)
{
    char *f[7], *end, q[DIAG_QUOTE_MAX];
    int nf = split_tabs(line, f, 6);
    if (nf != 6)
        return diag_set(d, lineno, "The line has %s%d tab-separated fields, not the 6 of "
                        "idxquery's output (query rank name label cos angle_deg).",
                        nf > 6 ? "more than " : "", nf > 6 ? 6 : nf);
    errno = 0;
    r->rank = strtol(f[1], &end, 10);
    if (end == f[1] || *end || errno || r->rank < 1)
        return diag_set(d, lineno, "The rank %s is not a whole number from 1 up.",
                        diag_quote(q, f[1], strlen(f[1])));
    r->cos = strtod(f[4], &end);
    if (end == f[4] || *end || !(r->cos >= -1 && r->cos <= 1))
        return diag_set(d, lineno, "The cosine %s is not a number between -1 and 1.",
                        diag_quote(q, f[4], strlen(f[4])));
    r->angle = strtod(f[5], &end);
    if (end == f[5] || *end || !(r->angle >= 0 && r->angle <= 180))
        return diag_set(d, lineno, "The angle %s is not a number of degrees between 0 and 180.",
                        diag_quote(q, f[5], strlen(f[5])));
    if (!*f[0] || !*f[2])
        return diag_set(d, lineno, "The %s field is empty.", *f[0] ? "name" : "query");
    r->line = lineno;
    r->query = dup_n(f[0], strlen(f[0]));
    r->name = dup_n(f[2], strlen(f[2]));
    r->label = dup_n(f[3], strlen(f[3]));
    if (!r->query || !r->name || !r->label)
        return diag_set(d, lineno, "Out of memory.");
    return 0;
}

/* See sheet.h. */
int sheet_read_tsv(struct input *in, struct sheet_match **rows, size_t *n, struct diag *d)
{
    struct sheet_match *v = NULL;
    size_t nv = 0, cap = 0;
    char *line;
    size_t len;
    int rc;
    while ((rc = input_getline(in, &line, &len, SHEET_MAX_LINE, d)) == 1) {
        if (len == 0 || (in->line == 1 && strcmp(line, TSV_HEADER) == 0))
            continue;
        if (nv == cap) {
            size_t ncap = cap ? 2 * cap : 64;
            struct sheet_match *t = realloc(v, ncap * sizeof *t);
            if (!t) {
                rc = diag_set(d, in->line, "Out of memory for %zu matches.", ncap);
                break;
            }
            v = t;
            cap = ncap;
        }
        memset(&v[nv], 0, sizeof v[nv]);
        nv++;
        if (parse_match(line, in->line, &v[nv - 1], d) < 0) {
            rc = -1;
            break;
        }
    }
    if (rc < 0) {
        sheet_free_matches(v, nv);
        return -1;
    }
    *rows = v;
    *n = nv;
    return 0;
}

/* 1 when name may be looked up as a file name: not empty, no '/', no "..". */
static int sheet_name_ok(const char *name)
{
    return *name && !strchr(name, '/') && !strstr(name, "..");
}

/* Free a list read by sheet_read_list. */
void sheet_free_list(struct sheet_entry *list, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        free(list[i].name);
        free(list[i].path);
    }
    free(list);
}

/* The motion name of a file path: its base name without .bvh.gz or .bvh;
 * its length in *len, or 0 when the path names no BVH file. */
static const char *name_of_path(const char *path, size_t *len)
{
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    size_t l = strlen(base);
    if (l > 7 && strcmp(base + l - 7, ".bvh.gz") == 0)
        *len = l - 7;
    else if (l > 4 && strcmp(base + l - 4, ".bvh") == 0)
        *len = l - 4;
    else
        *len = 0;
    return base;
}

/* See sheet.h. */
int sheet_read_list(struct input *in, struct sheet_entry **list, size_t *n, struct diag *d)
{
    struct sheet_entry *v = NULL;
    size_t nv = 0, cap = 0, len, nlen;
    char *line, q[DIAG_QUOTE_MAX], q2[DIAG_QUOTE_MAX], q3[DIAG_QUOTE_MAX];
    int rc;
    while ((rc = input_getline(in, &line, &len, SHEET_MAX_LINE, d)) == 1) {
        if (len == 0 || line[0] == '#')
            continue;
        const char *base = name_of_path(line, &nlen);
        if (nlen == 0) {
            rc = diag_set(d, in->line, "%s is not a .bvh or .bvh.gz file name.",
                          diag_quote(q, line, len));
            break;
        }
        for (size_t i = 0; i < nv && rc >= 0; i++)
            if (strlen(v[i].name) == nlen && memcmp(v[i].name, base, nlen) == 0)
                rc = diag_set(d, in->line, "%s names motion %s again (first listed as %s).",
                              diag_quote(q, line, len),
                              diag_quote(q2, v[i].name, strlen(v[i].name)),
                              diag_quote(q3, v[i].path, strlen(v[i].path)));
        if (rc < 0)
            break;
        if (nv == cap) {
            size_t ncap = cap ? 2 * cap : 64;
            struct sheet_entry *t = realloc(v, ncap * sizeof *t);
            if (!t) {
                rc = diag_set(d, in->line, "Out of memory for %zu list entries.", ncap);
                break;
            }
            v = t;
            cap = ncap;
        }
        v[nv].name = dup_n(base, nlen);
        v[nv].path = dup_n(line, len);
        nv++;
        if (!v[nv - 1].name || !v[nv - 1].path) {
            rc = diag_set(d, in->line, "Out of memory.");
            break;
        }
    }
    if (rc < 0) {
        sheet_free_list(v, nv);
        return -1;
    }
    *list = v;
    *n = nv;
    return 0;
}

/* Find the file of motion name: the list's entry, else the first
 * DIR/NAME.bvh or DIR/NAME.bvh.gz that is a regular file.  *path is
 * allocated (free it); NULL (and 0) when there is none. */
static int sheet_find(const struct sheet_opts *o, const char *name, char **path, struct diag *d)
{
    static const char *const ext[] = {".bvh", ".bvh.gz"};
    struct stat st;
    *path = NULL;
    for (size_t i = 0; i < o->nlist; i++)
        if (strcmp(o->list[i].name, name) == 0) {
            if (!(*path = dup_n(o->list[i].path, strlen(o->list[i].path))))
                return diag_set(d, 0, "Out of memory.");
            return 0;
        }
    if (!sheet_name_ok(name))
        return 0;
    for (size_t i = 0; i < o->ndirs; i++)
        for (int e = 0; e < 2; e++) {
            size_t len = strlen(o->dirs[i]) + strlen(name) + 9;
            char *p = malloc(len);
            if (!p)
                return diag_set(d, 0, "Out of memory.");
            snprintf(p, len, "%s/%s%s", o->dirs[i], name, ext[e]);
            if (stat(p, &st) == 0 && S_ISREG(st.st_mode)) {
                *path = p;
                return 0;
            }
            free(p);
        }
    return 0;
}

/* The page's style sheet: the animated figure of a row shows while the
 * pointer is over its cell or after a click on "play" (a checkbox, so no
 * script is needed). */
static const char sheet_css[] =
    "body{font-family:sans-serif;margin:1em;color:#222;background:#fff}\n"
    "h1{font-size:1.4em}h2{font-size:1.15em;margin-top:1.5em}\n"
    "table{border-collapse:collapse}\n"
    "th,td{border-bottom:1px solid #ddd;padding:2px 8px;text-align:left;vertical-align:middle}\n"
    "td.num{text-align:right;font-variant-numeric:tabular-nums}\n"
    ".note{color:#a40000}\n"
    ".legend .l{color:" SVG_COLOUR_LEFT "}.legend .r{color:" SVG_COLOUR_RIGHT "}\n"
    ".query{display:flex;align-items:center;gap:8px}\n"
    ".play{display:inline-flex;flex-direction:column;align-items:center;cursor:pointer;"
    "color:" SVG_COLOUR_RIGHT "}\n"
    ".play input{margin:0}.play .anim{visibility:hidden}\n"
    ".play:hover .anim,.play input:checked~.anim,.query .anim{visibility:visible}\n";

/* Split a name from the TSV into the motion it draws: "NAME@START-END"
 * (a window entry) draws frames [START, END) of NAME; a query "NAME:K"
 * (the K-th query vector of NAME) draws NAME.  base gets the motion's
 * name (cap bytes at most); *first and *count the frames (count 0: all). */
static void motion_of(const char *name, int is_query, char *base, size_t cap, size_t *first,
                      size_t *count)
{
    size_t len = strlen(name);
    const char *cut = name + len, *at = strrchr(name, is_query ? ':' : '@');
    char *end;
    *first = *count = 0;
    if (at && at > name && at[1] >= '0' && at[1] <= '9') {
        unsigned long a = strtoul(at + 1, &end, 10), b = a;
        int ok = is_query ? *end == '\0'
                          : *end == '-' && end[1] >= '0' && end[1] <= '9' &&
                            (b = strtoul(end + 1, &end, 10), *end == '\0') && b > a;
        if (ok) {
            cut = at;
            *first = is_query ? 0 : a;
            *count = is_query ? 0 : b - a;
        }
    }
    len = (size_t)(cut - name) < cap ? (size_t)(cut - name) : cap - 1;
    memcpy(base, name, len);
    base[len] = '\0';
}

/* A note in place of a drawing: an element of class "note". */
static void note(FILE *fp, const char *tag, const char *attrs, const char *a, const char *b,
                 const char *c)
{
    fprintf(fp, "<%s class=\"note\"%s>", tag, attrs);
    svg_escape(fp, a);
    svg_escape(fp, b);
    svg_escape(fp, c);
    fprintf(fp, "</%s>", tag);
}

/* Where a motion was looked for, for the note of a missing one. */
static void not_found(FILE *fp, const struct sheet_opts *o, const char *tag, const char *attrs,
                      const char *base)
{
    fprintf(fp, "<%s class=\"note\"%s>Not found: no ", tag, attrs);
    svg_escape(fp, base);
    fputs(".bvh or ", fp);
    svg_escape(fp, base);
    fputs(".bvh.gz in ", fp);
    for (size_t i = 0; i < o->ndirs; i++) {
        fputs(i ? ", " : "", fp);
        svg_escape(fp, o->dirs[i]);
    }
    fprintf(fp, "%s%s.</%s>", o->ndirs ? "" : "no directory", o->nlist ? " nor the list" : "",
            tag);
}

/* Draw motion name (a query when is_query) as two elements tag: the
 * animated figure and the strip; or one note instead.  -1 only when out of
 * memory. */
static int draw(FILE *fp, const struct sheet_opts *o, const char *name, int is_query,
                const char *tag, struct diag *d)
{
    const char *span = strcmp(tag, "td") == 0 ? " colspan=\"2\"" : "";
    char base[1024], *path, msg[sizeof d->msg + 64];
    struct svg_opts so = o->svg;
    struct matrix m = {0, 0, NULL};
    motion_of(name, is_query, base, sizeof base, &so.first, &so.count);
    if (sheet_find(o, base, &path, d) < 0)
        return -1;
    if (!path) {
        if (sheet_name_ok(base))
            not_found(fp, o, tag, span, base);
        else
            note(fp, tag, span, "Not looked up: the name '", base, "' holds '/' or '..'.");
        return 0;
    }
    struct diag e = {0, ""};
    if (o->positions(o->ctx, path, &m, &so.frame_time, &e) < 0 || stickfig_check(&m, &e) < 0) {
        if (e.line)
            snprintf(msg, sizeof msg, ":%ld: %s", e.line, e.msg);
        else
            snprintf(msg, sizeof msg, ": %s", e.msg);
        note(fp, tag, span, "Cannot draw ", path, msg);
    } else if (so.count && so.first + so.count > m.rows) {
        snprintf(msg, sizeof msg, " has only %zu frames, fewer than the window's end %zu.",
                 m.rows, so.first + so.count);
        note(fp, tag, span, "", path, msg);
    } else {
        so.title = name;
        fprintf(fp, "<%s class=\"motion\"><label class=\"play\"><input type=\"checkbox\"/>"
                "<span>play</span><span class=\"anim\">", tag);
        so.animate = 1;
        so.standalone = 0;
        so.n = 0;
        int rc = svg_write(fp, &m, &so, &e);
        fprintf(fp, "</span></label></%s><%s class=\"strip\">", tag, tag);
        so.animate = 0;
        so.n = o->svg.n;
        if (rc == 0)
            rc = svg_write(fp, &m, &so, &e);
        fprintf(fp, "</%s>", tag);
        if (rc < 0) {
            matrix_free(&m);
            free(path);
            *d = e;
            return -1;
        }
    }
    matrix_free(&m);
    free(path);
    return 0;
}

/* One section: the query's drawing, then its matches (rows of the same
 * query, in input order). */
static int section(FILE *fp, const struct sheet_match *rows, size_t n, size_t q,
                   const struct sheet_opts *o, struct diag *d)
{
    fputs("<section>\n<h2>Query <span class=\"name\">", fp);
    svg_escape(fp, rows[q].query);
    fputs("</span></h2>\n<div class=\"query\">", fp);
    if (draw(fp, o, rows[q].query, 1, "div", d) < 0)
        return -1;
    fputs("</div>\n<table>\n<thead><tr><th>rank</th><th>name</th><th>label</th>"
          "<th>similarity</th><th>motion</th><th>poses</th></tr></thead>\n<tbody>\n", fp);
    for (size_t i = q; i < n; i++) {
        if (strcmp(rows[i].query, rows[q].query) != 0)
            continue;
        fprintf(fp, "<tr class=\"match\"><td class=\"num\">%ld</td><td class=\"name\">",
                rows[i].rank);
        svg_escape(fp, rows[i].name);
        fputs("</td><td class=\"label\">", fp);
        svg_escape(fp, rows[i].label);
        fprintf(fp, "</td><td class=\"num\">cos %.4f<br/>%.2f&#176;</td>", rows[i].cos,
                rows[i].angle);
        if (draw(fp, o, rows[i].name, 0, "td", d) < 0)
            return -1;
        fputs("</tr>\n", fp);
    }
    fputs("</tbody>\n</table>\n</section>\n", fp);
    return 0;
}

/* See sheet.h. */
int sheet_write(FILE *fp, const struct sheet_match *rows, size_t n, const struct sheet_opts *o,
                struct diag *d)
{
    fprintf(fp, "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n"
            "<title>mocapidx contact sheet</title>\n<style>\n%s</style>\n</head>\n<body>\n"
            "<h1>mocapidx contact sheet</h1>\n<p class=\"legend\">Each query, then its matches "
            "best first.  Left limbs <span class=\"l\">red</span>, right limbs "
            "<span class=\"r\">blue</span>; point at or click <em>play</em> to see a "
            "match move.</p>\n", sheet_css);
    if (n == 0)
        fputs("<p class=\"note\">No matches in the input.</p>\n", fp);
    for (size_t q = 0; q < n; q++) {
        size_t i = 0;
        while (i < q && strcmp(rows[i].query, rows[q].query) != 0)
            i++;
        if (i == q && section(fp, rows, n, q, o, d) < 0)
            return -1;
    }
    fputs("</body>\n</html>\n", fp);
    if (ferror(fp))
        return diag_set(d, 0, "Cannot write the page: %s.", strerror(errno));
    return 0;
}
