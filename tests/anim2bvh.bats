#!/usr/bin/env bats
# anim2bvh: one animation of an FBX, glTF, Collada ... file as BVH text.
# Skipped as a whole when anim2bvh was not built (configure found no
# libassimp, or --without-assimp).
load common

B="$DATA/bvh"
FORMATS="$MOCAPIDX_SHARED/data/formats"
GEN="$MOCAPIDX_SRCDIR/tests/gltfgen.py"
FK="$MOCAPIDX_SRCDIR/tests/bvhfk.py"
# Round trips must give the same joint positions within this fraction of
# the body size (the diagonal of the box around all joint positions); the
# glTF keys are single precision, and the largest difference measured is
# 2.3e-7.
TOL=1e-5

setup() {
    GLTF=$BATS_FILE_TMPDIR
    [ -x "$MOCAPIDX_BUILDDIR/anim2bvh" ] || skip "anim2bvh not built (configure found no libassimp)"
    # LeakSanitizer: nothing of assimp's needs suppressing in 5.2, but a
    # newer assimp's leaks would be listed in this file (see its comments).
    export LSAN_OPTIONS="suppressions=$MOCAPIDX_SRCDIR/tests/valgrind/assimp.lsan${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
}

# Skip unless assimp's command-line tool (Debian package assimp-utils) is there.
need_assimp() {
    command -v assimp >/dev/null 2>&1 || skip "assimp (assimp-utils) not installed"
}

need_formats() {
    [ -f "$FORMATS/huesitos.fbx" ] || skip "shared formats data not present ($FORMATS)"
}

# The small glTF files of tests/gltfgen.py, made once: $GLTF/KIND.gltf.
setup_file() {
    local py k
    py=$(command -v python3) || return 0
    for k in nonuniform names static twoanims morph; do "$py" "$GEN" "$k" "$BATS_FILE_TMPDIR/$k.gltf"; done
}
gen() {
    [ -f "$GLTF/$1.gltf" ] || skip "python3 not available"
}

# BVH -> assimp export -> .glb -> anim2bvh for each file, then the same
# frame counts and joint positions (tests/bvhfk.py: forward kinematics
# from the two texts) and the same frame times (to the 7 digits of a float).
round_trip() {
    local src base t=$BATS_TEST_TMPDIR pairs=() a b
    for src in "$@"; do
        base=$(basename "$src"); base=${base%.gz}; base=${base%.bvh}
        gzip -dcf "$src" > "$t/$base.bvh"
        assimp export "$t/$base.bvh" "$t/$base.glb" > "$t/export.log" 2>&1 || { cat "$t/export.log"; return 1; }
        anim2bvh -o "$t/$base.out.bvh" "$t/$base.glb"
        a=$(awk '/^[ \t]*Frame Time:/ { print $3; exit }' "$t/$base.bvh")
        b=$(awk '/^[ \t]*Frame Time:/ { print $3; exit }' "$t/$base.out.bvh")
        awk -v a="$a" -v b="$b" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= 1e-6 * a) }' ||
            { echo "$base: frame time $a became $b"; return 1; }
        pairs+=("$t/$base.bvh" "$t/$base.out.bvh")
    done
    "$PYTHON" "$FK" --tol "$TOL" "${pairs[@]}"
}

# ------------------------------------------------------------ round trips

@test "anim2bvh: round trip of the hand-made fixture (ZXY root with positions last, XYZ, a six-channel YZX child)" {
    need_assimp; need_numpy
    run round_trip "$B/small.bvh"
    expect_status 0 "small.bvh: frames 3, joints 3"
}

@test "anim2bvh: round trips of other exporters' files (mixed, YXZ, rotation-first root, mixamo names)" {
    need_assimp; need_numpy; need_edge
    not_under_valgrind
    run round_trip "$EDGE"/{pybvh-mixed_orders,pybvh-yxz_crlf,pybvh-rotation_first_root,bvhpython-mixamo}.bvh
    expect_status 0 "bvhpython-mixamo.bvh: frames 69, joints 55"
}

@test "anim2bvh: round trips of CMU motions (gzip, 120 fps)" {
    need_assimp; need_numpy; need_cmu
    not_under_valgrind
    run round_trip "$CMU/09_03.bvh.gz" "$CMU/02_03.bvh.gz"
    expect_status 0 "02_03.bvh: frames "
}

