#!/usr/bin/env bats
# pos2limb: canonical joint positions -> one row saying which arm moves and how.
load common

setup() { T=$(mktemp -d); }
teardown() { rm -rf "$T"; }

BANDAI="$MOCAPIDX_SHARED/data/bandai2-dev"

# Frames of 16 canonical joints in the body frame (x left, y up, z
# forward): a body standing with its shoulders at (+-0.2, 1.5, 0), and the
# wrists where each line of stdin puts them: "LX LY LZ RX RY RZ".
frames() {
    awk '{ printf "0 1 0 0 1.5 0 0 1.6 0 0 1.8 0 0.2 1.5 0 0.2 1.25 0 %s %s %s", $1, $2, $3
                  printf " -0.2 1.5 0 -0.2 1.25 0 %s %s %s", $4, $5, $6
                  print " 0.1 1 0 0.1 0.5 0 0.1 0 0 -0.1 1 0 -0.1 0.5 0 -0.1 0 0" }'
}

# pos2limb's row of the .npy file $1 (more options after it) as text.
limb() {
    local f=$1
    shift
    pos2limb "$@" "$f" | mat2txt -p 17
}

# Succeed when the numbers of $1 and $2 (space-separated, as many) agree
# to $3 relative (to $3 absolute for values below 1), else print both.
agree() {
    awk -v a="$1" -v b="$2" -v tol="$3" 'BEGIN {
        n = split(a, x, " "); if (split(b, y, " ") != n) { print "counts differ"; exit 1 }
        for (i = 1; i <= n; i++) { d = x[i] - y[i]; d = d < 0 ? -d : d; s = y[i] < 0 ? -y[i] : y[i]
            if (d > tol * (s > 1 ? s : 1)) { printf "column %d: %.17g, expected %.17g\n", i, x[i], y[i]; bad = 1 } }
        exit bad }'
}

# Mirror frames on stdin (48 numbers a line): left and right joints
# swapped, x negated.
mirror() {
    awk '{ for (j = 0; j < 16; j++) { k = (j >= 4 && j <= 6) || (j >= 10 && j <= 12) ? j + 3 : (j >= 7 && j <= 9) || (j >= 13) ? j - 3 : j
                      o[3*j+1] = -$(3*k+1); o[3*j+2] = $(3*k+2); o[3*j+3] = $(3*k+3) }
                  for (i = 1; i <= 48; i++) printf "%s%.17g", (i > 1 ? " " : ""), o[i] + 0
                  print "" }'
}

# A frame before every frame on stdin but the first: the midpoint with the
# previous one (twice the rate).
double_rate() {
    awk 'NR > 1 { for (i = 1; i <= NF; i++) printf "%s%.17g", (i > 1 ? " " : ""), (p[i] + $i) / 2; print "" }
              { for (i = 1; i <= NF; i++) p[i] = $i; print }'
}

@test "pos2limb: --help prints the usage on stdout and exits 0" {
    run --separate-stderr pos2limb --help
    expect_status 0 "Usage: pos2limb [OPTION]... [FILE]"
    [ -z "$stderr" ]
    for o in --fps=N --channels --output=FILE --help --version "default 30"; do
        [[ "$output" == *"$o"* ]] || { echo "help lacks $o"; return 1; }
    done
    diff <(pos2limb -h) <(pos2limb --help)
}

@test "pos2limb: --version names the program and the package" {
    run pos2limb --version
    expect_status 0 "pos2limb (mocapidx) "
}

@test "pos2limb: usage errors exit 2 with the hint" {
    run --separate-stderr pos2limb --nope
    [ "$status" -eq 2 ] && [ -z "$output" ]
    [[ "$stderr" == *"Try 'pos2limb --help' for more information."* ]]
    run pos2limb a.npy b.npy
    expect_status 2 "pos2limb: Too many operands: 'b.npy'; give at most one FILE."
    [[ "$output" == *"Try 'pos2limb --help' for more information."* ]]
    run pos2limb --channels a.npy
    expect_status 2 "pos2limb: --channels prints the fixed column names; it reads no FILE."
    [[ "$output" == *"Try 'pos2limb --help'"* ]]
    for v in 0 -30 0.0001 2e6 abc '' nan; do
        run pos2limb --fps="$v" a.npy
        expect_status 2 "pos2limb: --fps " || { echo "--fps=$v"; return 1; }
        [[ "$output" == *"Try 'pos2limb --help'"* ]]
    done
    run pos2limb --fps
    expect_status 2 "Try 'pos2limb --help'"
}

