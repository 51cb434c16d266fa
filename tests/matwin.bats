#!/usr/bin/env bats
# matwin: overlapping windows of a frames matrix, as a .npy stream.
load common

# The rows 1 .. $1 as a $1 x 1 matrix in $BATS_TEST_TMPDIR/m$1.npy.
rows() { seq "$1" | txt2mat -o "$BATS_TEST_TMPDIR/m$1.npy"; }

# The windows of stdin as lines "a b c ..." (one per window).
flat() { mat2txt | awk 'NF == 0 { print s; s = ""; next } { s = s (s == "" ? "" : " ") $0 } END { print s }'; }

# matwin "$@" with its windows as flat lines.
win() { matwin "$@" > "$BATS_TEST_TMPDIR/out.npy" && flat < "$BATS_TEST_TMPDIR/out.npy"; }

# The span matrix $1 as lines "START END".
spans() { mat2txt "$1"; }

@test "matwin: --help prints the usage on stdout and exits 0" {
    run matwin --help
    expect_status 0 "Usage: matwin [OPTION]... [FILE]"
    for o in --length=LEN --hop=LEN --frame-time=S --stride=K --last=RULE --spans=FILE --output=FILE --version; do
        [[ "$output" == *"$o"* ]] || { echo "help lacks $o"; return 1; }
    done
}

@test "matwin: --version names the program and the package" {
    run matwin --version
    expect_status 0 "matwin (mocapidx) "
}

@test "matwin: bad options are usage errors (exit 2, the hint, nothing written)" {
    rows 9
    m="$BATS_TEST_TMPDIR/m9.npy"
    run matwin --nope "$m"
    expect_status 2 "Try 'matwin --help' for more information."
    run matwin -l 0 "$m"
    expect_status 2 "matwin: --length must be between 1 and"
    run matwin -l four "$m"
    expect_status 2 "matwin: --length takes a whole number, not 'four'."
    run matwin -p -1 "$m"
    expect_status 2 "matwin: --hop must be between 1 and"
    run matwin -l 1s "$m"
    expect_status 2 "matwin: --length '1s' is in seconds; give the frame time with --frame-time."
    run matwin -t 0.01 -p 0.001s "$m"
    expect_status 2 "matwin: --hop '0.001s': 0.001 seconds is less than half a row of 0.01 seconds."
    run matwin -t 0.01 -l xs "$m"
    expect_status 2 "matwin: --length takes a number, not 'x'."
    run matwin -t 0 "$m"
    expect_status 2 "matwin: --frame-time must be between"
    run matwin --stride 0 "$m"
    expect_status 2 "matwin: --stride must be between 1 and 1000000, not 0."
    run matwin --last middle "$m"
    expect_status 2 "matwin: --last takes end, drop or short, not 'middle'."
    run matwin -s "$BATS_TEST_TMPDIR/x" -o "$BATS_TEST_TMPDIR/x" "$m"
    expect_status 2 "matwin: --spans and -o name the same file"
    [ ! -e "$BATS_TEST_TMPDIR/x" ]
    run matwin "$m" "$m"
    expect_status 2 "Too many operands"
}

@test "matwin: whole windows start hop rows apart; the default --last=end adds the last L rows" {
    rows 9
    run win -l 4 -p 2 -s "$BATS_TEST_TMPDIR/s.npy" "$BATS_TEST_TMPDIR/m9.npy"
    expect_status 0
    [ "$output" = $'1 2 3 4\n3 4 5 6\n5 6 7 8\n6 7 8 9' ]
    run spans "$BATS_TEST_TMPDIR/s.npy"
    [ "$output" = $'0 4\n2 6\n4 8\n5 9' ]
}

@test "matwin: when the windows end at the last row, no window is added" {
    rows 10
    run win --last=end -l 4 -p 2 "$BATS_TEST_TMPDIR/m10.npy"
    [ "$output" = $'1 2 3 4\n3 4 5 6\n5 6 7 8\n7 8 9 10' ]
}

