#!/usr/bin/env bats
# pos2svg: canonical-body joint positions (bvh2pos output) to SVG stick figures.
load common

WALK="$MOCAPIDX_SRCDIR/examples/motions/02_01.bvh.gz"

# A T-pose on the canonical body, one row: hips at height 1, arms straight
# out along x (the actor's left is +x), facing +z, ankles at 0.05.
tpose_text() {
    echo "0 1 0  0 1.5 0  0 1.6 0  0 1.8 0" \
              " 0.2 1.5 0  0.5 1.5 0  0.8 1.5 0  -0.2 1.5 0  -0.5 1.5 0  -0.8 1.5 0" \
              " 0.1 1 0  0.1 0.5 0  0.1 0.05 0  -0.1 1 0  -0.1 0.5 0  -0.1 0.05 0"
}

setup() {
    T="$BATS_TEST_TMPDIR"
    tpose_text | txt2mat > "$T/tpose.npy"
}

# attr BONE ATTR FILE: attribute ATTR of the first line of BONE.
attr() {
    xmllint --xpath "string((//*[local-name()='line'][@data-bone='$1'])[1]/@$2)" "$3"
}

@test "pos2svg: --help prints the usage on stdout and exits 0; -h too" {
    run pos2svg --help
    expect_status 0 "Usage: pos2svg [OPTION]... [FILE]"
    [[ "$output" == *"--animate"* && "$output" == *"--view=VIEW"* && "$output" == *"bvh2pos"* ]]
    run pos2svg -h
    expect_status 0 "Usage: pos2svg"
}

@test "pos2svg: --version names the program and the package" {
    run pos2svg --version
    expect_status 0 "pos2svg (mocapidx) "
}

@test "pos2svg: an unknown option or a second operand is a usage error with the hint" {
    run pos2svg --bogus
    expect_status 2 "Try 'pos2svg --help' for more information."
    [[ "$output" != *Usage:* ]]
    run pos2svg "$T/tpose.npy" "$T/tpose.npy"
    expect_status 2 "Try 'pos2svg --help'"
}

