/* test_fk.c - library-level checks of bvh2pos's algorithms, run by
 * tests/bvh2pos.bats:
 *
 *   test_fk chain      lib/body/fk.c against positions worked out by hand for a
 *                      four-joint chain with known rotations, channel orders
 *                      ZYX, XYZ, YXZ and ZXY, and position channels on a
 *                      non-root joint
 *   test_fk bodyroot   lib/body/bodyroot.c: the first joint whose positions move
 *   test_fk resample   lib/body/resample.c on a ramp and its edge cases
 *   test_fk skeleton   lib/body/skeleton.c: structural rules (a clavicle named
 *                      LeftShoulder, twist helpers, zero-length links) and
 *                      the --map reader's errors
 *   test_fk bodyframe  lib/body/bodyframe.c: heading, origin, floor, size, up
 *
 * Failed checks print "FAIL: ..." and exit 1; success prints "ok: ..." and
 * exits 0.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "bodyframe.h"
#include "bodyroot.h"
#include "bvh.h"
#include "fk.h"
#include "resample.h"
#include "skeleton.h"

static int failures;

/* Report a failed check and remember it, for every test below. */
#define CHECK(cond, ...)                                                   \
    do {                                                                   \
        if (!(cond)) {                                                     \
            printf("FAIL: %s:%d: ", __FILE__, __LINE__);                   \
            printf(__VA_ARGS__);                                           \
            putchar('\n');                                                 \
            failures++;                                                    \
        }                                                                  \
    } while (0)

/* Parse BVH text into b and its frames (all columns) into m; exits on a
 * parse error, which is a broken test. */
static void load(const char *text, struct bvh *b, struct matrix *m)
{
    struct input in;
    struct diag d = {0, ""};
    struct bvh_column *cols;
    size_t ncols;
    bvh_init(b);
    input_open_memory(&in, text, strlen(text), "test");
    if (bvh_read_header(&in, b, &d) < 0 || bvh_all_columns(b, &cols, &ncols, &d) < 0 ||
        bvh_read_motion(&in, b, cols, ncols, 1, 1, m, &d) < 0) {
        printf("FAIL: cannot parse the test file: %ld: %s\n", d.line, d.msg);
        exit(1);
    }
    free(cols);
    input_close(&in);
}

/* Compare 3 values to 1e-12. */
static void expect3(const char *what, const double *got, double x, double y, double z)
{
    CHECK(fabs(got[0] - x) < 1e-12 && fabs(got[1] - y) < 1e-12 && fabs(got[2] - z) < 1e-12,
          "%s: got (%.15g, %.15g, %.15g), expected (%.15g, %.15g, %.15g)", what,
          got[0], got[1], got[2], x, y, z);
}

/* The chain: A (ROOT, ZYX) - B (XYZ) - C (YXZ) - D (ZXY with positions). */
static const char chain[] =
    "HIERARCHY\n"
    "ROOT A\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n"
    " JOINT B\n {\n  OFFSET 1 0 0\n  CHANNELS 3 Xrotation Yrotation Zrotation\n"
    "  JOINT C\n  {\n   OFFSET 0 2 0\n   CHANNELS 3 Yrotation Xrotation Zrotation\n"
    "   JOINT D\n   {\n    OFFSET 0 0 3\n"
    "    CHANNELS 6 Zrotation Xrotation Yrotation Xposition Yposition Zposition\n"
    "    End Site\n    {\n     OFFSET 0 1 0\n    }\n   }\n  }\n }\n}\n"
    "MOTION\nFrames: 5\nFrame Time: 0.1\n"
    /* 1: A at (10,20,30) turned 90 about Z; B 90 about X; C 90 about Y. */
    "10 20 30 90 0 0  90 0 0  90 0 0  0 0 0 1 0 0\n"
    /* 2: B 90 about X then 90 about Y: order matters. */
    "0 0 0 0 0 0  90 90 0  0 0 0  0 0 0 1 0 0\n"
    /* 3: A 30 about Y. */
    "0 0 0 0 30 0  0 0 0  0 0 0  0 0 0 1 0 0\n"
    /* 4: C 90 about Y then 90 about X (YXZ). */
    "0 0 0 0 0 0  0 0 0  90 90 0  0 0 0 1 0 0\n"
    /* 5: D's position channels (0 0 3.5) replace its offset (0 0 3); B
     * -90 about Z. */
    "0 0 0 0 0 0  0 0 -90  0 0 0  45 0 0 0 0 3.5\n";

