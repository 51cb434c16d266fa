/* test_bvh - checks of lib/bvh/bvh.c that tests/bvh2ang.bats runs:
 *
 *   test_bvh number        the number parser equals strtod bit for bit, alone
 *                          and inside frame lines read in place
 *   test_bvh rotations     rotations known by hand, several channel orders
 *   test_bvh roundtrip     expmap, quat and 6d back to matrices (1e-9)
 *   test_bvh deep N        a hierarchy N joints deep parses (no recursion)
 *   test_bvh bench FILE... in-process throughput of the parser (MB/s)
 *
 * Each prints "ok ..." and exits 0, or names the first failure and exits 1.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "bvh.h"
#include "check.h"

/* Report a failed check (CHECK's report), giving up after 20. */
static void fail(const char *what)
{
    CHECK(0, "%s", what);
    if (failures >= 20) {
        fprintf(stderr, "too many failures\n");
        exit(1);
    }
}

/* A deterministic generator for random tokens and angles. */
static uint64_t rng_state = 88172645463325252ull;
static uint64_t rng(void)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return rng_state;
}

/* Compare bvh_parse_number with strtod on one token that is valid. */
static void check_token(const char *t)
{
    double a = 0, b = strtod(t, NULL);
    int rc = bvh_parse_number(t, strlen(t), &a);
    if (isinf(b)) {
        /* Overflow: refused, as bvh2ang refuses what no double holds. */
        if (rc == 0) {
            char msg[256];
            snprintf(msg, sizeof msg, "'%s' overflows but was accepted as %g", t, a);
            fail(msg);
        }
        return;
    }
    if (rc < 0 || memcmp(&a, &b, sizeof a) != 0) {
        char msg[256];
        snprintf(msg, sizeof msg, "'%s': parsed %.17g, strtod %.17g", t, a, b);
        fail(msg);
    }
}

/* Random decimal tokens of every shape the grammar allows, plus edge
 * cases, must parse to strtod's bits; junk must be refused. */
/* The frame reader parses tokens in place in its read buffer, ended by a
 * blank, CR, LF or the end of the input: parse 200000 random tokens laid
 * out as frame lines (3 numbers each, separators and line ends of every
 * kind, lines cut by the 64 KiB buffer anywhere) and compare every value
 * with strtod.  Returns the token count. */
static long test_frame_tokens(void)
{
    enum { FRAMES = 66667 };
    size_t cap = (size_t)FRAMES * 3 * 48 + 512, len = 0;
    char *text = malloc(cap);
    double *want = malloc((size_t)FRAMES * 3 * sizeof *want);
    if (!text || !want) {
        fail("out of memory");
        return 0;
    }
    len += (size_t)sprintf(text, "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n"
                           "End Site\n{\nOFFSET 0 1 0\n}\n}\nMOTION\nFrames: %d\nFrame Time: 0.01\n", FRAMES);
    static const char *const sep[] = { " ", "\t", "  ", " \t ", "\v", "\f" };
    static const char *const eol[] = { "\n", "\r\n", "\r", " \n", "\t\r\n", "\n\n" };
    for (int f = 0; f < FRAMES; f++) {
        for (int c = 0; c < 3; c++) {
            char *t = text + len, *p = t;
            uint64_t r = rng();
            if (r & 1)
                *p++ = r & 2 ? '-' : '+';
            int ni = (int)(rng() % (r & 4 ? 4 : 21)), nf = (int)(rng() % (r & 8 ? 6 : 21));
            for (int i = 0; i < ni; i++)
                *p++ = (char)('0' + rng() % 10);
            if (nf || !ni)
                *p++ = '.';
            for (int i = 0; i < nf || (!ni && !nf && i < 1); i++)
                *p++ = (char)('0' + rng() % 10);
            if (r & 16)
                p += sprintf(p, "%c%d", r & 32 ? 'e' : 'E', (int)(rng() % 70) - 35);
            *p = '\0';
            want[3 * f + c] = strtod(t, NULL);
            len += (size_t)(p - t);
            const char *s = c < 2 ? sep[rng() % 6] : eol[rng() % 6];
            len += (size_t)sprintf(text + len, "%s", s);
        }
    }
    struct input in;
    struct bvh b;
    struct bvh_column *cols;
    size_t ncols;
    struct matrix m = {0, 0, NULL};
    struct diag d = {0, ""};
    input_open_memory(&in, text, len, "tokens");
    bvh_init(&b);
    if (bvh_read_header(&in, &b, &d) < 0 || bvh_rotation_columns(&b, 0, NULL, 0, &cols, &ncols, &d) < 0
        || bvh_read_motion(&in, &b, cols, ncols, 1, 1, &m, &d) < 0) {
        char msg[sizeof d.msg + 64];
        snprintf(msg, sizeof msg, "frame tokens:%ld: %s", d.line, d.msg);
        fail(msg);
    } else {
        if (m.rows != FRAMES || m.cols != 3)
            fail("frame tokens: wrong shape");
        for (size_t i = 0; i < m.rows * m.cols && i < (size_t)FRAMES * 3; i++)
            if (memcmp(&m.data[i], &want[i], sizeof *want) != 0) {
                char msg[200];
                snprintf(msg, sizeof msg, "frame tokens: value %zu: parsed %.17g, strtod %.17g",
                         i, m.data[i], want[i]);
                fail(msg);
            }
        free(cols);
    }
    matrix_free(&m);
    bvh_free(&b);
    input_close(&in);
    free(text);
    free(want);
    return FRAMES * 3;
}