@test "pos2limb: --channels lists the 20 column names" {
    run pos2limb --channels
    expect_status 0
    [ "${#lines[@]}" -eq 20 ]
    [ "$(echo ${lines[@]:0:6})" = "lwrist.height.mean lwrist.height.std lwrist.height.p90 lwrist.speed.mean lwrist.speed.std lwrist.speed.p90" ]
    [ "${lines[6]}" = rwrist.height.mean ] && [ "${lines[11]}" = rwrist.speed.p90 ]
    [ "$(echo ${lines[@]:12:4})" = "lwrist.raised.x.rms lwrist.raised.y.rms lwrist.raised.z.rms lwrist.raised.share" ]
    [ "${lines[16]}" = rwrist.raised.x.rms ] && [ "${lines[19]}" = rwrist.raised.share ]
    [ "$(printf '%s\n' "${lines[@]}" | sort -u | wc -l)" -eq 20 ]
}

@test "pos2limb: a left wrist that goes up once and stays: the values by hand" {
    # 6 frames; the left wrist hangs 0.5 below its shoulder, rises to 0.5
    # above it at frame 3 (a velocity of (0, 1, 0) x 30 = (0, 30, 0) once),
    # and stays; the right one hangs still.  Over frames 1-5: h = -0.5 -0.5
    # 0.5 0.5 0.5, mean 0.1, std sqrt(0.24), p90 (p = 3.6 between the 0.5s)
    # 0.5; speed 0 0 30 0 0, mean 6, std sqrt(900/5 - 36) = 12, p90 0 + 0.6
    # x 30 = 18; raised: frames 3-5, share 3/5, rms of u_y sqrt(900/3).
    printf '0.2 %s 0 -0.2 1 0\n' 1 1 1 2 2 2 | frames | txt2mat -o "$T/p.npy"
    run limb "$T/p.npy"
    expect_status 0
    agree "$output" "0.1 $(awk 'BEGIN { printf "%.17g", sqrt(0.24) }') 0.5 6 12 18 -0.5 0 -0.5 0 0 0 0 $(awk 'BEGIN { printf "%.17g", sqrt(300) }') 0 0.6 0 0 0 0" 1e-12
    # One frame the wrist does not rise above: h = 0 is not raised.
    printf '0.2 %s 0 -0.2 1 0\n' 1 1.5 1.5 | frames | txt2mat -o "$T/q.npy"
    run limb "$T/q.npy"
    agree "$output" "0 0 0 7.5 7.5 13.5 -0.5 0 -0.5 0 0 0 0 0 0 0 0 0 0 0" 1e-12
}

@test "pos2limb: a left wrist waving sideways above the shoulder, the right raised and still: the lateral rms" {
    # The left wrist 0.5 above its shoulder, x 0.3 0.1 0.3 0.1 0.3 (0.1 on
    # either side of the shoulder): u_x = +-0.2 x fps each frame, u_y = u_z
    # = 0; the right wrist raised 0.5 and still.
    printf '%s 2 0 -0.2 2 0\n' 0.3 0.1 0.3 0.1 0.3 | frames | txt2mat -o "$T/p.npy"
    run limb "$T/p.npy" --fps 10
    expect_status 0
    agree "$output" "0.5 0 0.5 2 0 2 0.5 0 0.5 0 0 0 2 0 0 1 0 0 0 1" 1e-12
    run limb "$T/p.npy"
    agree "$output" "0.5 0 0.5 6 0 6 0.5 0 0.5 0 0 0 6 0 0 1 0 0 0 1" 1e-12
    # Forward (z) instead of sideways: the rms moves to the z column.
    printf '0.2 2 %s -0.2 2 0\n' 0.1 -0.1 0.1 -0.1 0.1 | frames | txt2mat -o "$T/z.npy"
    run limb "$T/z.npy" --fps 10
    agree "$output" "0.5 0 0.5 2 0 2 0.5 0 0.5 0 0 0 0 0 2 1 0 0 0 1" 1e-12
}

