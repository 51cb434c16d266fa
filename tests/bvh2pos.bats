#!/usr/bin/env bats
# bvh2pos: BVH motion -> .npy matrix of joint positions (forward
# kinematics, canonical body, body frame, body scale, resampling), and the
# skeleton-independence tests: the same take under other joint names,
# roots, units and headings gives the same output.
load common

B="$DATA/bvh"
VARIANT="$MOCAPIDX_SRCDIR/tests/bvhvariant.py"

# Each argument list $2 ... (split into words) with humanoid.bvh is a
# usage error: the message $1, then the hint, on stderr; nothing on stdout.
expect_usage_each() {
    local msg=$1 args
    shift
    for args in "$@"; do
        run --separate-stderr bvh2pos $args "$B/humanoid.bvh"
        [ "$status" -eq 2 ] && [ -z "$output" ] || return 1
        [ "${stderr_lines[0]}" = "bvh2pos: $msg" ] || return 1
        [ "${stderr_lines[1]}" = "Try 'bvh2pos --help' for more information." ] || return 1
    done
}

@test "bvh2pos: --help lists every option, --version prints the version" {
    run bvh2pos --help
    expect_status 0 "Usage: bvh2pos"
    for o in --joints --map --frame --up --scale --fps --bones --local --channels --output --help --version; do
        [[ "$output" == *"$o"* ]]
    done
    run bvh2pos -h
    expect_status 0 "Usage: bvh2pos"
    run bvh2pos --version
    expect_status 0 "bvh2pos (mocapidx)"
}

@test "bvh2pos: usage errors exit 2 with the hint" {
    for args in "--joints some" "--frame local" "--up x" "--scale cm" "--fps 0" "--fps junk" \
                "--fps -30" "--bogus" "a.bvh b.bvh" "--map"; do
        run bvh2pos $args
        expect_status 2 "Try 'bvh2pos --help' for more information."
    done
    run bvh2pos --joints some
    [[ "$output" == *"--joints takes canonical or all, not 'some'."* ]]
    run bvh2pos --frame local
    [[ "$output" == *"--frame takes body or world, not 'local'."* ]]
    run bvh2pos --up x
    [[ "$output" == *"--up takes y or z, not 'x'."* ]]
    run bvh2pos --scale cm
    [[ "$output" == *"--scale takes body or none, not 'cm'."* ]]
    # --bones needs the canonical joints, in either order of the options,
    # with --channels too.
    expect_usage_each "--bones gives the canonical bones' directions, so it cannot be used with --joints all." \
        "--bones --joints all" "--joints all --bones" "--channels --bones --joints all"
    # --local adds to --bones, so it needs it.
    expect_usage_each "--local adds columns to the bones' directions, so it needs --bones." \
        "--local" "--channels --local" "--local --joints all"
}

@test "bvh2pos: the library checks (forward kinematics, body root, resampling, rules, body frame)" {
    for t in chain bodyroot resample skeleton bodyframe; do
        run "$UNIT/test_fk" $t
        expect_status 0 "ok:"
    done
}