static int test_number(void)
{
    static const char *const good[] = {
        "0", "-0", "+0", "0.0", "-0.000000", ".5", "5.", "-.5", "1e0", "1E+2", "1e-2",
        "9007199254740992", "9007199254740993", "9007199254740993.0", "1e22", "1e23",
        "8.98846567431158e307", "1.7976931348623157e308", "2.2250738585072014e-308",
        "4.9e-324", "1e-400", "0.1", "0.2", "0.3", "123456789012345678901234567890",
        "0.000000000000000000000000000001", "-17.3198", "9.3722", ".0083333",
        "0.0417083750417", "1.00000000000000011102230246251565404236316680908203125",
        "1.00000000000000011102230246251565404236316680908203124", "00000000000000000000000001.5",
        "1e0000000000000000000000000022", "3.14159265358979323846264338327950288",
    };
    static const char *const bad[] = {
        "", "-", "+", ".", "-.", "e5", "1e", "1e+", "1e-", "0x10", "inf", "-inf", "nan",
        "infinity", "1.2.3", "1,5", "--1", "+-1", "1e5x", "12a", "1e400", "-1e400", " 1", "1 ",
        "1..2", "1ee2",
    };
    long n = 0;
    for (size_t i = 0; i < sizeof good / sizeof *good; i++, n++)
        check_token(good[i]);
    for (size_t i = 0; i < sizeof bad / sizeof *bad; i++, n++) {
        double v;
        if (bvh_parse_number(bad[i], strlen(bad[i]), &v) == 0) {
            char msg[128];
            snprintf(msg, sizeof msg, "'%s' accepted as %g", bad[i], v);
            fail(msg);
        }
    }
    char t[128];
    for (int k = 0; k < 300000; k++, n++) {
        char *p = t;
        uint64_t r = rng();
        if (r & 1)
            *p++ = '-';
        int ni = (int)(rng() % (r & 2 ? 4 : 24)), nf = (int)(rng() % (r & 4 ? 8 : 24));
        if (ni == 0 && nf == 0)
            ni = 1;
        for (int i = 0; i < ni; i++)
            *p++ = (char)('0' + rng() % 10);
        if (nf || (r & 8)) {
            *p++ = '.';
            for (int i = 0; i < nf; i++)
                *p++ = (char)('0' + rng() % 10);
        }
        if (r & 16)
            p += sprintf(p, "e%d", (int)(rng() % 80) - 40);
        else if (r & 32)
            p += sprintf(p, "e%d", (int)(rng() % 660) - 330);
        *p = '\0';
        check_token(t);
    }
    /* Every length of integer and fraction part from 0 to 25 digits (odd
     * and even runs: the digit loop takes two at a time). */
    for (int ni = 0; ni <= 25; ni++)
        for (int nf = 0; nf <= 25; nf++)
            for (int rep = 0; rep < 4; rep++, n++) {
                char *p = t;
                if (rep & 1)
                    *p++ = '-';
                for (int i = 0; i < ni; i++)
                    *p++ = (char)('0' + rng() % 10);
                if (nf || ni == 0)
                    *p++ = '.';
                for (int i = 0; i < nf; i++)
                    *p++ = (char)('0' + rng() % 10);
                if (ni == 0 && nf == 0)
                    *p++ = '0';
                if (rep & 2)
                    p += sprintf(p, "e%d", (int)(rng() % 60) - 30);
                *p = '\0';
                check_token(t);
            }
    n += test_frame_tokens();
    if (failures)
        return 1;
    printf("ok %ld tokens\n", n);
    return 0;
}