/* Forward kinematics against the hand-computed positions. */
static void test_chain(void)
{
    struct bvh b;
    struct matrix m;
    struct fk f;
    struct diag d = {0, ""};
    double pos[12], rot[36];
    load(chain, &b, &m);
    CHECK(fk_init(&f, &b, NULL, &d) == 0, "fk_init: %s", d.msg);
    /* Frame 1: W_A = Rz90; p_B = (10,20,30) + Rz90 (1,0,0) = (10,21,30);
     * p_C = p_B + Rz90 Rx90 (0,2,0) = p_B + (0,0,2);
     * p_D = p_C + Rz90 Rx90 Ry90 (1,0,0) = p_C + (-1,0,0). */
    fk_frame(&f, MATRIX_ROW(&m, 0), pos, rot);
    expect3("frame 1 A", pos, 10, 20, 30);
    expect3("frame 1 B", pos + 3, 10, 21, 30);
    expect3("frame 1 C", pos + 6, 10, 21, 32);
    expect3("frame 1 D", pos + 9, 9, 21, 32);
    /* W_A = Rz90 maps x to y. */
    expect3("frame 1 W_A column x", (double[]){rot[0], rot[3], rot[6]}, 0, 1, 0);
    /* Frame 2: p_C = (1,0,0) + Rx90 Ry90 (0,2,0) = (1,0,2) (not (3,0,0),
     * which Ry90 Rx90 would give); p_D = p_C + Rx90 Ry90 (1,0,0) = p_C +
     * (0,1,0). */
    fk_frame(&f, MATRIX_ROW(&m, 1), pos, NULL);
    expect3("frame 2 C", pos + 6, 1, 0, 2);
    expect3("frame 2 D", pos + 9, 1, 1, 2);
    /* Frame 3: everything turned 30 about Y. */
    double c = cos(M_PI / 6), s = sin(M_PI / 6);
    fk_frame(&f, MATRIX_ROW(&m, 2), pos, NULL);
    expect3("frame 3 B", pos + 3, c, 0, -s);
    expect3("frame 3 C", pos + 6, c, 2, -s);
    expect3("frame 3 D", pos + 9, 2 * c, 2, -2 * s);
    /* Frame 4: p_D = (1,2,0) + Ry90 Rx90 (1,0,0) = (1,2,-1) (not (1,3,0)). */
    fk_frame(&f, MATRIX_ROW(&m, 3), pos, NULL);
    expect3("frame 4 D", pos + 9, 1, 2, -1);
    /* Frame 5: W_B = Rz(-90) maps y to x: p_C = (1,0,0) + (2,0,0); D's
     * translation is (0,0,3.5); its own rotation moves only what is below. */
    fk_frame(&f, MATRIX_ROW(&m, 4), pos, NULL);
    expect3("frame 5 C", pos + 6, 3, 0, 0);
    expect3("frame 5 D", pos + 9, 3, 0, 3.5);
    CHECK(fabs(fk_link_length(&b, 3, MATRIX_ROW(&m, 4)) - 3.5) < 1e-15, "link length with positions");
    CHECK(fabs(fk_link_length(&b, 3, NULL) - 3) < 1e-15, "link length from the offset");
    fk_free(&f);
    /* Only C wanted: A, B, C computed, D left alone. */
    unsigned char want[4] = {0, 0, 1, 0};
    CHECK(fk_init(&f, &b, want, &d) == 0 && f.nneed == 3, "fk_init with want: %zu joints", f.nneed);
    pos[9] = pos[10] = pos[11] = -7;
    fk_frame(&f, MATRIX_ROW(&m, 0), pos, NULL);
    expect3("want C", pos + 6, 10, 21, 32);
    expect3("D untouched", pos + 9, -7, -7, -7);
    fk_free(&f);
    matrix_free(&m);
    bvh_free(&b);
    if (!failures)
        printf("ok: forward kinematics of the chain\n");
}

