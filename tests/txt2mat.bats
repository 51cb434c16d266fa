#!/usr/bin/env bats
# txt2mat: whitespace-separated text to a .npy matrix (or stream).
load common

T="$DATA/text"

@test "txt2mat: --help prints the usage on stdout and exits 0" {
    run txt2mat --help
    expect_status 0 "Usage: txt2mat [OPTION]... [FILE]"
    [[ "$output" == *"--split"* && "$output" == *"--output=FILE"* ]]
}

@test "txt2mat: --version names the program and the package" {
    run txt2mat --version
    expect_status 0 "txt2mat (mocapidx) "
}

@test "txt2mat: an unknown option or two operands are usage errors" {
    run txt2mat -x
    expect_status 2 "Try 'txt2mat --help' for more information."
    run txt2mat "$T/mixed.txt" "$T/two.txt"
    expect_status 2 "txt2mat: Too many operands: '$T/two.txt'; give at most one FILE."
}

@test "txt2mat: spaces, tabs, CRLF, comments, blank lines and signs are read" {
    run sh -c "txt2mat '$T/mixed.txt' | mat2txt"
    expect_status 0
    [ "$output" = $'1 2 3 4\n5 6 7 8\n-0.94999999999999996 10 11.25 100' ]
}

@test "txt2mat: gzip-compressed text is read transparently" {
    txt2mat "$T/mixed.txt" > "$BATS_TEST_TMPDIR/a.npy"
    txt2mat "$T/mixed.txt.gz" | cmp - "$BATS_TEST_TMPDIR/a.npy"
}

@test "txt2mat: reads standard input for no operand and for '-'" {
    run sh -c "printf '1 2\n' | txt2mat | mat2txt"
    [ "$output" = "1 2" ]
    run sh -c "printf '3\n4\n' | txt2mat - | mat2txt"
    [ "$output" = $'3\n4' ]
}

@test "txt2mat: a last line without a newline is read" {
    run sh -c "printf '1 2\n3 4' | txt2mat | mat2txt"
    [ "$output" = $'1 2\n3 4' ]
}

@test "txt2mat: without -s blank lines are skipped, so blocks join into one matrix" {
    run sh -c "printf '1 2\n\n3 4\n' | txt2mat | mat2txt"
    [ "$output" = $'1 2\n3 4' ]
}

@test "txt2mat: -s writes one array per blank-line-separated block" {
    run sh -c "txt2mat -s '$T/two.txt' | mat2txt"
    expect_status 0
    [ "$output" = $'1 2 3\n4 5 6\n\n7 8\n9 10\n11 12' ]
    run "$UNIT/test_npy" read /dev/stdin < <(txt2mat --split "$T/two.txt")
    [ "$output" = $'2 x 3: 1 2 3 4 5 6\n3 x 2: 7 8 9 10 11 12\nend' ]
}

@test "txt2mat: without -s, blocks of different widths are a ragged-row error" {
    run txt2mat "$T/two.txt"
    expect_error 1 "txt2mat: $T/two.txt:5: This row has 2 numbers, but the first row (line 1) has 3."
}

@test "txt2mat: a ragged row is an error with its line number" {
    run txt2mat "$T/ragged.txt"
    expect_error 1 "txt2mat: $T/ragged.txt:3: This row has 2 numbers, but the first row (line 1) has 3."
}

@test "txt2mat: a bad number is quoted with its line and field" {
    run sh -c "printf '1 2\n3 4\n5 abc\n' | txt2mat"
    expect_error 1 "txt2mat: (standard input):3: Field 2, 'abc', is not a number."
    run sh -c "printf '1;2\n' | txt2mat"
    expect_error 1 "txt2mat: (standard input):1: Field 1, '1;2', is not a number."
    run sh -c "printf '0x1F\n' | txt2mat"
    expect_error 1 "Field 1, '0x1F', is not a number."
}

@test "txt2mat: NaN and infinities are rejected" {
    run sh -c "printf '1 NaN\n' | txt2mat"
    expect_error 1 "txt2mat: (standard input):1: Field 2, 'NaN', is not a finite number; NaN and infinities are not accepted."
    run sh -c "printf '1\n-inf\n' | txt2mat"
    expect_error 1 "(standard input):2: Field 1, '-inf', is not a finite number"
}

