#!/usr/bin/env bats
# pos2dir: canonical joint positions -> canonical bone directions.
load common

setup() { T=$(mktemp -d); }
teardown() { rm -rf "$T"; }

# One frame of 16 canonical joints: a T-pose 2 units tall around the origin
# (hips at 0 1 0), written as 48 numbers; $1 scales it, $2 shifts x.
tpose() {
    awk -v k="${1:-1}" -v s="${2:-0}" 'BEGIN {
        split("0 1 0  0 1.5 0  0 1.6 0  0 1.8 0  0.2 1.5 0  0.5 1.5 0  0.8 1.5 0  -0.2 1.5 0  -0.5 1.5 0  -0.8 1.5 0  0.1 1 0  0.1 0.5 0.1  0.1 0 0  -0.1 1 0  -0.1 0.5 0  -0.1 0 0", p, " ")
        n = 0; for (i = 1; i in p; i++) if (p[i] != "") q[n++] = p[i]
        for (i = 0; i < 48; i++) printf "%s%.17g", (i ? " " : ""), q[i] * k + (i % 3 == 0 ? s : 0)
        print "" }'
}

# Every x y z triple of every line of numbers on stdin turned by one fixed
# rotation (50 degrees about the axis (1, 2, 3), which tilts the vertical),
# then multiplied by $1 and shifted by (0.3, -2, 5).
rotate() {
    awk -v k="${1:-1}" 'BEGIN { a = 50 * atan2(0, -1) / 180; n = sqrt(14); x = 1 / n; y = 2 / n; z = 3 / n
            c = cos(a); s = sin(a); t = 1 - c
            R[1,1] = t*x*x + c;   R[1,2] = t*x*y - s*z; R[1,3] = t*x*z + s*y
            R[2,1] = t*x*y + s*z; R[2,2] = t*y*y + c;   R[2,3] = t*y*z - s*x
            R[3,1] = t*x*z - s*y; R[3,2] = t*y*z + s*x; R[3,3] = t*z*z + c
            sh[1] = 0.3; sh[2] = -2; sh[3] = 5 }
        { for (i = 1; i <= NF; i += 3) for (r = 1; r <= 3; r++)
                    printf "%s%.17g", (i + r > 2 ? " " : ""), k * (R[r,1] * $i + R[r,2] * $(i+1) + R[r,3] * $(i+2)) + sh[r]
            print "" }'
}

# Columns $1 to $2 of the .npy matrix $3 as text.
cols() {
    mat2txt -p 17 "$3" | cut -d' ' -f"$1-$2"
}

@test "pos2dir: --help prints the usage on stdout and exits 0" {
    run pos2dir --help
    expect_status 0 "Usage: pos2dir [OPTION]... [FILE]"
    for o in --local --channels --output=FILE --help --version; do
        [[ "$output" == *"$o"* ]] || { echo "help lacks $o"; return 1; }
    done
    run pos2dir -h
    expect_status 0 "Usage: pos2dir"
}

@test "pos2dir: --version names the program and the package" {
    run pos2dir --version
    expect_status 0 "pos2dir (mocapidx) "
}

@test "pos2dir: usage errors exit 2 with the hint" {
    run pos2dir --nope
    expect_status 2 "Try 'pos2dir --help' for more information."
    run pos2dir a.npy b.npy
    expect_status 2 "Too many operands"
    run pos2dir --channels a.npy
    expect_status 2 "pos2dir: --channels prints the fixed column names; it reads no FILE."
}

@test "pos2dir: --channels lists the 45 bone columns in the canonical bone order" {
    run pos2dir --channels
    expect_status 0
    [ "${#lines[@]}" -eq 45 ]
    [ "${lines[0]}" = hips-chest.x ]
    [ "${lines[14]}" = lshoulder-lelbow.z ]
    [ "${lines[44]}" = rknee-rankle.z ]
}

