#!/usr/bin/env bats
# Long takes: idxbuild -W (entries NAME@START-END, --list, --info),
# idxquery --suppress, scripts/windows end to end, and the scoring of
# make eval-windows.
load common

T="$BATS_TEST_TMPDIR"

# A window file $1: the text blocks of $2 (blank-line separated) as a
# stream of vectors, then the spans of $3 ("START END" lines).
winfile() {
    { printf -- "$2" | txt2mat -s; printf -- "$3" | txt2mat; } > "$1"
}

# Take a: four windows of 1 x 2 vectors; take b: two.
setup() {
    winfile "$T/a.vec" '1 0\n\n0.9 0.1\n\n0 1\n\n1 0.05\n' '0 4\n2 6\n4 8\n6 10\n'
    winfile "$T/b.vec" '0.99 0.02\n\n0.98 0.03\n' '100 220\n200 320\n'
    printf '0.6 0.6\n' | txt2mat -o "$T/p.vec"
    printf '1 0\n' | txt2mat -o "$T/q.npy"
}

@test "idxbuild -W: window i of NAME.vec is the entry NAME@START-END, with the file's label" {
    run idxbuild -W -o "$T/w.idx" -l takes "$T/a.vec" "$T/b.vec"
    expect_status 0
    run idxbuild --list "$T/w.idx"
    [ "$output" = $'a@0-4\ttakes\t-\na@2-6\ttakes\t-\na@4-8\ttakes\t-\na@6-10\ttakes\t-\nb@100-220\ttakes\t-\nb@200-320\ttakes\t-' ]
}

@test "idxbuild --info counts the window entries and their takes (when there are any)" {
    idxbuild --windows -o "$T/w.idx" "$T/a.vec" "$T/b.vec"
    idxbuild -o "$T/all.idx" "$T/w.idx" "$T/p.vec"
    run idxbuild --info "$T/all.idx"
    expect_status 0
    [[ "$output" == *$'entries\t7\n'* && "$output" == *$'\nwindows\t6\ntakes\t2' ]]
    idxbuild -o "$T/p.idx" "$T/p.vec"
    run idxbuild --info "$T/p.idx"
    [[ "$output" != *windows* && "$output" != *takes* ]]
}

@test "idxbuild -W: bad window files are errors naming the file, and write no index" {
    printf '1 0\n' | txt2mat -o "$T/one.vec"
    run idxbuild -W -o "$T/w.idx" "$T/one.vec"
    expect_error 1 "idxbuild: $T/one.vec: The file holds 1 array; a window file is N window vectors followed by their N x 2 spans."
    winfile "$T/shape.vec" '1 0\n\n1 0\n0 1\n' '0 4\n2 6\n'
    run idxbuild -W -o "$T/w.idx" "$T/shape.vec"
    expect_error 1 "idxbuild: $T/shape.vec: Window vector 2 is 2 x 2, the first is 1 x 2; the windows of a file have one shape."
    winfile "$T/count.vec" '1 0\n\n0 1\n' '0 4\n'
    run idxbuild -W -o "$T/w.idx" "$T/count.vec"
    expect_error 1 "idxbuild: $T/count.vec: The last array is 1 x 2; after 2 window vectors it must be their 2 x 2 spans."
    winfile "$T/frac.vec" '1 0\n\n0 1\n' '0 4\n2.5 6\n'
    run idxbuild -W -o "$T/w.idx" "$T/frac.vec"
    expect_error 1 "idxbuild: $T/frac.vec: Span 2 is [2.5, 6); a span is two whole frame numbers, 0 <= START < END <= 2^53."
    winfile "$T/back.vec" '1 0\n' '6 6\n'
    run idxbuild -W -o "$T/w.idx" "$T/back.vec"
    expect_error 1 "idxbuild: $T/back.vec: Span 1 is [6, 6)"
    winfile "$T/neg.vec" '1 0\n' '-1 6\n'
    run idxbuild -W -o "$T/w.idx" "$T/neg.vec"
    expect_error 1 "idxbuild: $T/neg.vec: Span 1 is [-1, 6)"
    [ ! -e "$T/w.idx" ]
    run idxbuild -W -o "$T/w.idx" "$T/a.vec" "$T/a.vec"
    expect_error 1 "a@0-4"
    run idxbuild -W --list "$T/a.vec"
    expect_status 2 "--list takes one INDEX and no other option."
}

