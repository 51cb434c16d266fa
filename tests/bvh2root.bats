#!/usr/bin/env bats
# bvh2root: BVH take -> frames x 4 .npy matrix of the body root's motion
# (velocity forward, lateral, vertical in the heading frame, body sizes per
# second; heading rate, radians per second, positive = left turn).
load common

B="$DATA/bvh"
VARIANT="$MOCAPIDX_SRCDIR/tests/bvhvariant.py"
MOTIONS="$MOCAPIDX_SRCDIR/examples/motions"
BANDAI="$MOCAPIDX_SHARED/data/bandai2-dev"

# humanoid.bvh with frame line $1 (1-based) replaced by $2 as $3.
humanoid_frame() {
    awk -v n="$1" -v line="$2" '
        /^Frame Time:/ { print; f = 1; next }
        f { i++; if (i == n) { print line; next } }
        { print }' "$B/humanoid.bvh" > "$3"
}

@test "bvh2root: --help lists every option, -h is --help, --version prints the version" {
    run bvh2root --help
    expect_status 0 "Usage: bvh2root"
    for o in --map --up --fps --channels --output --help --version; do
        [[ "$output" == *"$o"* ]]
    done
    diff <(bvh2root -h) <(bvh2root --help)
    run bvh2root --version
    expect_status 0 "bvh2root (mocapidx) "
    # What tests/cli.bats checks of its programs: the page documents every
    # option of --help, and has the standard sections.
    page=$(sed -e 's/\\-/-/g' -e 's/\\f[BIRP]//g' "$(man_page bvh2root.1)")
    for o in $(bvh2root --help | grep -oE -- '--[a-z][a-z0-9-]+' | sort -u); do
        grep -qF -- "$o" <<<"$page"
    done
    for s in NAME SYNOPSIS DESCRIPTION OPTIONS "EXIT STATUS" LIMITS NOTES EXAMPLES "SEE ALSO"; do
        grep -q "^\.SH $s\$" "$(man_page bvh2root.1)"
    done
}

@test "bvh2root: usage errors exit 2 with the message and the hint, nothing on stdout" {
    for args in "--up x" "--fps 0" "--fps junk" "--fps -30" "--bogus" "a.bvh b.bvh" "--map" \
                "--channels $B/humanoid.bvh"; do
        run --separate-stderr bvh2root $args
        [ "$status" -eq 2 ] && [ -z "$output" ] || { echo "$args: $status $output"; return 1; }
        [ "${stderr_lines[1]}" = "Try 'bvh2root --help' for more information." ] || { echo "$args: $stderr"; return 1; }
    done
    run --separate-stderr bvh2root --up x
    [ "${stderr_lines[0]}" = "bvh2root: --up takes y or z, not 'x'." ]
    run --separate-stderr bvh2root --channels "$B/humanoid.bvh"
    [ "${stderr_lines[0]}" = "bvh2root: --channels prints the fixed column names; it reads no FILE." ]
    run --separate-stderr bvh2root --fps 0
    [[ "${stderr_lines[0]}" == "bvh2root: "*"--fps"*"'0'"* ]]
}

@test "bvh2root: --channels prints the 4 column names, to -o too" {
    run bvh2root --channels
    expect_status 0
    [ "$output" = $'forward\nlateral\nvertical\nheading_rate' ]
    bvh2root --channels -o "$BATS_TEST_TMPDIR/names"
    [ "$(cat "$BATS_TEST_TMPDIR/names")" = "$output" ]
}