@test "pos2dir: --local --channels appends the 27 local columns, FRAME:BONE.AXIS" {
    run pos2dir --local --channels
    expect_status 0
    [ "${#lines[@]}" -eq 72 ]
    [ "$(printf '%s\n' "${lines[@]:0:45}")" = "$(pos2dir --channels)" ]
    [ "${lines[45]}" = chest:lshoulder-lelbow.x ]
    [ "${lines[57]}" = chest:neck-head.x ]
    [ "${lines[60]}" = pelvis:lhip-lknee.x ]
    [ "${lines[71]}" = pelvis:rknee-rankle.z ]
    run pos2dir --local --channels a.npy
    expect_status 2 "pos2dir: --channels prints the fixed column names; it reads no FILE."
}

@test "pos2dir: a T-pose gives the bone directions computed by hand, with --local too" {
    tpose | txt2mat -o "$T/p.npy"
    run sh -c "pos2dir '$T/p.npy' | mat2txt -p 6"
    expect_status 0
    # hips-chest up, chest-neck up, neck-head up, chest-lshoulder +x, the
    # left arm +x, chest-rshoulder and the right arm -x, hips-lhip +x, the
    # left thigh (0, -0.5, 0.1)/|.|, the left shin (0, -0.5, -0.1)/|.|, ...
    c=$(awk 'BEGIN { n = sqrt(0.26); printf "%.6g %.6g %.6g", -0.5 / n, 0.1 / n, -0.1 / n }')
    set -- $c
    [ "$output" = "0 1 0 0 1 0 0 1 0 1 0 0 1 0 0 1 0 0 -1 0 0 -1 0 0 -1 0 0 1 0 0 0 $1 $2 0 $1 $3 -1 0 0 0 -1 0 0 -1 0" ]
    # With --local: the same 45, then 27 more.  The chest and pelvis frames
    # of an upright torso facing +z with its shoulder and hip lines along x
    # are the identity, so each local direction is the global one
    # (lshoulder-lelbow, lelbow-lwrist, rshoulder-relbow, relbow-rwrist,
    # neck-head; lhip-lknee, lknee-lankle, rhip-rknee, rknee-rankle).
    pos2dir -o "$T/g.npy" "$T/p.npy"
    pos2dir --local -o "$T/l.npy" "$T/p.npy"
    [ "$(cols 1 45 "$T/l.npy")" = "$(cols 1 45 "$T/g.npy")" ]
    run sh -c "mat2txt -p 6 '$T/l.npy' | cut -d' ' -f46-72"
    expect_status 0
    [ "$output" = "1 0 0 1 0 0 -1 0 0 -1 0 0 0 1 0 0 $1 $2 0 $1 $3 0 -1 0 0 -1 0" ]
}

@test "pos2dir: --local with the torso bent forward 90 degrees at the hips: the arms' local directions are the T-pose's" {
    # Everything above the hips turned about the x axis by 90 degrees (y to
    # z): the arms still point along x, the neck-head bone along the spine.
    # Globally neck-head now points forward (0 0 1); in the chest frame it
    # is still (0 1 0), and so are the arms.  The legs have not moved, but
    # their pelvis frame (y = hips-chest) is turned: lhip-lknee's local
    # direction is R (0, -0.5, 0.1)/|.| with R's rows x = (1 0 0),
    # y = (0 0 1), z = x cross y = (0 -1 0).
    tpose | awk '{ for (j = 1; j <= 9; j++) { y = $(3*j+2) - 1; z = $(3*j+3); $(3*j+2) = 1 - z; $(3*j+3) = y } print }' |
        txt2mat -o "$T/p.npy"
    run sh -c "pos2dir --local '$T/p.npy' | mat2txt -p 6"
    expect_status 0
    set -- $output
    [ "$7 $8 $9" = "0 0 1" ]
    shift 45
    c=$(awk 'BEGIN { n = sqrt(0.26); printf "%.6g %.6g %.6g %.6g", 0.1 / n, 0.5 / n, -0.1 / n, 0.5 / n }')
    [ "$*" = "1 0 0 1 0 0 -1 0 0 -1 0 0 0 1 0 0 $(echo $c | cut -d' ' -f1,2) 0 $(echo $c | cut -d' ' -f3,4) 0 0 1 0 0 1" ]
}

