#!/usr/bin/env bats
# makefile-scale.bats - examples/Makefile at a library's size:
# 20,000 motions, more names than one command line or one awk string can
# hold.  The motions are 20,000 links (take_1.bvh ... take_20000.bvh) to
# three tiny BVH takes; labels.tsv labels take_I cK, K = I % 7.  The vectors
# of all but the first $REAL motions are links to the vectors the Makefile
# made of the three takes, so make finds them up to date and runs the
# default pipeline for $REAL motions under -j2: what the test exercises is
# the Makefile's route at 20,000 (the targets, the name list, the labelled
# list, idxbuild), not 20,000 runs of a pipeline, which cost a few
# processes each and are the same at any size (tests/examples.bats).
load common

N=20000
REAL=60

# tiny_takes: three tiny BVH takes.
. "$BATS_TEST_DIRNAME/tiny-takes.sh"

# examples/Makefile on the library $1 into OUT=$W/out; more arguments are
# make's.
scale_make() {
    local lib=$1
    shift
    # Not the jobserver of a make check -j2 around us: its "-j2 forced in
    # submake" warning would be one more line of output.
    env -u MAKEFLAGS -u MFLAGS -u MAKELEVEL make -f "$MOCAPIDX_SRCDIR/examples/Makefile" BIN="$MOCAPIDX_BUILDDIR/" \
        MOTIONS="$lib" OUT="$BATS_FILE_TMPDIR/out" "$@"
}

# The library ($W/lib), the vectors of the three takes made by the
# Makefile, links to them for all but the first $REAL motions, then the
# index of the 20,000 with make -j2.  Nothing under valgrind, without a
# python3 or from a path with a space (setup skips the tests then: bats 1.8
# cannot skip in setup_file).
setup_file() {
    if path_has_space; then return 0; fi
    [ -z "${MOCAPIDX_VALGRIND:-}" ] && PY=$(find_python) || return 0
    local w=$BATS_FILE_TMPDIR
    mkdir -p "$w/takes" "$w/lib"
    tiny_takes "$w/takes"
    printf 'a.bvh\ta\nb.bvh\tb\nc.bvh\tc\n' > "$w/takes/labels.tsv"
    scale_make "$w/takes" -s all
    # take_I links to take a, b or c by I % 3; labels.tsv has comments, a
    # blank line, and a label for take_20001, which is not in the library.
    "$PY" - "$w" "$N" "$REAL" <<'EOF'
import os, sys
w, n, real = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
with open(w + '/lib/labels.tsv', 'w') as labels:
    labels.write('# %d links to three takes\n\n' % n)
    for i in range(1, n + 2):
        take = 'abc'[i % 3]
        if i <= n:
            os.symlink('../takes/%s.bvh' % take, '%s/lib/take_%d.bvh' % (w, i))
            if i > real:
                os.symlink('%s.vec' % take, '%s/out/vec/take_%d.vec' % (w, i))
        labels.write('take_%d.bvh\t%s\n' % (i, 'added' if i > n else 'c%d' % (i % 7)))
    labels.write('# end\n')
EOF
    scale_make "$w/lib" -s -j2 all
}

setup() {
    not_under_valgrind
    need_path_without_space examples/Makefile
    need_python
    T=$BATS_TEST_TMPDIR
    W=$BATS_FILE_TMPDIR
}

# The entries of $W/out/motions.idx, "NAME<TAB>LABEL".
entries() {
    idxbuild --list "$W/out/motions.idx" | cut -f1,2
}

@test "makefile-scale: make -j2 indexes 20,000 motions, each with its label, in name order" {
    entries > "$T/got"
    [ "$(wc -l < "$T/got")" -eq "$N" ]
    awk -F'\t' -v n="$N" '!/^#/ && NF { sub(/\.bvh$/, "", $1); if (substr($1, 6) + 0 <= n) print $1 "\t" $2 }' \
        "$W/lib/labels.tsv" | LC_ALL=C sort > "$T/want"
    diff "$T/want" "$T/got"
    # The vectors the pipeline made under -j2 are those of their takes.
    local i takes=abc
    for i in 1 2 3 "$REAL"; do
        [ ! -L "$W/out/vec/take_$i.vec" ]
        cmp "$W/out/vec/take_$i.vec" "$W/out/vec/${takes:i % 3:1}.vec"
    done
    run idxbuild --info "$W/out/motions.idx"
    expect_status 0 $'sim\tzcos'
}

@test "makefile-scale: an unchanged rerun of the 20,000 does nothing" {
    touch "$T/mark"
    run scale_make "$W/lib" -q all
    expect_status 0
    run scale_make "$W/lib" --no-print-directory -j2 all
    expect_status 0 "Nothing to be done for 'all'."
    [ "${#lines[@]}" -eq 1 ]
    [ -z "$(find "$W/out" -newer "$T/mark")" ]
}

@test "makefile-scale: a label missing for one motion of 20,000 is an error naming labels.tsv and the motion" {
    # The same 20,000 motions (links to the library's), one label line less.
    cp -rs "$W/lib/." "$T/lib"
    rm "$T/lib/labels.tsv"
    grep -v '^take_12345\.bvh' "$W/lib/labels.tsv" > "$T/lib/labels.tsv"
    touch "$T/mark"
    run scale_make "$T/lib" -s -j2 all
    expect_status 2 "examples: $T/lib/labels.tsv: no label for take_12345"
    [ "$(printf '%s\n' "$output" | grep -c 'no label')" -eq 1 ]
    # The index and the lists are as they were; no temporary file is left.
    [ -z "$(find "$W/out" -newer "$T/mark" ! -type d)" ]
    [ -s "$W/out/list.tsv" ] && [ -s "$W/out/motions.idx" ]
    [ ! -e "$W/out/list.tsv.tmp" ]
}

@test "makefile-scale: a motion added to the 20,000 or removed remakes the list and the index" {
    cp "$W/out/motions.idx" "$T/before.idx"
    # take_20001 has had its label line all along: only the name list changed.
    ln -s ../takes/c.bvh "$W/lib/take_20001.bvh"
    run scale_make "$W/lib" -s -j2 all
    expect_status 0 "labels: $W/lib/labels.tsv -> $W/out/list.tsv"
    [ "$(entries | wc -l)" -eq $((N + 1)) ]
    [ "$(entries | grep -c $'^take_20001\tadded$')" -eq 1 ]
    rm "$W/lib/take_20001.bvh"
    run scale_make "$W/lib" -s -j2 all
    expect_status 0
    cmp "$T/before.idx" "$W/out/motions.idx"
    run scale_make "$W/lib" -q all
    expect_status 0
}