@test "bvh2root: a small humanoid by hand: the velocity in the heading frame, a left turn is positive" {
    # humanoid.bvh, 0.1 s a frame, body size 12: the hips at (0 9 0),
    # (1 9 2), (2 9.5 4), facing +z, then turned 90 and 45 degrees about y
    # (counterclockwise seen from above, to the left): headings 0, pi/2,
    # pi/4.  World velocities (numpy.gradient, / 12): (1 0 2) / 1.2,
    # (2 0.5 4) / 2.4, (1 0.5 2) / 1.2; heading rates pi/2 / 0.1,
    # pi/4 / 0.2, -pi/4 / 0.1.
    run rounded_matrix bvh2root "$B/humanoid.bvh"
    expect_status 0
    [ "${lines[0]}" = "1.66667 0.833333 0 15.708" ]
    [ "${lines[1]}" = "0.833333 -1.66667 0.208333 3.92699" ]
    [ "${lines[2]}" = "1.76777 -0.589256 0.416667 -7.85398" ]
    [ "${#lines[@]}" -eq 3 ]
    # gzip, standard input and '-' give the same bytes; -o writes them.
    gzip -c "$B/humanoid.bvh" > "$BATS_TEST_TMPDIR/h.bvh.gz"
    bvh2root "$B/humanoid.bvh" > "$BATS_TEST_TMPDIR/a.npy"
    bvh2root "$BATS_TEST_TMPDIR/h.bvh.gz" | cmp - "$BATS_TEST_TMPDIR/a.npy"
    bvh2root < "$B/humanoid.bvh" | cmp - "$BATS_TEST_TMPDIR/a.npy"
    bvh2root - < "$BATS_TEST_TMPDIR/h.bvh.gz" | cmp - "$BATS_TEST_TMPDIR/a.npy"
    bvh2root -o "$BATS_TEST_TMPDIR/b.npy" "$B/humanoid.bvh"
    cmp "$BATS_TEST_TMPDIR/a.npy" "$BATS_TEST_TMPDIR/b.npy"
}

@test "bvh2root: a frame without a heading keeps the previous one's; leading ones take the first heading" {
    # Frame 2 rolled 90 degrees about z (the hips vertically above each
    # other) keeps frame 1's heading 0: heading rates 0, pi/4 / 0.2,
    # pi/4 / 0.1; the velocity of row 1 in the heading 0 frame.
    humanoid_frame 2 "1 9 2 90 0 0$(printf ' 0%.0s' $(seq 51))" "$BATS_TEST_TMPDIR/mid.bvh"
    run rounded_matrix bvh2root "$BATS_TEST_TMPDIR/mid.bvh"
    expect_status 0
    [ "${lines[0]}" = "1.66667 0.833333 0 0" ]
    [ "${lines[1]}" = "1.66667 0.833333 0.208333 3.92699" ]
    # Frame 1 rolled: it takes frame 2's heading pi/2, so no turn is
    # invented before it (rates 0, -pi/4 / 0.2, -pi/4 / 0.1).
    humanoid_frame 1 "0 9 0 90 0 0$(printf ' 0%.0s' $(seq 51))" "$BATS_TEST_TMPDIR/first.bvh"
    run rounded_matrix bvh2root "$BATS_TEST_TMPDIR/first.bvh"
    expect_status 0
    [ "${lines[0]}" = "0.833333 -1.66667 0 0" ]
    [ "${lines[1]}" = "0.833333 -1.66667 0.208333 -3.92699" ]
    [ "${lines[2]}" = "1.76777 -0.589256 0.416667 -7.85398" ]
}

@test "bvh2root: a take standing still (one frame repeated) gives zeros" {
    need_python
    "$PY" - "$MOTIONS/02_01.bvh.gz" "$BATS_TEST_TMPDIR/still.bvh" <<'EOF'
import gzip, sys
text = gzip.open(sys.argv[1], "rt").read().splitlines()
m = next(i for i, l in enumerate(text) if l.startswith("Frame Time:"))
frame = text[m + 100]
open(sys.argv[2], "w").write("\n".join(text[:m - 1] + ["Frames: 40", text[m]] + [frame] * 40) + "\n")
EOF
    bvh2root "$BATS_TEST_TMPDIR/still.bvh" | mat2txt > "$BATS_TEST_TMPDIR/still.txt"
    [ "$(wc -l < "$BATS_TEST_TMPDIR/still.txt")" -eq 40 ]
    [ "$(sort -u "$BATS_TEST_TMPDIR/still.txt")" = "0 0 0 0" ]
    [ "$(bvh2root --fps 30 "$BATS_TEST_TMPDIR/still.bvh" | mat2txt | sort -u)" = "0 0 0 0" ]
}