/* The body root: which joint's positions move. */
static void test_bodyroot(void)
{
    static const char head[] =
        "HIERARCHY\nROOT R\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
        " JOINT H\n {\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
        "  JOINT S\n  {\n   OFFSET 0 1 0\n   CHANNELS 3 Zrotation Xrotation Yrotation\n"
        "   End Site\n   {\n    OFFSET 0 1 0\n   }\n  }\n }\n}\nMOTION\nFrames: 2\nFrame Time: 0.1\n";
    static const char *const frames[] = {
        "0 0 0 0 0 0 1 2 3 0 0 0 0 0 0\n0 0 0 0 0 0 1 2 4 0 0 0 0 0 0\n",   /* H moves */
        "5 0 0 0 0 0 1 2 3 0 0 0 0 0 0\n6 0 0 0 0 0 1 2 4 0 0 0 0 0 0\n",   /* R and H: R first */
        "0 0 0 0 0 0 1 2 3 0 0 0 0 0 0\n0 0 0 9 0 0 1 2 3 0 0 0 0 0 0\n",   /* none: the ROOT */
    };
    static const size_t expect[] = {1, 0, 0};
    for (int k = 0; k < 3; k++) {
        char text[1024];
        snprintf(text, sizeof text, "%s%s", head, frames[k]);
        struct bvh b;
        struct matrix m;
        struct diag d = {0, ""};
        load(text, &b, &m);
        CHECK(bvh_body_root_needs_motion(&b) == 1, "needs motion");
        size_t r = bvh_body_root(&b, &m);
        CHECK(r == expect[k], "case %d: body root %zu, expected %zu", k, r, expect[k]);
        struct bvh_column *cols;
        size_t n;
        CHECK(bvh_body_root_columns(&b, r, NULL, 0, &cols, &n, &d) == 0, "columns: %s", d.msg);
        CHECK(n == (r == 1 ? 3u : 6u), "case %d: %zu columns kept", k, n);
        CHECK(cols[0].joint == (r == 1 ? 2u : 1u), "case %d: first kept joint %zu", k, cols[0].joint);
        free(cols);
        matrix_free(&m);
        bvh_free(&b);
    }
    struct bvh b;
    struct matrix m;
    load("HIERARCHY\nROOT R\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Zposition\n"
         " JOINT H\n {\n  OFFSET 0 1 0\n  CHANNELS 1 Zrotation\n  End Site\n  {\n   OFFSET 0 1 0\n  }\n }\n}\n"
         "MOTION\nFrames: 1\nFrame Time: 0.1\n0 0 0 5\n", &b, &m);
    CHECK(bvh_body_root_needs_motion(&b) == 0 && bvh_body_root(&b, NULL) == 0, "only the ROOT moves");
    matrix_free(&m);
    bvh_free(&b);
    if (!failures)
        printf("ok: body root\n");
}

