/* sheet.h - the contact sheet of query results: idxquery's TSV in, one
 * self-contained HTML page out (inline SVG strips and animations from
 * svg.h, inline CSS, no script, nothing fetched from anywhere).
 *
 * Motion files are found by name in the directories and list the user
 * gave; a name with '/' or ".." is never looked up.  The joint positions
 * of a file come from a function the program supplies (bvh2pos's library),
 * so this module needs no BVH code.
 */
#ifndef MOCAPIDX_SHEET_H
#define MOCAPIDX_SHEET_H

#include <stdio.h>
#include "diag.h"
#include "io.h"
#include "matrix.h"
#include "svg.h"

/* One line of idxquery's output: query rank name label cos angle_deg. */
struct sheet_match {
    char *query, *name, *label;
    long rank;
    double cos, angle;
    long line;
};

/* One line of a list file: a motion file and the name it answers to (its
 * file name without .bvh or .bvh.gz). */
struct sheet_entry {
    char *name, *path;
};

/* Read idxquery's TSV, with or without its -H header line; blank lines
 * are skipped.  Fills *rows (free with sheet_free_matches). */
int sheet_read_tsv(struct input *in, struct sheet_match **rows, size_t *n, struct diag *d);
void sheet_free_matches(struct sheet_match *rows, size_t n);

/* Read a list file: one BVH path per line, '#' comments and blank lines
 * skipped; two paths with one name are an error. */
int sheet_read_list(struct input *in, struct sheet_entry **list, size_t *n, struct diag *d);
void sheet_free_list(struct sheet_entry *list, size_t n);

/* Joint positions (canonical body, frames x 48) and seconds per frame of
 * the motion file path; 0, or -1 with d filled. */
typedef int sheet_positions_fn(void *ctx, const char *path, struct matrix *pos,
                               double *frame_time, struct diag *d);

struct sheet_opts {
    const char *const *dirs;          /* -d DIR, in order */
    size_t ndirs;
    const struct sheet_entry *list;   /* list file entries, looked up first */
    size_t nlist;
    struct svg_opts svg;              /* view, poses, cell size of the strips */
    sheet_positions_fn *positions;
    void *ctx;
};

/* Write the page: a section per query (in order of first appearance), the
 * query's strip and animation on top, then a row per match.  A motion that
 * cannot be found or drawn is a row with a note.  0, or -1 on a write
 * error or when out of memory. */
int sheet_write(FILE *fp, const struct sheet_match *rows, size_t n, const struct sheet_opts *o,
                struct diag *d);

#endif