@test "bvh2root: the values are numpy's from bvh2pos --frame world --scale body, to 1e-9" {
    need_numpy
    # 05_08, a dance, spins more than three times: its heading crosses
    # +-pi, which the unwrapping must not turn into a jump.
    for fps in "" 30; do
        bvh2pos --frame world --scale body ${fps:+--fps $fps} -o "$BATS_TEST_TMPDIR/pos.npy" "$MOTIONS/05_08.bvh.gz"
        bvh2root ${fps:+--fps $fps} -o "$BATS_TEST_TMPDIR/root.npy" "$MOTIONS/05_08.bvh.gz"
        dt=${fps:+$(awk -v f="$fps" 'BEGIN { printf "%.17g", 1 / f }')}
        dt=${dt:-$(zcat "$MOTIONS/05_08.bvh.gz" | sed -n 's/^Frame Time: *//p')}
        "$PYTHON" - "$BATS_TEST_TMPDIR/pos.npy" "$BATS_TEST_TMPDIR/root.npy" "$dt" <<'EOF'
import sys
import numpy as np
p, got, dt = np.load(sys.argv[1]), np.load(sys.argv[2]), float(sys.argv[3])
hips, l = p[:, 0:3], p[:, 30:33] - p[:, 39:42]       # hips; lhip - rhip
theta = np.arctan2(-l[:, 2], l[:, 0])
v = np.gradient(hips, dt, axis=0)
s, c = np.sin(theta), np.cos(theta)
want = np.column_stack([v[:, 0] * s + v[:, 2] * c, v[:, 0] * c - v[:, 2] * s, v[:, 1],
                        np.gradient(np.unwrap(theta), dt)])
assert abs(np.diff(theta)).max() > np.pi, "the heading never crosses +-pi"
assert got.shape == want.shape, (got.shape, want.shape)
d = abs(got - want).max()
print("max difference %.3g" % d, file=sys.stderr)
# No jump at the crossings: after the T-pose rows, turns stay below 40 rad/s.
assert abs(got[2:, 3]).max() < 40, abs(got[2:, 3]).max()
sys.exit(0 if d <= 1e-9 else 1)
EOF
    done
}

@test "bvh2root: the take turned 90 degrees about the vertical gives the same output within 1e-9" {
    need_numpy
    for t in 02_01 05_08; do
        bvh2root -o "$BATS_TEST_TMPDIR/orig.npy" "$MOTIONS/$t.bvh.gz"
        bvh_variant bvh2root turned "--turn 90" "$MOTIONS/$t.bvh.gz" ""
        expect_npy_close "$BATS_TEST_TMPDIR/orig.npy" "$BATS_TEST_TMPDIR/turned.npy" 1e-9
        bvh_variant bvh2root turned "--turn 180" "$MOTIONS/$t.bvh.gz" "--fps 30"
        bvh2root --fps 30 -o "$BATS_TEST_TMPDIR/orig.npy" "$MOTIONS/$t.bvh.gz"
        expect_npy_close "$BATS_TEST_TMPDIR/orig.npy" "$BATS_TEST_TMPDIR/turned.npy" 1e-9
    done
    # The world positions did change.
    bvh2pos --frame world -o "$BATS_TEST_TMPDIR/pw.npy" "$MOTIONS/05_08.bvh.gz"
    bvh2pos --frame world -o "$BATS_TEST_TMPDIR/tw.npy" "$BATS_TEST_TMPDIR/turned.bvh"
    ! cmp -s "$BATS_TEST_TMPDIR/pw.npy" "$BATS_TEST_TMPDIR/tw.npy"
}

@test "bvh2root: the take mirrored left-right flips lateral and the heading rate, keeps forward and vertical" {
    need_numpy
    for t in 02_01 05_08; do
        bvh2root -o "$BATS_TEST_TMPDIR/orig.npy" "$MOTIONS/$t.bvh.gz"
        bvh_variant bvh2root mirrored "--mirror" "$MOTIONS/$t.bvh.gz" ""
        grep -q 'JOINT RightUpLeg' "$BATS_TEST_TMPDIR/mirrored.bvh"
        expect_npy_close "$BATS_TEST_TMPDIR/orig.npy" "$BATS_TEST_TMPDIR/mirrored.npy" 1e-9 0 "1 -1 1 -1"
        ! expect_npy_close "$BATS_TEST_TMPDIR/orig.npy" "$BATS_TEST_TMPDIR/mirrored.npy" 1e-3
    done
    # The mirror of a CMU skeleton renamed to another convention, and of
    # the mb names: the sides are swapped in every one.
    bvh2root -o "$BATS_TEST_TMPDIR/orig.npy" "$MOTIONS/02_01.bvh.gz"
    bvh_variant bvh2root mirrored "--mirror --rename mb" "$MOTIONS/02_01.bvh.gz" ""
    grep -q 'JOINT UpperLeg_L' "$BATS_TEST_TMPDIR/mirrored.bvh"
    expect_npy_close "$BATS_TEST_TMPDIR/orig.npy" "$BATS_TEST_TMPDIR/mirrored.npy" 1e-9 0 "1 -1 1 -1"
    "$PYTHON" "$VARIANT" --rename mb "$MOTIONS/02_01.bvh.gz" "$BATS_TEST_TMPDIR/mb.bvh"
    bvh_variant bvh2root mm "--mirror" "$BATS_TEST_TMPDIR/mb.bvh" ""
    expect_npy_close "$BATS_TEST_TMPDIR/orig.npy" "$BATS_TEST_TMPDIR/mm.npy" 1e-9 0 "1 -1 1 -1"
}

