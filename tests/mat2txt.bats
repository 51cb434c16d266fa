#!/usr/bin/env bats
# mat2txt: .npy matrices (and streams) to whitespace-separated text.
load common

N="$DATA/npy"

@test "mat2txt: --help prints the usage on stdout and exits 0" {
    run mat2txt --help
    expect_status 0 "Usage: mat2txt [OPTION]... [FILE]"
    [[ "$output" == *"--precision=DIGITS"* && "$output" == *"--delimiter=SEP"* ]]
    run mat2txt -h
    expect_status 0 "Usage: mat2txt"
}

@test "mat2txt: --version names the program and the package" {
    run mat2txt --version
    expect_status 0 "mat2txt (mocapidx) "
}

@test "mat2txt: an unknown option is a usage error with the hint" {
    run mat2txt --bogus
    expect_status 2 "Try 'mat2txt --help' for more information."
    [[ "$output" != *Usage:* ]]
}

@test "mat2txt: -p outside 1..17 or not a number is a usage error" {
    run mat2txt -p 0 "$N/f8-2x3.npy"
    expect_status 2 "mat2txt: -p must be between 1 and 17, not 0."
    run mat2txt -p 18 "$N/f8-2x3.npy"
    expect_status 2 "between 1 and 17"
    run mat2txt -p 3x "$N/f8-2x3.npy"
    expect_status 2 "mat2txt: -p takes a whole number, not '3x'."
}

@test "mat2txt: an empty delimiter or one with a line break is a usage error" {
    run mat2txt -d '' "$N/f8-2x3.npy"
    expect_status 2 "mat2txt: -d takes a non-empty delimiter without line breaks."
    run mat2txt -d $'a\nb' "$N/f8-2x3.npy"
    expect_status 2 "-d takes a non-empty delimiter"
}

@test "mat2txt: two operands are a usage error" {
    run mat2txt "$N/f8-2x3.npy" "$N/1d.npy"
    expect_status 2 "Too many operands: '$N/1d.npy'"
}

@test "mat2txt: %.17g by default, so every double reads back exactly" {
    printf '0.1 0.2 0.30000000000000004\n1e-310 -0 123456789012345678\n' | txt2mat > "$BATS_TEST_TMPDIR/a.npy"
    run mat2txt "$BATS_TEST_TMPDIR/a.npy"
    expect_status 0
    [ "$output" = $'0.10000000000000001 0.20000000000000001 0.30000000000000004\n9.9999999999999694e-311 -0 1.2345678901234568e+17' ]
    mat2txt "$BATS_TEST_TMPDIR/a.npy" | txt2mat | cmp - "$BATS_TEST_TMPDIR/a.npy"
}

@test "mat2txt: -p sets the significant digits" {
    printf '3.14159265358979 -2.6e-7\n' | txt2mat > "$BATS_TEST_TMPDIR/a.npy"
    run mat2txt -p 3 "$BATS_TEST_TMPDIR/a.npy"
    [ "$output" = "3.14 -2.6e-07" ]
    run mat2txt --precision=1 "$BATS_TEST_TMPDIR/a.npy"
    [ "$output" = "3 -3e-07" ]
}

@test "mat2txt: -d sets the delimiter; '\\t' is a tab" {
    run mat2txt -d , "$N/f8-2x3.npy"
    [ "$output" = $'1,2,3\n4,5,6.5' ]
    run mat2txt -d '\t' "$N/f8-2x3.npy"
    [ "$output" = $'1\t2\t3\n4\t5\t6.5' ]
    run mat2txt --delimiter=' | ' "$N/f8-2x3.npy"
    [ "$output" = $'1 | 2 | 3\n4 | 5 | 6.5' ]
}

@test "mat2txt: a stream prints with one blank line between matrices" {
    run mat2txt "$N/stream3.npy"
    expect_status 0
    [ "$output" = $'1 2\n\n3 4\n5 6\n\n7\n8\n9' ]
}

@test "mat2txt: a stream survives mat2txt | txt2mat -s byte for byte" {
    mat2txt "$N/stream3.npy" | txt2mat -s | cmp - "$N/stream3.npy"
}

