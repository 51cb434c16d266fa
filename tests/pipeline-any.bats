#!/usr/bin/env bats
# scripts/pipeline-any: the index vector of one motion for a library of
# mixed skeletons (bvh2pos --bones --local | matstat).
load common

PA="$MOCAPIDX_SRCDIR/scripts/pipeline-any"
B="$MOCAPIDX_BUILDDIR"

setup() { T=$(mktemp -d); }
teardown() { rm -rf "$T"; }

@test "pipeline-any: -h prints the header comment, -I the idxbuild options" {
    run sh "$PA" -h
    expect_status 0 "Usage: pipeline-any [-B BINDIR] [-m MAPFILE] [-b [-R]] FILE.bvh[.gz] > NAME.vec"
    [[ "$output" == *"bvh2pos --bones --local --fps 30 FILE"* && "$output" == *"| matstat --rows=dirhist"* && "$output" != *"set -eu"* ]]
    run sh "$PA" -I
    expect_status 0
    [ "$output" = "-s zcos" ]
}

@test "pipeline-any: usage errors exit 2 with the usage line" {
    run sh "$PA"
    expect_status 2 "Usage: pipeline-any [-B BINDIR] [-m MAPFILE] [-b [-R]] FILE.bvh[.gz], or pipeline-any [-b [-R]] -I"
    [[ "$output" == *"Try 'pipeline-any --help' for more information."* ]]
    run sh "$PA" a.bvh b.bvh
    expect_status 2 "Usage: "
    run sh "$PA" -I a.bvh
    expect_status 2 "Usage: "
    run sh "$PA" -Z a.bvh
    expect_status 2 "Usage: "
    run sh "$PA" -m
    expect_status 2 "Usage: "
}

@test "pipeline-any: a CMU take gives 1 x 1536 (24 directions' histograms over 64 points, at 30 fps), the same with -B and from PATH" {
    need_cmu
    sh "$PA" -B "$B" "$CMU/09_01.bvh.gz" > "$T/a.vec"
    sh "$PA" "$CMU/09_01.bvh.gz" > "$T/b.vec"
    cmp "$T/a.vec" "$T/b.vec"
    run sh -c "mat2txt '$T/a.vec' | awk '{ print NF }'"
    [ "$output" = "1536" ]
    # The stages by hand give the same bytes.
    bvh2pos --fps 30 "$CMU/09_01.bvh.gz" | pos2dir --local |
            matstat --rows=dirhist --bins 64 --kappa 25 > "$T/c.vec"
    cmp "$T/a.vec" "$T/c.vec"
}

@test "pipeline-any: -B with a directory that lacks the programs fails, nothing on stdout" {
    need_cmu
    run -127 --separate-stderr sh "$PA" -B "$T" "$CMU/09_01.bvh.gz"
    [ -z "$output" ]
    [[ "$stderr" == *"$T/bvh2pos"* ]]
}

@test "pipeline-any: -m passes a joint map to bvh2pos" {
    need_cmu
    printf 'lshoulder\tLeftArm\nlelbow\tLeftForeArm\nlwrist\tLeftFingerBase\n' > "$T/map.tsv"
    sh "$PA" "$CMU/09_01.bvh.gz" > "$T/a.vec"
    sh "$PA" -m "$T/map.tsv" "$CMU/09_01.bvh.gz" > "$T/b.vec"
    bvh2pos --fps 30 --map "$T/map.tsv" "$CMU/09_01.bvh.gz" | pos2dir --local |
            matstat --rows=dirhist > "$T/c.vec"
    ! cmp -s "$T/a.vec" "$T/b.vec"
    cmp "$T/b.vec" "$T/c.vec"
    printf 'elbow\tLeftArm\n' > "$T/bad.tsv"
    run --separate-stderr sh "$PA" -m "$T/bad.tsv" "$CMU/09_01.bvh.gz"
    [ "$status" -eq 1 ] && [ -z "$output" ]
    [[ "$stderr" == "bvh2pos: $T/bad.tsv:1: "* ]]
}

@test "pipeline-any: a missing file or an unmappable skeleton fails with bvh2pos's message, nothing on stdout" {
    run --separate-stderr sh "$PA" "$T/none.bvh"
    [ "$status" -eq 1 ] && [ -z "$output" ]
    [[ "$stderr" == "bvh2pos: $T/none.bvh: "* ]]
    need_edge
    run --separate-stderr sh "$PA" "$EDGE/pybvh-rotation_first_root.bvh"
    [ "$status" -eq 1 ] && [ -z "$output" ]
    [[ "$stderr" == *"--map"* ]]
}

@test "pipeline-any: a torso without a frame fails with bvh2pos's message, nothing on stdout" {
    sed '/JOINT Neck/,/CHANNELS/s/OFFSET 0 0 0/OFFSET 0 0.5 0/; /JOINT RightArm/,/CHANNELS/s/OFFSET -1.5 0 0/OFFSET 1.5 0.3 0/' \
        "$DATA/bvh/humanoid.bvh" > "$T/h.bvh"
    run --separate-stderr sh "$PA" "$T/h.bvh"
    [ "$status" -eq 1 ] && [ -z "$output" ]
    [ "$stderr" = "bvh2pos: $T/h.bvh: Frame 1: the line rshoulder-lshoulder is 0 degrees from the direction of chest-neck (at least 0.573 needed), so the chest has no frame." ]
}

@test "pipeline-any: one index of CMU takes, their renamed, rescaled, re-rooted, turned, 30 fps copies and other exporters' files" {
    need_cmu
    need_python
    for f in 02_01 07_01 09_01 09_02; do
        sh "$PA" "$CMU/$f.bvh.gz" > "$T/cmu-$f.vec"
    done
    "$PY" "$MOCAPIDX_SRCDIR/tests/bvhvariant.py" --rename daz --scale 2.54 --static-root "$CMU/02_02.bvh.gz" "$T/daz.bvh"
    "$PY" "$MOCAPIDX_SRCDIR/tests/bvhvariant.py" --rename mixamo --turn 90 --fps 30 "$CMU/09_03.bvh.gz" "$T/mixamo.bvh"
    sh "$PA" "$T/daz.bvh" > "$T/daz-02_02.vec"
    sh "$PA" "$T/mixamo.bvh" > "$T/mixamo-09_03.vec"
    set -- -l walk "$T/cmu-02_01.vec" "$T/cmu-07_01.vec" "$T/daz-02_02.vec" -l run "$T/cmu-09_01.vec" "$T/cmu-09_02.vec" "$T/mixamo-09_03.vec"
    if [ -d "$EDGE" ]; then
        for e in bvhpython-mixamo bvhpython-mocapbank_crlf pybvh-fingers_crlf; do
            sh "$PA" "$EDGE/$e.bvh" > "$T/$e.vec"
            set -- "$@" -l other "$T/$e.vec"
        done
    fi
    idxbuild $(sh "$PA" -I) -o "$T/db.idx" "$@"
    # The daz walk's best match among the others is a CMU walk, the mixamo
    # run's a CMU run.
    run sh -c "idxquery -k 2 '$T/db.idx' '$T/daz-02_02.vec' | cut -f3,4"
    expect_status 0
    [ "${lines[0]}" = "daz-02_02	walk" ]
    [[ "${lines[1]}" == cmu-*"	walk" ]]
    run sh -c "idxquery -k 2 '$T/db.idx' '$T/mixamo-09_03.vec' | cut -f3,4"
    [ "${lines[0]}" = "mixamo-09_03	run" ]
    [[ "${lines[1]}" == cmu-*"	run" ]]
}