@test "bvh2root: the take scaled by 2.54 gives the same output within 1e-9" {
    need_numpy
    bvh2root -o "$BATS_TEST_TMPDIR/orig.npy" "$MOTIONS/02_01.bvh.gz"
    bvh_variant bvh2root scaled "--scale 2.54" "$MOTIONS/02_01.bvh.gz" ""
    expect_npy_close "$BATS_TEST_TMPDIR/orig.npy" "$BATS_TEST_TMPDIR/scaled.npy" 1e-9
    # A static root above the hips, six channels everywhere, z up: the same.
    bvh_variant bvh2root s "--static-root --six-channels --rename mb --z-up" "$MOTIONS/02_01.bvh.gz" ""
    expect_npy_close "$BATS_TEST_TMPDIR/orig.npy" "$BATS_TEST_TMPDIR/s.npy" 1e-9
    bvh_variant bvh2root s "--z-up" "$MOTIONS/02_01.bvh.gz" "--up z"
    expect_npy_close "$BATS_TEST_TMPDIR/orig.npy" "$BATS_TEST_TMPDIR/s.npy" 1e-9
    bvh_variant bvh2root s "--z-up" "$MOTIONS/02_01.bvh.gz" "--up y"
    ! expect_npy_close "$BATS_TEST_TMPDIR/orig.npy" "$BATS_TEST_TMPDIR/s.npy" 1e-3
}

@test "bvh2root: a 120 fps take with --fps 30 against its copy of every 4th frame" {
    need_numpy
    bvh2root --fps 30 -o "$BATS_TEST_TMPDIR/orig.npy" "$MOTIONS/02_01.bvh.gz"
    # --fps 30 keeps every 4th frame exactly, so with --fps 30 the copy
    # gives the same bytes; at its own Frame Time (4 x .0083333 s, not
    # 1/30 s) every value within 1e-3 (they differ by 6e-6 relative).
    bvh_variant bvh2root f "--fps 30" "$MOTIONS/02_01.bvh.gz" "--fps 30"
    cmp "$BATS_TEST_TMPDIR/orig.npy" "$BATS_TEST_TMPDIR/f.npy"
    bvh2root -o "$BATS_TEST_TMPDIR/f.npy" "$BATS_TEST_TMPDIR/f.bvh"
    expect_npy_close "$BATS_TEST_TMPDIR/orig.npy" "$BATS_TEST_TMPDIR/f.npy" 1e-3
    ! cmp -s "$BATS_TEST_TMPDIR/orig.npy" "$BATS_TEST_TMPDIR/f.npy"
    # At 120 fps, 4 times the rows (less 3).
    [ "$(bvh2root "$MOTIONS/02_01.bvh.gz" | mat2txt | wc -l)" -eq 344 ]
    [ "$(mat2txt "$BATS_TEST_TMPDIR/orig.npy" | wc -l)" -eq 86 ]
}

