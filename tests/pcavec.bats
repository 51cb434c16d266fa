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


@test "pcavec: --summary, deprecated, warns once naming matstat and writes matstat's bytes" {
    T=$BATS_TEST_TMPDIR
    warning="pcavec: warning: --summary is deprecated: matstat --rows writes the summary rows (matstat(1)); pcavec will write principal axes only."
    mat '1 5 -4\n2 5 4\n3 5 -4\n6 5 4\n' "$T/m.npy"
    mat '0 1 0 0.6 0 0.8\n0 0.6 0.8 1 0 0\n' "$T/d.npy"
    for args in "mean:m" "std,mean:m" "mean,std,drms -t 0.5:m" "drms --frame-time=2:m" "dirhist --bins 8 --kappa 3:d" "dirhist:d"; do
        list=${args%:*} in=$T/${args##*:}.npy
        run --separate-stderr pcavec --summary=$list -o "$T/p.npy" "$in"
        expect_status 0 || { echo "list $list"; return 1; }
        [ "$stderr" = "$warning" ] || { echo "list $list: $stderr"; return 1; }
        matstat --rows=$list "$in" | cmp - "$T/p.npy"
    done
    # one warning however many times it is given
    run --separate-stderr pcavec --summary=std --summary=mean -o "$T/p.npy" "$T/m.npy"
    [ "$stderr" = "$warning" ]
    matstat --rows=mean "$T/m.npy" | cmp - "$T/p.npy"
}

@test "pcavec: --summary with axes: the -k axes at their place among the rows" {
    run sh -c "pcavec --summary=std,axes -k 3 '$P/aniso.npy' 2>/dev/null | mat2txt -p 12"
    expect_status 0
    [ "$output" = $'1.73205080757 1.15470053838 0.57735026919\n1 0 0\n0 1 0\n0 0 1' ]
    run sh -c "pcavec --summary=axes,std -k 2 '$P/aniso.npy' 2>/dev/null | mat2txt -p 12"
    [ "$output" = $'1 0 0\n0 1 0\n1.73205080757 1.15470053838 0.57735026919' ]
    mat '1 5 -4\n2 5 4\n3 5 -4\n6 5 1\n' "$BATS_TEST_TMPDIR/m.npy"
    run sh -c "pcavec --summary=mean,axes,drms -t 0.5 '$BATS_TEST_TMPDIR/m.npy' 2>/dev/null | mat2txt -p 12"
    [ "${lines[0]}" = "$(matstat -r mean "$BATS_TEST_TMPDIR/m.npy" | mat2txt -p 12)" ]
    [ "${lines[1]}" = "$(pcavec "$BATS_TEST_TMPDIR/m.npy" | mat2txt -p 12)" ]
    [ "${lines[2]}" = "$(matstat -r drms -t 0.5 "$BATS_TEST_TMPDIR/m.npy" | mat2txt -p 12)" ]
    # axes alone is the default
    [ "$(pcavec --summary=axes -k 2 "$P/aniso.npy" 2>/dev/null | od -An -tx1)" = "$(pcavec -k 2 "$P/aniso.npy" | od -An -tx1)" ]
    # without axes no principal axis is needed: a rank-1 input takes -k 5
    run sh -c "pcavec -k 5 --summary=mean '$P/line.npy' 2>/dev/null | mat2txt -p 12"
    expect_status 0 "3.5 5.33333333333"
}

@test "pcavec: --summary errors: names, -s, the options of the summary rows" {
    run pcavec --summary=mean,median "$P/line.npy"
    expect_status 2 "pcavec: --summary takes a comma list of axes, mean, std and drms, or dirhist alone, not 'mean,median'."
    run pcavec --summary= "$P/line.npy"
    expect_status 2 "pcavec: --summary takes a comma list of axes, mean, std and drms, or dirhist alone, not ''."
    run pcavec --summary=axes,mean,axes "$P/line.npy"
    expect_status 2 "pcavec: --summary lists 'axes' twice in 'axes,mean,axes'."
    run pcavec --summary=dirhist,axes "$P/line.npy"
    expect_status 2 "pcavec: --summary=dirhist writes a row of another width than the other summaries; it must be alone."
    run pcavec -s --summary=mean,std "$P/line.npy"
    expect_status 2 "pcavec: -s writes the axes' variance shares; it needs --summary=axes alone."
    run pcavec -s --summary=axes,mean "$P/line.npy"
    expect_status 2 "pcavec: -s writes the axes' variance shares; it needs --summary=axes alone."
    run pcavec -t 0.5 "$P/line.npy"
    expect_status 2 "pcavec: --frame-time scales the drms row; it needs drms in --summary."
    run pcavec --bins 10 --summary=axes "$P/line.npy"
    expect_status 2 "pcavec: --bins sets dirhist's histogram; it needs --summary=dirhist."
    run pcavec --kappa 3 "$P/line.npy"
    expect_status 2 "pcavec: --kappa sets dirhist's histogram; it needs --summary=dirhist."
    # the rows' own errors are matstat's, after the warning
    mat '1 2\n' "$BATS_TEST_TMPDIR/one.npy"
    run --separate-stderr pcavec --summary=drms -o "$BATS_TEST_TMPDIR/out.npy" "$BATS_TEST_TMPDIR/one.npy"
    [ "$status" -eq 1 ]
    [ "${stderr_lines[1]}" = "pcavec: $BATS_TEST_TMPDIR/one.npy: The input has a single row; drms, the size of the differences between successive rows, needs two or more." ]
    [ ! -e "$BATS_TEST_TMPDIR/out.npy" ]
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