@test "pos2limb: a CMU take's row equals numpy's computation of the same formulas (1e-12 relative)" {
    need_cmu
    need_numpy
    # 05_03 raises both arms; 02_01 (a walk) never does (the 0 rms branch).
    for take in 05_03 02_01; do
        bvh2pos --fps 30 "$CMU/$take.bvh.gz" | pos2limb > "$T/$take.limb.npy"
        bvh2pos --fps 30 "$CMU/$take.bvh.gz" > "$T/$take.npy"
        want=$("$PYTHON" - "$T/$take.npy" <<'EOF'
import sys, numpy as np
P = np.load(sys.argv[1]); r = 30.0; row = []; raised = []
for sh, wr in ((4, 6), (7, 9)):
    w = P[:, 3*wr:3*wr+3] - P[:, 3*sh:3*sh+3]
    h = w[1:, 1]; u = np.diff(w, axis=0) * r
    s = np.linalg.norm(u, axis=1); m = h > 0
    row += [h.mean(), h.std(), np.percentile(h, 90), s.mean(), s.std(), np.percentile(s, 90)]
    raised += [np.sqrt(np.mean(u[m, k] ** 2)) if m.any() else 0 for k in range(3)] + [m.mean()]
print(" ".join("%.17g" % v for v in row + raised))
EOF
)
        got=$(mat2txt -p 17 "$T/$take.limb.npy")
        # Relative to each value (none of the nonzero ones is below 1e-3).
        awk -v a="$got" -v b="$want" 'BEGIN { n = split(a, x, " "); split(b, y, " "); if (n != 20) exit 1
            for (i = 1; i <= n; i++) { d = x[i] - y[i]; d = d < 0 ? -d : d; s = y[i] < 0 ? -y[i] : y[i]
                if (d > 1e-12 * s) { printf "column %d: %.17g, numpy %.17g\n", i, x[i], y[i]; exit 1 } } }'
    done
    # The raised columns of 05_03 are not all 0, those of 02_01 are.
    [ "$(mat2txt "$T/05_03.limb.npy" | cut -d' ' -f16)" != 0 ]
    [ "$(mat2txt "$T/02_01.limb.npy" | cut -d' ' -f13-20)" = "0 0 0 0 0 0 0 0" ]
}

@test "pos2limb: a mirrored take (left and right swapped, x negated) swaps the left and right columns exactly" {
    need_cmu
    bvh2pos --fps 30 "$CMU/05_03.bvh.gz" | mat2txt -p 17 > "$T/p.txt"
    txt2mat -o "$T/p.npy" < "$T/p.txt"
    mirror < "$T/p.txt" | txt2mat -o "$T/m.npy"
    a=$(limb "$T/p.npy")
    b=$(limb "$T/m.npy")
    [ "$a" != "$b" ]
    set -- $a
    swapped="${*:7:6} ${*:1:6} ${*:17:4} ${*:13:4}"
    [ "$b" = "$swapped" ]
}