@test "anim2bvh: the round trip through the canonical body of bvh2pos agrees" {
    need_assimp; need_numpy; need_cmu
    command -v bvh2pos >/dev/null 2>&1 || skip "bvh2pos not built on this branch"
    local t=$BATS_TEST_TMPDIR
    gzip -dc "$CMU/09_03.bvh.gz" > "$t/a.bvh"
    assimp export "$t/a.bvh" "$t/a.glb" > /dev/null 2>&1
    anim2bvh "$t/a.glb" | bvh2pos -o "$t/b.npy"
    bvh2pos -o "$t/a.npy" "$t/a.bvh"
    "$PYTHON" -c '
import sys, numpy as np
a, b = np.load(sys.argv[1]), np.load(sys.argv[2])
assert a.shape == b.shape, (a.shape, b.shape)
size = np.ptp(a.reshape(-1, 3), axis=0).max()
d = np.abs(a - b).max()
assert d <= float(sys.argv[3]) * size, (d, size)' "$t/a.npy" "$t/b.npy" "$TOL"
    # Every joint, in the file's coordinates, for the hand-made fixture too.
    cp "$B/small.bvh" "$t/s.bvh"
    assimp export "$t/s.bvh" "$t/s.glb" > /dev/null 2>&1
    anim2bvh "$t/s.glb" | bvh2pos --joints all --frame world --scale none -o "$t/sb.npy"
    bvh2pos --joints all --frame world --scale none -o "$t/sa.npy" "$t/s.bvh"
    "$PYTHON" -c '
import sys, numpy as np
a, b = np.load(sys.argv[1]), np.load(sys.argv[2])
assert a.shape == b.shape == (3, 9), (a.shape, b.shape)
assert np.abs(a - b).max() <= 1e-5 * 139, np.abs(a - b).max()' "$t/sa.npy" "$t/sb.npy"
}

@test "anim2bvh: a .gltf with an external buffer reads from its path" {
    need_assimp; need_numpy
    local t=$BATS_TEST_TMPDIR
    cp "$B/small.bvh" "$t/s.bvh"
    assimp export "$t/s.bvh" "$t/s.gltf" > /dev/null 2>&1
    grep -q '"s.bin"' "$t/s.gltf"
    anim2bvh -o "$t/s.out.bvh" "$t/s.gltf"
    "$PYTHON" "$FK" --tol "$TOL" "$t/s.bvh" "$t/s.out.bvh"
    # ... and not from standard input, which has no directory to find s.bin in.
    run anim2bvh - < "$t/s.gltf"
    expect_error 1 "anim2bvh: (standard input): assimp cannot read the file: "
    [[ "$output" == *"s.bin"*"needs a path"* ]]
}

# ------------------------------------------------------------ input

@test "anim2bvh: standard input ('-' or no operand) and gzip give the bytes the path gives" {
    need_assimp
    local t=$BATS_TEST_TMPDIR
    cp "$B/small.bvh" "$t/s.bvh"
    assimp export "$t/s.bvh" "$t/s.glb" > /dev/null 2>&1
    anim2bvh "$t/s.glb" > "$t/ref.bvh"
    anim2bvh - < "$t/s.glb" > "$t/stdin.bvh"
    anim2bvh < "$t/s.glb" > "$t/none.bvh"
    gzip -c "$t/s.glb" > "$t/s.glb.gz"
    anim2bvh "$t/s.glb.gz" > "$t/gz.bvh"
    gzip -dc "$t/s.glb.gz" | anim2bvh > "$t/pipe.bvh"
    for f in stdin none gz pipe; do cmp "$t/ref.bvh" "$t/$f.bvh"; done
    # Text formats from standard input too (BVH itself, here).
    anim2bvh - < "$B/small.bvh" | cmp - <(anim2bvh "$B/small.bvh")
}

@test "anim2bvh: BVH in, BVH out: the same joint positions, rotations now ZYX" {
    need_numpy
    anim2bvh -o "$BATS_TEST_TMPDIR/s.bvh" "$B/small.bvh"
    "$PYTHON" "$FK" --tol "$TOL" "$B/small.bvh" "$BATS_TEST_TMPDIR/s.bvh"
    run grep -c "CHANNELS 3 Zrotation Yrotation Xrotation" "$BATS_TEST_TMPDIR/s.bvh"
    [ "$output" = 1 ]
    run grep -c "CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation" "$BATS_TEST_TMPDIR/s.bvh"
    [ "$output" = 2 ]
}

