#!/usr/bin/env bats
# pcavec: the first principal axes of a matrix's rows.
load common

P="$DATA/pca"

# Write text rows ($1) as the .npy file $2.
mat() { printf "$1" | txt2mat -o "$2"; }

@test "pcavec: --help prints the usage on stdout and exits 0" {
    run pcavec --help
    expect_status 0 "Usage: pcavec [OPTION]... [FILE]"
    for o in --axes=K --shares --summary=LIST --frame-time=S --bins=N --kappa=K --verbose --output=FILE --version; do
        [[ "$output" == *"$o"* ]] || { echo "help lacks $o"; return 1; }
    done
}

@test "pcavec: --version names the program and the package" {
    run pcavec --version
    expect_status 0 "pcavec (mocapidx) "
}

@test "pcavec: bad options are usage errors (exit 2, the hint, no output)" {
    run pcavec --nope
    expect_status 2 "Try 'pcavec --help' for more information."
    run pcavec -k 0 "$P/line.npy"
    expect_status 2 "pcavec: -k must be between 1 and 100000, not 0."
    run pcavec -k two "$P/line.npy"
    expect_status 2 "pcavec: -k takes a whole number, not 'two'."
    run pcavec "$P/line.npy" "$P/line.npy"
    expect_status 2 "Too many operands"
}

@test "pcavec: points on a line give that line's direction, canonical sign" {
    run sh -c "pcavec '$P/line.npy' | mat2txt -p 15"
    expect_status 0
    [ "$output" = "0.6 0.8" ]
    # The same points listed backwards and negated: same axis.
    run sh -c "mat2txt '$P/line.npy' | awk '{print -\$1, -\$2}' | tac | txt2mat | pcavec | mat2txt -p 15"
    [ "$output" = "0.6 0.8" ]
}

@test "pcavec: the sign is canonical: the largest-magnitude component is positive" {
    # Points along (1, -3): the axis is (-1, 3)/sqrt(10), not (1, -3)/sqrt(10).
    mat '0 0\n1 -3\n2 -6\n-1 3\n' "$BATS_TEST_TMPDIR/a.npy"
    run sh -c "pcavec '$BATS_TEST_TMPDIR/a.npy' | mat2txt -p 12"
    [ "$output" = "-0.316227766017 0.948683298051" ]
}

@test "pcavec: -k 3 on +-3e1, +-2e2, +-1e3 gives the axes in order of variance" {
    run sh -c "pcavec -k 3 '$P/aniso.npy' | mat2txt"
    expect_status 0
    [ "$output" = $'1 0 0\n0 1 0\n0 0 1' ]
}

@test "pcavec: -v prints each axis' share of the variance on stderr" {
    run sh -c "pcavec -v -k 3 -o '$BATS_TEST_TMPDIR/o.npy' '$P/aniso.npy'"
    expect_status 0
    [ "$output" = $'pcavec: axis 1: 64.3% of the variance\npcavec: axis 2: 28.6% of the variance\npcavec: axis 3: 7.1% of the variance' ]
    run sh -c "pcavec --verbose '$P/aniso.npy' 2>&1 >/dev/null"
    [ "$output" = "pcavec: axis 1: 64.3% of the variance" ]
}

@test "pcavec: without -v nothing goes to stderr" {
    run sh -c "pcavec -k 2 '$P/aniso.npy' 2>&1 >/dev/null"
    expect_status 0
    [ -z "$output" ]
}

@test "pcavec: -s appends the 1 x k shares as a second array of the stream" {
    run "$UNIT/test_npy" read /dev/stdin < <(pcavec -s -k 2 "$P/aniso.npy")
    expect_status 0
    [ "${lines[0]}" = "2 x 3: 1 0 0 0 1 0" ]
    [[ "${lines[1]}" == "1 x 2: "* && "${lines[2]}" == end ]]
    run sh -c "pcavec --shares -k 3 '$P/aniso.npy' | mat2txt -p 15"
    [ "$output" = $'1 0 0\n0 1 0\n0 0 1\n\n0.642857142857143 0.285714285714286 0.0714285714285714' ]
}