@test "pos2dir: --local columns do not change when the whole body is turned, tilted, scaled and moved" {
    { tpose 1; tpose 2.54 3; } > "$T/p.txt"
    if [ -d "$CMU" ]; then bvh2pos --frame world --scale none "$CMU/09_01.bvh.gz" | mat2txt -p 17 >> "$T/p.txt"; fi
    txt2mat -o "$T/p.npy" < "$T/p.txt"
    rotate 0.3 < "$T/p.txt" | txt2mat -o "$T/r.npy"
    pos2dir --local -o "$T/a.npy" "$T/p.npy"
    pos2dir --local -o "$T/b.npy" "$T/r.npy"
    cols 46 72 "$T/a.npy" > "$T/a.txt"
    cols 46 72 "$T/b.npy" > "$T/b.txt"
    [ "$(wc -l < "$T/a.txt")" -eq "$(wc -l < "$T/p.txt")" ]
    d=$(text_maxdiff "$T/a.txt" "$T/b.txt")
    echo "local columns: max difference $d" >&2
    awk -v d="$d" 'BEGIN { exit !(d < 1e-12) }'
    # The global columns do move (the rotation tilts the vertical).
    cols 1 45 "$T/a.npy" > "$T/a.txt"
    cols 1 45 "$T/b.npy" > "$T/b.txt"
    d=$(text_maxdiff "$T/a.txt" "$T/b.txt")
    awk -v d="$d" 'BEGIN { exit !(d > 0.5) }'
    # Every row is 24 unit vectors.
    mat2txt -p 17 "$T/b.npy" | awk '{ if (NF != 72) exit 1
        for (b = 0; b < 24; b++) { s = $(3*b+1)^2 + $(3*b+2)^2 + $(3*b+3)^2; if (s < 1 - 1e-12 || s > 1 + 1e-12) exit 1 } }'
}

@test "pos2dir: --local with the shoulders at one place, or the hip line along the spine, is an error naming the frame" {
    # rshoulder moved onto lshoulder (its bones keep their lengths).
    { tpose; tpose | awk '{ $22 = $13; $23 = $14; $24 = $15; print }'; } | txt2mat -o "$T/p.npy"
    run pos2dir --local -o "$T/out.npy" "$T/p.npy"
    expect_error 1 "pos2dir: $T/p.npy: Frame 2: rshoulder and lshoulder are 0 apart, so the chest has no frame (its left-right axis needs them at two places)."
    [ ! -e "$T/out.npy" ]
    # Without --local no frame is needed.
    pos2dir -o "$T/out.npy" "$T/p.npy"
    # lhip - rhip = (a, 0.2, 0): with a = 0.001 the sine of its angle from
    # hips-chest (0 1 0) is 0.005 (0.286 degrees), below BONEDIR_MIN_SINE
    # 0.01 (0.573 degrees); with a = 0.004, 0.02, above it.
    for a in 0.004 0.001; do
        { tpose; tpose; tpose | awk -v a=$a '{ $40 = 0.1 - a; $41 = 0.8; $42 = 0; print }'; } | txt2mat -o "$T/p$a.npy"
    done
    pos2dir --local -o "$T/out.npy" "$T/p0.004.npy"
    run pos2dir --local -o "$T/bad.npy" "$T/p0.001.npy"
    expect_error 1 "pos2dir: $T/p0.001.npy: Frame 3: the line rhip-lhip is 0.286 degrees from the direction of hips-chest (at least 0.573 needed), so the pelvis has no frame."
    [ ! -e "$T/bad.npy" ]
    # Exactly parallel, the chest: rshoulder straight above lshoulder.
    tpose | awk '{ $22 = $13; $23 = $14 + 0.3; $24 = $15; print }' | txt2mat -o "$T/q.npy"
    run pos2dir --local "$T/q.npy"
    expect_error 1 "pos2dir: $T/q.npy: Frame 1: the line rshoulder-lshoulder is 0 degrees from the direction of chest-neck (at least 0.573 needed), so the chest has no frame."
}

