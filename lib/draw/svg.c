/* svg.c - stick-figure strips and animations as SVG (see svg.h). */
#include <errno.h>
#include <math.h>
#include <string.h>
#include "svg.h"

/* See svg.h. */
int svg_escape(FILE *fp, const char *s)
{
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        const char *rep = c == '&' ? "&amp;" : c == '<' ? "&lt;" : c == '>' ? "&gt;"
                        : c == '"' ? "&quot;" : c == '\'' ? "&#39;"
                        : (c < 0x20 && c != '\t') || c == 0x7f ? "\xef\xbf\xbd" : NULL;
        if (rep ? fputs(rep, fp) == EOF : putc(c, fp) == EOF)
            return -1;
    }
    return 0;
}

/* A coordinate with prec decimals, never "-0.00". */
static void put_num(FILE *fp, double v, int prec)
{
    double q = prec == 1 ? 10 : 100;
    v = round(v * q) / q;
    if (v == 0)
        v = 0;          /* turns -0 into 0 */
    fprintf(fp, "%.*f", prec, v);
}

/* The colour of bone b. */
static const char *bone_colour(int b)
{
    enum stickfig_side s = stickfig_bone_side(b);
    return s == STICKFIG_LEFT ? SVG_COLOUR_LEFT : s == STICKFIG_RIGHT ? SVG_COLOUR_RIGHT
                                                                      : SVG_COLOUR_CENTRE;
}

/* Drawing order: left bones, then the centre, then the right. */
static int bone_at(int i)
{
    static int order[STICKFIG_BONES];
    static int ready;
    if (!ready) {
        int k = 0;
        for (int side = STICKFIG_LEFT; k < STICKFIG_BONES;
             side = side == STICKFIG_LEFT ? STICKFIG_CENTRE : STICKFIG_RIGHT)
            for (int b = 0; b < STICKFIG_BONES; b++)
                if ((int)stickfig_bone_side(b) == side)
                    order[k++] = b;
        ready = 1;
    }
    return order[i];
}

/* The number of keyframes --animate uses for count frames at frame_time
 * seconds each when no -n is given: SVG_ANIMATE_KEYS_PER_SECOND over the
 * take's duration plus one, at least 2, at most SVG_ANIMATE_MAX_KEYS and
 * the frame count. */
static size_t svg_animate_keys(size_t count, double frame_time)
{
    double secs = (double)(count > 0 ? count - 1 : 0) * frame_time;
    double keys = floor(secs * SVG_ANIMATE_KEYS_PER_SECOND + 0.5) + 1;
    keys = fmax(2, fmin(keys, SVG_ANIMATE_MAX_KEYS));
    return (size_t)keys > count ? count : (size_t)keys;
}

/* The <svg> start tag and title of a width x height drawing. */
static void open_svg(FILE *fp, const struct svg_opts *o, double width, double height,
                     const char *cls)
{
    if (o->standalone)
        fputs("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\"", fp);
    else
        fputs("<svg", fp);
    fprintf(fp, " class=\"%s\" width=\"%.0f\" height=\"%.0f\" viewBox=\"0 0 %.0f %.0f\""
            " font-family=\"sans-serif\" font-size=\"11\" stroke-width=\"3\""
            " stroke-linecap=\"round\">\n", cls, width, height, width, height);
    if (o->title) {
        fputs("<title>", fp);
        svg_escape(fp, o->title);
        fputs("</title>\n", fp);
    }
    fprintf(fp, "<rect class=\"background\" width=\"%.0f\" height=\"%.0f\" fill=\"#ffffff\"/>\n",
            width, height);
}

/* The ground line across a drawing width pixels wide. */
static void ground_line(FILE *fp, const struct stickfig_layout *L, double width)
{
    if (!L->has_ground)
        return;
    fputs("<line class=\"ground\" x1=\"0\" y1=\"", fp);
    put_num(fp, L->ground_y, 2);
    fprintf(fp, "\" x2=\"%.0f\" y2=\"", width);
    put_num(fp, L->ground_y, 2);
    fputs("\" stroke=\"#999999\" stroke-width=\"1\"/>\n", fp);
}

/* The time label centred under the figure in the cell at x0. */
static void time_label(FILE *fp, const struct stickfig_layout *L, double x0, const char *text)
{
    fputs("<text class=\"time\" x=\"", fp);
    put_num(fp, x0 + L->cell_w / 2, 2);
    fputs("\" y=\"", fp);
    put_num(fp, L->ground_y + 14, 2);
    fprintf(fp, "\" text-anchor=\"middle\" stroke=\"none\" fill=\"#333333\">%s</text>\n", text);
}

/* One figure: pose k of L shifted right by x0 pixels. */
static void figure(FILE *fp, const struct stickfig_layout *L, size_t k, double x0)
{
    for (int i = 0; i < STICKFIG_BONES; i++) {
        int b = bone_at(i);
        const double *p = L->xy[k][canon_bones[b][0]], *q = L->xy[k][canon_bones[b][1]];
        fprintf(fp, "<line data-bone=\"%s-%s\" x1=\"", canon_names[canon_bones[b][0]],
                canon_names[canon_bones[b][1]]);
        put_num(fp, x0 + p[0], 2);
        fputs("\" y1=\"", fp);
        put_num(fp, p[1], 2);
        fputs("\" x2=\"", fp);
        put_num(fp, x0 + q[0], 2);
        fputs("\" y2=\"", fp);
        put_num(fp, q[1], 2);
        fprintf(fp, "\" stroke=\"%s\"/>\n", bone_colour(b));
    }
    fputs("<circle class=\"head\" cx=\"", fp);
    put_num(fp, x0 + L->xy[k][CANON_HEAD][0], 2);
    fputs("\" cy=\"", fp);
    put_num(fp, L->xy[k][CANON_HEAD][1], 2);
    fputs("\" r=\"", fp);
    put_num(fp, L->head_r, 2);
    fprintf(fp, "\" fill=\"#ffffff\" stroke=\"%s\" stroke-width=\"2\"/>\n", SVG_COLOUR_CENTRE);
}