@test "matwin: --last=drop leaves the tail out, --last=short writes it as a shorter window" {
    rows 9
    run win --last drop -l 4 -p 2 "$BATS_TEST_TMPDIR/m9.npy"
    expect_status 0
    [ "$output" = $'1 2 3 4\n3 4 5 6\n5 6 7 8' ]
    run win --last short -l 4 -p 2 -s "$BATS_TEST_TMPDIR/s.npy" "$BATS_TEST_TMPDIR/m9.npy"
    [ "$output" = $'1 2 3 4\n3 4 5 6\n5 6 7 8\n7 8 9' ]
    run spans "$BATS_TEST_TMPDIR/s.npy"
    [ "$output" = $'0 4\n2 6\n4 8\n6 9' ]
}

@test "matwin: a motion no longer than one window is one window, the whole motion, under every rule" {
    rows 3
    for rule in end drop short; do
        run win --last $rule -l 4 -s "$BATS_TEST_TMPDIR/s.npy" "$BATS_TEST_TMPDIR/m3.npy"
        expect_status 0
        [ "$output" = "1 2 3" ]
        run spans "$BATS_TEST_TMPDIR/s.npy"
        [ "$output" = "0 3" ]
    done
    rows 4
    run win -l 4 -p 1 "$BATS_TEST_TMPDIR/m4.npy"
    [ "$output" = "1 2 3 4" ]
}

@test "matwin: a hop longer than the length leaves gaps; the default hop is a quarter of the length" {
    rows 10
    run win -l 2 -p 3 --last drop "$BATS_TEST_TMPDIR/m10.npy"
    [ "$output" = $'1 2\n4 5\n7 8' ]
    run win -l 8 "$BATS_TEST_TMPDIR/m10.npy"
    [ "$output" = $'1 2 3 4 5 6 7 8\n3 4 5 6 7 8 9 10' ]
    # Default length 60 rows, hop 15: a 100-row motion has windows at 0, 15, 30 and the last 60 rows.
    rows 100
    matwin -s "$BATS_TEST_TMPDIR/s.npy" "$BATS_TEST_TMPDIR/m100.npy" > /dev/null
    run spans "$BATS_TEST_TMPDIR/s.npy"
    [ "$output" = $'0 60\n15 75\n30 90\n40 100' ]
}

@test "matwin: every column of a row goes into its window" {
    printf '1 2 3\n4 5 6\n7 8 9\n' | txt2mat -o "$BATS_TEST_TMPDIR/w.npy"
    run sh -c "matwin -l 2 -p 1 '$BATS_TEST_TMPDIR/w.npy' | mat2txt"
    [ "$output" = $'1 2 3\n4 5 6\n\n4 5 6\n7 8 9' ]
}

@test "matwin: --stride gives spans in source frames, END just after the last sampled frame" {
    rows 9
    matwin --stride 4 -l 4 -p 2 --last short -s "$BATS_TEST_TMPDIR/s.npy" "$BATS_TEST_TMPDIR/m9.npy" > /dev/null
    run spans "$BATS_TEST_TMPDIR/s.npy"
    [ "$output" = $'0 13\n8 21\n16 29\n24 33' ]
}

@test "matwin: lengths in seconds use --frame-time and --stride, rounded to the nearest row" {
    rows 100
    m="$BATS_TEST_TMPDIR/m100.npy"
    # 0.1 s a frame: 2 s = 20 rows, 0.5 s = 5 rows.
    matwin -t 0.1 -l 2s -p 0.5s -s "$BATS_TEST_TMPDIR/a.npy" "$m" > /dev/null
    matwin -l 20 -p 5 -s "$BATS_TEST_TMPDIR/b.npy" "$m" > /dev/null
    cmp "$BATS_TEST_TMPDIR/a.npy" "$BATS_TEST_TMPDIR/b.npy"
    # At stride 4 a row lasts 0.4 s: 2 s = 5 rows, 0.5 s rounds to 1 row; spans in source frames.
    matwin --frame-time=0.1 --stride=4 --length=2s --hop=0.5s --last=drop -s "$BATS_TEST_TMPDIR/c.npy" "$m" > /dev/null
    run sh -c "mat2txt '$BATS_TEST_TMPDIR/c.npy' | head -n 2"
    [ "$output" = $'0 17\n4 21' ]
    # At 0.2 s a row, 0.45 s is 2.25 rows (2) and 0.55 s 2.75 rows (3).
    matwin -t 0.2 -l 0.45s -p 1 --last drop -s "$BATS_TEST_TMPDIR/d.npy" "$m" > /dev/null
    run sh -c "mat2txt '$BATS_TEST_TMPDIR/d.npy' | head -n 1"
    [ "$output" = "0 2" ]
    matwin -t 0.2 -l 0.55s -p 1 --last drop -s "$BATS_TEST_TMPDIR/d.npy" "$m" > /dev/null
    run sh -c "mat2txt '$BATS_TEST_TMPDIR/d.npy' | head -n 1"
    [ "$output" = "0 3" ]
}