@test "pos2limb: the same motion at twice the rate (--fps 60, midpoints between the frames) gives the same speeds" {
    need_cmu
    bvh2pos --fps 30 "$CMU/05_03.bvh.gz" | mat2txt -p 17 > "$T/p.txt"
    txt2mat -o "$T/p.npy" < "$T/p.txt"
    double_rate < "$T/p.txt" | txt2mat -o "$T/d.npy"
    [ "$(mat2txt "$T/d.npy" | wc -l)" -eq $(( 2 * $(wc -l < "$T/p.txt") - 1 )) ]
    set -- $(limb "$T/p.npy")
    a30=("$@")
    set -- $(limb "$T/d.npy" --fps 60)
    a60=("$@")
    # Each velocity of the 30 fps take appears twice at 60 fps (up to the
    # rounding of the midpoints): the speed means and standard deviations
    # agree to 1e-9 (over the 98 CMU takes to 5e-15).
    agree "${a60[3]} ${a60[4]} ${a60[9]} ${a60[10]}" "${a30[3]} ${a30[4]} ${a30[9]} ${a30[10]}" 1e-9
    # The speed p90s (the sorted doubled values interpolate at another
    # place) within 10% (over the CMU takes: 7% at most); the heights (the
    # midpoints join in) within 0.02 body sizes (0.014) and the shares
    # raised within 0.01 (0.006).  The raised rms columns are not compared:
    # a frame at a raised interval's edge may go in or out with its
    # velocity.
    agree "${a60[5]} ${a60[11]}" "${a30[5]} ${a30[11]}" 0.1
    agree "${a60[*]:0:3} ${a60[*]:6:3} ${a60[15]} ${a60[19]}" "${a30[*]:0:3} ${a30[*]:6:3} ${a30[15]} ${a30[19]}" 0.02
    agree "${a60[15]} ${a60[19]}" "${a30[15]} ${a30[19]}" 0.01
    # Read at the wrong rate, the speeds halve.
    set -- $(limb "$T/d.npy")
    agree "$4 ${10}" "$(awk -v a="${a30[3]}" -v b="${a30[9]}" 'BEGIN { printf "%.17g %.17g", a / 2, b / 2 }')" 1e-9
}

@test "pos2limb: bandai: every left-hand raise and wave has the left wrist above the right; waves move it sideways more" {
    [ -f "$BANDAI/labels.tsv" ] || skip "shared bandai2-dev data not present ($BANDAI)"
    not_under_valgrind
    awk -F'\t' '$2 == "raise-up-left-hand" || $2 == "wave-left-hand"' "$BANDAI/labels.tsv" > "$T/takes.tsv"
    [ "$(wc -l < "$T/takes.tsv")" -eq 50 ]
    while IFS=$'\t' read -r f label; do
        printf '%s %s ' "$label" "$f"
        bvh2pos --fps 30 "$BANDAI/$f" | pos2limb | mat2txt -p 17
    done < "$T/takes.tsv" > "$T/rows.txt"
    [ "$(wc -l < "$T/rows.txt")" -eq 50 ]
    # Fields: 1 label, 2 file, then the 20 columns from field 3 (column c is
    # field c + 2).  The left share raised (col 16) is greater than the
    # right (col 20) in every take except the 7 of the "feminine" style,
    # whose left wrist peaks just below the shoulder (both shares 0); in
    # every take the left height's p90 (col 3) is above the right's (col 9)
    # by more than 0.25 body sizes.
    awk '{ share_ok = $18 > $22 || ($2 ~ /_feminine_/ && $18 == 0 && $22 == 0)
                  if (!share_ok) { print "share raised: " $0; bad = 1 }
                  if (!($5 - $11 > 0.25)) { print "height p90: " $0; bad = 1 }
                  if ($2 ~ /_feminine_/) fem++ }
              END { if (fem != 7) { print fem " feminine takes"; bad = 1 }; exit bad }' "$T/rows.txt"
    # The mean left lateral rms (col 13) of the waves is above that of the
    # raises (measured: 0.73 and 0.16).
    awk '$1 == "wave-left-hand" { w += $15; nw++ } $1 == "raise-up-left-hand" { r += $15; nr++ }
              END { printf "wave %.3f raise %.3f\n", w / nw, r / nr; exit !(nw == 22 && nr == 28 && w / nw > 2 * r / nr) }' "$T/rows.txt"
}

