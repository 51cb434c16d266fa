#!/usr/bin/env bats
# bvh2ang: BVH motion -> .npy matrix of rotation channels.
load common

B="$DATA/bvh"

# The rotation columns of a BVH file's frames, computed independently with
# awk from its CHANNELS lines (every name ending in "rotation" is kept),
# printed with %.10g like `mat2txt -p 10`.
awk_rotations() {
    gzip -dcf "$1" | tr -d '\r' | awk '
        /^[ \t]*CHANNELS/ { for (i = 3; i <= NF; i++) { n++; if ($i ~ /rotation$/) keep[n] = 1 } next }
        motion && NF { s = ""; for (i = 1; i <= NF; i++) if (i in keep) s = s (s == "" ? "" : " ") sprintf("%.10g", $i); print s; next }
        /^[ \t]*Frame Time/ { motion = 1 }'
}

# bvh2ang with its standard output discarded, for error checks: the
# output is streamed, so a bad frame line comes after the rows before it.
bvh2ang_err() {
    bvh2ang "$@" > /dev/null
}

# bvh2ang's matrix as text with 10 significant digits.
as_text() {
    bvh2ang "$@" | mat2txt -p 10
}

SMALL="1.5 -2.25 3 4 5 6 -11.125 12.5 130
2 3 4 40 50 60 -110 120 130
0.001 0.002 0.003 -0 0 5 179.99 -179.99 0.5"

# ------------------------------------------------------------ values

@test "bvh2ang: values of a hand-made file: root rotations first, six channels on a child, positions dropped" {
    run as_text "$B/small.bvh"
    expect_status 0
    [ "$output" = "$SMALL" ]
}

@test "bvh2ang: CRLF, lone CR, mixed endings with tabs and trailing blanks give the same bytes" {
    bvh2ang -o "$BATS_TEST_TMPDIR/ref.npy" "$B/small.bvh"
    for f in small-crlf small-cr small-mixed small-style; do
        bvh2ang -o "$BATS_TEST_TMPDIR/$f.npy" "$B/$f.bvh"
        cmp "$BATS_TEST_TMPDIR/ref.npy" "$BATS_TEST_TMPDIR/$f.npy"
    done
}