/* Resampling a ramp v = 10 * t: every output row must be 10 * k / fps. */
static void test_resample(void)
{
    double data[2 * 13];
    for (int i = 0; i < 13; i++) {
        data[2 * i] = 10 * (i * 0.1);
        data[2 * i + 1] = -1;
    }
    struct matrix in = {13, 2, data}, out;
    struct diag d = {0, ""};
    /* 10 fps, 1.2 s -> 4 fps: 0, 0.25, ... 1.0 (5 rows). */
    CHECK(resample_linear(&in, 0.1, 4, &out, &d) == 0 && out.rows == 5 && out.cols == 2,
          "4 fps: %zu rows", out.rows);
    for (size_t k = 0; k < out.rows; k++)
        CHECK(fabs(MATRIX_AT(&out, k, 0) - 10 * (double)k / 4) < 1e-12 && MATRIX_AT(&out, k, 1) == -1,
              "4 fps row %zu: %g", k, MATRIX_AT(&out, k, 0));
    matrix_free(&out);
    /* Upsampling 10 -> 30: 37 rows, the last at 1.2 s exactly. */
    CHECK(resample_linear(&in, 0.1, 30, &out, &d) == 0 && out.rows == 37, "30 fps: %zu rows", out.rows);
    CHECK(out.rows == 37 && fabs(MATRIX_AT(&out, 36, 0) - 12) < 1e-12, "30 fps last row");
    matrix_free(&out);
    CHECK(resample_linear(&in, 0, 30, &out, &d) == -1 && strstr(d.msg, "Frame Time is 0"), "%s", d.msg);
    CHECK(resample_linear(&in, 0.1, 0, &out, &d) == -1, "fps 0");
    struct matrix empty = {0, 2, data};
    CHECK(resample_linear(&empty, 0.1, 30, &out, &d) == 0 && out.rows == 0 && out.cols == 2, "no rows");
    matrix_free(&out);
    struct matrix one = {1, 2, data};
    CHECK(resample_linear(&one, 0.1, 30, &out, &d) == 0 && out.rows == 1, "one row");
    matrix_free(&out);
    /* A rounded Frame Time: 0.0333333 s at 30 fps keeps every row (13, not
     * 12: the last is 12 x 0.0333333 s, before 12 / 30 s) and each row's
     * values exactly; .0083333 s (120.0005 fps) at 30 keeps rows 0, 4, 8, 12.
     * Past the 0.1% slack (0.0333 s: 30.03 fps) the take is interpolated. */
    CHECK(resample_linear(&in, 0.0333333, 30, &out, &d) == 0 && out.rows == 13, "30 to 30: %zu rows",
          out.rows);
    for (size_t k = 0; k < out.rows; k++)
        CHECK(MATRIX_AT(&out, k, 0) == data[2 * k], "30 to 30 row %zu: %.17g", k, MATRIX_AT(&out, k, 0));
    matrix_free(&out);
    CHECK(resample_linear(&in, .0083333, 30, &out, &d) == 0 && out.rows == 4, "120 to 30: %zu rows",
          out.rows);
    for (size_t k = 0; k < out.rows; k++)
        CHECK(MATRIX_AT(&out, k, 0) == data[2 * 4 * k], "120 to 30 row %zu: %.17g", k,
              MATRIX_AT(&out, k, 0));
    matrix_free(&out);
    CHECK(resample_linear(&in, 0.0333, 30, &out, &d) == 0 && out.rows == 12, "30.03 to 30: %zu rows",
          out.rows);
    CHECK(out.rows == 12 && MATRIX_AT(&out, 1, 0) != data[2], "30.03 to 30: interpolated");
    matrix_free(&out);
    if (!failures)
        printf("ok: resampling\n");
}

/* A small humanoid: the joint names are filled in (printf %s, 18 of them
 * in the order below), so one structure is tried under several
 * conventions.  It has a clavicle between the chest and each shoulder and a
 * zero-length neck base. */