@test "txt2mat: a number beyond the double range is rejected; underflow is kept" {
    run sh -c "printf '1e309\n' | txt2mat"
    expect_error 1 "Field 1, '1e309', is out of the range of double-precision numbers."
    run sh -c "printf '1e-320\n' | txt2mat | mat2txt"
    expect_status 0
    [ "$output" = "9.9998886718268301e-321" ]
}

@test "txt2mat: empty or comment-only input is an error, no output" {
    run sh -c ": | txt2mat"
    expect_error 1 "txt2mat: (standard input): The input holds no numbers; there is no matrix to write."
    run txt2mat -o "$BATS_TEST_TMPDIR/x.npy" - < <(printf '# only\n\n  \n')
    expect_error 1 "The input holds no numbers"
    [ ! -e "$BATS_TEST_TMPDIR/x.npy" ]
}

@test "txt2mat: a NUL byte is an error (not a text file)" {
    run sh -c "printf '1 2\n3\0004\n' | txt2mat"
    expect_error 1 "(standard input):2: The line holds a NUL byte"
}

@test "txt2mat: a line longer than 16 MiB is an error with its number" {
    run sh -c "{ echo 1; head -c 17000000 /dev/zero | tr '\0' 1; echo; } | txt2mat"
    expect_error 1 "txt2mat: (standard input):2: The line is longer than 16777216 bytes."
}

@test "txt2mat: -o writes atomically; a failure leaves an existing file alone" {
    txt2mat -o "$BATS_TEST_TMPDIR/a.npy" "$T/mixed.txt"
    run mat2txt "$BATS_TEST_TMPDIR/a.npy"
    [ "${lines[0]}" = "1 2 3 4" ]
    cp "$BATS_TEST_TMPDIR/a.npy" "$BATS_TEST_TMPDIR/keep.npy"
    run txt2mat -o "$BATS_TEST_TMPDIR/a.npy" "$T/ragged.txt"
    expect_error 1 "This row has 2 numbers"
    cmp "$BATS_TEST_TMPDIR/a.npy" "$BATS_TEST_TMPDIR/keep.npy"
    [ "$(ls -A "$BATS_TEST_TMPDIR" | sort | tr '\n' ' ')" = "a.npy keep.npy " ]
}

@test "txt2mat: a missing input file is an error naming it" {
    run txt2mat "$BATS_TEST_TMPDIR/none.txt"
    expect_error 1 "txt2mat: $BATS_TEST_TMPDIR/none.txt: Cannot open the file: No such file or directory."
}

@test "txt2mat: a write error (disk full) is reported, exit 1" {
    [ -w /dev/full ] || skip "/dev/full not available"
    run sh -c "txt2mat '$T/mixed.txt' > /dev/full"
    expect_error 1 "txt2mat: Cannot write to standard output: No space left on device."
}

@test "txt2mat: the library-level text checks pass" {
    run "$UNIT/test_npy" text
    expect_status 0 "ok: text"
}

@test "txt2mat: with numpy, output equals numpy.loadtxt of the same text" {
    need_numpy
    "$PYTHON" -c '
import sys, numpy as np
rng = np.random.default_rng(11)
a = rng.standard_normal((40, 93)) * 10.0 ** rng.integers(-8, 8, (40, 93))
np.savetxt(sys.argv[1] + "/a.txt", a, fmt="%.10e", header="made by numpy.savetxt")' "$BATS_TEST_TMPDIR"
    txt2mat -o "$BATS_TEST_TMPDIR/a.npy" "$BATS_TEST_TMPDIR/a.txt"
    run "$PYTHON" -c '
import sys, numpy as np
got, want = np.load(sys.argv[1] + "/a.npy"), np.loadtxt(sys.argv[1] + "/a.txt")
assert got.shape == want.shape == (40, 93) and (got == want).all()
print("ok")' "$BATS_TEST_TMPDIR"
    [ "$output" = ok ]
}