@test "idxbuild -W --blocks: each block's windows in turn, then the spans; window i packs its blocks" {
    # Three windows of two blocks: 1 x 2 rows, then 1 x 3 rows.
    { printf '1 0\n\n0 1\n\n1 1\n' | txt2mat -s; printf '1 0 0\n\n0 1 0\n\n0 0 1\n' | txt2mat -s
      printf '0 4\n2 6\n4 8\n' | txt2mat; } > "$T/bw.vec"
    run idxbuild -W -b 1,1 -o "$T/bw.idx" -l take "$T/bw.vec"
    expect_status 0
    run idxbuild --info "$T/bw.idx"
    [[ "$output" == *$'\nblocks\t1x2:1,1x3:1\n'* && "$output" == *$'\nwindows\t3\ntakes\t1' ]]
    run idxbuild --list "$T/bw.idx"
    [ "$output" = $'bw@0-4\ttake\t-\nbw@2-6\ttake\t-\nbw@4-8\ttake\t-' ]
    # The same entries from whole-motion vector files of the same blocks.
    for i in 1 2 3; do
        { mat2txt "$T/bw.vec" | awk -v i=$i 'NF == 0 { n++; next } n == i - 1 { print }' | txt2mat
          mat2txt "$T/bw.vec" | awk -v i=$i 'NF == 0 { n++; next } n == i + 2 { print }' | txt2mat
        } > "$T/w$i.vec"
    done
    idxbuild -b 1,1 -o "$T/bm.idx" "$T/w1.vec" "$T/w2.vec" "$T/w3.vec"
    { printf '0 1\n' | txt2mat; printf '0 1 0\n' | txt2mat; } > "$T/q.vec"
    a=$(idxquery -k 3 "$T/bw.idx" "$T/q.vec" | cut -f3,5)
    b=$(idxquery -k 3 "$T/bm.idx" "$T/q.vec" | cut -f3,5 | sed 's/^w1/bw@0-4/; s/^w2/bw@2-6/; s/^w3/bw@4-8/')
    [ "$a" = "$b" ] && [ "${a%%$'\t'*}" = "bw@2-6" ]
}

@test "idxbuild -W --blocks: files of the wrong count or shapes are errors naming the file" {
    printf '0 4\n' | txt2mat > "$T/span.npy"
    printf '1 0\n' | txt2mat > "$T/a.npy"
    printf '1 0 0\n' | txt2mat > "$T/b.npy"
    printf '1 0 0 0\n' | txt2mat > "$T/c.npy"
    cat "$T/a.npy" "$T/span.npy" > "$T/short.vec"
    run idxbuild -W -b 1,1 -o "$T/w.idx" "$T/short.vec"
    expect_error 1 "idxbuild: $T/short.vec: The file holds 2 arrays; a window file of 2 blocks is N window vectors of each block, then their N x 2 spans."
    cat "$T/a.npy" "$T/a.npy" "$T/b.npy" "$T/span.npy" > "$T/odd.vec"
    run idxbuild -W -b 1,1 -o "$T/w.idx" "$T/odd.vec"
    expect_error 1 "idxbuild: $T/odd.vec: The file holds 3 window arrays before its spans, not a multiple of 2: with 2 blocks every window has one array in each block."
    printf '0 4\n2 6\n' | txt2mat > "$T/spans2.npy"
    cat "$T/a.npy" "$T/a.npy" "$T/b.npy" "$T/c.npy" "$T/spans2.npy" > "$T/shape.vec"
    run idxbuild -W -b 1,1 -o "$T/w.idx" "$T/shape.vec"
    expect_error 1 "idxbuild: $T/shape.vec: Window vector 2 of block 2 (array 4) is 1 x 4, the block's first is 1 x 3; the windows of a block have one shape."
    cat "$T/a.npy" "$T/b.npy" "$T/span.npy" > "$T/one.vec"
    cat "$T/a.npy" "$T/c.npy" "$T/span.npy" > "$T/other.vec"
    run idxbuild -W -b 1,1 -o "$T/w.idx" "$T/one.vec" "$T/other.vec"
    expect_error 1 "idxbuild: $T/other.vec: Window 1: Block 2 is 1 x 4, but the entries' blocks are 1x2,1x3; an index holds one layout: its vectors must come from the same pipeline."
    cat "$T/a.npy" "$T/b.npy" "$T/spans2.npy" > "$T/count.vec"
    run idxbuild -W -b 1,1 -o "$T/w.idx" "$T/count.vec"
    expect_error 1 "idxbuild: $T/count.vec: The last array is 2 x 2; after 1 window vectors it must be their 1 x 2 spans."
    [ ! -e "$T/w.idx" ]
}

