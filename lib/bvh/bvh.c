/* bvh.c - BVH parser, the hierarchy: ROOT, JOINT and End Site blocks up to
 * and including the MOTION header (Frames:, Frame Time:).
 *
 * The hierarchy is parsed line by line with an explicit heap stack of open
 * blocks (no recursion, so no nesting depth can overflow the C stack).
 * The frame lines are read by bvh_frames.c, numbers and lines by
 * bvh_lex.h, rotations by rot.c, column choice and names by bvh_names.c.
 */
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include "bvh_lex.h"

/* Cut the next whitespace-separated token from *p; returns its start (NUL
 * terminated in place) or NULL at the end of the line. */
static char *next_token(char **p)
{
    char *s = skip_space(*p);
    if (!*s) {
        *p = s;
        return NULL;
    }
    char *e = s;
    while (*e && !is_space((unsigned char)*e))
        e++;
    if (*e)
        *e++ = '\0';
    *p = e;
    return s;
}

/* Read the next line that holds a token; *s points at its first token. */
static int next_nonblank(struct input *in, struct bvh *b, char **s,
                         struct diag *d)
{
    for (;;) {
        char *p;
        size_t n;
        int r = bvh_next_line(in, b, &p, &n, d);
        if (r <= 0)
            return r;
        p = skip_space(p);
        if (*p) {
            /* Drop trailing separators so "rest of line" means the text. */
            char *e = p + strlen(p);
            while (e > p && is_space((unsigned char)e[-1]))
                *--e = '\0';
            *s = p;
            return 1;
        }
    }
}

/* ------------------------------------------------------------ hierarchy */

static const char *const channel_names[6] = {
    "Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation"
};

/* The canonical name of a channel, for column names and messages. */
const char *bvh_channel_name(int channel)
{
    return channel >= 0 && channel < 6 ? channel_names[channel] : "?";
}

/* Empty description, ready for bvh_read_header or bvh_free. */
void bvh_init(struct bvh *b)
{
    memset(b, 0, sizeof *b);
}

/* Release the joints and their names. */
void bvh_free(struct bvh *b)
{
    for (size_t i = 0; i < b->njoints; i++)
        free(b->joints[i].name);
    free(b->joints);
    bvh_init(b);
}

/* An open block of the hierarchy: a joint, or an End Site (joint -1). */
struct block {
    long joint;
    long line;
    int has_offset, has_child;
};

struct parse {
    struct input *in;
    struct bvh *b;
    struct diag *d;
    struct block *stack;
    size_t depth, cap;
    char q[DIAG_QUOTE_MAX];
};

/* Quote a token for a message. */
static const char *quote(struct parse *ps, const char *s)
{
    return diag_quote(ps->q, s, strlen(s));
}

/* Describe the innermost open block for messages: "joint 'X'" or "End
 * Site". Uses a static buffer, one call per message. */
static const char *block_name(struct parse *ps, const struct block *bl)
{
    static char buf[DIAG_QUOTE_MAX + 16];
    if (bl->joint < 0)
        return "End Site";
    const char *name = ps->b->joints[bl->joint].name;
    char q[DIAG_QUOTE_MAX];
    snprintf(buf, sizeof buf, "joint %s", diag_quote(q, name, strlen(name)));
    return buf;
}

/* Case-insensitive keyword test. */
static int is_word(const char *tok, const char *word)
{
    return tok && strcasecmp(tok, word) == 0;
}

/* Make room for one more element of size bytes in the array *p holding
 * n of *cap, for the joint list and the block stack. */
static int grow_array(void **p, size_t n, size_t *cap, size_t size, struct diag *d, long line)
{
    if (n < *cap)
        return 0;
    size_t c = *cap ? *cap * 2 : 32;
    void *np = realloc(*p, c * size);
    if (!np)
        return diag_set(d, line, "Out of memory for the hierarchy.");
    *p = np;
    *cap = c;
    return 0;
}

/* Push a new open block onto the parse stack (grows on the heap). */
static int push_block(struct parse *ps, long joint, long line)
{
    void *v = ps->stack;
    if (grow_array(&v, ps->depth, &ps->cap, sizeof *ps->stack, ps->d, line) < 0)
        return -1;
    ps->stack = v;
    ps->stack[ps->depth++] = (struct block){ joint, line, 0, 0 };
    return 0;
}

