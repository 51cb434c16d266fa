/* svg.h - stick-figure SVG: a strip of poses or one animated figure, from
 * canonical-body joint positions (stickfig.h does the layout), and the
 * XML escaping of text from data.
 *
 * Colours (an animator's convention, distinguishable without red-green
 * vision): the actor's left limbs red, the right limbs blue, spine, neck
 * and head dark grey.  Within a figure the left side is drawn first, so in
 * the side view (seen from the actor's right) the near right limbs are on
 * top.  The animation is SMIL (<animate> on each line's end points), which
 * a browser plays with no script.
 */
#ifndef MOCAPIDX_SVG_H
#define MOCAPIDX_SVG_H

#include <stdio.h>
#include "diag.h"
#include "matrix.h"
#include "stickfig.h"

#define SVG_COLOUR_LEFT "#c8102e"
#define SVG_COLOUR_RIGHT "#1f5fbf"
#define SVG_COLOUR_CENTRE "#333333"

/* With --animate, keyframes at this many per second of motion, at most
 * SVG_ANIMATE_MAX_KEYS. */
#define SVG_ANIMATE_KEYS_PER_SECOND 25
#define SVG_ANIMATE_MAX_KEYS 250

struct svg_opts {
    enum stickfig_view view;
    size_t n;                 /* poses of a strip, keyframes of an animation (0: default) */
    double cell_w, cell_h;    /* pixels of one figure */
    double frame_time;        /* seconds per frame of the matrix */
    int animate;              /* 1: one figure playing the motion */
    int standalone;           /* 1: an SVG file (XML declaration, xmlns); 0: inline in HTML */
    const char *title;        /* <title> text (escaped), or NULL */
    size_t first, count;      /* the frames to draw (count 0: all from first) */
};

/* Write s with &, <, >, " and ' escaped, and control characters other
 * than tab as U+FFFD (XML 1.0 cannot hold them).  0, or -1 on a write error. */
int svg_escape(FILE *fp, const char *s);

/* Write the strip (or, with o->animate, the animated figure) of the
 * positions matrix m, which must have passed stickfig_check.  Returns 0,
 * or -1 with d filled (a write error sets errno too). */
int svg_write(FILE *fp, const struct matrix *m, const struct svg_opts *o, struct diag *d);

#endif