@test "pos2limb --ends: --channels lists the 12 names; a wrist moved sideways and up, by hand" {
    run pos2limb --ends --channels
    expect_status 0
    [ "${#lines[@]}" -eq 12 ]
    [ "$(echo ${lines[@]:0:3})" = "lwrist.vx.absmean lwrist.vy.absmean lwrist.vz.absmean" ]
    [ "${lines[3]}" = rwrist.vx.absmean ] && [ "${lines[6]}" = lankle.vx.absmean ] && [ "${lines[11]}" = rankle.vz.absmean ]
    # 5 frames at 30 a second: the left wrist goes 0.1 out, back, out, back
    # (|v_x| = 3 at each of the 4 steps), the right one up 0.2 once (|v_y|
    # = 6 at 1 of 4); the ankles stand still.
    printf '%s 1 0 -0.2 %s 0\n' 0.2 1 0.3 1.2 0.2 1.2 0.3 1.2 0.2 1.2 | frames | txt2mat -o "$T/p.npy"
    run limb "$T/p.npy" --ends
    expect_status 0
    agree "$output" "3 0 0 0 1.5 0 0 0 0 0 0 0" 1e-12
    # --fps scales every value; the sign of a step does not count
    run limb "$T/p.npy" --ends --fps 60
    agree "$output" "6 0 0 0 3 0 0 0 0 0 0 0" 1e-12
    # the checks are those of the row: fewer than 2 frames
    printf '0.2 1 0 -0.2 1 0\n' | frames | txt2mat -o "$T/one.npy"
    run pos2limb --ends -o "$T/out.npy" "$T/one.npy"
    expect_error 1 "pos2limb: $T/one.npy: The input has 1 frame; at least 2 are needed (the velocities are differences of successive frames)."
    [ ! -e "$T/out.npy" ]
}

@test "pos2limb --ends: a CMU take equals numpy; its mirror swaps the sides exactly" {
    need_cmu
    need_numpy
    bvh2pos --fps 30 "$CMU/05_03.bvh.gz" > "$T/p.npy"
    got=$(limb "$T/p.npy" --ends)
    want=$("$PYTHON" - "$T/p.npy" <<'EOF'
import sys, numpy as np
P = np.load(sys.argv[1]); row = []
for root, end in ((4, 6), (7, 9), (10, 12), (13, 15)):
    w = P[:, 3*end:3*end+3] - P[:, 3*root:3*root+3]
    row += list(np.abs(np.diff(w, axis=0) * 30.0).mean(axis=0))
print(" ".join("%.17g" % v for v in row))
EOF
)
    agree "$got" "$want" 1e-12
    mat2txt -p 17 "$T/p.npy" | mirror | txt2mat -o "$T/m.npy"
    b=$(limb "$T/m.npy" --ends)
    set -- $got
    [ "$b" = "${*:4:3} ${*:1:3} ${*:10:3} ${*:7:3}" ]
    [ "$b" != "$got" ]
}

@test "pos2limb: a matrix that is not 48 columns wide is refused, nothing written" {
    printf '0.2 1 0 -0.2 1 0\n0.2 1.1 0 -0.2 1 0\n' | frames | txt2mat -o "$T/p.npy"
    pos2dir "$T/p.npy" > "$T/dir.npy"
    run pos2limb -o "$T/out.npy" "$T/dir.npy"
    expect_error 1 "pos2limb: $T/dir.npy: The input has 45 columns, expected 48 (the 16 canonical joints x 3): use the canonical positions bvh2pos writes by default."
    [ ! -e "$T/out.npy" ]
}

@test "pos2limb: fewer than 2 frames is an error" {
    printf '0.2 1 0 -0.2 1 0\n' | frames | txt2mat -o "$T/p.npy"
    run pos2limb -o "$T/out.npy" "$T/p.npy"
    expect_error 1 "pos2limb: $T/p.npy: The input has 1 frame; at least 2 are needed (the velocities are differences of successive frames)."
    [ ! -e "$T/out.npy" ]
}

@test "pos2limb: a value beyond 1e6 is an error naming the frame and the column" {
    printf '0.2 1 0 -0.2 1 0\n1e7 1 0 -0.2 1 0\n' | frames | txt2mat -o "$T/p.npy"
    run pos2limb -o "$T/out.npy" "$T/p.npy"
    expect_error 1 "pos2limb: $T/p.npy: Frame 2, column 19 (lwrist.x) holds 1e+07, not a position in body sizes (at most 1e+06 in magnitude); use the canonical positions bvh2pos writes."
    [ ! -e "$T/out.npy" ]
    # 1e6 itself is accepted, and so is a column pos2limb does not use.
    printf '0.2 1 0 -0.2 1 0\n1e6 1 0 -0.2 1 0\n' | frames | txt2mat -o "$T/q.npy"
    pos2limb "$T/q.npy" > /dev/null
    printf '0.2 1 0 -0.2 1 0\n0.2 1 0 -0.2 1 0\n' | frames | awk 'NR == 1 { $48 = -2e6 } { print }' | txt2mat -o "$T/r.npy"
    run pos2limb "$T/r.npy"
    expect_error 1 "pos2limb: $T/r.npy: Frame 1, column 48 (rankle.z) holds -2e+06, not a position"
}