/* Add a joint named name (the rest of its ROOT/JOINT line) to b. */
static int add_joint(struct parse *ps, char *name, long parent)
{
    struct bvh *b = ps->b;
    long line = b->line;
    if (!*name)
        return diag_set(ps->d, line, "The joint has no name.");
    size_t len = strlen(name);
    if (len > BVH_MAX_NAME)
        return diag_set(ps->d, line, "The joint name %s is longer than %d bytes.",
                        quote(ps, name), BVH_MAX_NAME);
    void *v = b->joints;
    if (grow_array(&v, b->njoints, &b->joints_cap, sizeof *b->joints, ps->d, line) < 0)
        return -1;
    b->joints = v;
    struct bvh_joint *j = &b->joints[b->njoints];
    memset(j, 0, sizeof *j);
    j->name = malloc(len + 1);
    if (!j->name)
        return diag_set(ps->d, line, "Out of memory for the hierarchy.");
    memcpy(j->name, name, len + 1);
    j->parent = parent;
    j->line = line;
    j->nchannels = -1;
    b->njoints++;
    return push_block(ps, (long)b->njoints - 1, line);
}

/* After ROOT/JOINT/End Site: the rest of the line may end with "{" (then
 * it is cut off and *brace set); otherwise the next line must be "{". */
static int strip_brace(char *rest, int *brace)
{
    size_t n = strlen(rest);
    *brace = 0;
    if (n > 0 && rest[n - 1] == '{') {
        rest[--n] = '\0';
        while (n > 0 && is_space((unsigned char)rest[n - 1]))
            rest[--n] = '\0';
        *brace = 1;
    }
    return 0;
}

/* Require the "{" that opens the block just pushed. */
static int expect_open(struct parse *ps, int brace, const char *what)
{
    if (brace)
        return 0;
    char *s;
    int r = next_nonblank(ps->in, ps->b, &s, ps->d);
    if (r < 0)
        return -1;
    if (r == 0)
        return diag_set(ps->d, ps->b->line, "The file ends before the '{' of %s.", what);
    if (strcmp(s, "{") != 0)
        return diag_set(ps->d, ps->b->line, "Expected '{' to open %s, found %s.",
                        what, quote(ps, s));
    return 0;
}

/* Parse "OFFSET x y z" (p after the keyword). */
static int parse_offset(struct parse *ps, char *p, struct block *bl)
{
    long line = ps->b->line;
    if (bl->has_offset)
        return diag_set(ps->d, line, "The %s has a second OFFSET line.", block_name(ps, bl));
    double off[3];
    int n = 0;
    char *tok;
    while ((tok = next_token(&p))) {
        if (n == 3)
            return diag_set(ps->d, line, "OFFSET has more than 3 numbers.");
        if (!parse_number(tok, &off[n]))
            return diag_set(ps->d, line, "The OFFSET value %s is not a number.", quote(ps, tok));
        n++;
    }
    if (n < 3)
        return diag_set(ps->d, line, "OFFSET has %d numbers, expected 3.", n);
    bl->has_offset = 1;
    if (bl->joint >= 0)
        memcpy(ps->b->joints[bl->joint].offset, off, sizeof off);
    return 0;
}

/* Parse "CHANNELS n name..." (p after the keyword). */
static int parse_channels(struct parse *ps, char *p, struct block *bl)
{
    struct bvh *b = ps->b;
    long line = b->line;
    if (bl->joint < 0)
        return diag_set(ps->d, line, "An End Site cannot have CHANNELS.");
    struct bvh_joint *j = &b->joints[bl->joint];
    if (j->nchannels >= 0)
        return diag_set(ps->d, line, "The %s has a second CHANNELS line.", block_name(ps, bl));
    if (bl->has_child)
        return diag_set(ps->d, line, "The CHANNELS of %s come after its child joints; "
                        "they must come first.", block_name(ps, bl));
    char *tok = next_token(&p);
    if (!tok)
        return diag_set(ps->d, line, "CHANNELS has no count.");
    char *end;
    errno = 0;
    unsigned long long n = is_digit((unsigned char)*tok) ? strtoull(tok, &end, 10) : 0;
    if (!is_digit((unsigned char)*tok) || *end || errno == ERANGE)
        return diag_set(ps->d, line, "The CHANNELS count %s is not a whole number.", quote(ps, tok));
    if (n < 1 || n > BVH_MAX_CHANNELS)
        return diag_set(ps->d, line, "The CHANNELS count %s is out of range; a joint has 1 to %d channels.",
                        quote(ps, tok), BVH_MAX_CHANNELS);
    int k = 0;
    unsigned seen = 0;
    while ((tok = next_token(&p))) {
        int c;
        for (c = 0; c < 6; c++)
            if (strcasecmp(tok, channel_names[c]) == 0)
                break;
        if (c == 6)
            return diag_set(ps->d, line, "%s is not a channel name (expected Xposition, Yposition, "
                            "Zposition, Xrotation, Yrotation or Zrotation).", quote(ps, tok));
        if (seen & (1u << c))
            return diag_set(ps->d, line, "The channel %s appears twice in the CHANNELS of %s.",
                            channel_names[c], block_name(ps, bl));
        seen |= 1u << c;
        if ((unsigned long long)k < n)
            j->channel[k] = (unsigned char)c;
        k++;
    }
    if ((unsigned long long)k != n)
        return diag_set(ps->d, line, "CHANNELS says %llu but names %d channel%s.",
                        n, k, k == 1 ? "" : "s");
    j->nchannels = k;
    j->first_column = b->nchannels;
    b->nchannels += (size_t)k;
    return 0;
}