@test "bvh2ang: --channels names the columns in file order, each joint's own order" {
    run bvh2ang --channels "$B/small.bvh"
    expect_status 0
    [ "$output" = "Hips.Zrotation
Hips.Xrotation
Hips.Yrotation
Chest.Xrotation
Chest.Yrotation
Chest.Zrotation
Leg.Yrotation
Leg.Zrotation
Leg.Xrotation" ]
}

@test "bvh2ang: the .npy header states frames x rotation channels" {
    run sh -c "bvh2ang '$B/small.bvh' | head -c 128"
    [[ "$output" == *"'shape': (3, 9)"* ]]
    [[ "$output" == *"'descr': '<f8'"* ]]
}

@test "bvh2ang: --radians multiplies by pi/180" {
    run as_text --radians "$B/small.bvh"
    expect_status 0
    want=$(printf '%s\n' "$SMALL" | awk '{ s = ""; for (i = 1; i <= NF; i++) s = s (i > 1 ? " " : "") sprintf("%.10g", $i * 3.14159265358979323846 / 180); print s }')
    [ "$output" = "$want" ]
}

@test "bvh2ang: --no-root-rotation and -x drop a joint's rotations" {
    run as_text --no-root-rotation "$B/small.bvh"
    [ "$output" = "$(printf '%s\n' "$SMALL" | cut -d' ' -f4-)" ]
    run as_text -x Chest "$B/small.bvh"
    [ "$output" = "$(printf '%s\n' "$SMALL" | cut -d' ' -f1-3,7-)" ]
    run as_text --exclude=Leg -x Hips "$B/small.bvh"
    [ "$output" = "$(printf '%s\n' "$SMALL" | cut -d' ' -f4-6)" ]
    run bvh2ang --channels -x Chest --no-root-rotation "$B/small.bvh"
    [ "$output" = "Leg.Yrotation
Leg.Zrotation
Leg.Xrotation" ]
}

@test "bvh2ang: dropping every joint gives frames x 0" {
    run sh -c "bvh2ang -x Hips -x Chest -x Leg '$B/small.bvh' | head -c 128"
    [[ "$output" == *"'shape': (3, 0)"* ]]
}

@test "bvh2ang: -x with an unknown joint is an error naming it" {
    run bvh2ang -x Chest -x Tail "$B/small.bvh"
    expect_error 1 "bvh2ang: $B/small.bvh: No joint is named 'Tail'."
}

@test "bvh2ang: --stride N keeps every Nth frame starting at the first" {
    run as_text --stride 2 "$B/small.bvh"
    [ "$output" = "$(printf '%s\n' "$SMALL" | sed -n '1p;3p')" ]
    run as_text --stride=3 "$B/small.bvh"
    [ "$output" = "$(printf '%s\n' "$SMALL" | sed -n 1p)" ]
    run as_text --stride 1000 "$B/small.bvh"
    [ "$output" = "$(printf '%s\n' "$SMALL" | sed -n 1p)" ]
}

@test "bvh2ang: --stride still checks the frames it skips" {
    run bvh2ang_err --stride 2 "$B/err-few.bvh"
    expect_error 1 "err-few.bvh:29: Frame 2 has 14 numbers, expected 15."
}

@test "bvh2ang: several ROOTs: each root's rotations, --no-root-rotation drops them all" {
    run as_text "$B/two-roots.bvh"
    [ "$output" = "2 4 5
8 10 11" ]
    run bvh2ang --channels "$B/two-roots.bvh"
    [ "$output" = "A.Zrotation
A.Xrotation
B.Yrotation" ]
    run sh -c "bvh2ang --no-root-rotation '$B/two-roots.bvh' | head -c 128"
    [[ "$output" == *"'shape': (2, 0)"* ]]
}

@test "bvh2ang: Frames: 0 gives an empty 0 x 9 matrix" {
    run sh -c "bvh2ang '$B/frames0.bvh' | head -c 128"
    [[ "$output" == *"'shape': (0, 9)"* ]]
}

@test "bvh2ang: a hierarchy 100000 joints deep parses (library, no recursion)" {
    run "$UNIT/test_bvh" deep 100000
    expect_status 0 "ok 100000 joints, 300000 columns"
}

@test "bvh2ang: a 20000-deep file converts" {
    awk 'BEGIN { print "HIERARCHY"; for (i = 0; i < 20000; i++) printf "%s J%d\n{\nOFFSET 0 1 0\nCHANNELS 1 Zrotation\n", i ? "JOINT" : "ROOT", i;
                 for (i = 0; i < 20000; i++) print "}"; print "MOTION\nFrames: 1\nFrame Time: 0.1";
                 for (i = 0; i < 20000; i++) printf "%d ", i % 360; print "" }' > "$BATS_TEST_TMPDIR/deep.bvh"
    run sh -c "bvh2ang '$BATS_TEST_TMPDIR/deep.bvh' | head -c 128"
    [[ "$output" == *"'shape': (1, 20000)"* ]]
    run sh -c "bvh2ang '$BATS_TEST_TMPDIR/deep.bvh' | mat2txt | cut -d' ' -f19999-"
    [ "$output" = "198 199" ]
}

# ------------------------------------------------------------ input, output

@test "bvh2ang: reads standard input, '-', and gzip" {
    bvh2ang -o "$BATS_TEST_TMPDIR/ref.npy" "$B/small.bvh"
    bvh2ang < "$B/small.bvh" > "$BATS_TEST_TMPDIR/stdin.npy"
    cmp "$BATS_TEST_TMPDIR/ref.npy" "$BATS_TEST_TMPDIR/stdin.npy"
    bvh2ang - < "$B/small.bvh" > "$BATS_TEST_TMPDIR/dash.npy"
    cmp "$BATS_TEST_TMPDIR/ref.npy" "$BATS_TEST_TMPDIR/dash.npy"
    gzip -c "$B/small.bvh" > "$BATS_TEST_TMPDIR/small.bvh.gz"
    bvh2ang "$BATS_TEST_TMPDIR/small.bvh.gz" > "$BATS_TEST_TMPDIR/gz.npy"
    cmp "$BATS_TEST_TMPDIR/ref.npy" "$BATS_TEST_TMPDIR/gz.npy"
    gzip -c "$B/small.bvh" | bvh2ang > "$BATS_TEST_TMPDIR/gzpipe.npy"
    cmp "$BATS_TEST_TMPDIR/ref.npy" "$BATS_TEST_TMPDIR/gzpipe.npy"
}

@test "bvh2ang: gzip seen from a first read of one byte, members back to back, bytes after them" {
    local T=$BATS_TEST_TMPDIR
    bvh2ang -o "$T/ref.npy" "$B/small.bvh"
    gzip -c "$B/small.bvh" > "$T/small.bvh.gz"
    # the pipe delivers the magic's first byte alone
    { head -c 1 "$T/small.bvh.gz"; sleep 0.2; tail -c +2 "$T/small.bvh.gz"; } | bvh2ang > "$T/slow.npy"
    cmp "$T/ref.npy" "$T/slow.npy"
    # the file cut in two, each half its own gzip member
    local half=$(( $(wc -c < "$B/small.bvh") / 2 ))
    { head -c "$half" "$B/small.bvh" | gzip -c; tail -c +$((half + 1)) "$B/small.bvh" | gzip -c; } > "$T/two.bvh.gz"
    bvh2ang "$T/two.bvh.gz" > "$T/two.npy"
    cmp "$T/ref.npy" "$T/two.npy"
    # a plain file that starts with 0x1f is plain
    { printf '\037'; cat "$B/small.bvh"; } > "$T/odd.bvh"
    run bvh2ang "$T/odd.bvh"
    expect_error 1 "bvh2ang: $T/odd.bvh:1:"
    [[ "$output" != *gzip* ]]
    { cat "$T/small.bvh.gz"; printf 'garbage'; } > "$T/junk.bvh.gz"
    run bvh2ang -o "$T/junk.npy" "$T/junk.bvh.gz"
    expect_status 1
    [[ "$output" == "bvh2ang: $T/junk.bvh.gz:"*": The gzip data is followed by bytes that are not gzip data." ]]
    [ ! -e "$T/junk.npy" ]
}

# A BVH file of 40000 frames of small.bvh's skeleton (15 channels), with
# pseudo-random numbers (awk's srand(1): the same file every run), and
# its gzip form: many times the read buffers (64 KiB of text, 16 KiB of
# compressed bytes), so lines and members are cut at every place.
make_big() {
    local T=$BATS_TEST_TMPDIR
    {
        sed -n '1,/^MOTION/p' "$B/small.bvh"
        echo "Frames: 40000"
        echo "Frame Time: 0.008333"
        awk 'BEGIN { srand(1); for (i = 0; i < 40000; i++) { s = "";
                 for (j = 0; j < 15; j++) s = s sprintf(" %.4f", (rand() - 0.5) * 360); print substr(s, 2) } }'
    } > "$T/big.bvh"
    gzip -1 -c "$T/big.bvh" > "$T/big.bvh.gz"
    [ "$(wc -c < "$T/big.bvh.gz")" -gt 65536 ]
}

@test "bvh2ang: large gzip input gives the bytes of the plain file, from a file and a pipe" {
    local T=$BATS_TEST_TMPDIR
    make_big
    bvh2ang -o "$T/plain.npy" "$T/big.bvh"
    bvh2ang -o "$T/gz.npy" "$T/big.bvh.gz"
    cmp "$T/plain.npy" "$T/gz.npy"
    bvh2ang < "$T/big.bvh.gz" > "$T/pipe.npy"
    cmp "$T/plain.npy" "$T/pipe.npy"
    # the values are the file's: its last frame, through awk
    [ "$(mat2txt -p 10 "$T/gz.npy" | tail -n 1)" = "$(awk_rotations "$T/big.bvh" | tail -n 1)" ]
    # members back to back, the second starting inside a frame line
    local half=$(( $(wc -c < "$T/big.bvh") / 2 ))
    { head -c "$half" "$T/big.bvh" | gzip -1 -c; tail -c +$((half + 1)) "$T/big.bvh" | gzip -1 -c; } > "$T/two.bvh.gz"
    bvh2ang "$T/two.bvh.gz" | cmp - "$T/plain.npy"
}

@test "bvh2ang: large gzip input cut short, corrupt, or followed by junk is an error at its line" {
    local T=$BATS_TEST_TMPDIR size
    make_big
    size=$(wc -c < "$T/big.bvh.gz")
    head -c $((size / 2)) "$T/big.bvh.gz" > "$T/cut.bvh.gz"
    run bvh2ang -o "$T/cut.npy" "$T/cut.bvh.gz"
    expect_status 1
    [[ "$output" =~ ^"bvh2ang: $T/cut.bvh.gz:"[0-9]+": The gzip data is truncated (unexpected end of file)."$ ]]
    [ ! -e "$T/cut.npy" ]
    # a CRC-32 in the trailer that disagrees: found after the last frame
    cp "$T/big.bvh.gz" "$T/bad.bvh.gz"
    printf '\377\377\377\377' | dd of="$T/bad.bvh.gz" bs=1 seek=$((size - 8)) conv=notrunc status=none
    run bvh2ang_err "$T/bad.bvh.gz"
    expect_status 1
    [[ "$output" =~ ^"bvh2ang: $T/bad.bvh.gz:"[0-9]+": The gzip data is corrupt: incorrect data check."$ ]]
    { cat "$T/big.bvh.gz"; printf 'junk'; } > "$T/junk.bvh.gz"
    run bvh2ang_err "$T/junk.bvh.gz"
    expect_status 1
    [[ "$output" =~ ^"bvh2ang: $T/junk.bvh.gz:"[0-9]+": The gzip data is followed by bytes that are not gzip data."$ ]]
    # the same messages through a pipe
    run sh -c "bvh2ang < '$T/cut.bvh.gz' > /dev/null"
    expect_status 1
    [[ "$output" == *": The gzip data is truncated (unexpected end of file)." ]]
}

@test "bvh2ang: reading only the header of large gzip input does not wait for the rest of a slow pipe" {
    local T=$BATS_TEST_TMPDIR
    make_big
    mkfifo "$T/fifo"
    # the writer sends the file, then holds the pipe open for 60 s
    { cat "$T/big.bvh.gz"; sleep 60; } > "$T/fifo" 2>/dev/null &
    local writer=$!
    run timeout 30 bvh2ang --channels "$T/fifo"
    pkill -P "$writer" 2>/dev/null || true
    kill "$writer" 2>/dev/null || true
    expect_status 0
    [ "${lines[0]}" = "$(bvh2ang --channels "$B/small.bvh" | head -n 1)" ]
    [ "${#lines[@]}" -eq 9 ]
}

@test "bvh2ang: errors on standard input are reported as (standard input)" {
    run sh -c "bvh2ang < '$B/err-few.bvh' > /dev/null"
    expect_error 1 "bvh2ang: (standard input):29: Frame 2 has 14 numbers, expected 15."
}

@test "bvh2ang: -o writes the file; a failure leaves no file and no temporary" {
    bvh2ang -o "$BATS_TEST_TMPDIR/out.npy" "$B/small.bvh"
    [ -s "$BATS_TEST_TMPDIR/out.npy" ]
    mkdir "$BATS_TEST_TMPDIR/d"
    run bvh2ang -o "$BATS_TEST_TMPDIR/d/out.npy" "$B/err-truncated.bvh"
    expect_error 1 "truncated"
    [ -z "$(ls -A "$BATS_TEST_TMPDIR/d")" ]
    run bvh2ang --channels -o "$BATS_TEST_TMPDIR/d/names.txt" "$B/small.bvh"
    expect_status 0
    [ "$(wc -l < "$BATS_TEST_TMPDIR/d/names.txt")" -eq 9 ]
}

@test "bvh2ang: output is streamed: a truncated file gives the rows before the cut, then the error" {
    run sh -c "bvh2ang '$B/err-truncated.bvh' 2> '$BATS_TEST_TMPDIR/err' > '$BATS_TEST_TMPDIR/out.npy'"
    expect_status 1
    [ "$(cat "$BATS_TEST_TMPDIR/err")" = "bvh2ang: $B/err-truncated.bvh:30: The file ends after 3 frames, but Frames: says 5; it is truncated." ]
    # The header comes from Frames: (5 x 9); the 3 rows present follow it.
    head -c 128 "$BATS_TEST_TMPDIR/out.npy" | grep -q "'shape': (5, 9)"
    [ "$(wc -c < "$BATS_TEST_TMPDIR/out.npy")" -eq $((128 + 3 * 9 * 8)) ]
    # A reader downstream fails too, instead of taking a short matrix.
    run mat2txt "$BATS_TEST_TMPDIR/out.npy"
    expect_error 1 "promises 5 x 9 values but only 27 follow"
    # --stride: the header has ceil(Frames / N) rows.
    run sh -c "bvh2ang --stride 2 '$B/err-truncated.bvh' 2>/dev/null | head -c 128"
    [[ "$output" == *"'shape': (3, 9)"* ]]
}

@test "bvh2ang: with -o, a truncated file or a bad frame leaves no file and no temporary" {
    mkdir "$BATS_TEST_TMPDIR/d"
    for f in err-truncated err-few err-badnum err-nul; do
        run bvh2ang -o "$BATS_TEST_TMPDIR/d/out.npy" "$B/$f.bvh"
        expect_error 1 "bvh2ang: $B/$f.bvh:"
        [ -z "$(ls -A "$BATS_TEST_TMPDIR/d")" ]
    done
    # An existing file is left as it was.
    echo old > "$BATS_TEST_TMPDIR/d/out.npy"
    run bvh2ang -o "$BATS_TEST_TMPDIR/d/out.npy" "$B/err-truncated.bvh"
    expect_status 1
    [ "$(cat "$BATS_TEST_TMPDIR/d/out.npy")" = old ]
    [ "$(ls -A "$BATS_TEST_TMPDIR/d")" = out.npy ]
}

@test "bvh2ang: memory does not grow with the frame count (48 MB of output in 30 MB)" {
    awk 'BEGIN { print "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation";
                 print "JOINT B\n{\nOFFSET 0 1 0\nCHANNELS 3 Zrotation Xrotation Yrotation\nEnd Site\n{\nOFFSET 0 1 0\n}\n}\n}";
                 print "MOTION\nFrames: 1000000\nFrame Time: 0.01";
                 for (i = 0; i < 1000000; i++) print "0 0 0", i % 360, "-1.5 2", i % 7, "3.25 4" }' > "$BATS_TEST_TMPDIR/long.bvh"
    limit=30000
    (ulimit -v $limit; bvh2ang --version > /dev/null 2>&1) || limit=unlimited
    run sh -c "ulimit -v $limit; bvh2ang '$BATS_TEST_TMPDIR/long.bvh' | wc -c"
    expect_status 0
    [ "$output" -eq $((128 + 1000000 * 6 * 8)) ]
    run sh -c "bvh2ang --stride 100000 '$BATS_TEST_TMPDIR/long.bvh' | mat2txt | tail -1"
    [ "$output" = "0 -1.5 2 3 3.25 4" ]   # frame 900000: 900000 % 360, 900000 % 7
}