/* Parse a BVH held in a string through the library as bvh2ang does, and
 * convert its rotations to repr. */
static int parse_string(const char *text, int repr, struct bvh *b, struct matrix *m,
                        struct bvh_column **cols, size_t *ncols)
{
    struct input in;
    struct diag d = {0, ""};
    input_open_memory(&in, text, strlen(text), "(test)");
    bvh_init(b);
    if (bvh_read_header(&in, b, &d) < 0 || bvh_rotation_columns(b, 0, NULL, 0, cols, ncols, &d) < 0
        || bvh_read_motion(&in, b, *cols, *ncols, 1, 1, m, &d) < 0
        || bvh_convert(b, *cols, *ncols, repr, 0, m, NULL, NULL, &d) < 0) {
        fprintf(stderr, "FAIL: parse: line %ld: %s\n", d.line, d.msg);
        input_close(&in);
        return -1;
    }
    input_close(&in);
    return 0;
}

/* Compare n doubles within tol. */
static void expect_near(const char *what, const double *got, const double *want, int n, double tol)
{
    for (int i = 0; i < n; i++)
        if (!(fabs(got[i] - want[i]) <= tol)) {
            char msg[256];
            snprintf(msg, sizeof msg, "%s: element %d is %.17g, expected %.17g", what, i, got[i], want[i]);
            fail(msg);
            return;
        }
}

/* Rotations whose matrices, quaternions, rotation vectors and 6d columns
 * are known by hand. */