# ------------------------------------------------------------ frames

@test "anim2bvh: --fps 30 of a 120 fps motion keeps every fourth frame exactly" {
    need_assimp; need_numpy; need_cmu
    local t=$BATS_TEST_TMPDIR
    gzip -dc "$CMU/09_03.bvh.gz" > "$t/a.bvh"
    assimp export "$t/a.bvh" "$t/a.glb" > /dev/null 2>&1
    run anim2bvh --list --fps 30 "$t/a.glb"
    expect_status 0
    [ "$(cut -f3,4,5 <<< "$output")" = "$(printf '33\t30\tresampled')" ]
    anim2bvh --fps 30 -o "$t/b.bvh" "$t/a.glb"
    grep -q '^Frame Time: 0.0333333333$' "$t/b.bvh"
    # Frames 0, 4, ..., 128 of the original, with Frame Time 1/30.
    awk '/^Frames:/ { print "Frames: 33"; next } /^Frame Time:/ { print "Frame Time: 0.0333333"; m = 1; k = 0; next }
         m { if (k++ % 4 == 0) print; next } { print }' "$t/a.bvh" > "$t/a30.bvh"
    "$PYTHON" "$FK" --tol "$TOL" "$t/a30.bvh" "$t/b.bvh"
}

@test "anim2bvh: keys on no uniform grid are resampled at 30 fps: linear positions, slerp rotations" {
    gen nonuniform
    run anim2bvh --list "$GLTF/nonuniform.gltf"
    expect_status 0
    [ "$output" = "$(printf '0\t1\t31\t30\tresampled\tnonuniform')" ]
    anim2bvh "$GLTF/nonuniform.gltf" > "$BATS_TEST_TMPDIR/n.bvh"
    grep -q '^Frames: 31$' "$BATS_TEST_TMPDIR/n.bvh"
    # Frame k at t = k/30: root x = 3t; mid turns about Z by the keys
    # 0, 30, 60, 90 degrees at 0, 0.1, 0.35, 1 s, a constant axis, so slerp
    # is linear in the angle between keys.
    awk 'm { k++; t = k / 30; x = 3 * t
             if (t <= 0.1) z = 300 * t; else if (t <= 0.35) z = 30 + 120 * (t - 0.1); else z = 60 + 30 * (t - 0.35) / 0.65
             d = $1 - x; e = $7 - z; if (d < 0) d = -d; if (e < 0) e = -e
             if (d > 1e-6 || e > 1e-4 || $2 != 0 || $4 != 0 || $8 != 0 || $9 != 0) { print "frame " k ": " $0 " expected x " x " z " z; bad = 1 } }
         /^Frame Time:/ { m = 1; k = -1 }
         END { exit bad }' "$BATS_TEST_TMPDIR/n.bvh"
    # --fps 10: 11 frames, the key at 0.1 s exactly.
    anim2bvh --fps 10 "$GLTF/nonuniform.gltf" > "$BATS_TEST_TMPDIR/n10.bvh"
    grep -q '^Frames: 11$' "$BATS_TEST_TMPDIR/n10.bvh"
    [ "$(awk 'm && ++k == 2 { print $1, $7 } /^Frame Time:/ { m = 1 }' "$BATS_TEST_TMPDIR/n10.bvh")" = "0.3 30.0000002" ]
}