/* A strip: the poses of L side by side, each with its time under it. */
static void strip(FILE *fp, const struct stickfig_layout *L, const struct svg_opts *o)
{
    double width = L->cell_w * (double)L->n;
    open_svg(fp, o, width, L->cell_h, "mocapidx-strip");
    ground_line(fp, L, width);
    for (size_t k = 0; k < L->n; k++) {
        double x0 = L->cell_w * (double)k;
        char t[64];
        fprintf(fp, "<g class=\"pose\" data-frame=\"%zu\">\n", L->frames[k]);
        figure(fp, L, k, x0);
        snprintf(t, sizeof t, "%.2f s", (double)(L->frames[k] - o->first) * o->frame_time);
        time_label(fp, L, x0, t);
        fputs("</g>\n", fp);
    }
    fputs("</svg>\n", fp);
}

/* The SMIL <animate> of one attribute through the keyframes: coordinate
 * c (0 x, 1 y) of joint j. */
static void animate(FILE *fp, const struct stickfig_layout *L, const char *attr, int j, int c,
                    double dur)
{
    fprintf(fp, "<animate attributeName=\"%s\" dur=\"", attr);
    put_num(fp, dur, 2);
    fputs("s\" repeatCount=\"indefinite\" values=\"", fp);
    for (size_t k = 0; k < L->n; k++) {
        if (k)
            putc(';', fp);
        put_num(fp, L->xy[k][j][c], 1);
    }
    fputs("\"/>\n", fp);
}

/* One figure playing the keyframes of L in a loop (a still figure when
 * there is only one keyframe). */
static void animation(FILE *fp, const struct stickfig_layout *L, const struct svg_opts *o)
{
    double dur = (double)(L->frames[L->n - 1] - L->frames[0]) * o->frame_time;
    int moving = L->n > 1 && dur > 0;
    open_svg(fp, o, L->cell_w, L->cell_h, "mocapidx-animation");
    ground_line(fp, L, L->cell_w);
    fprintf(fp, "<g class=\"pose animated\" data-frame=\"%zu\" data-keys=\"%zu\">\n",
            L->frames[0], L->n);
    for (int i = 0; i < STICKFIG_BONES; i++) {
        int b = bone_at(i), p = canon_bones[b][0], q = canon_bones[b][1];
        fprintf(fp, "<line data-bone=\"%s-%s\" x1=\"", canon_names[p], canon_names[q]);
        put_num(fp, L->xy[0][p][0], 2);
        fputs("\" y1=\"", fp);
        put_num(fp, L->xy[0][p][1], 2);
        fputs("\" x2=\"", fp);
        put_num(fp, L->xy[0][q][0], 2);
        fputs("\" y2=\"", fp);
        put_num(fp, L->xy[0][q][1], 2);
        fprintf(fp, "\" stroke=\"%s\">%s", bone_colour(b), moving ? "\n" : "");
        if (moving) {
            animate(fp, L, "x1", p, 0, dur);
            animate(fp, L, "y1", p, 1, dur);
            animate(fp, L, "x2", q, 0, dur);
            animate(fp, L, "y2", q, 1, dur);
        }
        fputs("</line>\n", fp);
    }
    fputs("<circle class=\"head\" cx=\"", fp);
    put_num(fp, L->xy[0][CANON_HEAD][0], 2);
    fputs("\" cy=\"", fp);
    put_num(fp, L->xy[0][CANON_HEAD][1], 2);
    fputs("\" r=\"", fp);
    put_num(fp, L->head_r, 2);
    fprintf(fp, "\" fill=\"#ffffff\" stroke=\"%s\" stroke-width=\"2\">%s", SVG_COLOUR_CENTRE,
            moving ? "\n" : "");
    if (moving) {
        animate(fp, L, "cx", CANON_HEAD, 0, dur);
        animate(fp, L, "cy", CANON_HEAD, 1, dur);
    }
    fputs("</circle>\n", fp);
    char t[64];
    snprintf(t, sizeof t, "%.2f s loop", dur);
    time_label(fp, L, 0, t);
    fputs("</g>\n</svg>\n", fp);
}

/* See svg.h. */
int svg_write(FILE *fp, const struct matrix *m, const struct svg_opts *o, struct diag *d)
{
    size_t count = o->count ? o->count : (o->first < m->rows ? m->rows - o->first : 0);
    size_t n = o->n ? o->n : o->animate ? svg_animate_keys(count, o->frame_time) : 8;
    struct stickfig_layout L;
    if (stickfig_layout(m, o->first, count, n, o->view, o->cell_w, o->cell_h, &L, d) < 0)
        return -1;
    if (o->animate)
        animation(fp, &L, o);
    else
        strip(fp, &L, o);
    stickfig_layout_free(&L);
    if (ferror(fp))
        return diag_set(d, 0, "Cannot write the SVG: %s.", strerror(errno));
    return 0;
}