static int test_rotations(void)
{
    const double h = sqrt(0.5), third = 2 * M_PI / 3 / sqrt(3);
    double R[9];
    int zyx[3] = { BVH_ZROTATION, BVH_YROTATION, BVH_XROTATION };
    int xy[2] = { BVH_XROTATION, BVH_YROTATION }, yx[2] = { BVH_YROTATION, BVH_XROTATION };
    double a90[3] = { M_PI / 2, 0, 0 }, b90[2] = { M_PI / 2, M_PI / 2 };
    bvh_euler_matrix(zyx, a90, 3, R);
    expect_near("Rz(90) in ZYX order", R, (double[]){ 0, -1, 0, 1, 0, 0, 0, 0, 1 }, 9, 1e-15);
    bvh_euler_matrix(xy, b90, 2, R);
    expect_near("Rx(90) Ry(90)", R, (double[]){ 0, 0, 1, 1, 0, 0, 0, 1, 0 }, 9, 1e-15);
    bvh_euler_matrix(yx, b90, 2, R);
    expect_near("Ry(90) Rx(90)", R, (double[]){ 0, 1, 0, 0, 0, -1, -1, 0, 0 }, 9, 1e-15);
    int y1[1] = { BVH_YROTATION };
    double a30[1] = { M_PI / 6 };
    bvh_euler_matrix(y1, a30, 1, R);
    expect_near("Ry(30) alone", R, (double[]){ sqrt(3) / 2, 0, 0.5, 0, 1, 0, -0.5, 0, sqrt(3) / 2 }, 9, 1e-15);

    /* Joint A: Z=90 (ZYX); B: X=90 Y=90 (XY order, Z missing); C: Y=90
     * X=90 (YXZ with Z=0); D: X=180 then -180 (the quat sign must hold). */
    const char *text =
        "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n"
        " JOINT B\n {\n  OFFSET 0 1 0\n  CHANNELS 2 Xrotation Yrotation\n"
        "  JOINT C\n  {\n   OFFSET 0 1 0\n   CHANNELS 3 Yrotation Xrotation Zrotation\n"
        "   JOINT D\n   {\n    OFFSET 0 1 0\n    CHANNELS 1 Xrotation\n    End Site\n    {\n     OFFSET 0 1 0\n    }\n   }\n  }\n }\n}\n"
        "MOTION\nFrames: 2\nFrame Time: 0.1\n"
        "1 2 3 90 0 0 90 90 90 90 0 180\n"
        "1 2 3 90 0 0 90 90 90 90 0 -179\n";
    struct bvh b;
    struct matrix m;
    struct bvh_column *cols;
    size_t ncols;
    if (parse_string(text, BVH_REPR_QUAT, &b, &m, &cols, &ncols) < 0)
        return 1;
    if (m.rows != 2 || m.cols != 16)
        fail("quat: shape");
    else {
        expect_near("quat A", MATRIX_ROW(&m, 0), (double[]){ h, 0, 0, h }, 4, 1e-15);
        expect_near("quat B", MATRIX_ROW(&m, 0) + 4, (double[]){ 0.5, 0.5, 0.5, 0.5 }, 4, 1e-15);
        /* Ry(90) Rx(90) = [[0 1 0] [0 0 -1] [-1 0 0]]: 120 deg about (1, 1, -1). */
        expect_near("quat C", MATRIX_ROW(&m, 0) + 8, (double[]){ 0.5, 0.5, 0.5, -0.5 }, 4, 1e-15);
        expect_near("quat D frame 1", MATRIX_ROW(&m, 0) + 12, (double[]){ 0, 1, 0, 0 }, 4, 1e-15);
        /* -179 deg about X is q = (cos -89.5, sin -89.5, 0, 0) = (0.0087, -1, 0, 0);
         * the hemisphere rule flips it next to (0, 1, 0, 0). */
        double c = cos(-179.0 * M_PI / 360), s = sin(-179.0 * M_PI / 360);
        expect_near("quat D frame 2", MATRIX_ROW(&m, 1) + 12, (double[]){ -c, -s, 0, 0 }, 4, 1e-15);
    }
    matrix_free(&m);
    free(cols);
    bvh_free(&b);

    if (parse_string(text, BVH_REPR_EXPMAP, &b, &m, &cols, &ncols) < 0)
        return 1;
    expect_near("expmap A", MATRIX_ROW(&m, 0), (double[]){ 0, 0, M_PI / 2 }, 3, 1e-15);
    expect_near("expmap B", MATRIX_ROW(&m, 0) + 3, (double[]){ third, third, third }, 3, 1e-15);
    expect_near("expmap C", MATRIX_ROW(&m, 0) + 6, (double[]){ third, third, -third }, 3, 1e-15);
    expect_near("expmap D", MATRIX_ROW(&m, 1) + 9, (double[]){ -179.0 * M_PI / 180, 0, 0 }, 3, 1e-14);
    matrix_free(&m);
    free(cols);
    bvh_free(&b);

    if (parse_string(text, BVH_REPR_6D, &b, &m, &cols, &ncols) < 0)
        return 1;
    expect_near("6d A", MATRIX_ROW(&m, 0), (double[]){ 0, 1, 0, -1, 0, 0 }, 6, 1e-15);
    expect_near("6d B", MATRIX_ROW(&m, 0) + 6, (double[]){ 0, 1, 0, 0, 0, 1 }, 6, 1e-15);
    matrix_free(&m);
    free(cols);
    bvh_free(&b);

    /* unwrap: 170, -170 (a jump of -340 = +20), 190 -> 170, 190, 190. */
    const char *wrap =
        "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 1 Zrotation\n}\nMOTION\nFrames: 4\nFrame Time: 1\n"
        "170\n-170\n190\n-540\n";
    if (parse_string(wrap, BVH_REPR_UNWRAP, &b, &m, &cols, &ncols) < 0)
        return 1;
    expect_near("unwrap", m.data, (double[]){ 170, 190, 190, 180 }, 4, 0);
    matrix_free(&m);
    free(cols);
    bvh_free(&b);
    if (failures)
        return 1;
    printf("ok rotations\n");
    return 0;
}

/* Rotation matrix of a unit quaternion (w, x, y, z). */
static void quat_matrix(const double *q, double R[9])
{
    double w = q[0], x = q[1], y = q[2], z = q[3];
    double v[9] = { 1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),
                    2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
                    2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y) };
    memcpy(R, v, sizeof v);
}

