/* bvh.h - the BVH motion capture format: hierarchy, motion, rotations.
 *
 * A BVH file holds a HIERARCHY (ROOT, JOINT and End Site blocks, each with
 * an OFFSET and, for joints, a CHANNELS line naming 1 to 6 of Xposition
 * Yposition Zposition Xrotation Yrotation Zrotation in any order) and a
 * MOTION section (Frames:, Frame Time:, then one line of numbers per frame,
 * one number per channel in the order the CHANNELS lines appear).
 *
 * Reading is in two steps so a program can choose its columns before the
 * bulk of the file arrives: bvh_read_header() reads everything up to and
 * including the Frame Time: line; bvh_read_frames() reads the frame lines
 * and hands the chosen columns of every stride-th frame, one row at a time,
 * to a function (bvh2ang streams them out; memory stays O(line));
 * bvh_read_motion() collects them into a matrix instead.  Nothing is
 * recursive: any nesting depth is parsed with a heap stack that grows with
 * the input.  Nothing is sized by a count read from the file: the frame
 * matrix grows as frame lines actually arrive.
 *
 * Lines end with LF, CRLF or a lone CR (all may be mixed); tokens are
 * separated by any run of spaces, tabs, vertical tabs and form feeds.
 * Blank lines are ignored everywhere.
 */
#ifndef MOCAPIDX_BVH_H
#define MOCAPIDX_BVH_H

#include <stddef.h>
#include "diag.h"
#include "io.h"
#include "matrix.h"

#define BVH_MAX_LINE ((size_t)16 << 20)    /* bytes per line (16 MiB) */
#define BVH_MAX_NAME 255                   /* bytes per joint name */
#define BVH_MAX_CHANNELS 6                 /* channels per joint */

enum bvh_channel {
    BVH_XPOSITION, BVH_YPOSITION, BVH_ZPOSITION,
    BVH_XROTATION, BVH_YROTATION, BVH_ZROTATION
};

/* True for the three rotation channels. */
#define BVH_IS_ROTATION(c) ((c) >= BVH_XROTATION)
/* The axis of a channel: 0 for X, 1 for Y, 2 for Z. */
#define BVH_AXIS(c) ((int)(c) % 3)

struct bvh_joint {
    char *name;
    long parent;                /* index of the parent joint, -1 for a root */
    long line;                  /* line of its ROOT or JOINT keyword */
    double offset[3];
    int nchannels;
    unsigned char channel[BVH_MAX_CHANNELS];   /* enum bvh_channel, file order */
    size_t first_column;        /* index of its first number in a frame line */
};

struct bvh {
    struct bvh_joint *joints;
    size_t njoints, joints_cap;
    size_t nchannels;           /* numbers per frame line */
    unsigned long long frames_declared;   /* what Frames: says */
    double frame_time;          /* what Frame Time: says, in seconds */
    long frame_time_line;       /* line of Frame Time: */
    /* Internal line state (lone-CR splitting, line numbers): */
    char *rest;                 /* unread part of the current input line */
    size_t rest_len;
    long line;                  /* lines read so far */
    /* Filled by bvh_read_motion(): */
    size_t frames_read;         /* frame lines parsed (all of them, any stride) */
    unsigned long long extra_lines;        /* frame lines after the declared ones */
    long extra_first, extra_last;          /* their line numbers */
};

/* One output column: which number of the frame line, and what it is. */
struct bvh_column {
    size_t source;              /* index in the frame line */
    size_t joint;               /* index in bvh.joints */
    int channel;                /* enum bvh_channel */
};

/* Initialise b to an empty description (safe to bvh_free). */
void bvh_init(struct bvh *b);

/* Release everything b holds and reinitialise it. */
void bvh_free(struct bvh *b);

/* Read the HIERARCHY and the MOTION header (Frames:, Frame Time:) from in.
 * Every malformation is an error with its line number. */
int bvh_read_header(struct input *in, struct bvh *b, struct diag *d);

/* Choose the output columns: every rotation channel in file order, except
 * the roots' when no_root is set and those of the joints named in exclude.
 * A name in exclude that names no joint is an error quoting it.  *cols is
 * allocated (free it); *ncols may be 0. */
int bvh_rotation_columns(const struct bvh *b, int no_root,
                         const char *const *exclude, size_t nexclude,
                         struct bvh_column **cols, size_t *ncols,
                         struct diag *d);

/* Receives one output row of bvh_read_frames (ncols doubles, valid during
 * the call); returns 0, or -1 to stop the reading (with d set, or with a
 * reason the function's owner records itself, e.g. a failed write). */
typedef int bvh_row_fn(void *ctx, const double *row, struct diag *d);