@test "mat2txt: reads standard input for no operand and for '-'" {
    run sh -c "mat2txt < '$N/f8-2x3.npy'"
    [ "$output" = $'1 2 3\n4 5 6.5' ]
    run sh -c "mat2txt - < '$N/f8-2x3.npy'"
    [ "$output" = $'1 2 3\n4 5 6.5' ]
}

@test "mat2txt: a bad array on stdin is reported as standard input" {
    run sh -c "mat2txt < '$N/i4.npy'"
    expect_error 1 "mat2txt: (standard input): The array's dtype '<i4' is not supported"
}

@test "mat2txt: a bad second array of a stream names its position" {
    cat "$N/f8-2x3.npy" "$N/nan.npy" > "$BATS_TEST_TMPDIR/s.npy"
    run mat2txt -o "$BATS_TEST_TMPDIR/out.txt" "$BATS_TEST_TMPDIR/s.npy"
    expect_error 1 "mat2txt: $BATS_TEST_TMPDIR/s.npy: Array 2 of the stream: The array holds NaN at row 1, column 0"
    [ ! -e "$BATS_TEST_TMPDIR/out.txt" ]
}

@test "mat2txt: -o writes the file and leaves no temporary behind" {
    run mat2txt -o "$BATS_TEST_TMPDIR/out.txt" "$N/f8-2x3.npy"
    expect_status 0
    [ -z "$output" ]
    [ "$(cat "$BATS_TEST_TMPDIR/out.txt")" = $'1 2 3\n4 5 6.5' ]
    [ "$(ls -A "$BATS_TEST_TMPDIR")" = out.txt ]
}

@test "mat2txt: a failure never touches an existing -o file" {
    echo keep > "$BATS_TEST_TMPDIR/out.txt"
    run mat2txt -o "$BATS_TEST_TMPDIR/out.txt" "$N/truncated-body.npy"
    expect_error 1 "The array is truncated"
    [ "$(cat "$BATS_TEST_TMPDIR/out.txt")" = keep ]
    [ "$(ls -A "$BATS_TEST_TMPDIR")" = out.txt ]
}

@test "mat2txt: a missing input file is an error naming it" {
    run mat2txt "$BATS_TEST_TMPDIR/nope.npy"
    expect_error 1 "mat2txt: $BATS_TEST_TMPDIR/nope.npy: Cannot open the file: No such file or directory."
}

@test "mat2txt: -o into a missing directory is an error" {
    run mat2txt -o "$BATS_TEST_TMPDIR/no/such/dir/x.txt" "$N/f8-2x3.npy"
    expect_error 1 "Cannot create a file beside the output"
}

@test "mat2txt: a write error (disk full) is reported, exit 1" {
    [ -w /dev/full ] || skip "/dev/full not available"
    run sh -c "mat2txt '$N/f8-2x3.npy' > /dev/full"
    expect_error 1 "mat2txt: Cannot write to standard output: No space left on device."
}

@test "mat2txt: with numpy, the text equals numpy.savetxt('%.17g') and loadtxt reads it exactly" {
    need_numpy
    "$PYTHON" -c '
import sys, numpy as np
a = np.random.default_rng(3).standard_normal((50, 93)) * 1e5
np.save(sys.argv[1] + "/a.npy", a)
np.savetxt(sys.argv[1] + "/want.txt", a, fmt="%.17g", delimiter="\t")' "$BATS_TEST_TMPDIR"
    mat2txt -d '\t' "$BATS_TEST_TMPDIR/a.npy" > "$BATS_TEST_TMPDIR/got.txt"
    cmp "$BATS_TEST_TMPDIR/got.txt" "$BATS_TEST_TMPDIR/want.txt"
    run "$PYTHON" -c '
import sys, numpy as np
assert (np.loadtxt(sys.argv[1] + "/got.txt") == np.load(sys.argv[1] + "/a.npy")).all()
print("ok")' "$BATS_TEST_TMPDIR"
    [ "$output" = ok ]
}