/* Rodrigues' formula for a rotation vector. */
static void expmap_matrix(const double *e, double R[9])
{
    double t = sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
    double q[4] = { cos(t / 2), 0, 0, 0 };
    for (int k = 0; k < 3; k++)
        q[1 + k] = t > 0 ? e[k] / t * sin(t / 2) : 0;
    quat_matrix(q, R);
}

/* The rotation whose first two columns are c (6d), third = c1 x c2. */
static void sixd_matrix(const double *c, double R[9])
{
    const double *a = c, *b = c + 3;
    double v[9] = { a[0], b[0], a[1] * b[2] - a[2] * b[1],
                    a[1], b[1], a[2] * b[0] - a[0] * b[2],
                    a[2], b[2], a[0] * b[1] - a[1] * b[0] };
    memcpy(R, v, sizeof v);
}

/* Random angles in every channel order (3, 2 and 1 axes): each
 * representation converted back to a matrix equals the Euler matrix. */
static int test_roundtrip(void)
{
    static const char *const orders[] = {
        "Xrotation Yrotation Zrotation", "Xrotation Zrotation Yrotation", "Yrotation Xrotation Zrotation",
        "Yrotation Zrotation Xrotation", "Zrotation Xrotation Yrotation", "Zrotation Yrotation Xrotation",
        "Zrotation Xrotation", "Yrotation",
    };
    const int nord = 8, frames = 500;
    size_t cap = 1 << 20, len = 0;
    char *text = malloc(cap);
    len += (size_t)sprintf(text + len, "HIERARCHY\n");
    int nch = 0;
    for (int j = 0; j < nord; j++) {
        int k = (int)(strlen(orders[j]) + 1) / 10;
        nch += k;
        len += (size_t)sprintf(text + len, "%s J%d\n{\nOFFSET 0 0 0\nCHANNELS %d %s\n", j ? "JOINT" : "ROOT", j, k, orders[j]);
    }
    for (int j = 0; j < nord; j++)
        len += (size_t)sprintf(text + len, "}\n");
    len += (size_t)sprintf(text + len, "MOTION\nFrames: %d\nFrame Time: 0.01\n", frames);
    for (int f = 0; f < frames; f++) {
        for (int c = 0; c < nch; c++)
            len += (size_t)sprintf(text + len, "%.6f ", (double)(rng() % 720000000) / 1e6 - 360.0);
        text[len++] = '\n';
    }
    text[len] = '\0';
    struct bvh b;
    struct matrix eu, rep;
    struct bvh_column *cols;
    size_t ncols;
    if (parse_string(text, BVH_REPR_EULER, &b, &eu, &cols, &ncols) < 0)
        return 1;
    free(cols);
    bvh_free(&b);
    double worst = 0;
    for (int repr = BVH_REPR_EXPMAP; repr <= BVH_REPR_6D; repr++) {
        if (parse_string(text, repr, &b, &rep, &cols, &ncols) < 0)
            return 1;
        size_t w = repr == BVH_REPR_EXPMAP ? 3 : repr == BVH_REPR_QUAT ? 4 : 6;
        for (size_t f = 0; f < eu.rows; f++) {
            size_t col = 0;
            for (int j = 0; j < nord; j++) {
                int ch[3], n = 0;
                double a[3];
                for (; col < ncols && cols[col].joint == (size_t)j; col++) {
                    ch[n] = cols[col].channel;
                    a[n++] = MATRIX_AT(&eu, f, col) * M_PI / 180;
                }
                double R[9], S[9];
                const double *v = MATRIX_ROW(&rep, f) + w * (size_t)j;
                bvh_euler_matrix(ch, a, n, R);
                if (repr == BVH_REPR_EXPMAP)
                    expmap_matrix(v, S);
                else if (repr == BVH_REPR_QUAT)
                    quat_matrix(v, S);
                else
                    sixd_matrix(v, S);
                for (int i = 0; i < 9; i++)
                    worst = fmax(worst, fabs(R[i] - S[i]));
                if (repr == BVH_REPR_QUAT && f > 0) {
                    const double *p = v - rep.cols;
                    if (p[0] * v[0] + p[1] * v[1] + p[2] * v[2] + p[3] * v[3] < 0)
                        fail("quat: consecutive frames on opposite hemispheres");
                }
            }
        }
        matrix_free(&rep);
        free(cols);
        bvh_free(&b);
    }
    matrix_free(&eu);
    free(text);
    if (!(worst <= 1e-9)) {
        char msg[96];
        snprintf(msg, sizeof msg, "round trip error %.3g exceeds 1e-9", worst);
        fail(msg);
    }
    if (failures)
        return 1;
    printf("ok roundtrip %d frames x %d orders, max error %.3g\n", frames, nord, worst);
    return 0;
}