@test "pos2dir: every row is 15 unit vectors, whatever the scale and place of the body" {
    { tpose 1; tpose 2.54 3; tpose 0.01 -7; } | txt2mat -o "$T/p.npy"
    run sh -c "pos2dir '$T/p.npy' | mat2txt -p 12"
    expect_status 0
    [ "${#lines[@]}" -eq 3 ]
    [ "${lines[0]}" = "${lines[1]}" ] && [ "${lines[0]}" = "${lines[2]}" ]
    echo "${lines[0]}" | awk '{ if (NF != 45) exit 1
        for (b = 0; b < 15; b++) { s = $(3*b+1)^2 + $(3*b+2)^2 + $(3*b+3)^2; if (s < 1 - 1e-9 || s > 1 + 1e-9) exit 1 } }'
}

@test "pos2dir: a matrix that is not 48 columns wide is refused, nothing written" {
    printf '1 2 3\n' | txt2mat -o "$T/p.npy"
    run pos2dir -o "$T/out.npy" "$T/p.npy"
    expect_error 1 "pos2dir: $T/p.npy: The input has 3 columns, expected 48 (the 16 canonical joints x 3 that bvh2pos writes by default)."
    [ ! -e "$T/out.npy" ]
}

@test "pos2dir: a bone of zero length is an error naming the frame and the bone" {
    { tpose; tpose | awk '{ $31 = $34; $32 = $35; $33 = $36; print }'; } | txt2mat -o "$T/p.npy"
    run pos2dir -o "$T/out.npy" "$T/p.npy"
    expect_error 1 "pos2dir: $T/p.npy: Frame 2: the bone lhip-lknee has length 0, so no direction (its two joints are at one place)."
    [ ! -e "$T/out.npy" ]
}

@test "pos2dir: empty input and a missing file are one-line errors" {
    run pos2dir < /dev/null
    expect_error 1 "pos2dir: (standard input): The input is empty"
    run pos2dir "$T/none.npy"
    expect_error 1 "pos2dir: $T/none.npy:"
}

@test "pos2dir: -o writes the same matrix as standard output, gzip input is read" {
    tpose | txt2mat -o "$T/p.npy"
    gzip -c "$T/p.npy" > "$T/p.npy.gz"
    pos2dir -o "$T/a.npy" "$T/p.npy"
    pos2dir - < "$T/p.npy.gz" > "$T/b.npy"
    cmp "$T/a.npy" "$T/b.npy"
}

@test "pos2dir: a CMU take renamed to DAZ names, in inches, 30 fps: the same directions" {
    need_cmu
    need_python
    "$PY" "$MOCAPIDX_SRCDIR/tests/bvhvariant.py" --fps 30 "$CMU/02_01.bvh.gz" "$T/a.bvh"
    "$PY" "$MOCAPIDX_SRCDIR/tests/bvhvariant.py" --rename daz --scale 2.54 --static-root --fps 30 "$CMU/02_01.bvh.gz" "$T/b.bvh"
    bvh2pos "$T/a.bvh" | pos2dir | mat2txt > "$T/a.txt"
    bvh2pos "$T/b.bvh" | pos2dir | mat2txt > "$T/b.txt"
    [ "$(wc -l < "$T/a.txt")" -gt 10 ]
    paste -d' ' "$T/a.txt" "$T/b.txt" | awk '{ n = NF / 2; for (i = 1; i <= n; i++) { d = $i - $(i + n); if (d < 0) d = -d; if (d > m) m = d } }
        END { print "max difference", m; exit !(m < 1e-6) }'
}