@test "bvh2ang: a failed write stops the conversion there, before a bad line further on" {
    [ -w /dev/full ] || skip "no /dev/full"
    # 5000 frames (360 KB of output) and a bad last line: the write fails
    # first, so that is the error, not the frame.
    { sed -n 1,27p "$B/small.bvh" | sed 's/^Frames:.*/Frames: 5000/'
      for i in $(seq 4999); do echo "1 2 3 4 5 6 7 8 9 10 11 12 13 14 15"; done
      echo "1 2 3 4 5 6 7 8 9 10 11 12 13 14 x"; } > "$BATS_TEST_TMPDIR/late.bvh"
    run bvh2ang_err "$BATS_TEST_TMPDIR/late.bvh"
    expect_error 1 "late.bvh:5027: Frame 5000, number 15: 'x' is not a number."
    run sh -c "bvh2ang '$BATS_TEST_TMPDIR/late.bvh' > /dev/full"
    expect_error 1 "bvh2ang: Cannot write to standard output: No space left on device."
    run bvh2ang -o /dev/full "$BATS_TEST_TMPDIR/late.bvh"
    expect_error 1 "bvh2ang: /dev/full: Cannot write the output: No space left on device."
}

@test "bvh2ang: lines cut by the read buffer: LF, CRLF, lone CR, gzip and a pipe give the same bytes" {
    # 1.4 MB of frames with numbers of varying length, so the 64 KiB
    # buffer ends at every kind of place: in a number, a CR, a CRLF.
    awk 'BEGIN { srand(7); print "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 3 Zrotation Xrotation Yrotation\nEnd Site\n{\nOFFSET 0 1 0\n}\n}";
                 print "MOTION\nFrames: 40000\nFrame Time: 0.01";
                 for (i = 0; i < 40000; i++) { printf "%.*f %d %.*e", int(rand() * 9), rand() * 360 - 180, int(rand() * 1000), int(rand() * 12), rand() * 1e5;
                                               printf (rand() < 0.1 ? " \t\n\n" : "\n") } }' > "$BATS_TEST_TMPDIR/lf.bvh"
    awk_rotations "$BATS_TEST_TMPDIR/lf.bvh" > "$BATS_TEST_TMPDIR/want"
    as_text "$BATS_TEST_TMPDIR/lf.bvh" > "$BATS_TEST_TMPDIR/got"
    cmp "$BATS_TEST_TMPDIR/got" "$BATS_TEST_TMPDIR/want"
    bvh2ang -o "$BATS_TEST_TMPDIR/ref.npy" "$BATS_TEST_TMPDIR/lf.bvh"
    sed 's/$/\r/' "$BATS_TEST_TMPDIR/lf.bvh" > "$BATS_TEST_TMPDIR/crlf.bvh"
    tr '\n' '\r' < "$BATS_TEST_TMPDIR/lf.bvh" > "$BATS_TEST_TMPDIR/cr.bvh"
    awk '{ printf "%s%s", $0, NR % 3 == 0 ? "\r\n" : NR % 3 == 1 ? "\r" : "\n" }' "$BATS_TEST_TMPDIR/lf.bvh" > "$BATS_TEST_TMPDIR/mixed.bvh"
    for f in crlf cr mixed; do
        bvh2ang -o "$BATS_TEST_TMPDIR/$f.npy" "$BATS_TEST_TMPDIR/$f.bvh"
        cmp "$BATS_TEST_TMPDIR/ref.npy" "$BATS_TEST_TMPDIR/$f.npy"
    done
    gzip -c "$BATS_TEST_TMPDIR/mixed.bvh" > "$BATS_TEST_TMPDIR/mixed.bvh.gz"
    bvh2ang "$BATS_TEST_TMPDIR/mixed.bvh.gz" | cmp - "$BATS_TEST_TMPDIR/ref.npy"
    cat "$BATS_TEST_TMPDIR/crlf.bvh" | bvh2ang | cmp - "$BATS_TEST_TMPDIR/ref.npy"
    # An error on a line past several buffers still names its line.
    sed '30001s/ [0-9]* / 12x /' "$BATS_TEST_TMPDIR/crlf.bvh" > "$BATS_TEST_TMPDIR/bad.bvh"
    run bvh2ang_err "$BATS_TEST_TMPDIR/bad.bvh"
    expect_error 1 "bad.bvh:30001: Frame "
    [[ "$output" == *", number 2: '12x' is not a number." ]]
}