/* Read the frame lines after bvh_read_header(), calling emit(ctx, row, d)
 * with columns cols[0..ncols-1] of frame k * stride, in order.  Every frame
 * line is parsed and checked whatever the stride; more than
 * MATRIX_MAX_ELEMENTS values is an error.  Frame lines after the Frames:
 * count are counted in b->extra_lines (not parsed); with strict they are an
 * error instead.  Fewer lines than Frames: is an error (after the rows of
 * the lines present were emitted).  Returns 0 or -1. */
int bvh_read_frames(struct input *in, struct bvh *b,
                    const struct bvh_column *cols, size_t ncols,
                    size_t stride, int strict, bvh_row_fn *emit, void *ctx,
                    struct diag *d);

/* Read the frame lines after bvh_read_header() into out (allocated here):
 * row k holds columns cols[0..ncols-1] of frame k * stride.  Every frame
 * line is parsed and checked whatever the stride.  Frame lines after the
 * Frames: count are counted in b->extra_lines (not parsed); with strict
 * they are an error instead.  Fewer lines than Frames: is an error. */
int bvh_read_motion(struct input *in, struct bvh *b,
                    const struct bvh_column *cols, size_t ncols,
                    size_t stride, int strict, struct matrix *out,
                    struct diag *d);

/* The name of a channel, e.g. "Xrotation". */
const char *bvh_channel_name(int channel);

/* Parse one decimal number token s[0..len-1] (sign, digits, point, digits,
 * exponent; no hex, infinity or NaN) into *v, rounded exactly as strtod
 * does.  Returns 0, or -1 when it is not such a number or overflows. */
int bvh_parse_number(const char *s, size_t len, double *v);

/* Rotation representations for bvh_convert() (bvh2ang --repr). */
enum bvh_repr { BVH_REPR_EULER, BVH_REPR_UNWRAP, BVH_REPR_EXPMAP,
                BVH_REPR_QUAT, BVH_REPR_6D };

/* Parse "euler", "unwrap", "expmap", "quat" or "6d"; -1 for anything else. */
int bvh_repr_parse(const char *name);

/* The rotation matrix R = R_c1 * R_c2 * ... of the rotation channels
 * ch[0..n-1] (enum bvh_channel, rotations only) with angles a[] in radians;
 * R is row-major 3 x 3.  An axis the list lacks is a zero rotation. */
void bvh_euler_matrix(const int *ch, const double *a, int n, double R[9]);

/* Row-wise conversion of Euler rows (degrees, columns described by cols)
 * to a representation, for streaming output: expmap and 6d depend on the
 * row alone, unwrap and quat also on the previous row, which the converter
 * keeps.  Rows must be given in order. */
struct bvh_converter {
    const struct bvh_column *cols;
    size_t ncols;
    size_t out_cols;            /* values per output row */
    int repr, radians;
    size_t rows;                /* rows converted so far */
    double *prev;               /* unwrap: previous row; quat: quaternions */
    double *mix;                /* bvh_convert_between's Euler row */
};

/* Prepare c (the column list must outlive it).  An unknown repr is an
 * error. */
int bvh_converter_init(struct bvh_converter *c, const struct bvh_column *cols,
                       size_t ncols, int repr, int radians, struct diag *d);

/* Convert the next row: src has c->ncols values, dst gets c->out_cols
 * (dst may equal src when out_cols == ncols, i.e. euler and unwrap). */
void bvh_convert_row(struct bvh_converter *c, const double *src, double *dst);

/* Convert the next row as a fraction w (0 <= w < 1) of the way from the
 * Euler row src to the one after it, next (bvh2ang --fps between
 * frames): euler and unwrap interpolate each angle linearly the shorter
 * way round (exactly the rotation for a joint turning about one of its
 * channels' axes); expmap, quat and 6d interpolate each joint's rotation
 * itself, at constant angular speed along the shorter arc (slerp), and
 * write that. */
void bvh_convert_between(struct bvh_converter *c, const double *src, const double *next,
                         double w, double *dst);

/* Release c. */
void bvh_converter_free(struct bvh_converter *c);

/* The output column names of representation repr for cols: *names gets
 * one allocated name per output column (free with bvh_free_names). */
int bvh_column_names(const struct bvh *b, const struct bvh_column *cols,
                     size_t ncols, int repr, char ***names, size_t *nnames,
                     struct diag *d);

/* Convert m (frames x euler columns described by cols, in degrees) to the
 * representation repr, in place or into a new matrix (m is replaced).
 * Euler and unwrap keep the columns (radians when radians is set);
 * expmap, quat and 6d write 3, 4 and 6 columns per joint, in the order the
 * joints' first columns appear.  *names receives one column name per
 * output column (free with bvh_free_names), unless names is NULL. */
int bvh_convert(const struct bvh *b, const struct bvh_column *cols,
                size_t ncols, int repr, int radians, struct matrix *m,
                char ***names, size_t *nnames, struct diag *d);

/* Free a name list from bvh_convert or bvh_column_names. */
void bvh_free_names(char **names, size_t n);

#endif