/* A hierarchy n joints deep, each with 3 rotation channels. */
static int test_deep(long n)
{
    size_t cap = (size_t)n * 80 + 256, len = 0;
    char *text = malloc(cap);
    if (!text)
        return 1;
    len += (size_t)sprintf(text + len, "HIERARCHY\n");
    for (long i = 0; i < n; i++)
        len += (size_t)sprintf(text + len, "%s J%ld\n{\nOFFSET 0 1 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n",
                               i ? "JOINT" : "ROOT", i);
    for (long i = 0; i < n; i++)
        text[len++] = '}', text[len++] = '\n';
    len += (size_t)sprintf(text + len, "MOTION\nFrames: 0\nFrame Time: 1\n");
    struct bvh b;
    struct matrix m;
    struct bvh_column *cols;
    size_t ncols;
    int rc = parse_string(text, BVH_REPR_EULER, &b, &m, &cols, &ncols);
    if (rc == 0) {
        if (b.njoints != (size_t)n || ncols != (size_t)n * 3 || b.joints[n - 1].parent != n - 2)
            fail("deep: wrong joint or column count");
        else
            printf("ok %zu joints, %zu columns\n", b.njoints, ncols);
        matrix_free(&m);
        free(cols);
        bvh_free(&b);
    }
    free(text);
    return rc < 0 || failures;
}

/* In-process throughput of the library over files (one process, as
 * numpy.loadtxt runs in one): prints bytes, seconds and MB/s. */
static int bench(int argc, char **argv)
{
    double secs = 0;
    unsigned long long bytes = 0;
    for (int i = 0; i < argc; i++) {
        FILE *fp = fopen(argv[i], "rb");
        if (!fp) {
            perror(argv[i]);
            return 1;
        }
        size_t cap = 1 << 20, len = 0, got;
        char *buf = malloc(cap);
        while ((got = fread(buf + len, 1, cap - len, fp)) > 0)
            if ((len += got) == cap)
                buf = realloc(buf, cap *= 2);
        fclose(fp);
        struct timespec t0, t1;
        clock_gettime(CLOCK_MONOTONIC, &t0);
        struct bvh b;
        struct matrix m;
        struct bvh_column *cols;
        size_t ncols;
        struct input in;
        struct diag d = {0, ""};
        input_open_memory(&in, buf, len, argv[i]);
        bvh_init(&b);
        if (bvh_read_header(&in, &b, &d) < 0 || bvh_rotation_columns(&b, 0, NULL, 0, &cols, &ncols, &d) < 0
            || bvh_read_motion(&in, &b, cols, ncols, 1, 0, &m, &d) < 0) {
            fprintf(stderr, "%s:%ld: %s\n", argv[i], d.line, d.msg);
            return 1;
        }
        clock_gettime(CLOCK_MONOTONIC, &t1);
        secs += (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
        bytes += len;
        matrix_free(&m);
        free(cols);
        bvh_free(&b);
        input_close(&in);
        free(buf);
    }
    printf("%llu %.6f %.1f\n", bytes, secs, (double)bytes / secs / 1e6);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc >= 2 && strcmp(argv[1], "number") == 0)
        return test_number();
    if (argc >= 2 && strcmp(argv[1], "rotations") == 0)
        return test_rotations();
    if (argc >= 2 && strcmp(argv[1], "roundtrip") == 0)
        return test_roundtrip();
    if (argc >= 3 && strcmp(argv[1], "deep") == 0)
        return test_deep(atol(argv[2]));
    if (argc >= 2 && strcmp(argv[1], "bench") == 0)
        return bench(argc - 2, argv + 2);
    fprintf(stderr, "usage: test_bvh number|rotations|roundtrip|deep N|bench FILE...\n");
    return 2;
}