@test "idxquery --suppress keeps the best window of each run of overlapping windows of a take" {
    idxbuild -W -o "$T/w.idx" "$T/a.vec" "$T/b.vec"
    idxbuild -o "$T/all.idx" "$T/w.idx" "$T/p.vec"
    run sh -c "idxquery -k 10 '$T/all.idx' '$T/q.npy' | cut -f2,3"
    [ "$output" = $'1\ta@0-4\n2\tb@100-220\n3\tb@200-320\n4\ta@6-10\n5\ta@2-6\n6\tp\n7\ta@4-8' ]
    run sh -c "idxquery --suppress -k 10 '$T/all.idx' '$T/q.npy' | cut -f2,3"
    expect_status 0
    [ "$output" = $'1\ta@0-4\n2\tb@100-220\n3\ta@6-10\n4\tp' ]
    # -k counts the windows kept; the TSV is unchanged otherwise.
    run sh -c "idxquery --suppress -k 3 -H '$T/all.idx' '$T/q.npy'"
    [ "${lines[0]}" = $'query\trank\tname\tlabel\tcos\tangle_deg' ]
    [ "${#lines[@]}" -eq 4 ] && [[ "${lines[3]}" == $'q\t3\ta@6-10\t-\t0.99'* ]]
    # With an epsilon limit: the matches first, then the suppression.
    run sh -c "idxquery --suppress -e 0.01 '$T/all.idx' '$T/q.npy' | cut -f3"
    [ "$output" = $'a@0-4\nb@100-220\na@6-10' ]
}

@test "idxquery --suppress on an index without window entries changes nothing" {
    idxbuild -o "$T/p.idx" "$T/p.vec" "$T/q.npy"
    a=$(idxquery -k 5 "$T/p.idx" "$T/q.npy")
    b=$(idxquery --suppress -k 5 "$T/p.idx" "$T/q.npy")
    [ "$a" = "$b" ]
}

@test "scripts/windows: -I, -h and usage errors" {
    run "$MOCAPIDX_SRCDIR/scripts/windows" -I
    expect_status 0
    [ "$output" = "-s zcos --windows" ]
    run "$MOCAPIDX_SRCDIR/scripts/windows" -h
    expect_status 0 "Usage: windows [-B BINDIR]"
    run "$MOCAPIDX_SRCDIR/scripts/windows"
    expect_status 2 "Usage:"
    run "$MOCAPIDX_SRCDIR/scripts/windows" -x a.bvh
    expect_status 2 "Usage:"
    printf 'HIERARCHY\n' > "$T/bad.bvh"
    run "$MOCAPIDX_SRCDIR/scripts/windows" "$T/bad.bvh"
    expect_status 1 "no 'Frame Time:' line with a number."
    # A Frames: line is not taken for the missing Frame Time:.
    printf 'HIERARCHY\nMOTION\nFrames: 10\n' > "$T/noft.bvh"
    run "$MOCAPIDX_SRCDIR/scripts/windows" "$T/noft.bvh"
    expect_status 1 "$T/noft.bvh: no 'Frame Time:' line with a number."
    # Five frames make 2 rows at stride 4 (a window: frames 0 and 4), four
    # make 1 (none); at stride 2 four make frames 0 and 2, the span [0, 3).
    for n in 4 5; do
        zcat "$MOCAPIDX_SRCDIR/examples/motions/02_01.bvh.gz" |
            awk -v n=$n '/^Frames:/ { print "Frames: " n; f = 1; next } f && /^Frame Time/ { print; m = 0; g = 1; next }
                         g { if (m++ < n) print; next } { print }' > "$T/short$n.bvh"
    done
    run "$MOCAPIDX_SRCDIR/scripts/windows" -b "$T/short4.bvh"
    expect_status 1 "$T/short4.bvh: its 4 frames make 1 row at stride 4; a window needs 2 or more (a smaller -s keeps more)."
    [ "$(echo "$output" | wc -l)" -eq 1 ]
    run sh -c "'$MOCAPIDX_SRCDIR/scripts/windows' -s 2 '$T/short4.bvh' | mat2txt | tail -n 1"
    [ "$output" = "0 3" ]
    run sh -c "'$MOCAPIDX_SRCDIR/scripts/windows' '$T/short5.bvh' | mat2txt | tail -n 1"
    [ "$output" = "0 5" ]
}