@test "pcavec: fewer rows than columns (4 x 6) works" {
    run sh -c "pcavec -s -k 2 '$P/wide.npy' | mat2txt -p 15"
    expect_status 0
    [ "$output" = $'1 0 0 0 0 0\n0 0 0 1 0 0\n\n0.9 0.1' ]
}

@test "pcavec: one column gives the axis (1)" {
    mat '5\n-1\n2\n' "$BATS_TEST_TMPDIR/a.npy"
    run sh -c "pcavec -s '$BATS_TEST_TMPDIR/a.npy' | mat2txt"
    [ "$output" = $'1\n\n1' ]
}

@test "pcavec: a single row is an error" {
    mat '1 2 3\n' "$BATS_TEST_TMPDIR/a.npy"
    run pcavec -o "$BATS_TEST_TMPDIR/o.npy" "$BATS_TEST_TMPDIR/a.npy"
    expect_error 1 "pcavec: $BATS_TEST_TMPDIR/a.npy: The input has a single row; it has no variance, so no principal axis can be found."
    [ ! -e "$BATS_TEST_TMPDIR/o.npy" ]
}

@test "pcavec: constant input is an error, even when averaging would round" {
    mat '0.1 7\n0.1 7\n0.1 7\n' "$BATS_TEST_TMPDIR/a.npy"
    run pcavec "$BATS_TEST_TMPDIR/a.npy"
    expect_error 1 "All 3 rows of the input are equal; with no variance there is no principal axis."
}

@test "pcavec: -k beyond the directions of variance is an error naming both" {
    run pcavec -k 2 "$P/line.npy"
    expect_error 1 "pcavec: $P/line.npy: 2 principal axes were asked for, but the 6 x 2 input varies along only 1."
    run pcavec -k 4 "$P/aniso.npy"
    expect_error 1 "4 principal axes were asked for, but the 6 x 3 input varies along only 3."
    run pcavec -k 4 "$P/wide.npy"
    expect_error 1 "the 4 x 6 input varies along only 2."
}

@test "pcavec: a 0 x 3 matrix is an error" {
    run pcavec "$DATA/npy/empty-0x3.npy"
    expect_error 1 "The input is a 0 x 3 matrix; principal axes need rows and columns."
}

@test "pcavec: bad or empty input is an error from the matrix reader" {
    run pcavec "$DATA/npy/nan.npy"
    expect_error 1 "pcavec: $DATA/npy/nan.npy: The array holds NaN"
    run sh -c ": | pcavec"
    expect_error 1 "pcavec: (standard input): The input is empty; a .npy matrix was expected."
    run pcavec "$BATS_TEST_TMPDIR/missing.npy"
    expect_error 1 "Cannot open the file: No such file or directory."
}

@test "pcavec: a stream of arrays is a stream of motions: one result each, in order" {
    T=$BATS_TEST_TMPDIR
    pcavec "$P/line.npy" > "$T/r1.npy"
    pcavec "$P/aniso.npy" > "$T/r2.npy"
    cat "$P/line.npy" "$P/aniso.npy" > "$T/two.npy"
    run pcavec "$T/two.npy" -o "$T/out2.npy"
    expect_status 0
    [ -z "$output" ]
    cat "$T/r1.npy" "$T/r2.npy" | cmp - "$T/out2.npy"
    cat "$P/aniso.npy" "$P/line.npy" "$P/aniso.npy" | pcavec > "$T/out3.npy"
    cat "$T/r2.npy" "$T/r1.npy" "$T/r2.npy" | cmp - "$T/out3.npy"
    run sh -c "mat2txt -p 15 '$T/out2.npy' | head -n 1"
    [ "$output" = "0.6 0.8" ]
}