@test "matwin: -o writes the windows to a file; both outputs are .npy numpy reads" {
    need_numpy
    rows 9
    matwin -l 4 -p 2 -o "$BATS_TEST_TMPDIR/w.npy" -s "$BATS_TEST_TMPDIR/s.npy" "$BATS_TEST_TMPDIR/m9.npy"
    run "$PYTHON" -c "
import numpy as np
f = open('$BATS_TEST_TMPDIR/w.npy', 'rb'); s = np.load('$BATS_TEST_TMPDIR/s.npy')
for a, b in s.astype(int):
        w = np.load(f); assert w.shape == (b - a, 1) and (w[:, 0] == np.arange(a + 1, b + 1)).all(), (a, b, w)
assert f.read() == b''
print(len(s))"
    expect_status 0
    [ "$output" = 4 ]
}

@test "matwin: standard input, gzip input" {
    rows 9
    gzip -c "$BATS_TEST_TMPDIR/m9.npy" > "$BATS_TEST_TMPDIR/m9.npy.gz"
    a=$(matwin -l 4 < "$BATS_TEST_TMPDIR/m9.npy" | od -An -tx1)
    b=$(matwin -l 4 - < "$BATS_TEST_TMPDIR/m9.npy.gz" | od -An -tx1)
    c=$(matwin -l 4 "$BATS_TEST_TMPDIR/m9.npy" | od -An -tx1)
    [ "$a" = "$b" ] && [ "$a" = "$c" ]
}

@test "matwin: a matrix of no rows is an error and writes nothing" {
    need_numpy
    "$PYTHON" -c "import numpy as np; np.save('$BATS_TEST_TMPDIR/e.npy', np.zeros((0, 3)))"
    run matwin -o "$BATS_TEST_TMPDIR/o.npy" -s "$BATS_TEST_TMPDIR/s.npy" "$BATS_TEST_TMPDIR/e.npy"
    expect_error 1 "matwin: $BATS_TEST_TMPDIR/e.npy: The motion has no frames, so it has no window."
    [ ! -e "$BATS_TEST_TMPDIR/o.npy" ] && [ ! -e "$BATS_TEST_TMPDIR/s.npy" ]
}

@test "matwin: bad input: a missing file, not .npy, a truncated body" {
    run matwin "$BATS_TEST_TMPDIR/nope.npy"
    expect_error 1 "matwin: $BATS_TEST_TMPDIR/nope.npy"
    printf 'hello\n' > "$BATS_TEST_TMPDIR/t.txt"
    run matwin "$BATS_TEST_TMPDIR/t.txt"
    expect_error 1 "matwin: $BATS_TEST_TMPDIR/t.txt"
    rows 9
    head -c 100 "$BATS_TEST_TMPDIR/m9.npy" > "$BATS_TEST_TMPDIR/cut.npy"
    run matwin -o "$BATS_TEST_TMPDIR/o.npy" "$BATS_TEST_TMPDIR/cut.npy"
    expect_error 1 "matwin: $BATS_TEST_TMPDIR/cut.npy"
    [ ! -e "$BATS_TEST_TMPDIR/o.npy" ]
}

@test "matwin: a stream of several matrices: the first is cut, a warning names the rest" {
    rows 9
    rows 3
    cat "$BATS_TEST_TMPDIR/m9.npy" "$BATS_TEST_TMPDIR/m3.npy" > "$BATS_TEST_TMPDIR/two.npy"
    run --separate-stderr matwin -l 4 -p 2 -s "$BATS_TEST_TMPDIR/s.npy" "$BATS_TEST_TMPDIR/two.npy"
    expect_status 0
    [[ "$stderr" == "matwin: "*"warning"* ]]
    run spans "$BATS_TEST_TMPDIR/s.npy"
    [ "$output" = $'0 4\n2 6\n4 8\n5 9' ]
}