/* Close the innermost block, checking it is complete. */
static int close_block(struct parse *ps)
{
    long line = ps->b->line;
    if (ps->depth == 0)
        return diag_set(ps->d, line, "A '}' closes no open block.");
    struct block *bl = &ps->stack[ps->depth - 1];
    if (!bl->has_offset)
        return diag_set(ps->d, line, "The %s (line %ld) has no OFFSET line.", block_name(ps, bl), bl->line);
    if (bl->joint >= 0 && ps->b->joints[bl->joint].nchannels < 0)
        return diag_set(ps->d, line, "The %s (line %ld) has no CHANNELS line.", block_name(ps, bl), bl->line);
    ps->depth--;
    return 0;
}

/* Parse "WORD ... : value" header lines of MOTION: s is the line, words the
 * keywords before the colon ("Frames" or "Frame", "Time").  Returns the
 * value text or NULL when the line is not such a line. */
static char *header_value(char *s, const char *w1, const char *w2)
{
    size_t n1 = strlen(w1);
    if (strncasecmp(s, w1, n1) != 0)
        return NULL;
    s += n1;
    if (w2) {
        if (!is_space((unsigned char)*s))
            return NULL;
        s = skip_space(s);
        size_t n2 = strlen(w2);
        if (strncasecmp(s, w2, n2) != 0)
            return NULL;
        s += n2;
    }
    s = skip_space(s);
    if (*s != ':')
        return NULL;
    return skip_space(s + 1);
}

/* Parse the three MOTION header lines. */
static int parse_motion_header(struct parse *ps)
{
    struct bvh *b = ps->b;
    char *s, *v;
    int r = next_nonblank(ps->in, b, &s, ps->d);
    if (r < 0)
        return -1;
    if (r == 0)
        return diag_set(ps->d, b->line, "The file ends before the 'Frames:' line of MOTION.");
    if (!(v = header_value(s, "Frames", NULL)))
        return diag_set(ps->d, b->line, "Expected 'Frames: N' after MOTION, found %s.", quote(ps, s));
    char *end;
    errno = 0;
    b->frames_declared = is_digit((unsigned char)*v) ? strtoull(v, &end, 10) : 0;
    if (!is_digit((unsigned char)*v) || *end || errno == ERANGE)
        return diag_set(ps->d, b->line, "The frame count %s is not a whole number.", quote(ps, v));
    r = next_nonblank(ps->in, b, &s, ps->d);
    if (r < 0)
        return -1;
    if (r == 0)
        return diag_set(ps->d, b->line, "The file ends before the 'Frame Time:' line of MOTION.");
    if (!(v = header_value(s, "Frame", "Time")))
        return diag_set(ps->d, b->line, "Expected 'Frame Time: SECONDS' after Frames:, found %s.",
                        quote(ps, s));
    if (!parse_number(v, &b->frame_time) || !(b->frame_time >= 0))
        return diag_set(ps->d, b->line, "The frame time %s is not a number of seconds.", quote(ps, v));
    b->frame_time_line = b->line;
    if (b->nchannels > BVH_MAX_LINE / 2)
        return diag_set(ps->d, b->line, "The hierarchy declares %zu channels, more than a frame line "
                        "of %zu bytes can hold.", b->nchannels, BVH_MAX_LINE);
    return 0;
}

/* One line inside the hierarchy (after HIERARCHY): s is the trimmed line,
 * p its text after the first token.  Sets *motion when MOTION is reached. */