@test "scripts/windows: a take's windows index as TAKE@START-END and a clip of it is found there" {
    need_cmu
    not_under_valgrind
    w="$MOCAPIDX_SRCDIR/scripts/windows"
    # A take of two clips end to end: 02_01 (walk, 344 frames) then 09_01 (run, 149 frames).
    { zcat "$CMU/02_01.bvh.gz"; zcat "$CMU/09_01.bvh.gz" | sed '1,/^Frame Time/d'; } |
        awk '/^Frames:/ { print "Frames: 493"; next } { print }' > "$T/take.bvh"
    "$w" "$T/take.bvh" > "$T/take.vec"
    "$w" -q "$CMU/09_01.bvh.gz" > "$T/run.vec"
    idxbuild $("$w" -I) -o "$T/take.idx" "$T/take.vec"
    run idxbuild --list "$T/take.idx"
    [ "${lines[0]}" = $'take@0-357\t-\t-' ]
    [[ "${lines[${#lines[@]}-1]}" == $'take@136-493\t-\t-' ]]
    # The run lies at frames 344-493: the best window overlaps it by at least
    # half of the shorter of the two.
    run sh -c "idxquery --suppress -k 1 '$T/take.idx' '$T/run.vec' | cut -f3"
    expect_status 0
    start=${output#take@}; start=${start%-*}; end=${output##*-}
    len=$(( end - start < 149 ? end - start : 149 ))
    [ $(( 2 * ((end < 493 ? end : 493) - (start > 344 ? start : 344)) )) -ge "$len" ]
    # Same input, byte-identical vectors.
    "$w" "$T/take.bvh" | cmp - "$T/take.vec"
}

@test "scripts/windows -b: each block's windows, cut as the rotations' are, and a clip found by them" {
    not_under_valgrind
    w="$MOCAPIDX_SRCDIR/scripts/windows" m="$MOCAPIDX_SRCDIR/examples/motions"
    run "$w" -b -I
    [ "$status" -eq 0 ] && [ "$output" = "-b 1,0.5,0.5,0.5 --windows" ]
    # A take of two clips end to end: 02_01 (walk, 344 frames) then 09_01 (run, 149 frames).
    { zcat "$m/02_01.bvh.gz"; zcat "$m/09_01.bvh.gz" | sed '1,/^Frame Time/d'; } |
        awk '/^Frames:/ { print "Frames: 493"; next } { print }' > "$T/take.bvh"
    "$w" "$T/take.bvh" > "$T/plain.vec"
    "$w" -b "$T/take.bvh" > "$T/take.vec"
    # The arrays as text, one file each: a1 ... aK.
    mat2txt "$T/take.vec" | awk -v d="$T" 'BEGIN { f = d "/a1" } NF == 0 { close(f); f = d "/a" ++n + 1; next } { print > f }'
    n=$(mat2txt "$T/plain.vec" | awk 'NF == 0 { n++ } END { print n }')     # N windows
    [ -f "$T/a$((4 * n + 1))" ] && [ ! -f "$T/a$((4 * n + 2))" ]
    # Block 1 and the spans are the plain windows' own.
    { for i in $(seq 1 "$n"); do txt2mat "$T/a$i"; done; txt2mat "$T/a$((4 * n + 1))"; } | cmp - "$T/plain.vec"
    # Window 2's blocks: the root's and the limbs' rows of its span, at the
    # rows' rate (1 / (4 x .0083333) frames a second).
    fps=$(awk 'BEGIN { printf "%.17g", 1 / (4 * .0083333) }')
    span=$(sed -n 2p "$T/a$((4 * n + 1))")
    start=${span% *} end=${span#* }
    bvh2root --fps "$fps" "$T/take.bvh" | mat2txt | sed -n "$((start / 4 + 1)),$(((end + 3) / 4))p" | txt2mat > "$T/root2"
    bvh2pos --fps "$fps" "$T/take.bvh" | mat2txt | sed -n "$((start / 4 + 1)),$(((end + 3) / 4))p" | txt2mat > "$T/pos2"
    matstat --rows=mean,std --anchor=0.5 "$T/root2" | mat2txt | cmp - "$T/a$((n + 2))"
    pos2limb --fps "$fps" "$T/pos2" | mat2txt | cmp - "$T/a$((2 * n + 2))"
    pos2limb --fps "$fps" --ends "$T/pos2" | mat2txt | cmp - "$T/a$((3 * n + 2))"
    # A clip's query: one array per block, which the take's index ranks.
    "$w" -b -q "$m/09_01.bvh.gz" > "$T/run.vec"
    [ "$(mat2txt "$T/run.vec" | awk 'NF == 0 { n++ } END { print n + 1 }')" -eq 4 ]
    idxbuild $("$w" -b -I) -o "$T/take.idx" "$T/take.vec"
    run sh -c "idxquery --suppress -k 1 '$T/take.idx' '$T/run.vec' | cut -f3"
    expect_status 0
    start=${output#take@}; start=${start%-*}; end=${output##*-}
    len=$(( end - start < 149 ? end - start : 149 ))
    [ $(( 2 * ((end < 493 ? end : 493) - (start > 344 ? start : 344)) )) -ge "$len" ]
    "$w" -b "$T/take.bvh" | cmp - "$T/take.vec"
}

@test "score-windows: right hits overlap by half the shorter, repeats are skipped, AP and hit@1" {
    need_python
    printf '# take\tstart\tend\tlabel\tclip\nt\t0\t100\twalk\ta\nt\t100\t200\trun\tb\nt\t200\t300\twalk\tc\n' > "$T/seg.tsv"
    printf 'qw.bvh\twalk\nqr.bvh\trun\n' > "$T/q.tsv"
    # walk: t@0-50 finds a (P 1/1), t@10-60 is a repeat (skipped), t@90-150
    # overlaps a by 10 < 30 (wrong), t@250-300 finds c (P 2/3): AP 0.833.
    # run: t@250-300 is wrong, t@120-180 finds b (P 1/2): AP 0.5, hit@1 0.
    printf '%s\n' $'qw.bvh\t1\t1\tt@0-50\t-\t0.9\t1' $'qw.bvh\t1\t2\tt@10-60\t-\t0.8\t1' \
        $'qw.bvh\t1\t3\tt@90-150\t-\t0.7\t1' $'qw.bvh\t1\t4\tt@250-300\t-\t0.6\t1' \
        $'qw.bvh\t1\t5\tt@255-300\t-\t0.5\t1' \
        $'qr.bvh\t1\t1\tt@250-300\t-\t0.9\t1' $'qr.bvh\t1\t2\tt@120-180\t-\t0.8\t1' > "$T/r.tsv"
    run "$PY" "$MOCAPIDX_SRCDIR/eval/score-windows" "$T/seg.tsv" "$T/q.tsv" "$T/r.tsv"
    expect_status 0
    [ "${lines[1]}" = $'class\trun\t1\t0.500\t0.000' ]
    [ "${lines[2]}" = $'class\twalk\t1\t0.833\t1.000' ]
    [ "${lines[3]}" = $'all\tall\t2\t0.667\t0.500' ]
    # A wrong hit t@100-160 overlapping the wrong t@90-150 costs a rank (AP
    # (1 + 2/4) / 2) unless -n drops it, as idxquery --suppress would.
    printf 'qw.bvh\t1\t3\tt@100-160\t-\t0.65\t1\n' > "$T/extra.tsv"
    sed '3r '"$T/extra.tsv" "$T/r.tsv" > "$T/r2.tsv"
    run "$PY" "$MOCAPIDX_SRCDIR/eval/score-windows" "$T/seg.tsv" "$T/q.tsv" "$T/r2.tsv"
    [ "${lines[2]}" = $'class\twalk\t1\t0.750\t1.000' ]
    run "$PY" "$MOCAPIDX_SRCDIR/eval/score-windows" -n "$T/seg.tsv" "$T/q.tsv" "$T/r2.tsv"
    [ "${lines[2]}" = $'class\twalk\t1\t0.833\t1.000' ]
    printf 'qw.bvh\t1\t1\tplain\t-\t0.9\t1\n' > "$T/bad.tsv"
    run "$PY" "$MOCAPIDX_SRCDIR/eval/score-windows" "$T/seg.tsv" "$T/q.tsv" "$T/bad.tsv"
    expect_error 1 "score-windows: $T/bad.tsv: entry 'plain' is not TAKE@START-END."
}