static const char humanoid[] =
    "HIERARCHY\nROOT %s\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    " JOINT %s\n {\n  OFFSET 1 -1 0\n  CHANNELS 3 Zrotation Xrotation Yrotation\n"       /* lhip */
    "  JOINT %s\n  {\n   OFFSET 0 -4 0\n   CHANNELS 3 Zrotation Xrotation Yrotation\n"     /* lknee */
    "   JOINT %s\n   {\n    OFFSET 0 -4 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n" /* lankle */
    "    End Site\n    {\n     OFFSET 0 0 1\n    }\n   }\n  }\n }\n"
    " JOINT %s\n {\n  OFFSET -1 -1 0\n  CHANNELS 3 Zrotation Xrotation Yrotation\n"      /* rhip */
    "  JOINT %s\n  {\n   OFFSET 0 -4 0\n   CHANNELS 3 Zrotation Xrotation Yrotation\n"
    "   JOINT %s\n   {\n    OFFSET 0 -4 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n"
    "    End Site\n    {\n     OFFSET 0 0 1\n    }\n   }\n  }\n }\n"
    " JOINT %s\n {\n  OFFSET 0 3 0\n  CHANNELS 3 Zrotation Xrotation Yrotation\n"        /* chest */
    "  JOINT %s\n  {\n   OFFSET 0 0 0\n   CHANNELS 3 Zrotation Xrotation Yrotation\n"      /* neck base */
    "   JOINT %s\n   {\n    OFFSET 0 1 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n"  /* head */
    "    End Site\n    {\n     OFFSET 0 1 0\n    }\n   }\n  }\n"
    "  JOINT %s\n  {\n   OFFSET 0.5 0 0\n   CHANNELS 3 Zrotation Xrotation Yrotation\n"    /* lclavicle */
    "   JOINT %s\n   {\n    OFFSET 1 0 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n"  /* lshoulder */
    "    JOINT %s\n    {\n     OFFSET 2 0 0\n     CHANNELS 3 Zrotation Xrotation Yrotation\n" /* twist */
    "     JOINT %s\n     {\n      OFFSET 1 0 0\n      CHANNELS 3 Zrotation Xrotation Yrotation\n" /* lelbow */
    "      JOINT %s\n      {\n       OFFSET 3 0 0\n       CHANNELS 3 Zrotation Xrotation Yrotation\n" /* lwrist */
    "       End Site\n       {\n        OFFSET 1 0 0\n       }\n      }\n     }\n    }\n   }\n  }\n"
    "  JOINT %s\n  {\n   OFFSET -1.5 0 0\n   CHANNELS 3 Zrotation Xrotation Yrotation\n"   /* rshoulder */
    "   JOINT %s\n   {\n    OFFSET -3 0 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n" /* relbow */
    "    JOINT %s\n    {\n     OFFSET -3 0 0\n     CHANNELS 3 Zrotation Xrotation Yrotation\n" /* rwrist */
    "     End Site\n     {\n      OFFSET -1 0 0\n     }\n    }\n   }\n  }\n }\n}\n"
    "MOTION\nFrames: 1\nFrame Time: 0.1\n0 9 0%s\n";

/* Build the humanoid with the 18 names given, every angle 0. */
static void humanoid_load(const char *const n[18], struct bvh *b, struct matrix *m)
{
    char zeros[18 * 3 * 2 + 1] = "", *text = malloc(16384);
    if (!text)
        exit(1);
    for (int k = 0; k < 18 * 3; k++)
        strcat(zeros, " 0");
    snprintf(text, 16384, humanoid, n[0], n[1], n[2], n[3], n[4], n[5], n[6], n[7], n[8], n[9],
             n[10], n[11], n[12], n[13], n[14], n[15], n[16], n[17], zeros);
    load(text, b, m);
    free(text);
}

/* The index of joint name in b, or -2. */
static long joint(const struct bvh *b, const char *name)
{
    for (size_t j = 0; j < b->njoints; j++)
        if (strcmp(b->joints[j].name, name) == 0)
            return (long)j;
    return -2;
}

/* Check map against the 16 expected joint names. */
static void expect_map(const char *what, const struct bvh *b, const skel_map map,
                       const char *const want[CANON_JOINTS])
{
    for (int c = 0; c < CANON_JOINTS; c++)
        CHECK(map[c] == joint(b, want[c]), "%s: %s is joint %ld (%s), expected %s", what,
              canon_names[c], map[c], map[c] >= 0 ? b->joints[map[c]].name : "none", want[c]);
}

/* Read a map file from text. */
static int map_from(const char *text, const struct bvh *b, skel_map map, struct diag *d)
{
    struct input in;
    input_open_memory(&in, text, strlen(text), "map");
    int rc = skel_map_read(&in, b, map, d);
    input_close(&in);
    return rc;
}

/* The structural rules and the map reader. */
static void test_skeleton(void)
{
    struct bvh b;
    struct matrix m;
    struct diag d = {0, ""};
    skel_map map;
    unsigned missing = 99;
    /* CMU style: LeftShoulder is the clavicle; a twist helper in the arm;
     * Neck a zero-length link at the chest. */
    static const char *const cmu2[18] = {
        "Hips", "LeftUpLeg", "LeftLeg", "LeftFoot", "RightUpLeg", "RightLeg", "RightFoot",
        "Spine1", "Neck", "Head", "LeftShoulder", "LeftArm", "LeftArmTwist", "LeftForeArm",
        "LeftHand", "RightArm", "RightForeArm", "RightHand",
    };
    static const char *const cmu2_want[CANON_JOINTS] = {
        "Hips", "Spine1", "Neck", "Head", "LeftArm", "LeftForeArm", "LeftHand",
        "RightArm", "RightForeArm", "RightHand",
        "LeftUpLeg", "LeftLeg", "LeftFoot", "RightUpLeg", "RightLeg", "RightFoot",
    };
    humanoid_load(cmu2, &b, &m);
    skel_map_clear(map);
    CHECK(skel_map_rules(&b, map, &missing, &d) == 0 && missing == 0, "cmu2: %s", d.msg);
    expect_map("cmu2", &b, map, cmu2_want);
    /* The body size: legs 8, hips to head 3 + 0 + 1 = 4. */
    CHECK(fabs(body_size(&b, map, MATRIX_ROW(&m, 0)) - 12) < 1e-12, "body size %g",
          body_size(&b, map, MATRIX_ROW(&m, 0)));
    /* A map overrides: lwrist given as the elbow moves the elbow up. */
    skel_map_clear(map);
    CHECK(map_from("# comment\n\nlwrist\tLeftForeArm\r\nhead\tNeck\n", &b, map, &d) == 0, "map: %s", d.msg);
    CHECK(skel_map_rules(&b, map, &missing, &d) == 0, "map rules: %s", d.msg);
    CHECK(map[CANON_LWRIST] == joint(&b, "LeftForeArm") && map[CANON_LELBOW] == joint(&b, "LeftArm")
          && map[CANON_LSHOULDER] == joint(&b, "LeftShoulder") && map[CANON_HEAD] == joint(&b, "Neck"),
          "map-derived arm");
    /* Map errors, with their lines. */
    static const char *const bad[][2] = {
        {"lwrist LeftHand\n", "1: Expected 'CANONICAL<TAB>JOINT', found 'lwrist LeftHand' without a TAB"},
        {"#\nwrist\tLeftHand\n", "2: Unknown canonical joint 'wrist'"},
        {"lwrist\tLeftHand\nlwrist\tLeftHand\n", "2: The canonical joint 'lwrist' is given twice"},
        {"lwrist\tLefthand\n", "1: The skeleton has no joint named 'Lefthand' (for lwrist)"},
    };
    for (size_t k = 0; k < sizeof bad / sizeof *bad; k++) {
        char got[600];
        skel_map_clear(map);
        d.line = 0;
        int rc = map_from(bad[k][0], &b, map, &d);
        snprintf(got, sizeof got, "%ld: %s", d.line, d.msg);
        CHECK(rc == -1 && strstr(got, bad[k][1]), "map error %zu: got '%s'", k, got);
    }
    matrix_free(&m);
    bvh_free(&b);
    /* mocapbank style: LeftCollar is the clavicle and LeftShoulder the
     * shoulder; DAZ, Bandai and biped names. */
    static const char *const conv[][18] = {
        {"Hips", "LeftHip", "LeftKnee", "LeftAnkle", "RightHip", "RightKnee", "RightAnkle",
         "Chest2", "Neck0", "Head", "LeftCollar", "LeftShoulder", "LeftShoulderRoll", "LeftElbow",
         "LeftWrist", "RightShoulder", "RightElbow", "RightWrist"},
        {"hip", "lThigh", "lShin", "lFoot", "rThigh", "rShin", "rFoot", "chest", "neck", "head",
         "lCollar", "lShldr", "lShldrTwist", "lForeArm", "lHand", "rShldr", "rForeArm", "rHand"},
        {"Hips", "UpperLeg_L", "LowerLeg_L", "Foot_L", "UpperLeg_R", "LowerLeg_R", "Foot_R",
         "Chest", "Neck", "Head", "Shoulder_L", "UpperArm_L", "UpperArm_Twist_L", "LowerArm_L",
         "Hand_L", "UpperArm_R", "LowerArm_R", "Hand_R"},
        {"Bip01 Pelvis", "Bip01 L Thigh", "Bip01 L Calf", "Bip01 L Foot", "Bip01 R Thigh",
         "Bip01 R Calf", "Bip01 R Foot", "Bip01 Spine2", "Bip01 Neck", "Bip01 Head",
         "Bip01 L Clavicle", "Bip01 L UpperArm", "Bip01 LUpArmTwist", "Bip01 L Forearm",
         "Bip01 L Hand", "Bip01 R UpperArm", "Bip01 R Forearm", "Bip01 R Hand"},
        {"mixamorig:Hips", "mixamorig:LeftUpLeg", "mixamorig:LeftLeg", "mixamorig:LeftFoot",
         "mixamorig:RightUpLeg", "mixamorig:RightLeg", "mixamorig:RightFoot", "mixamorig:Spine2",
         "mixamorig:Neck", "mixamorig:Head", "mixamorig:LeftShoulder", "mixamorig:LeftArm",
         "mixamorig:LeftArmRoll", "mixamorig:LeftForeArm", "mixamorig:LeftHand",
         "mixamorig:RightArm", "mixamorig:RightForeArm", "mixamorig:RightHand"},
    };
    /* Canonical joint -> index in the 19 names. */
    static const int slot[CANON_JOINTS] = { 0, 7, 8, 9, 11, 13, 14, 15, 16, 17, 1, 2, 3, 4, 5, 6 };
    for (size_t k = 0; k < sizeof conv / sizeof *conv; k++) {
        const char *want[CANON_JOINTS];
        for (int c = 0; c < CANON_JOINTS; c++)
            want[c] = conv[k][slot[c]];
        humanoid_load(conv[k], &b, &m);
        skel_map_clear(map);
        CHECK(skel_map_rules(&b, map, &missing, &d) == 0, "convention %zu: %s", k, d.msg);
        expect_map(conv[k][0], &b, map, want);
        matrix_free(&m);
        bvh_free(&b);
    }
    /* No wrists: the error names them and the message lists the joints. */
    static const char *const nohands[18] = {
        "Hips", "LeftUpLeg", "LeftLeg", "LeftFoot", "RightUpLeg", "RightLeg", "RightFoot",
        "Spine1", "Neck", "Head", "LeftShoulder", "LeftArm", "LeftArmTwist", "LeftForeArm",
        "LeftPaw", "RightArm", "RightForeArm", "RightPaw",
    };
    humanoid_load(nohands, &b, &m);
    skel_map_clear(map);
    CHECK(skel_map_rules(&b, map, &missing, &d) == -1, "no hands accepted");
    unsigned want_missing = 1u << CANON_LWRIST | 1u << CANON_LELBOW | 1u << CANON_LSHOULDER |
        1u << CANON_RWRIST | 1u << CANON_RELBOW | 1u << CANON_RSHOULDER | 1u << CANON_CHEST;
    CHECK(missing == want_missing, "missing %#x, expected %#x", missing, want_missing);
    char *msg = skel_missing_message(&b, missing);
    CHECK(msg && strstr(msg, "canonical chest, lshoulder, lelbow, lwrist, rshoulder, relbow, "
                        "rwrist; its joints are 'Hips', 'LeftUpLeg'")
          && strstr(msg, "'RightPaw'; give the missing ones with --map FILE"), "message: %s", msg);
    free(msg);
    matrix_free(&m);
    bvh_free(&b);
    CHECK(canon_index("rankle") == 15 && canon_index("Hips") == -1, "canon_index");
    if (!failures)
        printf("ok: skeleton rules\n");
}

/* The body frame of hand-made rows: joints hips, lhip, rhip, lankle,
 * rankle, head (6 joints, 18 columns). */
static void test_bodyframe(void)
{
    /* Row 0: hips at (5, 10, 7), facing -x (left is +z... left = lhip - rhip
     * = (0,0,2), so x axis = +z world, forward = x cross y = (-1,0,0)).
     * Row 1: the hip joints vertically aligned: the heading is kept. */
    double data[2 * 18] = {
        5, 10, 7,   5, 9, 8,   5, 9, 6,   5, 1, 8,   5, 2, 6,   4, 15, 7,
        0, 10, 0,   0, 9, 0,   0, 8, 0,   1, 1, 1,   0, 3, 0,   0, 15, 0,
    };
    struct matrix m = {2, 18, data};
    struct body_ref r = {0, 1, 2, 3, 4, 5};
    CHECK(body_detect_up(&m, &r) == BODY_UP_Y, "up y");
    body_frame(&m, &r);
    /* Row 0: the head (4,15,7) is 1 forward of the hips: z = 1; y = 15 - 1. */
    expect3("row 0 hips", data, 0, 9, 0);
    expect3("row 0 lhip", data + 3, 1, 8, 0);
    expect3("row 0 head", data + 15, 0, 14, 1);
    /* Row 1 keeps row 0's heading: world +z is body x, world -x body z. */
    expect3("row 1 lankle", data + 18 + 9, 1, 0, -1);
    /* z-up input: (x, y, z) -> (x, z, -y). */
    double zd[18] = { 0, 0, 10,  1, 0, 9,  -1, 0, 9,  1, 0, 1,  -1, 0, 1,  0, 0, 15 };
    struct matrix z = {1, 18, zd};
    CHECK(body_detect_up(&z, &r) == BODY_UP_Z, "up z");
    body_to_y_up(&z, BODY_UP_Z);
    expect3("z-up head", zd + 15, 0, 15, 0);
    body_scale(&z, 5);
    expect3("scaled head", zd + 15, 0, 3, 0);
    if (!failures)
        printf("ok: body frame\n");
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: test_fk chain|bodyroot|resample|skeleton|bodyframe\n");
        return 2;
    }
    if (strcmp(argv[1], "chain") == 0)
        test_chain();
    else if (strcmp(argv[1], "bodyroot") == 0)
        test_bodyroot();
    else if (strcmp(argv[1], "resample") == 0)
        test_resample();
    else if (strcmp(argv[1], "skeleton") == 0)
        test_skeleton();
    else if (strcmp(argv[1], "bodyframe") == 0)
        test_bodyframe();
    else {
        fprintf(stderr, "test_fk: unknown test '%s'\n", argv[1]);
        return 2;
    }
    return failures ? 1 : 0;
}
