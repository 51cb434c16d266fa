/* index_inputs.h - the inputs of an index build (idxbuild): the list of
 * files to read, from operands, directories and FILE<TAB>LABEL lists, and
 * the build itself, which reads each input (a vector file or an index,
 * told apart by content) into an index_builder and decides the recorded
 * similarity and kind.
 * Pure: every failure is a struct diag, and index_build.where names the
 * file it is about.
 */
#ifndef MOCAPIDX_INDEX_INPUTS_H
#define MOCAPIDX_INDEX_INPUTS_H

#include <stddef.h>
#include "diag.h"
#include "index.h"
#include "io.h"
#include "matrix.h"

#define INDEX_LIST_MAX_LINE 8192   /* bytes in one line of a -f list */

/* One input: its path (copied), the label of its vector entries, and the
 * name of its entry when a list gives one (else NULL: the file's stem). */
struct index_input {
    char *path;
    const char *label;          /* borrowed, or one of index_inputs.labels */
    const char *name;           /* NULL, or one of index_inputs.labels */
};

/* The inputs in command-line order, and the labels (and names) copied
 * from lists. */
struct index_inputs {
    struct index_input *v;
    size_t n, cap;
    char **labels;
    size_t nlabels;
};

/* Append an operand: the vector files of path when it is a directory
 * (index_inputs_add_dir), else path itself (index_inputs_add). */
int index_inputs_add_operand(struct index_inputs *s, const char *path, const char *label,
                             struct diag *d);

/* Append the FILE<TAB>LABEL lines of in, or FILE<TAB>LABEL<TAB>NAME to
 * name the entry (blank lines and # comments skipped); a bad line is an
 * error at its line (d->line). */
int index_inputs_read_list(struct index_inputs *s, struct input *in, struct diag *d);

/* Release the paths and the copied labels. */
void index_inputs_free(struct index_inputs *s);

/* A build in progress. */
struct index_build {
    struct index_builder *b;
    int replace;                /* --replace */
    int windows;                /* -W: vector files are window files */
    int sim_given;              /* -s fixed the similarity */
    const char *sim_from;       /* else the first index read, which decided it */
    const char *pipeline_from;  /* what set the pipeline recorded: "--pipeline" or an index */
    int kind;                   /* -1 until decided */
    struct index_layout layout; /* --blocks: nblocks arrays per vector file;
                                   rows and cols 0 until the first file */
    char kind_from[300];        /* what decided it, for messages */
    const char *where;          /* after a failure: the file it is about, or NULL */
    /* private: what is being read, freed by index_build_free */
    struct input in;
    int in_open;
    struct matrix axes, shares, extra;
    struct matrix blk[INDEX_MAX_BLOCKS];    /* a vector file's blocks */
    double *packed;             /* one entry's blocks packed (layout.nblocks > 1) */
    struct matrix *wvecs;       /* a window file's vectors */
    size_t nwvecs;
    char *name;
    struct index ix;
    int ix_open;
};

/* Start a build: sim and kind are -1 when not given (-s, --kind);
 * sim_arg is -s's argument, for messages.  (-s zcos with --kind axes is
 * the caller's usage error.) */
int index_build_init(struct index_build *bd, int sim, int kind, const char *sim_arg,
                     int replace, int windows, struct diag *d);

/* "W1,W2,...": one positive weight per block (1 to INDEX_MAX_BLOCKS), for
 * idxbuild --blocks; a bad list is an error quoting it. */
int index_parse_weights(const char *s, double *w, uint32_t *n, struct diag *d);

/* --blocks: every vector file holds n arrays, the blocks of one entry,
 * weighing w[0 .. n-1] (index.h, struct index_layout); the first file fixes
 * their sizes.  The similarity becomes zcos and the kind summary unless
 * -s or --kind chose others, which is an error (several blocks are
 * compared by zcos only).  Right after index_build_init. */
int index_build_set_blocks(struct index_build *bd, const double *w, uint32_t n,
                           struct diag *d);

/* --pipeline: record name (index_check_pipeline) as the pipeline that
 * made the entries; an index read whose record differs is then an error.
 * Without it, the first index read that records one decides. */
int index_build_set_pipeline(struct index_build *bd, const char *name, struct diag *d);

/* Add one input: every entry of an index (path "-": an index on standard
 * input), or the one entry of a vector file, named after it (with -W, the
 * entries NAME@START-END of a window file's windows). */
int index_build_add(struct index_build *bd, const struct index_input *src, struct diag *d);

/* idxbuild -a: add every entry of the index at path if it exists (none
 * when it does not); a path that exists but cannot be examined is an
 * error. */
int index_build_append(struct index_build *bd, const char *path, struct diag *d);

/* The last checks (zcos needs summary rows), the kind recorded; then
 * index_builder_write(bd->b, ...) writes the index. */
int index_build_finish(struct index_build *bd, struct diag *d);

/* Release the build (safe after any failure). */
void index_build_free(struct index_build *bd);

#endif