@test "pcavec: a stream with -s and -v: each result's axes then its shares, in order" {
    T=$BATS_TEST_TMPDIR
    cat "$P/line.npy" "$P/aniso.npy" > "$T/two.npy"
    pcavec -s "$P/line.npy" > "$T/s1.npy"
    pcavec -s "$P/aniso.npy" > "$T/s2.npy"
    pcavec -s "$T/two.npy" | cmp - <(cat "$T/s1.npy" "$T/s2.npy")
    run --separate-stderr pcavec -v "$T/two.npy"
    expect_status 0
    [ "${#stderr_lines[@]}" -eq 2 ]
    [ "${stderr_lines[0]}" = "$(pcavec -v "$P/line.npy" 2>&1 >/dev/null)" ]
    [ "${stderr_lines[1]}" = "$(pcavec -v "$P/aniso.npy" 2>&1 >/dev/null)" ]
}

@test "pcavec: a bad array after the first is named by its position; no output file" {
    T=$BATS_TEST_TMPDIR
    cat "$P/line.npy" "$DATA/npy/nan.npy" > "$T/bad2.npy"
    run pcavec -o "$T/out.npy" "$T/bad2.npy"
    expect_error 1 "pcavec: $T/bad2.npy: Array 2 of the stream: The array holds NaN"
    [ ! -e "$T/out.npy" ]
    cat "$P/line.npy" "$P/aniso.npy" "$DATA/npy/truncated-body.npy" > "$T/bad3.npy"
    run pcavec -o "$T/out.npy" "$T/bad3.npy"
    expect_error 1 "pcavec: $T/bad3.npy: Array 3 of the stream: The array is truncated"
    [ ! -e "$T/out.npy" ]
    # What fails in the computation is named by position too.
    cat "$P/aniso.npy" "$P/line.npy" > "$T/rank.npy"
    run pcavec -k 2 -o "$T/out.npy" "$T/rank.npy"
    expect_error 1 "pcavec: $T/rank.npy: Array 2 of the stream: 2 principal axes were asked for"
    [ ! -e "$T/out.npy" ]
    run sh -c ": | pcavec -o '$T/out.npy'"
    expect_error 1 "pcavec: (standard input): The input is empty; a .npy matrix was expected."
    [ ! -e "$T/out.npy" ]
}

@test "pcavec: a BVH file where a .npy is expected says to run bvh2ang first" {
    T=$BATS_TEST_TMPDIR
    msg="This is a BVH file, not a .npy matrix; convert it first with bvh2ang (or scripts/pipeline)."
    run pcavec "$DATA/bvh/small.bvh"
    expect_error 1 "pcavec: $DATA/bvh/small.bvh: $msg"
    printf '\357\273\277\r\n  \n' | cat - "$DATA/bvh/small.bvh" | gzip > "$T/bom.bvh.gz"
    run pcavec "$T/bom.bvh.gz"
    expect_error 1 "$msg"
    # Not every non-.npy input is a BVH file.
    printf 'HIERARCH' > "$T/short"
    run pcavec "$T/short"
    expect_error 1 "This is not a .npy array"
    run pcavec "$DATA/npy/bad-magic.npy"
    expect_error 1 "This is not a .npy array"
}

@test "pcavec: reads stdin ('-' or none) and gzip input" {
    want=$(pcavec "$P/aniso.npy" | od -An -tx1)
    [ "$(pcavec < "$P/aniso.npy" | od -An -tx1)" = "$want" ]
    [ "$(pcavec - < "$P/aniso.npy" | od -An -tx1)" = "$want" ]
    [ "$(gzip -c "$P/aniso.npy" | pcavec | od -An -tx1)" = "$want" ]
}

@test "pcavec: -o writes the file atomically; a failure leaves an old file alone" {
    pcavec -o "$BATS_TEST_TMPDIR/o.npy" "$P/aniso.npy"
    pcavec "$P/aniso.npy" | cmp - "$BATS_TEST_TMPDIR/o.npy"
    run pcavec -k 9 -o "$BATS_TEST_TMPDIR/o.npy" "$P/aniso.npy"
    expect_error 1 "varies along only 3"
    pcavec "$P/aniso.npy" | cmp - "$BATS_TEST_TMPDIR/o.npy"
    [ "$(ls -A "$BATS_TEST_TMPDIR")" = o.npy ]
}