@test "matwin: a failed write is an error and leaves no spans file" {
    rows 9
    run matwin -s "$BATS_TEST_TMPDIR/s.npy" -o /dev/full "$BATS_TEST_TMPDIR/m9.npy"
    expect_error 1 "matwin: "
    [ ! -e "$BATS_TEST_TMPDIR/s.npy" ]
    run matwin -s /dev/full "$BATS_TEST_TMPDIR/m9.npy"
    expect_status 1 "matwin: /dev/full"
    run matwin -s "$BATS_TEST_TMPDIR/no/such/dir/s.npy" -o "$BATS_TEST_TMPDIR/w.npy" "$BATS_TEST_TMPDIR/m9.npy"
    [ ! -e "$BATS_TEST_TMPDIR/w.npy" ]
    run matwin -s "$BATS_TEST_TMPDIR/no/such/dir/s.npy" "$BATS_TEST_TMPDIR/m9.npy"
    [ -z "$output" ] || [[ "$output" != *NUMPY* ]]
    expect_error 1 "matwin: $BATS_TEST_TMPDIR/no/such/dir/s.npy"
}

@test "matwin: same input and options, byte-identical output" {
    rows 100
    a=$(matwin -l 7 -p 3 "$BATS_TEST_TMPDIR/m100.npy" | md5sum)
    b=$(matwin -l 7 -p 3 "$BATS_TEST_TMPDIR/m100.npy" | md5sum)
    [ "$a" = "$b" ]
}

@test "window library: spans, source spans and seconds, with their errors" {
    run "$UNIT/test_window" spans 9 4 2 short
    [ "$output" = $'0 4\n2 6\n4 8\n6 9' ]
    run "$UNIT/test_window" spans 0 4 2 end
    expect_status 1 "error: The motion has no frames, so it has no window."
    run "$UNIT/test_window" spans 5 4 0 end
    expect_status 1 "error: A window of 4 frames every 0 frames is not a window; both must be at least 1."
    run "$UNIT/test_window" source 2 5 3
    [ "$output" = "6 13" ]
    run "$UNIT/test_window" source 3 3 1
    expect_status 1 "error: The window [3, 3) holds no frame."
    run "$UNIT/test_window" source 0 1 0
    expect_status 1 "error: A stride of 0 source frames per row is not a stride."
    run "$UNIT/test_window" source 0 9007199254740993 1
    expect_status 1 "is past 2^53 source frames."
    run "$UNIT/test_window" seconds 2 0.0083333 4 100
    [ "$output" = 60 ]
    run "$UNIT/test_window" seconds -1 1 1 10
    expect_status 1 "error: A duration of -1 seconds is not a positive time."
    run "$UNIT/test_window" seconds 1 0 1 10
    expect_status 1 "error: A frame time of 0 seconds is not a positive time."
    run "$UNIT/test_window" seconds 1 1 0 10
    expect_status 1 "error: A stride of 0 source frames per row is not a stride."
    run "$UNIT/test_window" seconds 100 1 1 10
    expect_status 1 "error: 100 seconds at 1 seconds a row is more than 10 rows."
}

@test "window library: entry names NAME@START-END are parsed strictly" {
    run "$UNIT/test_window" parse take@0-240 take@240-0 take@5-5 @1-2 a@1-2x a@-2 a@1- b@c@3-40 a@01-2 a@99999999999999999999-1 plain
    [ "$output" = $'4 0 240\nno\nno\nno\nno\nno\nno\n3 3 40\n1 1 2\nno\nno' ]
}

@test "window library: suppression keeps the best window of each run of overlapping windows of a take" {
    run "$UNIT/test_window" suppress t@0-10 t@5-15 u@5-15 t@10-20 plain t@9-11 t@20-30 t@19-21 plain
    expect_status 0
    [ "$output" = $'t@0-10\nu@5-15\nt@10-20\nplain\nt@20-30\nplain' ]
    run "$UNIT/test_window" suppress
    [ -z "$output" ]
}