@test "bvh2pos: forward kinematics of a chain with known rotations and channel orders, by hand" {
    # fk-chain.bvh: A (ROOT, ZYX) - B (XYZ) - C (YXZ) - D (ZXY, position
    # channels replacing its offset); the positions below are worked out in
    # tests/unit/test_fk.c's comments.
    run rounded_matrix bvh2pos --joints all --frame world --scale none --up y "$B/fk-chain.bvh"
    expect_status 0
    [ "$output" = "10 20 30 10 21 30 10 21 32 9 21 32
0 0 0 1 0 0 1 0 2 1 1 2
0 0 0 0.866025 0 -0.5 0.866025 2 -0.5 1.73205 2 -1
0 0 0 1 0 0 1 2 0 1 2 -1
0 0 0 1 0 0 3 0 0 3 0 3.5" ]
    # Its offsets run more along z than y, so z is detected as up and
    # (x, y, z) becomes (x, z, -y); --up z says the same.
    run rounded_matrix bvh2pos --joints all --frame world --scale none "$B/fk-chain.bvh"
    [ "$(printf '%s\n' "$output" | sed -n 1p)" = "10 30 -20 10 30 -21 10 32 -21 9 32 -21" ]
    [ "$output" = "$(rounded_matrix bvh2pos --joints all --frame world --scale none --up z "$B/fk-chain.bvh")" ]
}

@test "bvh2pos: --channels prints the canonical column names, or every joint's" {
    run bvh2pos --channels "$B/small.bvh"
    expect_status 0
    [ "$(printf '%s\n' "$output" | wc -l)" -eq 48 ]
    [ "$(printf '%s\n' "$output" | sed -n '1p;2p;3p;48p' | tr '\n' ' ')" = "hips.x hips.y hips.z rankle.z " ]
    [ "$(printf '%s\n' "$output" | sed -n '13~3p' | tr '\n' ' ')" = "lshoulder.x lelbow.x lwrist.x rshoulder.x relbow.x rwrist.x lhip.x lknee.x lankle.x rhip.x rknee.x rankle.x " ]
    run bvh2pos --channels --joints all "$B/small.bvh"
    [ "$output" = "Hips.x
Hips.y
Hips.z
Chest.x
Chest.y
Chest.z
Leg.x
Leg.y
Leg.z" ]
    run bvh2pos --channels --joints all -o "$BATS_TEST_TMPDIR/c.txt" "$B/small.bvh"
    expect_status 0
    [ "$(sed -n 4p "$BATS_TEST_TMPDIR/c.txt")" = "Chest.x" ]
}

@test "bvh2pos: --bones --channels prints pos2dir's 45 bone column names" {
    run bvh2pos --bones --channels "$B/small.bvh"
    expect_status 0
    [ "${#lines[@]}" -eq 45 ]
    [ "${lines[0]} ${lines[44]}" = "hips-chest.x rknee-rankle.z" ]
    [ "$output" = "$(pos2dir --channels)" ]
    run bvh2pos --local --bones --channels "$B/small.bvh"
    expect_status 0
    [ "${#lines[@]}" -eq 72 ]
    [ "${lines[45]} ${lines[71]}" = "chest:lshoulder-lelbow.x pelvis:rknee-rankle.z" ]
    [ "$output" = "$(pos2dir --local --channels)" ]
}

@test "bvh2pos: --bones (--local) writes exactly what pos2dir (--local) makes of the positions, for every option" {
    # The humanoid with its Neck moved 0.5 up from Spine1 (where it sits,
    # making chest-neck of length 0), a CMU take and two other exporters'.
    sed '/JOINT Neck/,/CHANNELS/s/OFFSET 0 0 0/OFFSET 0 0.5 0/' "$B/humanoid.bvh" > "$BATS_TEST_TMPDIR/h.bvh"
    files=("$BATS_TEST_TMPDIR/h.bvh")
    [ -d "$CMU" ] && files+=("$CMU/02_01.bvh.gz")
    [ -d "$EDGE" ] && files+=("$EDGE/pybvh-mixed_orders.bvh" "$EDGE/bvhpython-mixamo.bvh")
    for f in "${files[@]}"; do
        for opts in "" "--fps 30" "--frame world" "--scale none" "--up y --fps 47.5 --frame world --scale none"; do
            bvh2pos $opts "$f" | pos2dir > "$BATS_TEST_TMPDIR/want.npy"
            bvh2pos --bones $opts "$f" > "$BATS_TEST_TMPDIR/got.npy"
            cmp "$BATS_TEST_TMPDIR/want.npy" "$BATS_TEST_TMPDIR/got.npy"
            bvh2pos $opts "$f" | pos2dir --local > "$BATS_TEST_TMPDIR/want.npy"
            bvh2pos --bones --local $opts "$f" > "$BATS_TEST_TMPDIR/gotl.npy"
            cmp "$BATS_TEST_TMPDIR/want.npy" "$BATS_TEST_TMPDIR/gotl.npy"
        done
    done
    run sh -c "head -c 128 '$BATS_TEST_TMPDIR/got.npy'"
    [[ "$output" == *", 45)"* ]]
    run sh -c "head -c 128 '$BATS_TEST_TMPDIR/gotl.npy'"
    [[ "$output" == *", 72)"* ]]
    # -o and standard input as for the positions.
    bvh2pos --bones -o "$BATS_TEST_TMPDIR/o.npy" < "$BATS_TEST_TMPDIR/h.bvh"
    bvh2pos "$BATS_TEST_TMPDIR/h.bvh" | pos2dir | cmp - "$BATS_TEST_TMPDIR/o.npy"
}

@test "bvh2pos: --bones with a bone of length 0 fails with pos2dir's message, and no output file" {
    # humanoid.bvh's Neck has OFFSET 0 0 0 on Spine1: the chest and the
    # neck are at one place.
    run --separate-stderr bvh2pos --bones -o "$BATS_TEST_TMPDIR/b.npy" "$B/humanoid.bvh"
    [ "$status" -eq 1 ] && [ -z "$output" ]
    [ "$stderr" = "bvh2pos: $B/humanoid.bvh: Frame 1: the bone chest-neck has length 0, so no direction (its two joints are at one place)." ]
    [ ! -e "$BATS_TEST_TMPDIR/b.npy" ]
    # The mapping is checked first, as without --bones.
    need_edge
    run bvh2pos --bones "$EDGE/pybvh-full_precision_frame_time.bvh"
    expect_error 1 "its joints are 'Hips', 'Head'; give the missing ones with --map FILE"
}

@test "bvh2pos: --bones --local: a bone of length 0 or a torso without a frame fails with pos2dir's message, and no output file" {
    run --separate-stderr bvh2pos --bones --local -o "$BATS_TEST_TMPDIR/b.npy" "$B/humanoid.bvh"
    [ "$status" -eq 1 ] && [ -z "$output" ]
    [ "$stderr" = "bvh2pos: $B/humanoid.bvh: Frame 1: the bone chest-neck has length 0, so no direction (its two joints are at one place)." ]
    # The Neck moved up from Spine1, the RightArm put straight above the
    # LeftArm (1.5 to the left of Spine1, 0.3 up): the shoulder line is
    # parallel to chest-neck.
    sed '/JOINT Neck/,/CHANNELS/s/OFFSET 0 0 0/OFFSET 0 0.5 0/; /JOINT RightArm/,/CHANNELS/s/OFFSET -1.5 0 0/OFFSET 1.5 0.3 0/' \
        "$B/humanoid.bvh" > "$BATS_TEST_TMPDIR/h.bvh"
    bvh2pos --bones -o "$BATS_TEST_TMPDIR/b.npy" "$BATS_TEST_TMPDIR/h.bvh"
    run --separate-stderr bvh2pos --bones --local -o "$BATS_TEST_TMPDIR/l.npy" "$BATS_TEST_TMPDIR/h.bvh"
    [ "$status" -eq 1 ] && [ -z "$output" ]
    [ "$stderr" = "bvh2pos: $BATS_TEST_TMPDIR/h.bvh: Frame 1: the line rshoulder-lshoulder is 0 degrees from the direction of chest-neck (at least 0.573 needed), so the chest has no frame." ]
    [ ! -e "$BATS_TEST_TMPDIR/l.npy" ]
}

@test "bvh2pos: --bones --local: the local columns are the same in the world and the body frame, in any units, turned" {
    need_cmu
    need_python
    "$PY" "$VARIANT" --turn 90 --scale 2.54 "$CMU/09_03.bvh.gz" "$BATS_TEST_TMPDIR/t.bvh"
    bvh2pos --bones --local "$CMU/09_03.bvh.gz" | mat2txt -p 17 | cut -d' ' -f46-72 | txt2mat > "$BATS_TEST_TMPDIR/a.npy"
    for opts in "--frame world --scale none" "--frame world --up y"; do
        bvh2pos --bones --local $opts "$BATS_TEST_TMPDIR/t.bvh" | mat2txt -p 17 | cut -d' ' -f46-72 | txt2mat > "$BATS_TEST_TMPDIR/b.npy"
        expect_npy_close "$BATS_TEST_TMPDIR/a.npy" "$BATS_TEST_TMPDIR/b.npy" 1e-9
    done
    # The global ones move with the heading in the world frame.
    bvh2pos --bones "$CMU/09_03.bvh.gz" > "$BATS_TEST_TMPDIR/g.npy"
    bvh2pos --bones --frame world "$BATS_TEST_TMPDIR/t.bvh" > "$BATS_TEST_TMPDIR/gw.npy"
    ! expect_npy_close "$BATS_TEST_TMPDIR/g.npy" "$BATS_TEST_TMPDIR/gw.npy" 0.1
}

@test "bvh2pos: a position channel on a non-root joint replaces its offset" {
    # small.bvh: Leg has OFFSET 1 -1 0 and position channels 7 8 9 in
    # frame 1; the ROOT's channels put Hips at (10 20 30), so Leg - Hips is
    # W_hips (7 8 9), of length |(7 8 9)| = sqrt(194) whatever the rotation.
    run sh -c "bvh2pos --joints all --frame world --scale none --up y '$B/small.bvh' | mat2txt | sed -n 1p"
    expect_status 0
    read -r hx hy hz cx cy cz lx ly lz <<< "$output"
    [ "$(awk -v a="$hx $hy $hz" 'BEGIN { split(a, v); printf "%g %g %g", v[1], v[2], v[3] }')" = "10 20 30" ]
    awk -v hx="$hx" -v hy="$hy" -v hz="$hz" -v lx="$lx" -v ly="$ly" -v lz="$lz" \
        'BEGIN { d = sqrt((lx-hx)^2 + (ly-hy)^2 + (lz-hz)^2); exit !(d - sqrt(194) < 1e-9 && sqrt(194) - d < 1e-9) }'
}

@test "bvh2pos: the canonical body of a small humanoid: hips at the origin, y up, x to the left, body size" {
    # humanoid.bvh: legs of 4 + 4, hips to head 3 + 0 + 1: body size 12;
    # frame 0 stands still at the origin, the ankles on the floor.
    run sh -c "bvh2pos '$B/humanoid.bvh' | mat2txt | sed -n 1p"
    expect_status 0
    want="0 9 0 0 12 0 0 12 0 0 13 0 1.5 12 0 4.5 12 0 7.5 12 0 -1.5 12 0 -4.5 12 0 -7.5 12 0 1 8 0 1 4 0 1 0 0 -1 8 0 -1 4 0 -1 0 0"
    got=$(printf '%s\n' "$output" | awk '{ for (i = 1; i <= NF; i++) printf "%s%g", (i > 1 ? " " : ""), $i * 12 }')
    [ "$got" = "$want" ]
    # --scale none: the same in file units; --frame world: where the file
    # puts it (frame 1 is moved to (1 9 2) and turned 90 degrees about y,
    # which the body frame removes).
    run sh -c "bvh2pos --scale none '$B/humanoid.bvh' | mat2txt -p 6 | sed -n 1p"
    [ "$output" = "$want" ]
    run sh -c "bvh2pos --frame world --scale none '$B/humanoid.bvh' | mat2txt -p 6 | sed -n 2p | cut -d' ' -f1-3,31-33"
    [ "$output" = "1 9 2 1 8 1" ]
    run rounded_matrix bvh2pos --scale none "$B/humanoid.bvh"
    [ "$(printf '%s\n' "$output" | sed -n 2p | cut -d' ' -f1-3,31-33)" = "0 9 0 1 8 0" ]
}

@test "bvh2pos: gzip input, standard input and '-' give the same bytes; -o writes a file" {
    bvh2pos "$B/humanoid.bvh" > "$BATS_TEST_TMPDIR/plain.npy"
    gzip -c "$B/humanoid.bvh" > "$BATS_TEST_TMPDIR/h.bvh.gz"
    bvh2pos "$BATS_TEST_TMPDIR/h.bvh.gz" > "$BATS_TEST_TMPDIR/gz.npy"
    cmp "$BATS_TEST_TMPDIR/plain.npy" "$BATS_TEST_TMPDIR/gz.npy"
    bvh2pos < "$B/humanoid.bvh" > "$BATS_TEST_TMPDIR/stdin.npy"
    cmp "$BATS_TEST_TMPDIR/plain.npy" "$BATS_TEST_TMPDIR/stdin.npy"
    bvh2pos - < "$BATS_TEST_TMPDIR/h.bvh.gz" > "$BATS_TEST_TMPDIR/dash.npy"
    cmp "$BATS_TEST_TMPDIR/plain.npy" "$BATS_TEST_TMPDIR/dash.npy"
    run bvh2pos -o "$BATS_TEST_TMPDIR/o.npy" "$B/humanoid.bvh"
    expect_status 0
    [ -z "$output" ]
    cmp "$BATS_TEST_TMPDIR/plain.npy" "$BATS_TEST_TMPDIR/o.npy"
    run bvh2pos --output="$BATS_TEST_TMPDIR/o2.npy" "$B/humanoid.bvh"
    cmp "$BATS_TEST_TMPDIR/plain.npy" "$BATS_TEST_TMPDIR/o2.npy"
    run sh -c "head -c 128 '$BATS_TEST_TMPDIR/plain.npy'"
    [[ "$output" == *"'shape': (3, 48)"* ]]
}

@test "bvh2pos: --fps resamples the positions linearly" {
    # humanoid.bvh is at 10 fps over 0.2 s: 20 fps gives 5 rows, the middle
    # ones halfway between the frames (in world coordinates).
    run sh -c "bvh2pos --fps 20 --frame world --scale none '$B/humanoid.bvh' | mat2txt -p 6 | cut -d' ' -f1-3"
    expect_status 0
    [ "$output" = "0 9 0
0.5 9 1
1 9 2
1.5 9.25 3
2 9.5 4" ]
    run sh -c "bvh2pos --fps=5 --frame world --scale none '$B/humanoid.bvh' | mat2txt -p 6 | cut -d' ' -f1-3"
    [ "$output" = "0 9 0
2 9.5 4" ]
}

@test "bvh2pos: --fps at a whole fraction of a rounded Frame Time keeps frames exactly" {
    need_cmu
    need_edge
    # CMU's .0083333 s is 120.0005 fps: --fps 30 keeps frames 0, 4, 8, ...
    bvh2pos -o "$BATS_TEST_TMPDIR/120.npy" "$CMU/09_03.bvh.gz"
    bvh2pos --fps 30 -o "$BATS_TEST_TMPDIR/30.npy" "$CMU/09_03.bvh.gz"
    [ "$(mat2txt "$BATS_TEST_TMPDIR/120.npy" | awk 'NR % 4 == 1' | md5sum)" = "$(mat2txt "$BATS_TEST_TMPDIR/30.npy" | md5sum)" ]
    # a 2-frame file at 0.033333 s keeps both frames at --fps 30, as they are
    f="$EDGE/bvhio-example.bvh"
    [ "$(bvh2pos --bones --fps 30 "$f" | od -An -tx1)" = "$(bvh2pos --bones "$f" | od -An -tx1)" ]
    run sh -c "bvh2pos --fps 30 '$f' | head -c 128"
    [[ "$output" == *"'shape': (2, 48)"* ]]
    # 0.0333 s (30.03 fps) is past the 0.1%: interpolated, one frame fewer
    sed 's/^Frame Time:.*/Frame Time: 0.0333/' "$f" > "$BATS_TEST_TMPDIR/f.bvh"
    run sh -c "bvh2pos --fps 30 '$BATS_TEST_TMPDIR/f.bvh' | head -c 128"
    [[ "$output" == *"'shape': (1, 48)"* ]]
}

@test "bvh2pos: Frames: 0 gives 0 rows" {
    run sh -c "bvh2pos --joints all --frame world --scale none '$B/frames0.bvh' | head -c 128"
    expect_status 0
    [[ "$output" == *"'shape': (0, 9)"* ]]
    awk '/^Frames:/ { print "Frames: 0"; print "Frame Time: 0.1"; exit } { print }' "$B/humanoid.bvh" > "$BATS_TEST_TMPDIR/h0.bvh"
    run sh -c "bvh2pos --fps 30 '$BATS_TEST_TMPDIR/h0.bvh' | head -c 128"
    [[ "$output" == *"'shape': (0, 48)"* ]]
    run sh -c "bvh2pos --bones '$BATS_TEST_TMPDIR/h0.bvh' | head -c 128"
    [[ "$output" == *"'shape': (0, 45)"* ]]
}

@test "bvh2pos: a skeleton without the canonical joints: one line listing them, its joints, and --map" {
    run bvh2pos -o "$BATS_TEST_TMPDIR/out.npy" "$B/small.bvh"
    expect_error 1 "bvh2pos: $B/small.bvh: No joint of the skeleton maps to the canonical hips, chest, neck, head, lshoulder, lelbow, lwrist, rshoulder, relbow, rwrist, lhip, lknee, lankle, rhip, rknee, rankle; its joints are 'Hips', 'Chest', 'Leg'; give the missing ones with --map FILE (lines CANONICAL<TAB>JOINT)."
    [ ! -e "$BATS_TEST_TMPDIR/out.npy" ]
    # --frame body or --scale body alone need the mapping too; every joint
    # in the world at the file's size does not.
    run bvh2pos --joints all "$B/small.bvh"
    expect_error 1 "No joint of the skeleton maps to the canonical"
    run bvh2pos --joints all --frame world "$B/small.bvh"
    expect_error 1 "No joint of the skeleton maps to the canonical"
    run bvh2pos --joints all --scale none "$B/small.bvh"
    expect_error 1 "No joint of the skeleton maps to the canonical"
    run sh -c "bvh2pos --joints all --frame world --scale none '$B/small.bvh' | head -c 128"
    [[ "$output" == *"'shape': (3, 9)"* ]]
}

@test "bvh2pos: --map completes an unmappable skeleton, and overrides the rules" {
    # small.bvh's three joints stand for all 16.
    printf 'hips\tHips\nchest\tChest\nneck\tChest\nhead\tChest\n' > "$BATS_TEST_TMPDIR/m"
    for c in lshoulder lelbow lwrist rshoulder relbow rwrist; do printf '%s\tChest\n' $c; done >> "$BATS_TEST_TMPDIR/m"
    for c in lhip lknee lankle rhip rknee rankle; do printf '%s\tLeg\n' $c; done >> "$BATS_TEST_TMPDIR/m"
    run bvh2pos --map "$BATS_TEST_TMPDIR/m" --scale none --frame world --up y -o "$BATS_TEST_TMPDIR/m.npy" "$B/small.bvh"
    expect_status 0
    # Columns of hips, chest and lankle equal --joints all's Hips, Chest, Leg.
    bvh2pos --joints all --scale none --frame world --up y "$B/small.bvh" | mat2txt > "$BATS_TEST_TMPDIR/all.txt"
    mat2txt "$BATS_TEST_TMPDIR/m.npy" | cut -d' ' -f1-6,37-39 > "$BATS_TEST_TMPDIR/m.txt"
    cmp "$BATS_TEST_TMPDIR/all.txt" "$BATS_TEST_TMPDIR/m.txt"
    # Only some entries: the rules derive the rest from them.  With lwrist
    # mapped to LeftForeArm, lelbow becomes LeftArm (skipping the twist
    # helper) and lshoulder the clavicle LeftShoulder.
    printf '# the wrist one joint up\nlwrist\tLeftForeArm\n' | gzip -c > "$BATS_TEST_TMPDIR/w.gz"
    bvh2pos --frame world "$B/humanoid.bvh" | mat2txt > "$BATS_TEST_TMPDIR/rules.txt"
    run sh -c "bvh2pos -m '$BATS_TEST_TMPDIR/w.gz' --frame world '$B/humanoid.bvh' | mat2txt"
    expect_status 0
    [ "$(printf '%s\n' "$output" | cut -d' ' -f19)" = "$(cut -d' ' -f16 "$BATS_TEST_TMPDIR/rules.txt")" ]
    [ "$(printf '%s\n' "$output" | cut -d' ' -f16)" = "$(cut -d' ' -f13 "$BATS_TEST_TMPDIR/rules.txt")" ]
    [ "$(printf '%s\n' "$output" | cut -d' ' -f1-12,22-48)" = "$(cut -d' ' -f1-12,22-48 "$BATS_TEST_TMPDIR/rules.txt")" ]
}

@test "bvh2pos: --map file errors name the map file and line" {
    M="$BATS_TEST_TMPDIR/map"
    printf 'lwrist LeftHand\n' > "$M"
    run bvh2pos -m "$M" "$B/humanoid.bvh"
    expect_error 1 "bvh2pos: $M:1: Expected 'CANONICAL<TAB>JOINT', found 'lwrist LeftHand' without a TAB."
    printf '# ok\n\nwrist\tLeftHand\n' > "$M"
    run bvh2pos -m "$M" "$B/humanoid.bvh"
    expect_error 1 "bvh2pos: $M:3: Unknown canonical joint 'wrist' (expected one of hips, chest, neck, head, lshoulder ... rankle)."
    printf 'lwrist\tLeftHand\r\nlwrist\tLeftHand\n' > "$M"
    run bvh2pos -m "$M" "$B/humanoid.bvh"
    expect_error 1 "bvh2pos: $M:2: The canonical joint 'lwrist' is given twice."
    printf 'lwrist\tlefthand\n' > "$M"
    run bvh2pos -m "$M" "$B/humanoid.bvh"
    expect_error 1 "bvh2pos: $M:1: The skeleton has no joint named 'lefthand' (for lwrist)."
    run bvh2pos -m "$BATS_TEST_TMPDIR/none" "$B/humanoid.bvh"
    expect_error 1 "bvh2pos: $BATS_TEST_TMPDIR/none:"
}

@test "bvh2pos: bad BVH input is an error with its line, and no output file" {
    run bvh2pos -o "$BATS_TEST_TMPDIR/out.npy" "$B/err-few.bvh"
    expect_error 1 "err-few.bvh:"
    [ ! -e "$BATS_TEST_TMPDIR/out.npy" ]
    run bvh2pos "$B/err-no-root.bvh"
    expect_error 1 "err-no-root.bvh:2: MOTION comes before any ROOT joint."
    run bvh2pos "$BATS_TEST_TMPDIR/missing.bvh"
    expect_error 1 "bvh2pos: $BATS_TEST_TMPDIR/missing.bvh:"
    run bvh2pos -o "$BATS_TEST_TMPDIR/no/such/dir/out.npy" "$B/humanoid.bvh"
    expect_error 1 "bvh2pos: $BATS_TEST_TMPDIR/no/such/dir/out.npy"
    run bvh2pos -o /dev/full "$B/humanoid.bvh"
    expect_status 1 "bvh2pos: /dev/full"
}

@test "bvh2pos: --fps with a Frame Time of 0, and a body size of 0, are errors" {
    sed 's/^Frame Time: 0.1/Frame Time: 0/' "$B/humanoid.bvh" > "$BATS_TEST_TMPDIR/t0.bvh"
    run bvh2pos --fps 30 "$BATS_TEST_TMPDIR/t0.bvh"
    expect_error 1 "t0.bvh:114: The Frame Time is 0, so --fps cannot resample the take (it must be above 0)."
    run bvh2pos "$BATS_TEST_TMPDIR/t0.bvh"
    expect_status 0
    sed 's/OFFSET .*/OFFSET 0 0 0/' "$B/humanoid.bvh" > "$BATS_TEST_TMPDIR/z.bvh"
    printf 'hips\tHips\nchest\tSpine1\nneck\tNeck\nhead\tHead\n' > "$BATS_TEST_TMPDIR/m"
    for c in lshoulder:LeftArm lelbow:LeftForeArm lwrist:LeftHand rshoulder:RightArm relbow:RightForeArm \
             rwrist:RightHand lhip:LeftUpLeg lknee:LeftLeg lankle:LeftFoot rhip:RightUpLeg rknee:RightLeg rankle:RightFoot; do
        printf '%s\t%s\n' "${c%%:*}" "${c#*:}"
    done >> "$BATS_TEST_TMPDIR/m"
    run bvh2pos -m "$BATS_TEST_TMPDIR/m" "$BATS_TEST_TMPDIR/z.bvh"
    expect_error 1 "The body size (legs plus spine, along the bones) of this skeleton is 0, so --scale body cannot divide by it."
    run bvh2pos -m "$BATS_TEST_TMPDIR/m" --scale none "$BATS_TEST_TMPDIR/z.bvh"
    expect_status 0
}

@test "bvh2pos: frame lines after Frames: are ignored with a warning" {
    { cat "$B/humanoid.bvh"; tail -n 1 "$B/humanoid.bvh"; } > "$BATS_TEST_TMPDIR/x1.bvh"
    run --separate-stderr bvh2pos -o "$BATS_TEST_TMPDIR/x1.npy" "$BATS_TEST_TMPDIR/x1.bvh"
    expect_status 0
    [ "$stderr" = "bvh2pos: $BATS_TEST_TMPDIR/x1.bvh:118: warning: Frames: says 3 but 1 more frame line follows; it is ignored." ]
    bvh2pos "$B/humanoid.bvh" | cmp - "$BATS_TEST_TMPDIR/x1.npy"
    { cat "$BATS_TEST_TMPDIR/x1.bvh"; tail -n 1 "$B/humanoid.bvh"; } > "$BATS_TEST_TMPDIR/x2.bvh"
    run --separate-stderr bvh2pos "$BATS_TEST_TMPDIR/x2.bvh"
    [[ "$stderr" == *"Frames: says 3 but 2 more frame lines follow (lines 118-119); they are ignored." ]]
}

@test "bvh2pos: the variant script's errors" {
    need_python
    run "$PY" "$VARIANT" --rename asf "$B/small.bvh"
    expect_error 1 "bvhvariant.py: the joint 'Chest' is not a CMU BVH joint, so --rename asf cannot rename it."
    run "$PY" "$VARIANT" --fps 7 "$B/humanoid.bvh"
    expect_error 1 "bvhvariant.py: cannot resample 10 frames per second to 7 by keeping every k-th frame."
    run "$PY" "$VARIANT" --rename klingon "$B/humanoid.bvh"
    expect_status 2
}

# ---- skeleton independence: the same CMU takes written by
# ---- tests/bvhvariant.py under other names, roots, units, headings and
# ---- rates give the same canonical body.

@test "bvh2pos: CMU joints renamed to each convention give byte-identical output" {
    need_cmu
    need_python
    bvh2pos -o "$BATS_TEST_TMPDIR/orig.npy" "$CMU/09_03.bvh.gz"
    for conv in asf daz mb mixamo bip; do
        bvh_variant bvh2pos "r-$conv" "--rename $conv" "$CMU/09_03.bvh.gz" ""
        cmp "$BATS_TEST_TMPDIR/orig.npy" "$BATS_TEST_TMPDIR/r-$conv.npy"
    done
    grep -q 'JOINT mixamorig:LeftForeArm' "$BATS_TEST_TMPDIR/r-mixamo.bvh"
    grep -q 'JOINT lwrist' "$BATS_TEST_TMPDIR/r-asf.bvh"
    grep -q 'JOINT UpperLeg_L' "$BATS_TEST_TMPDIR/r-mb.bvh"
    grep -q 'JOINT Bip01 L Forearm' "$BATS_TEST_TMPDIR/r-bip.bvh"
    grep -q 'JOINT lShin' "$BATS_TEST_TMPDIR/r-daz.bvh"
}

@test "bvh2pos: a static root above the hips with six channels on every joint, a z-up file: same output within 1e-9" {
    need_cmu
    need_python
    bvh2pos -o "$BATS_TEST_TMPDIR/orig.npy" "$CMU/09_03.bvh.gz"
    bvh_variant bvh2pos s "--static-root --six-channels --rename mb" "$CMU/09_03.bvh.gz" ""
    grep -q '^ROOT joint_Root' "$BATS_TEST_TMPDIR/s.bvh"
    grep -q 'CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation' "$BATS_TEST_TMPDIR/s.bvh"
    expect_npy_close "$BATS_TEST_TMPDIR/orig.npy" "$BATS_TEST_TMPDIR/s.npy" 1e-9
    # The static root turns and moves the world: only the body frame agrees.
    bvh2pos --frame world -o "$BATS_TEST_TMPDIR/orig-w.npy" "$CMU/09_03.bvh.gz"
    bvh2pos --frame world -o "$BATS_TEST_TMPDIR/sw.npy" "$BATS_TEST_TMPDIR/s.bvh"
    ! expect_npy_close "$BATS_TEST_TMPDIR/orig-w.npy" "$BATS_TEST_TMPDIR/sw.npy" 0.1
    # z up, detected or given; the world frame agrees too, turned to y up.
    bvh_variant bvh2pos z "--z-up" "$CMU/09_03.bvh.gz" ""
    expect_npy_close "$BATS_TEST_TMPDIR/orig.npy" "$BATS_TEST_TMPDIR/z.npy" 1e-9
    bvh2pos --frame world --up z -o "$BATS_TEST_TMPDIR/zw.npy" "$BATS_TEST_TMPDIR/z.bvh"
    expect_npy_close "$BATS_TEST_TMPDIR/orig-w.npy" "$BATS_TEST_TMPDIR/zw.npy" 1e-9
    bvh2pos --up y -o "$BATS_TEST_TMPDIR/zy.npy" "$BATS_TEST_TMPDIR/z.bvh"
    ! expect_npy_close "$BATS_TEST_TMPDIR/orig.npy" "$BATS_TEST_TMPDIR/zy.npy" 0.1
}

@test "bvh2pos: offsets and positions scaled by 2.54: same output within 1e-9, 2.54 times with --scale none" {
    need_cmu
    need_python
    bvh2pos -o "$BATS_TEST_TMPDIR/orig.npy" "$CMU/09_03.bvh.gz"
    bvh_variant bvh2pos k "--scale 2.54 --rename daz" "$CMU/09_03.bvh.gz" ""
    expect_npy_close "$BATS_TEST_TMPDIR/orig.npy" "$BATS_TEST_TMPDIR/k.npy" 1e-9
    bvh2pos --scale none "$CMU/09_03.bvh.gz" | mat2txt | awk '{ for (i = 1; i <= NF; i++) printf "%s%.17g", (i > 1 ? " " : ""), $i * 2.54; print "" }' | txt2mat > "$BATS_TEST_TMPDIR/o254.npy"
    bvh2pos --scale none -o "$BATS_TEST_TMPDIR/kn.npy" "$BATS_TEST_TMPDIR/k.bvh"
    expect_npy_close "$BATS_TEST_TMPDIR/o254.npy" "$BATS_TEST_TMPDIR/kn.npy" 1e-9
}

@test "bvh2pos: the take turned 90 degrees about the vertical: same body frame within 1e-9, turned world" {
    need_cmu
    need_python
    bvh2pos -o "$BATS_TEST_TMPDIR/orig.npy" "$CMU/09_03.bvh.gz"
    bvh_variant bvh2pos t "--turn 90 --rename asf" "$CMU/09_03.bvh.gz" ""
    expect_npy_close "$BATS_TEST_TMPDIR/orig.npy" "$BATS_TEST_TMPDIR/t.npy" 1e-9
    # In the world, a turn of 90 degrees about y takes (x, y, z) to (z, y, -x).
    bvh2pos --frame world "$CMU/09_03.bvh.gz" | mat2txt | awk '{ for (i = 1; i <= NF; i += 3) printf "%s%s %s %.17g", (i > 1 ? " " : ""), $(i + 2), $(i + 1), -$i; print "" }' | txt2mat > "$BATS_TEST_TMPDIR/turned.npy"
    bvh2pos --frame world -o "$BATS_TEST_TMPDIR/tw.npy" "$BATS_TEST_TMPDIR/t.bvh"
    expect_npy_close "$BATS_TEST_TMPDIR/turned.npy" "$BATS_TEST_TMPDIR/tw.npy" 1e-9
    ! expect_npy_close "$BATS_TEST_TMPDIR/turned.npy" "$BATS_TEST_TMPDIR/orig.npy" 0.1
}

@test "bvh2pos: the take resampled from 120 to 30 fps: same --fps 30 output within 1e-3 of the body size" {
    need_cmu
    need_python
    bvh2pos --fps 30 -o "$BATS_TEST_TMPDIR/orig.npy" "$CMU/09_03.bvh.gz"
    # The file's Frame Time (0.008333) is not exactly 1/120 s, so the two
    # differ by up to a fraction of a 120-fps frame, and may by a row at
    # the end.
    bvh_variant bvh2pos f "--fps 30 --rename bip" "$CMU/09_03.bvh.gz" ""
    grep -q '^Frames: 33$' "$BATS_TEST_TMPDIR/f.bvh"
    expect_npy_close "$BATS_TEST_TMPDIR/orig.npy" "$BATS_TEST_TMPDIR/f.npy" 1e-3 1
    bvh2pos --fps 30 -o "$BATS_TEST_TMPDIR/f30.npy" "$BATS_TEST_TMPDIR/f.bvh"
    expect_npy_close "$BATS_TEST_TMPDIR/orig.npy" "$BATS_TEST_TMPDIR/f30.npy" 1e-3 1
    # Without --fps the original keeps its 120 fps: 4 times the rows.
    bvh2pos -o "$BATS_TEST_TMPDIR/o120.npy" "$CMU/09_03.bvh.gz"
    ! expect_npy_close "$BATS_TEST_TMPDIR/o120.npy" "$BATS_TEST_TMPDIR/f.npy" 1e9 1
}

@test "bvh2pos: every CMU take maps, and every mappable bvh-edge file" {
    need_cmu
    need_edge
    not_under_valgrind
    for f in "$CMU"/*.bvh.gz; do
        bvh2pos "$f" > /dev/null
    done
    for f in bvhio-example bvhpython-mixamo bvhpython-mocapbank_crlf pybvh-fingers_crlf \
             pybvh-mixed_orders pybvh-yxz_crlf; do
        run sh -c "bvh2pos '$EDGE/$f.bvh' | head -c 128"
        expect_status 0 "48)"
    done
    # Two files are too small to be a body: Hips and Head; Hips, Spine,
    # Head and LeftLeg.
    run bvh2pos "$EDGE/pybvh-full_precision_frame_time.bvh"
    expect_error 1 "its joints are 'Hips', 'Head'; give the missing ones with --map FILE"
    run bvh2pos "$EDGE/pybvh-rotation_first_root.bvh"
    expect_error 1 "its joints are 'Hips', 'Spine', 'Head', 'LeftLeg'; give"
}

@test "bvh2pos: the structure finds mocapbank's shoulder and CMU's (whose LeftShoulder is a clavicle)" {
    need_cmu
    need_edge
    # mocapbank: LeftCollar - LeftShoulder - LeftElbow; CMU: LeftShoulder -
    # LeftArm - LeftForeArm.  With --map naming the expected joints, the
    # output is the same as the rules'.
    printf 'lshoulder\tLeftShoulder\nlelbow\tLeftElbow\nrshoulder\tRightShoulder\n' > "$BATS_TEST_TMPDIR/mb"
    bvh2pos "$EDGE/bvhpython-mocapbank_crlf.bvh" > "$BATS_TEST_TMPDIR/a.npy"
    bvh2pos -m "$BATS_TEST_TMPDIR/mb" "$EDGE/bvhpython-mocapbank_crlf.bvh" | cmp - "$BATS_TEST_TMPDIR/a.npy"
    printf 'lshoulder\tLeftArm\nlelbow\tLeftForeArm\nrshoulder\tRightArm\nneck\tNeck1\nchest\tSpine1\n' > "$BATS_TEST_TMPDIR/cmu"
    bvh2pos "$CMU/02_01.bvh.gz" > "$BATS_TEST_TMPDIR/c.npy"
    bvh2pos -m "$BATS_TEST_TMPDIR/cmu" "$CMU/02_01.bvh.gz" | cmp - "$BATS_TEST_TMPDIR/c.npy"
    # ... and mapping CMU's clavicle as the shoulder does change it.
    printf 'lshoulder\tLeftShoulder\n' > "$BATS_TEST_TMPDIR/clav"
    ! bvh2pos -m "$BATS_TEST_TMPDIR/clav" "$CMU/02_01.bvh.gz" | cmp -s - "$BATS_TEST_TMPDIR/c.npy"
}

@test "bvh2pos: a walk faces +z in the body frame: the hips move forward" {
    need_cmu
    # The world hips' steps against the body's forward axis z = x cross y,
    # x the horizontal rhip -> lhip direction (columns 31-33 and 40-42).
    bvh2pos --frame world --scale none "$CMU/02_01.bvh.gz" | mat2txt | awk '
        NR > 1 { lx = $31 - $40; lz = $33 - $42; n = sqrt(lx * lx + lz * lz)
                 fx = -lz / n; fz = lx / n
                 s += ($1 - px) * fx + ($3 - pz) * fz; t += sqrt(($1 - px)^2 + ($3 - pz)^2) }
        { px = $1; pz = $3 }
        END { exit !(s / t > 0.9) }'
}