@test "pcavec: a write error (disk full) is reported, exit 1" {
    [ -w /dev/full ] || skip "/dev/full not available"
    run sh -c "pcavec '$P/aniso.npy' > /dev/full"
    expect_error 1 "pcavec: Cannot write to standard output: No space left on device."
}

@test "pcavec: the same input gives byte-identical output" {
    a=$(pcavec -s -k 5 "$P/som10x10.npy" | od -An -tx1)
    b=$(pcavec -s -k 5 "$P/som10x10.npy" | od -An -tx1)
    [ "$a" = "$b" ]
}

@test "pcavec: library: known axes, canonical signs, every error" {
    run "$UNIT/test_pca" known
    expect_status 0 "ok: known axes"
    run "$UNIT/test_pca" sign
    expect_status 0 "ok: signs"
    run "$UNIT/test_pca" errors
    expect_status 0 "ok: errors"
    run "$UNIT/test_pca" stats
    expect_status 0 "ok: stats"
}

@test "pcavec: --summary writes the column means and standard deviations, in the order listed" {
    # columns: 1 2 3 6 (mean 3, sd sqrt(3.5)), constant 5, -4 4 -4 4 (mean 0, sd 4)
    mat '1 5 -4\n2 5 4\n3 5 -4\n6 5 4\n' "$BATS_TEST_TMPDIR/m.npy"
    run sh -c "pcavec --summary=mean,std '$BATS_TEST_TMPDIR/m.npy' | mat2txt -p 12"
    expect_status 0
    [ "$output" = $'3 5 0\n1.87082869339 0 4' ]
    run sh -c "pcavec --summary=std,mean '$BATS_TEST_TMPDIR/m.npy' | mat2txt -p 12"
    [ "$output" = $'1.87082869339 0 4\n3 5 0' ]
    run sh -c "pcavec --summary=std '$BATS_TEST_TMPDIR/m.npy' | mat2txt -p 12"
    [ "$output" = "1.87082869339 0 4" ]
    # axes among them: the -k axes at their place; axes alone is the default
    run sh -c "pcavec --summary=std,axes -k 3 '$P/aniso.npy' | mat2txt -p 12"
    expect_status 0
    [ "$output" = $'1.73205080757 1.15470053838 0.57735026919\n1 0 0\n0 1 0\n0 0 1' ]
    [ "$(pcavec --summary=axes -k 2 "$P/aniso.npy" | od -An -tx1)" = "$(pcavec -k 2 "$P/aniso.npy" | od -An -tx1)" ]
    # without axes no principal axis is needed: a rank-1 input takes -k 5
    run sh -c "pcavec -k 5 --summary=mean '$P/line.npy' | mat2txt -p 12"
    expect_status 0
}