@test "bvh2root: fewer than 2 frames is a one-line error, exit 1, and no output file" {
    sed -e 's/^Frames: 3/Frames: 1/' "$B/humanoid.bvh" | sed -e '/^Frame Time/{n;q}' > "$BATS_TEST_TMPDIR/one.bvh"
    run bvh2root -o "$BATS_TEST_TMPDIR/out.npy" "$BATS_TEST_TMPDIR/one.bvh"
    expect_error 1 "bvh2root: $BATS_TEST_TMPDIR/one.bvh: The take has 1 frame, and a velocity needs at least 2."
    [ ! -e "$BATS_TEST_TMPDIR/out.npy" ]
    sed -e 's/^Frames: 3/Frames: 0/' "$B/humanoid.bvh" | sed -e '/^Frame Time/q' > "$BATS_TEST_TMPDIR/zero.bvh"
    run bvh2root "$BATS_TEST_TMPDIR/zero.bvh"
    expect_error 1 "bvh2root: $BATS_TEST_TMPDIR/zero.bvh: The take has 0 frames, and a velocity needs at least 2."
    # 3 frames over 0.2 s at 2 frames per second: 1 row.
    run bvh2root --fps 2 "$B/humanoid.bvh"
    expect_error 1 "bvh2root: $B/humanoid.bvh: The take has 1 frame at 2 frames per second, and a velocity needs at least 2."
    run bvh2root --fps 10 "$B/humanoid.bvh"
    expect_status 0
}

@test "bvh2root: a Frame Time of 0, missing canonical joints, a body size of 0, no heading: errors" {
    sed 's/^Frame Time: 0.1/Frame Time: 0/' "$B/humanoid.bvh" > "$BATS_TEST_TMPDIR/t0.bvh"
    run bvh2root "$BATS_TEST_TMPDIR/t0.bvh"
    expect_error 1 "bvh2root: $BATS_TEST_TMPDIR/t0.bvh:114: The Frame Time is 0, so no velocity can be computed (it must be above 0)."
    run bvh2root --fps 30 "$BATS_TEST_TMPDIR/t0.bvh"
    expect_error 1 "bvh2root: $BATS_TEST_TMPDIR/t0.bvh:114: The Frame Time is 0, so --fps cannot resample the take (it must be above 0)."
    # The mapping's message is bvh2pos's, word for word.
    run bvh2pos "$B/small.bvh"
    want=${output/bvh2pos:/bvh2root:}
    run bvh2root "$B/small.bvh"
    expect_error 1 "No joint of the skeleton maps to the canonical hips"
    [ "$output" = "$want" ]
    # All offsets 0: a body size of 0.
    sed 's/OFFSET .*/OFFSET 0 0 0/' "$B/humanoid.bvh" > "$BATS_TEST_TMPDIR/z.bvh"
    # The rules skip links of length 0, so a map names all 16 joints.
    echo "hips Hips chest Spine1 neck Neck head Head lshoulder LeftArm lelbow LeftForeArm lwrist LeftHand" \
         "rshoulder RightArm relbow RightForeArm rwrist RightHand lhip LeftUpLeg lknee LeftLeg" \
         "lankle LeftFoot rhip RightUpLeg rknee RightLeg rankle RightFoot" | xargs -n 2 printf '%s\t%s\n' > "$BATS_TEST_TMPDIR/m"
    run bvh2root -m "$BATS_TEST_TMPDIR/m" "$BATS_TEST_TMPDIR/z.bvh"
    expect_error 1 "bvh2root: $BATS_TEST_TMPDIR/z.bvh: The body size (legs plus spine, along the bones) of this skeleton is 0, so --scale body cannot divide by it."
    # Both hip joints at one place in every frame: no heading.
    sed -e '/JOINT LeftUpLeg/,/OFFSET/s/OFFSET 1 -1 0/OFFSET 0 -1 0/' \
        -e '/JOINT RightUpLeg/,/OFFSET/s/OFFSET -1 -1 0/OFFSET 0 -1 0/' "$B/humanoid.bvh" > "$BATS_TEST_TMPDIR/nh.bvh"
    run bvh2root -o "$BATS_TEST_TMPDIR/out.npy" "$BATS_TEST_TMPDIR/nh.bvh"
    expect_error 1 "bvh2root: $BATS_TEST_TMPDIR/nh.bvh: No frame has a heading: the hip joints (lhip, rhip) are vertically above each other, or at one place, in every frame."
    [ ! -e "$BATS_TEST_TMPDIR/out.npy" ]
}