@test "pos2svg: a strip is well-formed SVG with 8 poses by default, -n N gives N, evenly spaced" {
    bvh2pos "$WALK" > "$T/walk.npy"
    frames=$(bvh2pos "$WALK" | mat2txt | wc -l)
    pos2svg "$T/walk.npy" > "$T/walk.svg"
    xmllint --noout "$T/walk.svg"
    [ "$(xpath_count "//*[local-name()='g'][@class='pose']" "$T/walk.svg")" -eq 8 ]
    [ "$(xpath_count "//*[local-name()='line'][@data-bone]" "$T/walk.svg")" -eq $((8 * 15)) ]
    [ "$(xpath_count "//*[local-name()='circle'][@class='head']" "$T/walk.svg")" -eq 8 ]
    [ "$(xmllint --xpath 'string(/*/@width)' "$T/walk.svg")" -eq $((8 * 120)) ]
    pos2svg -n 3 "$T/walk.npy" > "$T/walk3.svg"
    xmllint --noout "$T/walk3.svg"
    [ "$(xpath_count "//*[local-name()='g'][@class='pose']" "$T/walk3.svg")" -eq 3 ]
    got=$(xmllint --xpath "//*[local-name()='g'][@class='pose']/@data-frame" "$T/walk3.svg" | tr -dc '0-9 ')
    mid=$(( (frames - 1 + 1) / 2 ))   # round((frames-1)/2)
    [ "$got" = " 0 $mid $((frames - 1))" ]
    # One frame is drawn once however many poses are asked for.
    pos2svg -n 5 "$T/tpose.npy" > "$T/one.svg"
    [ "$(xpath_count "//*[local-name()='g'][@class='pose']" "$T/one.svg")" -eq 1 ]
}

@test "pos2svg: a T-pose lands where the documented camera and scale put it (front view)" {
    pos2svg -v front "$T/tpose.npy" > "$T/t.svg"
    xmllint --noout "$T/t.svg"
    # Front: u = x.  Widest joint: the wrists, 0.8 from the hips; height
    # from the ankles (0.05, the ground) to the head (1.8).  s = min((120/2 -
    # 10) / 0.8, (200 - 30) / 1.75) = 62.5; x = 60 + s u, y = 10 + s (1.8 - v).
    read -r lx ly rx ry ax ay <<< "$(awk 'BEGIN { s = 62.5; printf "%.2f %.2f %.2f %.2f %.2f %.2f\n",
            60 + s * 0.8, 10 + s * 0.3, 60 - s * 0.8, 10 + s * 0.3, 60 + s * 0.1, 10 + s * 1.75 }')"
    [ "$(attr lelbow-lwrist x2 "$T/t.svg")" = "$lx" ]
    [ "$(attr lelbow-lwrist y2 "$T/t.svg")" = "$ly" ]
    [ "$(attr relbow-rwrist x2 "$T/t.svg")" = "$rx" ]
    [ "$(attr relbow-rwrist y2 "$T/t.svg")" = "$ry" ]
    [ "$(attr lknee-lankle x2 "$T/t.svg")" = "$ax" ]
    [ "$(attr lknee-lankle y2 "$T/t.svg")" = "$ay" ]
    [ "$(attr hips-chest x1 "$T/t.svg")" = "60.00" ]
    # The head at the head joint; the ground line at the ankles.
    [ "$(xmllint --xpath "string(//*[local-name()='circle']/@cy)" "$T/t.svg")" = "10.00" ]
    [ "$(xmllint --xpath "string(//*[local-name()='line'][@class='ground']/@y1)" "$T/t.svg")" = "$ay" ]
    # Left red, right blue.
    [ "$(attr lelbow-lwrist stroke "$T/t.svg")" = "#c8102e" ]
    [ "$(attr relbow-rwrist stroke "$T/t.svg")" = "#1f5fbf" ]
    [ "$(attr lhip-lknee stroke "$T/t.svg")" = "#c8102e" ]
    [ "$(attr hips-chest stroke "$T/t.svg")" = "#333333" ]
}

@test "pos2svg: side and top views of the T-pose, and --size" {
    # Side: u = z = 0 for every joint, so the height sets the scale:
    # s = 170 / 1.75; every x is the middle of the cell.
    pos2svg -v side "$T/tpose.npy" > "$T/s.svg"
    wy=$(awk 'BEGIN { printf "%.2f", 10 + 170 / 1.75 * 0.3 }')
    [ "$(attr lelbow-lwrist x2 "$T/s.svg")" = "60.00" ]
    [ "$(attr lelbow-lwrist y2 "$T/s.svg")" = "$wy" ]
    # Top: u = -x (the actor's left on the left), v = z = 0; no ground line.
    pos2svg --view=top "$T/tpose.npy" > "$T/p.svg"
    [ "$(attr lelbow-lwrist x2 "$T/p.svg")" = "10.00" ]
    [ "$(attr relbow-rwrist x2 "$T/p.svg")" = "110.00" ]
    [ "$(attr lelbow-lwrist y2 "$T/p.svg")" = "10.00" ]
    [ "$(xpath_count "//*[local-name()='line'][@class='ground']" "$T/p.svg")" -eq 0 ]
    # --size 200x100: s = min(90 / 0.8, 70 / 1.75) = 40.
    pos2svg -v front --size 200x100 "$T/tpose.npy" > "$T/z.svg"
    [ "$(xmllint --xpath 'string(/*/@width)' "$T/z.svg")" = 200 ]
    [ "$(xmllint --xpath 'string(/*/@height)' "$T/z.svg")" = 100 ]
    [ "$(attr lelbow-lwrist x2 "$T/z.svg")" = "$(awk 'BEGIN { printf "%.2f", 100 + 40 * 0.8 }')" ]
}

@test "pos2svg: the body faces the same way whatever its place and heading" {
    # The T-pose moved to (5, 0, 3) and turned 90 degrees about the vertical
    # (x, z) -> (z, -x): the same drawing.
    tpose_text | awk '{ for (i = 1; i <= NF; i += 3) printf "%s%g %g %g", (i > 1 ? " " : ""),
            $(i + 2) + 5, $(i + 1), -$i + 3; print "" }' | txt2mat > "$T/turned.npy"
    for v in side front top; do
        pos2svg -v $v --title t "$T/tpose.npy" > "$T/a.svg"
        pos2svg -v $v --title t "$T/turned.npy" > "$T/b.svg"
        cmp "$T/a.svg" "$T/b.svg"
    done
}

@test "pos2svg: the time under each pose is frame times --fps or --frame-time" {
    for i in 0 1 2; do tpose_text; done | txt2mat > "$T/three.npy"
    pos2svg -t 0.5 "$T/three.npy" > "$T/a.svg"
    [ "$(xmllint --xpath "//*[local-name()='text'][@class='time']/text()" "$T/a.svg" | tr '\n' ,)" = "0.00 s,0.50 s,1.00 s," ]
    pos2svg --fps 4 "$T/three.npy" > "$T/b.svg"
    [ "$(xmllint --xpath "//*[local-name()='text'][@class='time']/text()" "$T/b.svg" | tr '\n' ,)" = "0.00 s,0.25 s,0.50 s," ]
    # The default is 120 frames per second.
    pos2svg "$T/three.npy" > "$T/c.svg"
    pos2svg --frame-time "$(awk 'BEGIN { printf "%.17g", 1 / 120 }')" "$T/three.npy" > "$T/d.svg"
    cmp "$T/c.svg" "$T/d.svg"
}

@test "pos2svg: --animate draws one figure moved by SMIL through the keyframes, no script" {
    bvh2pos "$WALK" > "$T/walk.npy"
    frames=$(mat2txt "$T/walk.npy" | wc -l)
    pos2svg --animate "$T/walk.npy" > "$T/anim.svg"
    xmllint --noout "$T/anim.svg"
    [ "$(xpath_count "//*[local-name()='g'][contains(@class,'pose')]" "$T/anim.svg")" -eq 1 ]
    [ "$(xpath_count "//*[local-name()='animate']" "$T/anim.svg")" -eq $((15 * 4 + 2)) ]
    ! grep -qi "<script" "$T/anim.svg"
    # 25 keyframes a second plus one; the duration is first to last frame.
    keys=$(awk -v f="$frames" 'BEGIN { k = int((f - 1) / 120 * 25 + 0.5) + 1; print (k > 250 ? 250 : k) }')
    v=$(xmllint --xpath "string((//*[local-name()='animate'])[1]/@values)" "$T/anim.svg")
    [ "$(tr ';' '\n' <<< "$v" | wc -l)" -eq "$keys" ]
    dur=$(xmllint --xpath "string((//*[local-name()='animate'])[1]/@dur)" "$T/anim.svg")
    [ "$dur" = "$(awk -v f="$frames" 'BEGIN { printf "%.2fs", (f - 1) / 120 }')" ]
    [ "$(xmllint --xpath "string(//*[local-name()='animate'][1]/@repeatCount)" "$T/anim.svg")" = indefinite ]
    # -n sets the number of keyframes.
    pos2svg -a -n 5 "$T/walk.npy" > "$T/anim5.svg"
    v=$(xmllint --xpath "string((//*[local-name()='animate'])[1]/@values)" "$T/anim5.svg")
    [ "$(tr ';' '\n' <<< "$v" | wc -l)" -eq 5 ]
    # One frame: a still figure.
    pos2svg -a "$T/tpose.npy" > "$T/still.svg"
    xmllint --noout "$T/still.svg"
    [ "$(xpath_count "//*[local-name()='animate']" "$T/still.svg")" -eq 0 ]
    [ "$(xpath_count "//*[local-name()='line'][@data-bone]" "$T/still.svg")" -eq 15 ]
}

@test "pos2svg: --title and the input's name are escaped; standard input is named so" {
    pos2svg --title '<x&"y'"'"'>' "$T/tpose.npy" > "$T/a.svg"
    xmllint --noout "$T/a.svg"
    grep -qF '<title>&lt;x&amp;&quot;y&#39;&gt;</title>' "$T/a.svg"
    pos2svg < "$T/tpose.npy" > "$T/b.svg"
    grep -qF '<title>(standard input)</title>' "$T/b.svg"
    cp "$T/tpose.npy" "$T/a<b>&.npy"
    pos2svg "$T/a<b>&.npy" > "$T/c.svg"
    xmllint --noout "$T/c.svg"
    grep -qF 'a&lt;b&gt;&amp;.npy</title>' "$T/c.svg"
}

@test "pos2svg: output is deterministic, and -o writes the same bytes" {
    bvh2pos "$WALK" > "$T/walk.npy"
    pos2svg -n 4 "$T/walk.npy" > "$T/a.svg"
    pos2svg -n 4 "$T/walk.npy" > "$T/b.svg"
    cmp "$T/a.svg" "$T/b.svg"
    pos2svg -n 4 -o "$T/c.svg" --title "$T/walk.npy" < "$T/walk.npy"
    cmp "$T/a.svg" "$T/c.svg"
    [ "$(ls "$T" | grep -c '\.tmp\|XXXX')" -eq 0 ]
}

@test "pos2svg: a matrix that is not canonical-body positions says to run bvh2pos first" {
    bvh2ang "$WALK" > "$T/ang.npy"
    cols=$(mat2txt "$T/ang.npy" | head -n 1 | wc -w)
    run pos2svg "$T/ang.npy"
    expect_error 1 "pos2svg: $T/ang.npy: The matrix has $cols columns, not the 48 (16 joints x 3) of canonical-body joint positions; make them with bvh2pos first."
    # 48 columns of rotation angles: bones change length.
    bvh2ang "$WALK" | mat2txt | cut -d' ' -f1-48 | txt2mat > "$T/ang48.npy"
    run pos2svg "$T/ang48.npy"
    expect_error 1 "not canonical-body joint positions; make them with bvh2pos first."
    [[ "$output" == *"Bone "*" long in frame "* ]]
    # All zeros: no body.
    awk 'BEGIN { for (i = 0; i < 48; i++) printf "0 "; print "" }' | txt2mat > "$T/zero.npy"
    run pos2svg "$T/zero.npy"
    expect_error 1 "Every bone of the canonical body has zero length: not joint positions; make them with bvh2pos first."
    # No frames.
    printf '\x93NUMPY\x01\x00\x76\x00%-117s\n' "{'descr': '<f8', 'fortran_order': False, 'shape': (0, 48), }" > "$T/empty.npy"
    run pos2svg "$T/empty.npy"
    expect_error 1 "The matrix has no rows (frames); make the joint positions of a motion with bvh2pos first."
    run pos2svg -o "$T/out.svg" "$T/ang.npy"
    expect_error 1 "bvh2pos first"
    [ ! -e "$T/out.svg" ]
}

@test "pos2svg: input that is not a .npy matrix, a missing file, an empty input are errors" {
    echo "hello" > "$T/text"
    run pos2svg "$T/text"
    expect_error 1 "pos2svg: $T/text:"
    run pos2svg "$T/nonexistent.npy"
    expect_error 1 "pos2svg: $T/nonexistent.npy:"
    run pos2svg < /dev/null
    expect_error 1 "pos2svg: (standard input):"
}

@test "pos2svg: bad option values are usage errors quoting them" {
    run pos2svg -n 0 "$T/tpose.npy"
    expect_status 2 "pos2svg: -n must be between 1 and 10000, not 0."
    run pos2svg -n x "$T/tpose.npy"
    expect_status 2 "pos2svg: -n takes a whole number, not 'x'."
    run pos2svg --view back "$T/tpose.npy"
    expect_status 2 "pos2svg: --view takes side, front or top, not 'back'."
    run pos2svg --size 120 "$T/tpose.npy"
    expect_status 2 "pos2svg: --size takes WIDTHxHEIGHT in pixels, such as 120x200, not '120'."
    run pos2svg --size 8x200 "$T/tpose.npy"
    expect_status 2 "--size's width must be between 16 and 8192, not 8."
    run pos2svg --size 120x "$T/tpose.npy"
    expect_status 2 "--size's height takes a whole number, not ''."
    run pos2svg --fps 0 "$T/tpose.npy"
    expect_status 2 "pos2svg: --fps must be between"
    run pos2svg --frame-time=-1 "$T/tpose.npy"
    expect_status 2 "pos2svg: --frame-time must be between"
    run pos2svg -t abc "$T/tpose.npy"
    expect_status 2 "pos2svg: --frame-time takes a number, not 'abc'."
}

@test "pos2svg: a failed write is an error" {
    run pos2svg -o /dev/full "$T/tpose.npy"
    expect_error 1 "pos2svg: /dev/full:"
}

@test "pos2svg: chromium renders a strip with red left and blue right limbs" {
    command -v chromium >/dev/null || skip "chromium not installed"
    need_python
    bvh2pos "$WALK" | pos2svg -n 4 -o "$T/walk.svg"
    prof=$(mktemp -d)
    timeout 120 chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
        --disable-background-networking --disable-component-update --disable-sync \
        --user-data-dir="$prof" --screenshot="$T/walk.png" --window-size=480,200 \
        "file://$T/walk.svg" >/dev/null 2>&1 || true
    rm -rf "$prof"
    [ -s "$T/walk.png" ]
    read -r w h colours nonwhite red blue <<< "$("$PY" "$MOCAPIDX_SRCDIR/tests/pngstat.py" "$T/walk.png")"
    echo "png: $w x $h, $colours colours, $nonwhite not white, $red red, $blue blue" >&2
    [ "$w" -eq 480 ] && [ "$colours" -gt 20 ] && [ "$nonwhite" -gt 1000 ]
    [ "$red" -gt 200 ] && [ "$blue" -gt 200 ]
}

@test "pos2svg: chromium plays the --animate figure: two moments of it differ" {
    command -v chromium >/dev/null || skip "chromium not installed"
    bvh2pos "$WALK" | pos2svg -a -o "$T/anim.svg"
    for ms in 100 900; do
        prof=$(mktemp -d)
        timeout 120 chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
            --disable-background-networking --disable-component-update --disable-sync \
            --user-data-dir="$prof" --virtual-time-budget=$ms --screenshot="$T/at$ms.png" \
            --window-size=120,200 "file://$T/anim.svg" >/dev/null 2>&1 || true
        rm -rf "$prof"
        [ -s "$T/at$ms.png" ]
    done
    ! cmp -s "$T/at100.png" "$T/at900.png"
}