@test "pcavec: --summary errors: unknown or repeated names, -s, zero rows" {
    run pcavec --summary=mean,median "$P/line.npy"
    expect_status 2 "pcavec: --summary takes a comma list of axes, mean, std and drms, or dirhist alone, not 'mean,median'."
    run pcavec --summary= "$P/line.npy"
    expect_status 2 "pcavec: --summary takes a comma list of axes, mean, std and drms, or dirhist alone, not ''."
    run pcavec --summary=mean, "$P/line.npy"
    expect_status 2 "pcavec: --summary takes a comma list of axes, mean, std and drms, or dirhist alone, not 'mean,'."
    run pcavec --summary=std,mean,std "$P/line.npy"
    expect_status 2 "pcavec: --summary lists 'std' twice in 'std,mean,std'."
    run pcavec -s --summary=mean,std "$P/line.npy"
    expect_status 2 "pcavec: -s writes the axes' variance shares; it needs --summary=axes alone."
    mat '1 -1\n-1 1\n' "$BATS_TEST_TMPDIR/z.npy"
    run pcavec --summary=mean -o "$BATS_TEST_TMPDIR/out.npy" "$BATS_TEST_TMPDIR/z.npy"
    expect_error 1 "pcavec: $BATS_TEST_TMPDIR/z.npy: Every column mean of the 2 x 2 input is 0; a zero mean row has no direction to index."
    [ ! -e "$BATS_TEST_TMPDIR/out.npy" ]
    mat '1 2\n1 2\n1 2\n' "$BATS_TEST_TMPDIR/c.npy"
    run pcavec --summary=mean,std "$BATS_TEST_TMPDIR/c.npy"
    expect_error 1 "pcavec: $BATS_TEST_TMPDIR/c.npy: All 3 rows of the input are equal; their spread is a zero row, which has no direction to index."
    mat '1 2\n' "$BATS_TEST_TMPDIR/one.npy"
    run pcavec --summary=std "$BATS_TEST_TMPDIR/one.npy"
    expect_error 1 "pcavec: $BATS_TEST_TMPDIR/one.npy: The input has a single row, so its spread is a zero row, which has no direction to index."
    run sh -c "pcavec --summary=mean '$BATS_TEST_TMPDIR/one.npy' | mat2txt"
    expect_status 0 "1 2"
}

@test "pcavec: --summary=drms is the size of the row-to-row differences, per row or per second with -t" {
    # differences: 1 1 3 (root mean square sqrt(11/3)), 0 0 0, 8 -8 8 (8)
    mat '1 5 -4\n2 5 4\n3 5 -4\n6 5 4\n' "$BATS_TEST_TMPDIR/m.npy"
    run sh -c "pcavec --summary=drms '$BATS_TEST_TMPDIR/m.npy' | mat2txt -p 12"
    expect_status 0
    [ "$output" = "1.91485421551 0 8" ]
    # -t: seconds between rows; the row becomes per second (here x 2)
    run sh -c "pcavec --summary=mean,drms,std -t 0.5 '$BATS_TEST_TMPDIR/m.npy' | mat2txt -p 12"
    expect_status 0
    [ "$output" = $'3 5 0\n3.82970843103 0 16\n1.87082869339 0 4' ]
    run sh -c "pcavec --summary=drms --frame-time=2 '$BATS_TEST_TMPDIR/m.npy' | mat2txt -p 12"
    [ "$output" = "0.957427107756 0 4" ]
    # a steady drift is movement: a ramp's std is its spread, its drms its step
    mat '1 2\n2 4\n3 6\n' "$BATS_TEST_TMPDIR/ramp.npy"
    run sh -c "pcavec --summary=drms '$BATS_TEST_TMPDIR/ramp.npy' | mat2txt -p 12"
    [ "$output" = "1 2" ]
    # two rows are enough
    mat '1 2\n4 -2\n' "$BATS_TEST_TMPDIR/r2.npy"
    run sh -c "pcavec --summary=drms '$BATS_TEST_TMPDIR/r2.npy' | mat2txt -p 12"
    [ "$output" = "3 4" ]
    # one result per matrix of a stream, as for the other rows
    cat "$BATS_TEST_TMPDIR/m.npy" "$BATS_TEST_TMPDIR/m.npy" > "$BATS_TEST_TMPDIR/two.npy"
    [ "$(pcavec --summary=drms "$BATS_TEST_TMPDIR/two.npy" | mat2txt -p 12)" = $'1.91485421551 0 8\n\n1.91485421551 0 8' ]
}