@test "anim2bvh: the glTF skin's rotation keys become Z angles (decoded from the file independently)" {
    need_formats; need_python
    run anim2bvh --list "$FORMATS/simple_skin.gltf"
    [ "$output" = "$(printf '0\t5.5\t12\t2\tkeys\t')" ]
    anim2bvh "$FORMATS/simple_skin.gltf" > "$BATS_TEST_TMPDIR/s.bvh"
    # The angles 2 atan2(z, w) of the keys in the file's own buffer.
    "$PY" -c '
import base64, json, math, struct, sys
g = json.load(open(sys.argv[1]))
def acc(i):
    a = g["accessors"][i]; v = g["bufferViews"][a["bufferView"]]
    data = base64.b64decode(g["buffers"][v["buffer"]]["uri"].split(",")[1])
    n = {"SCALAR": 1, "VEC4": 4}[a["type"]] * a["count"]
    off = v.get("byteOffset", 0) + a.get("byteOffset", 0)
    return struct.unpack_from("<%df" % n, data, off)
s = g["animations"][0]["samplers"][0]
q = acc(s["output"])
for k in range(len(acc(s["input"]))):
    x, y, z, w = q[4 * k:4 * k + 4]
    print("%.4f" % math.degrees(2 * math.atan2(z, w)))' "$FORMATS/simple_skin.gltf" > "$BATS_TEST_TMPDIR/want"
    awk 'm { printf "%.4f\n", $7 } /^Frame Time:/ { m = 1 }' "$BATS_TEST_TMPDIR/s.bvh" > "$BATS_TEST_TMPDIR/got"
    diff "$BATS_TEST_TMPDIR/want" "$BATS_TEST_TMPDIR/got"
}

# ------------------------------------------------------------ shared formats

@test "anim2bvh: the shared FBX, glTF and Collada files convert, and bvh2ang (and bvh2pos) read the BVH" {
    need_formats
    local f frames
    for f in huesitos.fbx simple_skin.gltf anims_with_full_rotations_between_keys.dae; do
        frames=$(anim2bvh --list "$FORMATS/$f" | cut -f3)
        run --separate-stderr anim2bvh -o "$BATS_TEST_TMPDIR/$f.bvh" "$FORMATS/$f"
        expect_status 0 || { echo "file: $f"; return 1; }
        [ -z "$stderr" ] || { echo "$f: $stderr"; return 1; }
        grep -q "^Frames: $frames\$" "$BATS_TEST_TMPDIR/$f.bvh"
        run bash -c "bvh2ang '$BATS_TEST_TMPDIR/$f.bvh' | mat2txt | wc -l"
        [ "$output" -eq "$frames" ] || { echo "$f: $output rows, $frames frames"; return 1; }
        if command -v bvh2pos >/dev/null 2>&1; then
            bvh2pos --joints all --frame world --scale none -o "$BATS_TEST_TMPDIR/$f.npy" "$BATS_TEST_TMPDIR/$f.bvh"
        fi
    done
}

@test "anim2bvh: the FBX armature: 9 bones, 40 frames at 25 fps, Blender's 100x scale folded into the offsets" {
    need_formats
    run anim2bvh --list "$FORMATS/huesitos.fbx"
    [ "$output" = "$(printf '0\t1.56\t40\t25\tkeys\tArmature|Action')" ]
    anim2bvh "$FORMATS/huesitos.fbx" > "$BATS_TEST_TMPDIR/h.bvh"
    [ "$(grep -c JOINT "$BATS_TEST_TMPDIR/h.bvh")" -eq 9 ]
    grep -q '^ROOT Armature$' "$BATS_TEST_TMPDIR/h.bvh"
    grep -q '^Frame Time: 0.04$' "$BATS_TEST_TMPDIR/h.bvh"
    # Bone.001 lies 0.70501 from Bone in the file; the armature scales by 100.
    awk '/JOINT Bone.001$/ { j = 1 } j && /OFFSET/ { print ($3 > 70.50 && $3 < 70.51) ? "ok" : $0; exit }' \
        "$BATS_TEST_TMPDIR/h.bvh" | grep -qx ok
}

# ------------------------------------------------------------ animations and names

@test "anim2bvh: -a takes a name before an index; --list lists every animation" {
    gen twoanims
    local f=$GLTF/twoanims.gltf
    run anim2bvh --list "$f"
    [ "$output" = "$(printf '0\t1\t31\t30\tresampled\twalk\n1\t1\t31\t30\tresampled\t1')" ]
    anim2bvh "$f" > "$BATS_TEST_TMPDIR/first.bvh"
    anim2bvh -a walk "$f" | cmp - "$BATS_TEST_TMPDIR/first.bvh"
    anim2bvh -a 0 "$f" | cmp - "$BATS_TEST_TMPDIR/first.bvh"
    # "1" is the second animation's name, which wins over index 1.
    anim2bvh --animation=1 "$f" | cmp - "$BATS_TEST_TMPDIR/first.bvh"
}