@test "bvh2root: --map completes a skeleton and its errors name the map file; bad BVH input names the line" {
    # humanoid.bvh with its ankles renamed beyond the rules' reach.
    sed -e 's/LeftFoot/LFootX/' -e 's/RightFoot/RFootX/' "$B/humanoid.bvh" > "$BATS_TEST_TMPDIR/r.bvh"
    run bvh2root "$BATS_TEST_TMPDIR/r.bvh"
    expect_error 1 "No joint of the skeleton maps to the canonical"
    printf 'lankle\tLFootX\nrankle\tRFootX\n' > "$BATS_TEST_TMPDIR/r.map"
    bvh2root -m "$BATS_TEST_TMPDIR/r.map" "$BATS_TEST_TMPDIR/r.bvh" | cmp - <(bvh2root "$B/humanoid.bvh")
    printf 'lankle\tNoSuchJoint\n' > "$BATS_TEST_TMPDIR/bad.map"
    run bvh2root --map="$BATS_TEST_TMPDIR/bad.map" "$BATS_TEST_TMPDIR/r.bvh"
    expect_error 1 "bvh2root: $BATS_TEST_TMPDIR/bad.map:1: The skeleton has no joint named 'NoSuchJoint' (for lankle)."
    run bvh2root -m "$BATS_TEST_TMPDIR/no-such.map" "$B/humanoid.bvh"
    expect_error 1 "bvh2root: $BATS_TEST_TMPDIR/no-such.map: "
    run bvh2root "$BATS_TEST_TMPDIR/no-such.bvh"
    expect_error 1 "bvh2root: $BATS_TEST_TMPDIR/no-such.bvh: "
    humanoid_frame 2 "1 9 2" "$BATS_TEST_TMPDIR/few.bvh"
    run bvh2root -o "$BATS_TEST_TMPDIR/out.npy" "$BATS_TEST_TMPDIR/few.bvh"
    expect_error 1 "bvh2root: $BATS_TEST_TMPDIR/few.bvh:116: "
    [ ! -e "$BATS_TEST_TMPDIR/out.npy" ]
    # Frame lines after the Frames: count: a warning, the rows of the count.
    sed 's/^Frames: 3/Frames: 2/' "$B/humanoid.bvh" > "$BATS_TEST_TMPDIR/x.bvh"
    run --separate-stderr bvh2root -o "$BATS_TEST_TMPDIR/x.npy" "$BATS_TEST_TMPDIR/x.bvh"
    expect_status 0
    [[ "$stderr" == *"warning"* ]]
    [ "$(mat2txt "$BATS_TEST_TMPDIR/x.npy" | wc -l)" -eq 2 ]
}

@test "bvh2root: every CMU take gives one row per frame, 4 finite columns" {
    need_cmu
    not_under_valgrind
    local f bad
    for f in "$CMU"/*.bvh.gz; do
        bad=$(bvh2root "$f" | mat2txt | awk -v want="$(zcat "$f" | sed -n 's/^Frames: *//p')" '
            NF != 4 || /nan|inf/ { print "row " NR ": " $0; exit }
            END { if (NR != want) print NR " rows, not " want }')
        [ -z "$bad" ] || { echo "$f: $bad"; return 1; }
    done
}

@test "bvh2root: on bandai2-dev every walk-turn-left take turns left (mean heading rate > 0), every walk-turn-right take right" {
    [ -f "$BANDAI/labels.tsv" ] || skip "shared bandai2-dev data not present ($BANDAI)"
    not_under_valgrind
    local n=0 f m
    for f in "$BANDAI"/*_walk-turn-left_*.bvh.gz "$BANDAI"/*_walk-turn-right_*.bvh.gz; do
        m=$(bvh2root "$f" | mat2txt | awk '{ s += $4 } END { printf "%.4f", s / NR }')
        case $f in
        *_walk-turn-right_normal_033.bvh.gz)
            # Turns right by about 90 degrees in its first 130 frames, then
            # left by about 140 in its last 20: the mean is positive.
            [ "$(bvh2root "$f" | mat2txt | awk 'NR <= 130 { s += $4 } NR > 130 { t += $4 } END { print (s < -1 && t > 1) }')" = 1 ]
            awk -v m="$m" 'BEGIN { exit !(m > 0) }' ;;
        *_walk-turn-left_*)
            awk -v m="$m" 'BEGIN { exit !(m > 0.1) }' || { echo "$f: $m"; return 1; } ;;
        *)
            awk -v m="$m" 'BEGIN { exit !(m < -0.1) }' || { echo "$f: $m"; return 1; } ;;
        esac
        n=$((n + 1))
    done
    [ "$n" -eq 47 ]
}