@test "pcavec: --summary=drms and --frame-time errors: a single row, equal rows, -t without drms" {
    run pcavec -t 0.5 --summary=mean,std "$P/line.npy"
    expect_status 2 "pcavec: --frame-time scales the drms row; it needs drms in --summary."
    run pcavec -t 0.5 "$P/line.npy"
    expect_status 2 "pcavec: --frame-time scales the drms row; it needs drms in --summary."
    run pcavec --summary=drms -t 0 "$P/line.npy"
    expect_status 2 "pcavec: --frame-time must be between 1e-09 and 3600, not '0'."
    run pcavec --summary=drms -t fast "$P/line.npy"
    expect_status 2 "pcavec: --frame-time takes a number, not 'fast'."
    mat '1 2\n' "$BATS_TEST_TMPDIR/one.npy"
    run pcavec --summary=mean,drms -o "$BATS_TEST_TMPDIR/out.npy" "$BATS_TEST_TMPDIR/one.npy"
    expect_error 1 "pcavec: $BATS_TEST_TMPDIR/one.npy: The input has a single row; drms, the size of the differences between successive rows, needs two or more."
    [ ! -e "$BATS_TEST_TMPDIR/out.npy" ]
    mat '1 2\n1 2\n1 2\n' "$BATS_TEST_TMPDIR/c.npy"
    run pcavec --summary=mean,drms "$BATS_TEST_TMPDIR/c.npy"
    expect_error 1 "pcavec: $BATS_TEST_TMPDIR/c.npy: All 3 rows of the input are equal; their change from row to row is a zero row, which has no direction to index."
}

@test "pcavec: --summary=dirhist: each direction's soft histogram over the lattice, by hand" {
    # --bins 2: the lattice points are at heights y = 0.5 and -0.5, so (0 1 0)
    # has dot products 0.5 and -0.5 with them; with --kappa 1 its weights are
    # 1 and e^-1 over their sum, and the row holds their square roots:
    # sqrt(1 / (1 + e^-1)) = 0.8550196364, sqrt(1 / (1 + e)) = 0.5185956241.
    mat '0 1 0 0 -1 0\n' "$BATS_TEST_TMPDIR/u.npy"
    run sh -c "pcavec --summary=dirhist --bins 2 --kappa 1 '$BATS_TEST_TMPDIR/u.npy' | mat2txt -p 10"
    expect_status 0
    [ "$output" = "0.8550196364 0.5185956241 0.5185956241 0.8550196364" ]
    # over two frames the weights are averaged: up then down is half each
    mat '0 1 0\n0 -1 0\n' "$BATS_TEST_TMPDIR/ud.npy"
    run sh -c "pcavec --summary=dirhist --bins 2 --kappa 1 '$BATS_TEST_TMPDIR/ud.npy' | mat2txt -p 12"
    [ "$output" = "0.707106781187 0.707106781187" ]
    # the defaults are 64 points and kappa 25: 1 x 64 per triple, each
    # triple's squares summing to 1, its largest bin the point it is nearest
    mat '0 1 0 0.6 0 0.8\n0 0.6 0.8 1 0 0\n' "$BATS_TEST_TMPDIR/m.npy"
    [ "$(pcavec --summary=dirhist "$BATS_TEST_TMPDIR/m.npy" | od -An -tx1)" = "$(pcavec --summary=dirhist --bins 64 --kappa 25 "$BATS_TEST_TMPDIR/m.npy" | od -An -tx1)" ]
    run sh -c "pcavec --summary=dirhist '$BATS_TEST_TMPDIR/m.npy' | mat2txt -p 17 | awk '{ print NF; for (g = 0; g < 2; g++) { s = 0; for (k = 1; k <= 64; k++) s += \$(64 * g + k) ^ 2; printf \"%.12f\\n\", s } }'"
    expect_status 0
    [ "$output" = $'128\n1.000000000000\n1.000000000000' ]
    # a stream gives one histogram per matrix
    cat "$BATS_TEST_TMPDIR/u.npy" "$BATS_TEST_TMPDIR/ud.npy" > "$BATS_TEST_TMPDIR/two.npy"
    run sh -c "pcavec --summary=dirhist --bins 2 --kappa 1 '$BATS_TEST_TMPDIR/two.npy' | mat2txt -p 6"
    [ "$output" = $'0.85502 0.518596 0.518596 0.85502\n\n0.707107 0.707107' ]
    # a large kappa gives a hard histogram, never a NaN, even far from
    # every point
    run sh -c "pcavec --summary=dirhist --bins 2 --kappa 10000 '$BATS_TEST_TMPDIR/u.npy' | mat2txt"
    [ "$output" = "1 0 0 1" ]
}