@test "bvh2ang: a missing input file is an error naming it" {
    run bvh2ang "$BATS_TEST_TMPDIR/none.bvh"
    expect_error 1 "none.bvh"
}

@test "bvh2ang: deterministic: two runs give the same bytes" {
    bvh2ang "$B/small-mixed.bvh" > "$BATS_TEST_TMPDIR/a"
    bvh2ang "$B/small-mixed.bvh" > "$BATS_TEST_TMPDIR/b"
    cmp "$BATS_TEST_TMPDIR/a" "$BATS_TEST_TMPDIR/b"
}

# ------------------------------------------------------------ options

@test "bvh2ang: --help lists every option on stdout and exits 0" {
    run bvh2ang --help
    expect_status 0 "Usage: bvh2ang"
    for o in --channels --radians --no-root-rotation --exclude --stride --fps --repr --strict --output --help --version; do
        [[ "$output" == *"$o"* ]]
    done
    run bvh2ang -h
    expect_status 0 "Usage: bvh2ang"
}

@test "bvh2ang: --version" {
    run bvh2ang --version
    expect_status 0 "bvh2ang (mocapidx)"
}

@test "bvh2ang: usage errors exit 2 with the hint" {
    run bvh2ang --bogus "$B/small.bvh"
    expect_status 2 "Try 'bvh2ang --help' for more information."
    run bvh2ang --stride 0 "$B/small.bvh"
    expect_status 2 "--stride must be between 1 and"
    run bvh2ang --stride x "$B/small.bvh"
    expect_status 2 "--stride takes a whole number, not 'x'."
    run bvh2ang --repr euler2 "$B/small.bvh"
    expect_status 2 "--repr takes euler, unwrap, expmap, quat or 6d, not 'euler2'."
    run bvh2ang "$B/small.bvh" "$B/small.bvh"
    expect_status 2 "Too many operands"
    run bvh2ang -x
    expect_status 2 "Try 'bvh2ang --help'"
}

# ------------------------------------------------------------ extra frames

@test "bvh2ang: one frame line more than Frames: is a warning; the first Frames: frames are read" {
    run bvh2ang -o "$BATS_TEST_TMPDIR/o.npy" "$B/extra1.bvh"
    expect_error 0 "bvh2ang: $B/extra1.bvh:30: warning: Frames: says 2 but 1 more frame line follows; it is ignored."
    run mat2txt -p 10 "$BATS_TEST_TMPDIR/o.npy"
    [ "$output" = "$(printf '%s\n' "$SMALL" | sed -n 1,2p)" ]
}

@test "bvh2ang: several extra lines are named by range (blank lines do not count)" {
    run bvh2ang -o "$BATS_TEST_TMPDIR/o.npy" "$B/extra3.bvh"
    expect_error 0 "extra3.bvh:28: warning: Frames: says 0 but 3 more frame lines follow (lines 28-30); they are ignored."
}

@test "bvh2ang: --strict makes extra frame lines an error and writes nothing" {
    run bvh2ang --strict -o "$BATS_TEST_TMPDIR/o.npy" "$B/extra1.bvh"
    expect_error 1 "bvh2ang: $B/extra1.bvh:30: A frame line follows the 2 frames that Frames: declares."
    [ ! -e "$BATS_TEST_TMPDIR/o.npy" ]
    run bvh2ang --strict "$B/small.bvh"
    expect_status 0
}

# ------------------------------------------------------------ malformed input

# Each error fixture: exit 1, one line "bvh2ang: FILE:LINE: message".
err() {
    run bvh2ang_err "$B/$1.bvh"
    expect_error 1 "bvh2ang: $B/$1.bvh$2"
}

@test "bvh2ang: frames with too few or too many numbers" {
    err err-few ":29: Frame 2 has 14 numbers, expected 15."
    err err-many ":29: Frame 2 has 17 numbers, expected 15."
}

@test "bvh2ang: fewer frame lines than Frames: says is a truncated file" {
    err err-truncated ":30: The file ends after 3 frames, but Frames: says 5; it is truncated."
}