static int hierarchy_line(struct parse *ps, char *tok, char *p, int *motion)
{
    struct bvh *b = ps->b;
    long line = b->line;
    struct block *bl = ps->depth ? &ps->stack[ps->depth - 1] : NULL;
    int brace;
    if (is_word(tok, "}")) {
        if (*skip_space(p))
            return diag_set(ps->d, line, "Unexpected %s after '}'.", quote(ps, skip_space(p)));
        return close_block(ps);
    }
    if (is_word(tok, "MOTION")) {
        if (bl)
            return diag_set(ps->d, line, "MOTION appears inside %s opened at line %ld "
                            "(a '}' is missing).", block_name(ps, bl), bl->line);
        if (b->njoints == 0)
            return diag_set(ps->d, line, "MOTION comes before any ROOT joint.");
        *motion = 1;
        return 0;
    }
    if (!bl) {
        if (!is_word(tok, "ROOT"))
            return diag_set(ps->d, line, "Expected ROOT or MOTION, found %s.", quote(ps, tok));
        p = skip_space(p);
        strip_brace(p, &brace);
        if (add_joint(ps, p, -1) < 0)
            return -1;
        return expect_open(ps, brace, "the ROOT joint");
    }
    if (is_word(tok, "OFFSET"))
        return parse_offset(ps, p, bl);
    if (is_word(tok, "CHANNELS"))
        return parse_channels(ps, p, bl);
    if (is_word(tok, "JOINT") || is_word(tok, "ROOT")) {
        if (bl->joint < 0)
            return diag_set(ps->d, line, "An End Site cannot contain a joint.");
        if (is_word(tok, "ROOT"))
            return diag_set(ps->d, line, "ROOT appears inside %s; a ROOT opens a hierarchy.",
                            block_name(ps, bl));
        bl->has_child = 1;
        long parent = bl->joint;
        p = skip_space(p);
        strip_brace(p, &brace);
        if (add_joint(ps, p, parent) < 0)
            return -1;
        return expect_open(ps, brace, "the joint");
    }
    if (is_word(tok, "End")) {
        char *site = next_token(&p);
        if (!is_word(site, "Site") && !(site && strcasecmp(site, "Site{") == 0))
            return diag_set(ps->d, line, "Expected 'End Site', found 'End' followed by %s.",
                            quote(ps, site ? site : ""));
        brace = strcasecmp(site, "Site{") == 0;
        char *more = skip_space(p);
        if (is_word(more, "{"))
            brace = 1;
        else if (*more)
            return diag_set(ps->d, line, "Unexpected %s after 'End Site'.", quote(ps, more));
        if (bl->joint < 0)
            return diag_set(ps->d, line, "An End Site cannot contain an End Site.");
        bl->has_child = 1;
        if (push_block(ps, -1, line) < 0)
            return -1;
        return expect_open(ps, brace, "the End Site");
    }
    if (is_word(tok, "{"))
        return diag_set(ps->d, line, "A '{' opens no ROOT, JOINT or End Site.");
    return diag_set(ps->d, line, "Unexpected %s in %s (expected OFFSET, CHANNELS, JOINT, "
                    "End Site or '}').", quote(ps, tok), block_name(ps, bl));
}

/* Read the hierarchy and the MOTION header for bvh2ang and the tests. */
int bvh_read_header(struct input *in, struct bvh *b, struct diag *d)
{
    struct parse ps = { .in = in, .b = b, .d = d };
    char *s;
    int r = next_nonblank(in, b, &s, d);
    if (r < 0)
        return -1;
    if (r == 0)
        return diag_set(d, 0, "The file is empty.");
    quote(&ps, s);      /* the whole line, before tokenizing cuts it */
    char *p = s;
    char *tok = next_token(&p);
    if (!is_word(tok, "HIERARCHY") || *skip_space(p))
        return diag_set(d, b->line, "Expected HIERARCHY, found %s; this is not a BVH file.", ps.q);
    int motion = 0, rc = 0;
    while (!motion) {
        r = next_nonblank(in, b, &s, d);
        if (r < 0) {
            rc = -1;
            break;
        }
        if (r == 0) {
            if (ps.depth)
                rc = diag_set(d, b->line, "The file ends inside %s opened at line %ld "
                              "(a '}' is missing).", block_name(&ps, &ps.stack[ps.depth - 1]),
                              ps.stack[ps.depth - 1].line);
            else if (b->njoints == 0)
                rc = diag_set(d, b->line, "The HIERARCHY has no ROOT joint.");
            else
                rc = diag_set(d, b->line, "The file has no MOTION section.");
            break;
        }
        p = s;
        tok = next_token(&p);
        if (hierarchy_line(&ps, tok, p, &motion) < 0) {
            rc = -1;
            break;
        }
    }
    free(ps.stack);
    if (rc == 0)
        rc = parse_motion_header(&ps);
    return rc;
}