@test "pcavec: --summary=dirhist agrees with numpy on CMU bone directions" {
    need_cmu
    need_numpy
    bvh2pos --bones --fps 30 "$CMU/09_01.bvh.gz" -o "$BATS_TEST_TMPDIR/b.npy"
    pcavec --summary=dirhist --bins 40 --kappa 12 "$BATS_TEST_TMPDIR/b.npy" -o "$BATS_TEST_TMPDIR/h.npy"
    run "$PYTHON" -c "
import numpy as np, sys
X = np.load(sys.argv[1]); H = np.load(sys.argv[2]); K, kap = 40, 12.0
h = np.arange(K) + 0.5; y = 1 - 2 * h / K; r = np.sqrt(1 - y * y); a = np.pi * (1 + 5 ** 0.5) * h
P = np.stack([np.cos(a) * r, y, np.sin(a) * r], 1)
D = X.reshape(len(X), -1, 3) @ P.T
W = np.exp(kap * (D - D.max(2, keepdims=True))); W /= W.sum(2, keepdims=True)
ref = np.sqrt(W.mean(0)).reshape(1, -1)
print(H.shape, ref.shape, np.abs(H - ref).max() < 1e-12)
" "$BATS_TEST_TMPDIR/b.npy" "$BATS_TEST_TMPDIR/h.npy"
    expect_status 0
    [ "$output" = "(1, 600) (1, 600) True" ]
}

@test "pcavec: --summary=dirhist errors: not directions, not triples, no rows, other options" {
    run pcavec --summary=mean,dirhist "$P/line.npy"
    expect_status 2 "pcavec: --summary=dirhist writes a row of another width than the other summaries; it must be alone."
    run pcavec --bins 10 "$P/line.npy"
    expect_status 2 "pcavec: --bins sets dirhist's histogram; it needs --summary=dirhist."
    run pcavec --summary=mean --kappa 3 "$P/line.npy"
    expect_status 2 "pcavec: --kappa sets dirhist's histogram; it needs --summary=dirhist."
    run pcavec --summary=dirhist --bins 1 "$P/line.npy"
    expect_status 2 "pcavec: --bins must be between 2 and 4096, not 1."
    run pcavec --summary=dirhist --bins 5000 "$P/line.npy"
    expect_status 2 "pcavec: --bins must be between 2 and 4096, not 5000."
    run pcavec --summary=dirhist --kappa 0 "$P/line.npy"
    expect_status 2 "pcavec: --kappa must be between 0.001 and 10000, not '0'."
    run pcavec --summary=dirhist --kappa nan "$P/line.npy"
    expect_status 2 "pcavec: --kappa takes a number, not 'nan'."
    run pcavec --summary=dirhist -t 0.5 "$P/line.npy"
    expect_status 2 "pcavec: --frame-time scales the drms row; it needs drms in --summary."
    run pcavec --summary=dirhist -s "$P/line.npy"
    expect_status 2 "pcavec: -s writes the axes' variance shares; it needs --summary=axes alone."
    mat '0 1 0\n1 2 2\n' "$BATS_TEST_TMPDIR/pos.npy"
    run pcavec --summary=dirhist -o "$BATS_TEST_TMPDIR/out.npy" "$BATS_TEST_TMPDIR/pos.npy"
    expect_error 1 "pcavec: $BATS_TEST_TMPDIR/pos.npy: Frame 2, columns 1-3: (1, 2, 2) has length 3, not 1; dirhist summarises unit directions (bvh2pos --bones)."
    [ ! -e "$BATS_TEST_TMPDIR/out.npy" ]
    mat '0 1 0 0 0 0\n' "$BATS_TEST_TMPDIR/zero.npy"
    run pcavec --summary=dirhist "$BATS_TEST_TMPDIR/zero.npy"
    expect_error 1 "Frame 1, columns 4-6: (0, 0, 0) has length 0, not 1;"
    mat '0 1 0 0\n' "$BATS_TEST_TMPDIR/four.npy"
    run pcavec --summary=dirhist "$BATS_TEST_TMPDIR/four.npy"
    expect_error 1 "pcavec: $BATS_TEST_TMPDIR/four.npy: The input has 4 columns, not a multiple of 3; dirhist reads them as x y z triples of unit directions (bvh2pos --bones)."
    # the row's size is checked before it is allocated
    awk 'BEGIN { for (i = 0; i < 300000; i++) printf "0 1 0 "; print "" }' | txt2mat -o "$BATS_TEST_TMPDIR/wide.npy"
    run pcavec --summary=dirhist --bins 4096 "$BATS_TEST_TMPDIR/wide.npy"
    expect_error 1 "pcavec: $BATS_TEST_TMPDIR/wide.npy: The histogram of 300000 directions over 4096 points would exceed the limit of 1073741824 elements."
    run pcavec --summary=dirhist "$DATA/npy/empty-0x3.npy"
    expect_error 1 "The input is a 0 x 3 matrix; a histogram of directions needs rows and columns."
}