@test "pos2limb: NaN among the positions is refused by the reader, naming the row and column" {
    printf '0.2 1 0 -0.2 1 0\n0.2 1 0 -0.2 1 0\n' | frames | txt2mat -o "$T/p.npy"
    # Value 56 (row 1, column 8 from 0) overwritten by a NaN's bytes.
    off=$(( $(wc -c < "$T/p.npy") - 8 * 96 + 8 * 56 ))
    printf '\000\000\000\000\000\000\370\177' | dd of="$T/p.npy" bs=1 seek="$off" conv=notrunc 2>/dev/null
    run pos2limb -o "$T/out.npy" "$T/p.npy"
    expect_error 1 "pos2limb: $T/p.npy: The array holds NaN at row 1, column 8 (counting from 0)."
    [ ! -e "$T/out.npy" ]
}

@test "pos2limb: empty input, a missing file and a failed write are one-line errors, exit 1" {
    run pos2limb < /dev/null
    expect_error 1 "pos2limb: (standard input): The input is empty"
    run pos2limb "$T/none.npy"
    expect_error 1 "pos2limb: $T/none.npy:"
    [[ "$output" == *"No such file or directory"* ]]
    printf '0.2 1 0 -0.2 1 0\n0.2 2 0 -0.2 1 0\n' | frames | txt2mat -o "$T/p.npy"
    run pos2limb -o "$T/no/dir/out.npy" "$T/p.npy"
    expect_error 1 "pos2limb: $T/no/dir/out.npy"
    [ -w /dev/full ] || skip "/dev/full not available"
    run sh -c "pos2limb '$T/p.npy' > /dev/full"
    expect_status 1 "pos2limb: "
}

@test "pos2limb: a stream of arrays gives one row per array, in order; a bad one is named" {
    printf '0.2 1 0 -0.2 1 0\n0.2 2 0 -0.2 1 0\n' | frames | txt2mat -o "$T/a.npy"
    printf '0.2 1 0 -0.2 2 0\n0.2 2 0 -0.2 1 0\n0.2 2.5 0 -0.2 1 0\n' | frames | txt2mat -o "$T/b.npy"
    cat "$T/a.npy" "$T/b.npy" > "$T/ab.npy"
    for opt in "" --ends; do
        run --separate-stderr pos2limb $opt -o "$T/out.npy" "$T/ab.npy"
        [ "$status" -eq 0 ] && [ -z "$stderr" ]
        { pos2limb $opt "$T/a.npy"; pos2limb $opt "$T/b.npy"; } | cmp - "$T/out.npy"
        [ "$(mat2txt "$T/out.npy" | grep -c .)" -eq 2 ]
    done
    # The second take's rows differ from the first's: each array is its own take.
    ! cmp -s <(pos2limb "$T/a.npy") <(pos2limb "$T/b.npy")
    printf '0.2 1 0 -0.2 1 0\n' | frames | txt2mat -o "$T/one.npy"
    cat "$T/a.npy" "$T/one.npy" > "$T/bad.npy"
    rm -f "$T/out.npy"
    run pos2limb -o "$T/out.npy" "$T/bad.npy"
    expect_error 1 "pos2limb: $T/bad.npy: Array 2 of the stream: "
    [ ! -e "$T/out.npy" ]
}

@test "pos2limb: -o writes what standard output gets, a 1 x 20 .npy; gzip input is read" {
    printf '0.2 1 0 -0.2 1 0\n0.2 2 0 -0.2 1 0\n0.2 2 0.1 -0.2 1 0\n' | frames | txt2mat -o "$T/p.npy"
    gzip -c "$T/p.npy" > "$T/p.npy.gz"
    pos2limb -o "$T/a.npy" "$T/p.npy"
    pos2limb - < "$T/p.npy.gz" > "$T/b.npy"
    cmp "$T/a.npy" "$T/b.npy"
    run "$UNIT/test_npy" read "$T/a.npy"
    [[ "${lines[0]}" == "1 x 20: "* ]]
}