@test "bvh2ang: Frames: 99999999999 with three lines fails cleanly in bounded memory" {
    # 200 MB of address space, unless the build cannot start in it at all
    # (AddressSanitizer reserves terabytes of shadow memory).
    limit=200000
    (ulimit -v $limit; bvh2ang --version > /dev/null 2>&1) || limit=unlimited
    (ulimit -v $limit; bvh2ang "$B/err-huge-frames.bvh" 2> "$BATS_TEST_TMPDIR/err" > /dev/null) && false
    grep -q "err-huge-frames.bvh:30: The file ends after 3 frames, but Frames: says 99999999999; it is truncated." "$BATS_TEST_TMPDIR/err"
}

@test "bvh2ang: tokens that are not numbers are quoted" {
    err err-badnum ":29: Frame 2, number 7: '4O' is not a number."
    err err-inf ":30: Frame 3, number 13: 'inf' is not a number."
    err err-comma ":28: Frame 1, number 1: '1,5' is not a number."
    err err-overflow ":29: Frame 2, number 15: '1e999' is out of the range of a double."
    err err-offset-junk ":8: The OFFSET value 'five' is not a number."
}

@test "bvh2ang: unbalanced braces" {
    err err-open ":24: MOTION appears inside joint 'Hips' opened at line 2 (a '}' is missing)."
    err err-open-eof ":23: The file ends inside joint 'Hips' opened at line 2 (a '}' is missing)."
    err err-close ":25: A '}' closes no open block."
    err err-motion-inside ":24: MOTION appears inside joint 'Hips' opened at line 2 (a '}' is missing)."
    err err-no-brace ":7: Expected '{' to open the joint, found 'OFFSET 1 2 3'."
}

@test "bvh2ang: CHANNELS counts that disagree with the names or are out of range" {
    err err-count ":9: CHANNELS says 3 but names 2 channels."
    err err-count-more ":9: CHANNELS says 2 but names 3 channels."
    err err-count-huge ":9: The CHANNELS count '1000000' is out of range; a joint has 1 to 6 channels."
    err err-count-zero ":9: The CHANNELS count '0' is out of range; a joint has 1 to 6 channels."
    err err-count-junk ":9: The CHANNELS count 'three' is not a whole number."
}

@test "bvh2ang: unknown and repeated channel names" {
    err err-channel-name ":9: 'Wrotation' is not a channel name (expected Xposition, Yposition, Zposition, Xrotation, Yrotation or Zrotation)."
    err err-channel-dup ":9: The channel Xrotation appears twice in the CHANNELS of joint 'Chest'."
}

@test "bvh2ang: a missing MOTION section" {
    err err-no-motion ":24: The file has no MOTION section."
    err err-no-motion-junk ":25: Expected ROOT or MOTION, found 'MOTIONS'."
}

@test "bvh2ang: empty and non-BVH files" {
    err err-empty ": The file is empty."
    err err-blank ": The file is empty."
    err err-not-bvh ":1: Expected HIERARCHY, found 'P6 640 480 255'; this is not a BVH file."
    run bvh2ang < /dev/null
    expect_error 1 "bvh2ang: (standard input): The file is empty."
}

@test "bvh2ang: missing or invalid Frames: and Frame Time:" {
    err err-no-frames ":25: The file ends before the 'Frames:' line of MOTION."
    err err-frames-missing ":26: Expected 'Frames: N' after MOTION, found 'Frame Time: 0.1'."
    err err-frames-junk ":26: The frame count 'many' is not a whole number."
    err err-frames-neg ":26: The frame count '-3' is not a whole number."
    err err-frametime-eof ":26: The file ends before the 'Frame Time:' line of MOTION."
    err err-frametime-missing ":27: Expected 'Frame Time: SECONDS' after Frames:, found '1.5 -2.25 3 10 20 30 4 5 6 7 8 9 -11.125...'."
    err err-frametime-junk ":27: The frame time 'fast' is not a number of seconds."
}

@test "bvh2ang: a NUL byte is an error with its line" {
    err err-nul ":29: The line holds a NUL byte; this is not a text file."
}

@test "bvh2ang: a line longer than 16 MiB is an error with its line" {
    { sed -n 1,27p "$B/small.bvh"; head -c 17000000 /dev/zero | tr '\0' '1'; echo; } > "$BATS_TEST_TMPDIR/long.bvh"
    run bvh2ang_err "$BATS_TEST_TMPDIR/long.bvh"
    expect_error 1 "long.bvh:28: The line is longer than 16777216 bytes."
}

@test "bvh2ang: malformed joints: OFFSET, CHANNELS, names, nesting" {
    err err-no-offset ":13: The joint 'Chest' (line 6) has no OFFSET line."
    err err-offset ":8: OFFSET has 2 numbers, expected 3."
    err err-no-channels ":13: The joint 'Chest' (line 6) has no CHANNELS line."
    err err-endsite-channels ":13: An End Site cannot have CHANNELS."
    err err-channels-after-child ":13: The CHANNELS of joint 'Chest' come after its child joints; they must come first."
    err err-keyword ":9: Unexpected 'SCALE' in joint 'Chest' (expected OFFSET, CHANNELS, JOINT, End Site or '}')."
    err err-name-long ":6: The joint name 'CCCCCCCCCCCCCCCCCCCCCCCCCCCCCCCCCCCCCCCC...' is longer than 255 bytes."
    err err-no-name ":6: The joint has no name."
    err err-no-root ":2: MOTION comes before any ROOT joint."
    err err-root-in-joint ":6: ROOT appears inside joint 'Hips'; a ROOT opens a hierarchy."
    err err-joint-in-endsite ":13: An End Site cannot contain a joint."
}

# ------------------------------------------------------------ library checks

@test "bvh2ang: the number parser equals strtod bit for bit (300000 tokens)" {
    run "$UNIT/test_bvh" number
    expect_status 0 "ok"
}

# ------------------------------------------------------------ representations

@test "bvh2ang: --repr rotations known by hand in several channel orders" {
    run "$UNIT/test_bvh" rotations
    expect_status 0 "ok rotations"
}

@test "bvh2ang: --repr expmap, quat, 6d convert back to the Euler matrices within 1e-9" {
    run "$UNIT/test_bvh" roundtrip
    expect_status 0 "ok roundtrip"
}