@test "pcavec: library: orthonormal axes, C v = lambda v, shares sum to 1 (tall, wide, thin)" {
    for shape in "100 93 1" "40 93 2" "200 5 3" "2 7 4" "3 1 5"; do
        run "$UNIT/test_pca" random $shape
        expect_status 0 "ok:" || { echo "shape $shape"; return 1; }
    done
}

# Compare pcavec -s -k K on FILE with numpy.linalg.svd to 1e-9.
numpy_agrees() {
    pcavec -s -k "$2" -o "$BATS_TEST_TMPDIR/axes.npy" "$1" || return 1
    "$PYTHON" - "$1" "$2" "$BATS_TEST_TMPDIR/axes.npy" <<'PY'
import sys, numpy as np
x = np.load(sys.argv[1]); k = int(sys.argv[2])
with open(sys.argv[3], 'rb') as f:
    axes = np.load(f); shares = np.load(f)
u, s, vt = np.linalg.svd(x - x.mean(axis=0), full_matrices=False)
want = vt[:k]
for i in range(k):
    j = np.argmax(np.abs(want[i]))
    if want[i, j] < 0:
        want[i] = -want[i]
assert axes.shape == want.shape, (axes.shape, want.shape)
assert shares.shape == (1, k)
err = np.abs(axes - want).max()
serr = np.abs(shares[0] - (s[:k] ** 2) / (s ** 2).sum()).max()
assert err < 1e-9, err
assert serr < 1e-12, serr
print("ok %.1e %.1e" % (err, serr))
PY
}

@test "pcavec: with numpy, axes and shares of 10 x 10 SOM-like weights agree with numpy.linalg.svd" {
    need_numpy
    run numpy_agrees "$P/som10x10.npy" 10
    expect_status 0 "ok "
    run numpy_agrees "$P/som10x10.npy" 1
    expect_status 0 "ok "
}

@test "pcavec: with numpy, a 40 x 93 matrix (fewer rows than columns) agrees with numpy" {
    need_numpy
    "$PYTHON" -c '
import sys, numpy as np
rng = np.random.default_rng(8)
b = rng.standard_normal((6, 93)); c = rng.standard_normal((40, 6)) * [9, 6, 4, 2, 1, 0.5]
np.save(sys.argv[1], c @ b + 0.01 * rng.standard_normal((40, 93)))' "$BATS_TEST_TMPDIR/w.npy"
    run numpy_agrees "$BATS_TEST_TMPDIR/w.npy" 6
    expect_status 0 "ok "
}

@test "pcavec: with numpy and the CMU data, SOM weights of a real motion agree with numpy" {
    need_numpy
    need_cmu
    bvh2ang "$CMU/01_01.bvh.gz" | somtrain -o "$BATS_TEST_TMPDIR/w.npy"
    run numpy_agrees "$BATS_TEST_TMPDIR/w.npy" 3
    expect_status 0 "ok "
}