@test "anim2bvh: names are made safe for BVH: whitespace and braces become _, duplicates get _2, UTF-8 stays" {
    gen names
    anim2bvh -o "$BATS_TEST_TMPDIR/n.bvh" "$GLTF/names.gltf"
    run bvh2ang --channels "$BATS_TEST_TMPDIR/n.bvh"
    expect_status 0
    [ "$(sed -n '1p;4p;7p;10p' <<< "$output")" = "left_arm__x_.Zrotation
dup.Zrotation
dup_2.Zrotation
hand_$(printf '\303\251t\303\251').Zrotation" ]
}

@test "anim2bvh: same input, byte-identical output" {
    need_formats
    anim2bvh -o "$BATS_TEST_TMPDIR/a" "$FORMATS/anims_with_full_rotations_between_keys.dae"
    anim2bvh -o "$BATS_TEST_TMPDIR/b" "$FORMATS/anims_with_full_rotations_between_keys.dae"
    cmp "$BATS_TEST_TMPDIR/a" "$BATS_TEST_TMPDIR/b"
}

# ------------------------------------------------------------ errors

# Bad input: exit 1, one line on stderr (assimp's own log shows nothing),
# nothing on stdout, no -o file.
bad_input() {
    local want=$1; shift
    run --separate-stderr anim2bvh -o "$BATS_TEST_TMPDIR/out.bvh" "$@"
    [ "$status" -eq 1 ] || { echo "status $status: $stderr"; return 1; }
    [ -z "$output" ] || { echo "stdout: $output"; return 1; }
    [ "$(printf '%s\n' "$stderr" | wc -l)" -eq 1 ] || { echo "stderr: $stderr"; return 1; }
    [[ "$stderr" == "anim2bvh: "*"$want"* ]] || { echo "stderr: $stderr"; return 1; }
    [ ! -e "$BATS_TEST_TMPDIR/out.bvh" ]
}

@test "anim2bvh: a missing file, a directory: one-line errors, exit 1" {
    bad_input "$BATS_TEST_TMPDIR/none.glb: Cannot open the file: No such file or directory." "$BATS_TEST_TMPDIR/none.glb"
    bad_input "$BATS_TEST_TMPDIR: Cannot read the file: it is a directory." "$BATS_TEST_TMPDIR"
}

@test "anim2bvh: files that are not 3D assets: one-line errors, exit 1" {
    printf 'hello, world\n' > "$BATS_TEST_TMPDIR/notes.txt"
    bad_input "notes.txt: assimp cannot read the file: No suitable reader found" "$BATS_TEST_TMPDIR/notes.txt"
    cp "$BATS_TEST_TMPDIR/notes.txt" "$BATS_TEST_TMPDIR/notes.glb"
    bad_input "notes.glb: assimp cannot read the file: " "$BATS_TEST_TMPDIR/notes.glb"
    cp "$BATS_TEST_TMPDIR/notes.txt" "$BATS_TEST_TMPDIR/notes.fbx"
    bad_input "notes.fbx: assimp cannot read the file: " "$BATS_TEST_TMPDIR/notes.fbx"
    head -c 4096 "$B/small.bvh" | tr 'A-Za-z' 'N-ZA-Mn-za-m' > "$BATS_TEST_TMPDIR/rot13.dae"
    bad_input "rot13.dae: assimp cannot read the file: " "$BATS_TEST_TMPDIR/rot13.dae"
    printf 'glTF\002\000\000\000junk' > "$BATS_TEST_TMPDIR/cut.glb"
    bad_input "cut.glb: assimp cannot read the file: " "$BATS_TEST_TMPDIR/cut.glb"
    : > "$BATS_TEST_TMPDIR/empty"
    run anim2bvh - < "$BATS_TEST_TMPDIR/empty"
    expect_error 1 "anim2bvh: (standard input): The input is empty."
    printf 'not gzip after all' | gzip -c | head -c 12 > "$BATS_TEST_TMPDIR/cut.gz"
    bad_input "cut.gz: The gzip data is truncated" "$BATS_TEST_TMPDIR/cut.gz"
}

@test "anim2bvh: a file without animation: one-line error, exit 1; --list prints nothing" {
    gen static
    bad_input "static.gltf: The file holds no animation" "$GLTF/static.gltf"
    run --separate-stderr anim2bvh --list "$GLTF/static.gltf"
    [ "$status" -eq 0 ] && [ -z "$output" ] && [ -z "$stderr" ]
}

@test "anim2bvh: an animation that moves no node (a morph target's weight): one-line error, exit 1" {
    gen morph
    run anim2bvh --list "$GLTF/morph.gltf"
    [ "$output" = "$(printf '0\t1\t0\t0\tnone\tmorph')" ]
    bad_input "Animation 0 moves no node (it has only 0 mesh and 1 morph target channels)" "$GLTF/morph.gltf"
}

@test "anim2bvh: an animation index out of range or a name no animation has: one-line errors, exit 1" {
    gen twoanims
    bad_input "Animation index '2' is out of range: the file holds 2 animations (index 0 to 1)." \
        -a 2 "$GLTF/twoanims.gltf"
    bad_input "Animation index '99999999999999999999' is out of range" \
        -a 99999999999999999999 "$GLTF/twoanims.gltf"
    bad_input "No animation is named 'run', and it is not an index" -a run "$GLTF/twoanims.gltf"
    bad_input "No animation is named ''" -a '' "$GLTF/twoanims.gltf"
}

@test "anim2bvh: usage errors: bad --fps, two operands, --list with -a, unknown option (exit 2)" {
    local args
    for args in "--fps 0 x" "--fps 1001 x" "--fps abc x" "--fps nan x" "a b" "--list -a 0 x" "--bogus x" "-a"; do
        run --separate-stderr anim2bvh $args
        [ "$status" -eq 2 ] || { echo "$args: status $status"; return 1; }
        [ -z "$output" ] || { echo "$args: stdout $output"; return 1; }
        [[ "$stderr" == *"Try 'anim2bvh --help' for more information."* ]] || { echo "$args: $stderr"; return 1; }
    done
}

@test "anim2bvh: a write error is reported, exit 1" {
    [ -w /dev/full ] || skip "no /dev/full"
    run anim2bvh -o /dev/full "$B/small.bvh"
    expect_error 1 "anim2bvh: /dev/full: Cannot write the output"
}

# ------------------------------------------------------------ conventions

@test "anim2bvh: --help, -h, --version, and every long option in the man page" {
    run --separate-stderr anim2bvh --help
    expect_status 0 "Usage: anim2bvh"
    [ -z "$stderr" ]
    diff <(anim2bvh -h) <(anim2bvh --help)
    run anim2bvh --version
    expect_status 0 "anim2bvh (mocapidx) "
    local opt man; man=$(man_page anim2bvh.1)
    for opt in $(anim2bvh --help | grep -o -- '--[a-z][a-z-]*' | sort -u); do
        grep -q -- "${opt//-/\\\\-}" "$man" || { echo "$opt is not in $man"; return 1; }
    done
}

# ------------------------------------------------------------ examples/Makefile

@test "anim2bvh: examples/Makefile indexes a .glb motion beside BVH files and queries with one" {
    need_path_without_space examples/Makefile
    need_assimp; need_cmu
    local t=$BATS_TEST_TMPDIR
    mkdir -p "$t/m" "$t/q"
    cp "$MOCAPIDX_SRCDIR"/examples/motions/{02_01,05_03}.bvh.gz "$t/m/"
    gzip -dc "$CMU/09_03.bvh.gz" > "$t/09_03.bvh"
    assimp export "$t/09_03.bvh" "$t/m/09_03.glb" > /dev/null 2>&1
    cp "$t/m/09_03.glb" "$t/q/again.glb"
    printf '02_01.bvh.gz\twalk\n05_03.bvh.gz\tdance\n09_03.glb\trun\n' > "$t/m/labels.tsv"
    printf 'again.glb\trun\n' > "$t/q/labels.tsv"
    run make -s -f "$MOCAPIDX_SRCDIR/examples/Makefile" BIN="$MOCAPIDX_BUILDDIR/" \
        MOTIONS="$t/m" QUERIES="$t/q" OUT="$t/out" query
    expect_status 0 "== query again (run)"
    [ -s "$t/out/bvh/09_03.bvh" ] && [ -s "$t/out/vec/09_03.vec" ] && [ -s "$t/out/query/again.vec" ]
    # The index holds the three motions; the .glb query finds its own motion first.
    [ "$(grep -c $'^again\t' <<< "$output")" -eq 3 ]
    grep -q $'^again\t1\t09_03\trun\t' <<< "$output"
}