@test "bvh2ang: --repr column names and shapes" {
    run bvh2ang --channels --repr quat -x Chest -x Leg "$B/small.bvh"
    [ "$output" = "Hips.qw
Hips.qx
Hips.qy
Hips.qz" ]
    run bvh2ang --channels --repr expmap --no-root-rotation -x Leg "$B/small.bvh"
    [ "$output" = "Chest.ex
Chest.ey
Chest.ez" ]
    run bvh2ang --channels --repr 6d -x Hips -x Chest "$B/small.bvh"
    [ "$output" = "Leg.r00
Leg.r10
Leg.r20
Leg.r01
Leg.r11
Leg.r21" ]
    run bvh2ang --channels --repr unwrap "$B/small.bvh"
    [ "$output" = "$(bvh2ang --channels "$B/small.bvh")" ]
    for r in expmap:9 quat:12 6d:18 unwrap:9 euler:9; do
        run sh -c "bvh2ang --repr ${r%:*} '$B/small.bvh' | head -c 128"
        [[ "$output" == *"'shape': (3, ${r#*:})"* ]]
    done
}

@test "bvh2ang: --repr euler is the default; unwrap removes the 360-degree jumps of Leg" {
    bvh2ang "$B/small.bvh" > "$BATS_TEST_TMPDIR/a"
    bvh2ang --repr euler "$B/small.bvh" > "$BATS_TEST_TMPDIR/b"
    cmp "$BATS_TEST_TMPDIR/a" "$BATS_TEST_TMPDIR/b"
    # Leg.Yrotation goes -110 to 179.99, a step of +289.99, i.e. -70.01;
    # Leg.Zrotation goes 120 to -179.99, a step of -299.99, i.e. +60.01.
    run as_text --repr unwrap "$B/small.bvh"
    [ "$output" = "1.5 -2.25 3 4 5 6 -11.125 12.5 130
2 3 4 40 50 60 -110 120 130
0.001 0.002 0.003 -0 0 5 -180.01 180.01 0.5" ]
    run as_text --repr unwrap --radians -x Hips -x Chest "$B/small.bvh"
    [ "$(echo "$output" | sed -n 3p)" = "$(awk 'BEGIN { p = 3.14159265358979323846 / 180; printf "%.10g %.10g %.10g\n", -180.01 * p, 180.01 * p, 0.5 * p }')" ]
}

@test "bvh2ang: --repr quat rows are unit quaternions; --radians does not change them" {
    bvh2ang --repr quat "$B/small.bvh" > "$BATS_TEST_TMPDIR/a"
    bvh2ang --repr quat --radians "$B/small.bvh" > "$BATS_TEST_TMPDIR/b"
    cmp "$BATS_TEST_TMPDIR/a" "$BATS_TEST_TMPDIR/b"
    run sh -c "mat2txt '$BATS_TEST_TMPDIR/a' | awk '{ for (j = 1; j <= NF; j += 4) { n = \$j*\$j + \$(j+1)*\$(j+1) + \$(j+2)*\$(j+2) + \$(j+3)*\$(j+3); if (n < 1 - 1e-12 || n > 1 + 1e-12) print \"bad\", NR, j, n } }'"
    expect_status 0
    [ -z "$output" ]
}

# ------------------------------------------------------------ shared data

@test "bvh2ang: every CMU file converts, silently, to Frames: x 93" {
    need_cmu
    mkdir "$BATS_TEST_TMPDIR/cmu"
    for f in "$CMU"/*.bvh.gz; do
        b=$(basename "$f" .bvh.gz)
        bvh2ang "$f" > "$BATS_TEST_TMPDIR/cmu/$b.npy" 2> "$BATS_TEST_TMPDIR/err" || { cat "$BATS_TEST_TMPDIR/err"; false; }
        [ ! -s "$BATS_TEST_TMPDIR/err" ] || { cat "$BATS_TEST_TMPDIR/err"; false; }
        gzip -dc "$f" | sed -n '/^Frames:/{s/^Frames:[[:space:]]*\([0-9]*\).*/\1, 93/p;q;}'
    done > "$BATS_TEST_TMPDIR/want"
    [ "$(wc -l < "$BATS_TEST_TMPDIR/want")" -eq "$(ls "$CMU"/*.bvh.gz | wc -l)" ]
    grep -a -o "'shape': ([0-9]*, [0-9]*)" "$BATS_TEST_TMPDIR"/cmu/*.npy | sed "s/.*'shape': (//; s/)//" > "$BATS_TEST_TMPDIR/got"
    cmp "$BATS_TEST_TMPDIR/got" "$BATS_TEST_TMPDIR/want"
}

@test "bvh2ang: CMU values equal the numbers in the file" {
    need_cmu
    for f in "$CMU/01_01.bvh.gz" "$CMU/09_12.bvh.gz"; do
        as_text "$f" > "$BATS_TEST_TMPDIR/got"
        awk_rotations "$f" > "$BATS_TEST_TMPDIR/want"
        [ "$(wc -l < "$BATS_TEST_TMPDIR/want")" -gt 100 ]
        cmp "$BATS_TEST_TMPDIR/got" "$BATS_TEST_TMPDIR/want"
    done
}

@test "bvh2ang: every bvh-edge file converts and its values equal the numbers in the file" {
    need_edge
    n=0
    for f in "$EDGE"/*.bvh; do
        as_text "$f" > "$BATS_TEST_TMPDIR/got"
        awk_rotations "$f" > "$BATS_TEST_TMPDIR/want"
        [ -s "$BATS_TEST_TMPDIR/want" ]
        cmp "$BATS_TEST_TMPDIR/got" "$BATS_TEST_TMPDIR/want" || { echo "differs: $f"; false; }
        n=$((n + 1))
    done
    [ "$n" -ge 8 ]
}

@test "bvh2ang: rotation-first root, mixed orders and CRLF edge files keep each joint's order" {
    need_edge
    run bvh2ang --channels "$EDGE/pybvh-rotation_first_root.bvh"
    [ "$(echo "$output" | head -3 | tr '\n' ' ')" = "Hips.Zrotation Hips.Xrotation Hips.Yrotation " ]
    [ "$(echo "$output" | sed -n 7,9p | tr '\n' ' ')" = "Head.Zrotation Head.Yrotation Head.Xrotation " ]
    run bvh2ang --channels "$EDGE/pybvh-mixed_orders.bvh"
    [ "$(echo "$output" | head -3 | tr '\n' ' ')" = "Hips.Xrotation Hips.Zrotation Hips.Yrotation " ]
    run bvh2ang --channels "$EDGE/pybvh-yxz_crlf.bvh"
    [[ "$output" != *$'\r'* ]]
}

@test "bvh2ang: numpy.load of the output equals the BVH numbers parsed in Python" {
    need_numpy
    files=("$B/small.bvh" "$B/small-mixed.bvh" "$B/two-roots.bvh")
    [ -d "$EDGE" ] && files+=("$EDGE"/*.bvh)
    [ -f "$CMU/01_01.bvh.gz" ] && files+=("$CMU/01_01.bvh.gz" "$CMU/05_01.bvh.gz")
    set --
    k=0
    for f in "${files[@]}"; do
        k=$((k + 1))
        bvh2ang -o "$BATS_TEST_TMPDIR/$k.npy" "$f"
        set -- "$@" "$f" "$BATS_TEST_TMPDIR/$k.npy"
    done
    run "$PYTHON" - "$@" <<'EOF'
import gzip, re, sys
import numpy
args = sys.argv[1:]
for path, npy in zip(args[0::2], args[1::2]):
    raw = (gzip.open if path.endswith(".gz") else open)(path, "rb").read().decode()
    lines = re.split(r"\r\n|\r|\n", raw)
    keep, n, i = [], 0, 0
    while not lines[i].strip().startswith("Frame Time"):
        t = lines[i].split()
        if t and t[0] == "CHANNELS":
            for name in t[2:]:
                if name.endswith("rotation"):
                    keep.append(n)
                n += 1
        i += 1
    rows = [[float(x) for x in l.split()] for l in lines[i + 1:] if l.strip()]
    want = numpy.array([[r[k] for k in keep] for r in rows], dtype=float).reshape(len(rows), len(keep))
    got = numpy.load(npy)
    assert got.dtype == numpy.float64 and got.shape == want.shape, (path, got.shape, want.shape)
    assert numpy.array_equal(got, want), (path, numpy.argwhere(got != want)[:5])
    print("ok", path, got.shape)
print("checked", len(args) // 2)
EOF
    expect_status 0 "checked $k"
}

@test "bvh2ang: --no-root-rotation drops the body root (first joint whose positions move) and the static root above it" {
    # static-root.bvh: a static joint_Root above Hips, every joint with six
    # channels (Spine's positions are its constant offset), as Bandai's.
    run as_text --no-root-rotation "$B/static-root.bvh"
    expect_status 0
    [ "$output" = "7 8 9
17 18 19
27 28 29" ]
    run bvh2ang --channels --no-root-rotation "$B/static-root.bvh"
    [ "$output" = "Spine.Zrotation
Spine.Xrotation
Spine.Yrotation" ]
    run as_text --no-root-rotation --stride 2 "$B/static-root.bvh"
    [ "$output" = "7 8 9
27 28 29" ]
    # Without the option nothing is dropped.
    run as_text "$B/static-root.bvh"
    [ "$(printf '%s\n' "$output" | sed -n 1p)" = "1 2 3 4 5 6 7 8 9" ]
    # When only Spine's positions move, Spine is the body root: all go.
    awk 'NR > 23 { $7 = 5; $8 = 90; $9 = 0; $15 = NR } { print }' "$B/static-root.bvh" > "$BATS_TEST_TMPDIR/spine.bvh"
    run sh -c "bvh2ang --no-root-rotation '$BATS_TEST_TMPDIR/spine.bvh' | head -c 128"
    [[ "$output" == *"'shape': (3, 0)"* ]]
    # When no position changes, the body root is the ROOT: only its own go.
    awk 'NR > 23 { $7 = 5; $8 = 90; $9 = 0 } { print }' "$B/static-root.bvh" > "$BATS_TEST_TMPDIR/still.bvh"
    run as_text --no-root-rotation "$BATS_TEST_TMPDIR/still.bvh"
    [ "$(printf '%s\n' "$output" | sed -n 1p)" = "4 5 6 7 8 9" ]
}

@test "bvh2ang: --no-root-rotation reading the whole take still reports a bad frame line and extra lines" {
    { head -n 24 "$B/static-root.bvh"; echo "0 0 0 1 2 3"; } > "$BATS_TEST_TMPDIR/bad.bvh"
    run bvh2ang --no-root-rotation -o "$BATS_TEST_TMPDIR/out.npy" "$BATS_TEST_TMPDIR/bad.bvh"
    expect_error 1 "bad.bvh:25: Frame 2 has 6 numbers, expected 18."
    [ ! -e "$BATS_TEST_TMPDIR/out.npy" ]
    { cat "$B/static-root.bvh"; tail -n 1 "$B/static-root.bvh"; } > "$BATS_TEST_TMPDIR/extra.bvh"
    run --separate-stderr bvh2ang --no-root-rotation "$BATS_TEST_TMPDIR/extra.bvh"
    expect_status 0
    [[ "$stderr" == *"warning: Frames: says 3 but 1 more frame line follows"* ]]
    run bvh2ang --no-root-rotation --strict "$BATS_TEST_TMPDIR/extra.bvh"
    expect_status 1
}

# ------------------------------------------------------------ --fps

@test "bvh2ang: --fps 30 on the bundled 120 fps CMU takes is --stride 4, byte for byte, in every --repr" {
    for f in "$MOCAPIDX_SRCDIR"/examples/motions/*.bvh.gz; do
        for r in euler unwrap expmap quat 6d; do
            cmp <(bvh2ang --repr "$r" --fps 30 "$f") <(bvh2ang --repr "$r" --stride 4 "$f") || { echo "$f $r"; return 1; }
        done
        cmp <(bvh2ang --no-root-rotation --repr 6d --fps=30 "$f") <(bvh2ang --no-root-rotation --repr 6d --stride 4 "$f")
        # a rate the file's is a whole multiple of: every 2nd, every 3rd, every frame
        cmp <(bvh2ang --fps 60 "$f") <(bvh2ang --stride 2 "$f")
        cmp <(bvh2ang --fps 40 "$f") <(bvh2ang --stride 3 "$f")
        cmp <(bvh2ang --fps 120 "$f") <(bvh2ang "$f")
    done
    # the body root found from the frames (the whole take read first) too
    cmp <(bvh2ang --no-root-rotation --fps 5 "$B/static-root.bvh") <(bvh2ang --no-root-rotation --stride 2 "$B/static-root.bvh")
}

# A 120 fps take (Frame Time .0083333, as CMU's) of a joint turning at a
# constant 100 degrees a second about the axis (1 2 3) (channels Z X Y)
# and of one turning about its X axis alone, written by numpy.
constant_rate_bvh() {
    "$PYTHON" - "$1" <<'PY'
import numpy as np, sys
ft, n = 0.0083333, 181
axis = np.array([1.0, 2, 3]) / np.sqrt(14)
def rot(t):
    a = np.radians(100 * t); K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(a) * K + (1 - np.cos(a)) * K @ K
def zxy(R):   # R = Rz(a) Rx(b) Ry(c)
    return np.degrees([np.arctan2(-R[0, 1], R[1, 1]), np.arcsin(R[2, 1]), np.arctan2(-R[2, 0], R[2, 2])])
with open(sys.argv[1], 'w') as f:
    f.write("HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Zposition\n"
            " JOINT Arm\n {\n  OFFSET 0 1 0\n  CHANNELS 3 Zrotation Xrotation Yrotation\n"
            "  JOINT Hand\n  {\n   OFFSET 0 1 0\n   CHANNELS 1 Xrotation\n"
            "   End Site\n   {\n    OFFSET 0 1 0\n   }\n  }\n }\n}\n")
    f.write("MOTION\nFrames: %d\nFrame Time: %s\n" % (n, ft))
    for i in range(n):
        f.write("0 0 %r %s %r\n" % (i * 0.1, " ".join(repr(v) for v in zxy(rot(i * ft))), 170 + 100 * i * ft))
PY
}

@test "bvh2ang: --fps 30 and 50 of a constant-rate rotation at 120 fps: the rotation itself at each time (numpy)" {
    need_numpy
    T=$BATS_TEST_TMPDIR
    constant_rate_bvh "$T/turn.bvh"
    for fps in 30 50; do
        for r in euler quat 6d expmap; do
            bvh2ang --repr "$r" --fps "$fps" -o "$T/$r-$fps.npy" "$T/turn.bvh"
        done
        run "$PYTHON" - "$T" "$fps" <<'PY'
import numpy as np, sys
d, fps = sys.argv[1], int(sys.argv[2])
ft, n = 0.0083333, 181
axis = np.array([1.0, 2, 3]) / np.sqrt(14)
# output row k is at time k / fps, up to the last frame's (180 ft); at a
# whole fraction of the file's rate (within 0.1%: .0083333 is 120.0005 fps)
# it is frame k m itself, at time k m ft
step = 1 / (fps * ft)
if abs(step - round(step)) <= 1e-3 * round(step): step = round(step)
t = np.arange(int(np.floor(180 / step + 1e-9)) + 1) * step * ft
a = np.radians(100 * t)
q = np.stack([np.cos(a / 2)] + [np.sin(a / 2) * c for c in axis], 1)
K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
R = np.array([np.eye(3) + np.sin(x) * K + (1 - np.cos(x)) * K @ K for x in a])
six = np.concatenate([R[:, :, 0], R[:, :, 1]], 1)
hand = 170 + 100 * t                        # X alone: its angle, the shorter way round
hand_q = np.stack([np.cos(np.radians(hand) / 2), np.sin(np.radians(hand) / 2), 0 * t, 0 * t], 1)
ok = []
Q = np.load(d + "/quat-%d.npy" % fps); ok.append(Q.shape == (len(t), 8))
ok.append(np.abs(Q[:, :4] - q).max() < 1e-9)
s = np.where(np.sum(Q[:, 4:] * hand_q, 1) < 0, -1, 1)[:, None]
ok.append(np.abs(Q[:, 4:] - s * hand_q).max() < 1e-9)
S = np.load(d + "/6d-%d.npy" % fps); ok.append(np.abs(S[:, :6] - six).max() < 1e-9)
E = np.load(d + "/expmap-%d.npy" % fps); ok.append(np.abs(E[:, :3] - a[:, None] * axis).max() < 1e-9)
# Euler angles: each angle linearly between the two frames around, the
# shorter way round; for the Hand turning about X alone that is its angle
X = np.array([[float(v) for v in line.split()[3:]] for line in open(d + "/turn.bvh").read().split("Frame Time: 0.0083333\n")[1].splitlines()])
tin = np.arange(n) * ft
lin = np.stack([np.interp(t, tin, np.unwrap(X[:, j], period=360)) for j in range(4)], 1)
U = np.load(d + "/euler-%d.npy" % fps)
wrap = lambda v: (v + 180) % 360 - 180
ok.append(np.abs(wrap(U - lin)).max() < 1e-9)
ok.append(np.abs(wrap(U[:, 3] - hand)).max() < 1e-9)
print(len(t), all(ok), ok)
PY
        expect_status 0
        [ "${lines[0]}" = "$([ "$fps" = 30 ] && echo 46 || echo 75) True [True, True, True, True, True, True, True]" ] || { echo "fps $fps"; return 1; }
    done
    # 30 fps is the 4th frames themselves
    cmp "$T/6d-30.npy" <(bvh2ang --repr 6d --stride 4 "$T/turn.bvh")
}

@test "bvh2ang: --fps above the file's rate interpolates between every two frames; rows up to the last frame's time" {
    T=$BATS_TEST_TMPDIR
    printf 'HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 2 Xrotation Yrotation\n End Site\n {\n  OFFSET 0 1 0\n }\n}\nMOTION\nFrames: 3\nFrame Time: 0.5\n0 170\n10 -170\n40 -150\n' > "$T/a.bvh"
    run as_text --fps 4 "$T/a.bvh"
    expect_status 0
    # Y from 170 to -170 goes the shorter way, through 180
    [ "$output" = "0 170
5 180
10 -170
25 -160
40 -150" ]
    # 2/3 of a frame apart: each angle from the frame before, plus that share
    # of its change to the next taken the shorter way (so 170 + 2/3 x 20)
    run as_text --fps 3 "$T/a.bvh"
    [ "$output" = "0 170
6.666666667 183.3333333
20 -163.3333333
40 -150" ]
    run as_text --fps 3 --repr unwrap "$T/a.bvh"
    [ "$output" = "0 170
6.666666667 183.3333333
20 196.6666667
40 210" ]
    # a single frame gives itself; Frames: 0 gives 0 rows
    printf 'HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 1 Xrotation\n End Site\n {\n  OFFSET 0 1 0\n }\n}\nMOTION\nFrames: 1\nFrame Time: 0.5\n7\n' > "$T/one.bvh"
    run as_text --fps 3 "$T/one.bvh"
    expect_status 0 "7"
    sed 's/^Frames: 1/Frames: 0/; $d' "$T/one.bvh" > "$T/none.bvh"
    run sh -c "bvh2ang --fps 3 '$T/none.bvh' | head -c 128"
    [[ "$output" == *"'shape': (0, 1)"* ]]
}

@test "bvh2ang: --fps errors: with --stride, out of range, a Frame Time of 0, bad frames while resampling" {
    run bvh2ang --fps 30 --stride 4 "$B/small.bvh"
    expect_status 2 "bvh2ang: --fps and --stride both choose the frames; give one."
    run bvh2ang --stride 1 --fps 30 "$B/small.bvh"
    expect_status 2 "bvh2ang: --fps and --stride both choose the frames; give one."
    run bvh2ang --fps 0 "$B/small.bvh"
    expect_status 2 "bvh2ang: --fps must be between 0.001 and 1e+06, not '0'."
    run bvh2ang --fps fast "$B/small.bvh"
    expect_status 2 "bvh2ang: --fps takes a number, not 'fast'."
    sed 's/^Frame Time:.*/Frame Time: 0/' "$B/small.bvh" > "$BATS_TEST_TMPDIR/ft0.bvh"
    run bvh2ang --fps 30 -o "$BATS_TEST_TMPDIR/out.npy" "$BATS_TEST_TMPDIR/ft0.bvh"
    expect_error 1 "bvh2ang: $BATS_TEST_TMPDIR/ft0.bvh:27: The Frame Time is 0, so --fps cannot resample the take (it must be above 0)."
    [ ! -e "$BATS_TEST_TMPDIR/out.npy" ]
    # --channels needs no Frame Time
    run bvh2ang --channels --fps 30 "$BATS_TEST_TMPDIR/ft0.bvh"
    expect_status 0
    # a bad frame line while reading the take to interpolate: no output file
    { head -n 28 "$B/small.bvh"; echo "1 2"; } > "$BATS_TEST_TMPDIR/bad.bvh"
    run bvh2ang --fps 7 -o "$BATS_TEST_TMPDIR/out.npy" "$BATS_TEST_TMPDIR/bad.bvh"
    expect_error 1 "bad.bvh:29: Frame 2 has 2 numbers"
    [ ! -e "$BATS_TEST_TMPDIR/out.npy" ]
}
