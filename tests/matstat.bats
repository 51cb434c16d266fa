#!/usr/bin/env bats
# matstat: summary rows of a matrix's rows.
load common

P="$DATA/pca"
M="$DATA/matstat"

# Write text rows ($1) as the .npy file $2.
mat() { printf "$1" | txt2mat -o "$2"; }

@test "matstat: --help prints the usage on stdout and exits 0" {
    run matstat --help
    expect_status 0 "Usage: matstat [OPTION]... [FILE]"
    for o in --rows=LIST --frame-time=S --fps=N --bins=N --kappa=K --output=FILE --version; do
        [[ "$output" == *"$o"* ]] || { echo "help lacks $o"; return 1; }
    done
}

@test "matstat: --version names the program and the package" {
    run matstat --version
    expect_status 0 "matstat (mocapidx) "
}

@test "matstat: bad options are usage errors (exit 2, the hint, no output)" {
    run matstat --nope
    expect_status 2 "Try 'matstat --help' for more information."
    run matstat -k 2 "$P/line.npy"
    expect_status 2 "Try 'matstat --help' for more information."
    run matstat "$P/line.npy" "$P/line.npy"
    expect_status 2 "Too many operands"
}

@test "matstat: the rows of pcavec --summary, byte for byte (kept outputs of the bundled 02_01)" {
    # made by pcavec --summary before matstat existed: the recommended
    # pipeline's rows, pipeline-any's histogram, and the root block's rows
    T=$BATS_TEST_TMPDIR
    m=$MOCAPIDX_SRCDIR/examples/motions/02_01.bvh.gz
    bvh2ang --no-root-rotation --repr 6d --stride 4 "$m" | matstat --rows=mean,std,drms -t 0.0333332 | cmp - "$M/02_01-6d-mean-std-drms.npy"
    bvh2pos --bones --local --fps 30 "$m" | matstat --rows=dirhist | cmp - "$M/02_01-dirhist.npy"
    bvh2root --fps 30 "$m" | matstat --rows=mean,std | cmp - "$M/02_01-root-mean-std.npy"
    # and pcavec's deprecated --summary still writes them, through the same code
    bvh2ang --no-root-rotation --repr 6d --stride 4 "$m" | pcavec --summary=mean,std,drms -t 0.0333332 2>/dev/null | cmp - "$M/02_01-6d-mean-std-drms.npy"
}

@test "matstat: mean, std and drms agree with numpy on the frames of a bundled motion" {
    need_numpy
    T=$BATS_TEST_TMPDIR
    bvh2ang --no-root-rotation --repr 6d --stride 3 "$MOCAPIDX_SRCDIR/examples/motions/05_03.bvh.gz" -o "$T/f.npy"
    matstat --rows=drms,std,mean --fps 40 "$T/f.npy" -o "$T/r.npy"
    run "$PYTHON" -c "
import numpy as np, sys
X = np.load(sys.argv[1]); R = np.load(sys.argv[2])
ref = np.stack([np.sqrt((np.diff(X, axis=0) ** 2).mean(0)) * 40, X.std(0), X.mean(0)])
print(R.shape == ref.shape, np.abs(R - ref).max() < 1e-12)
" "$T/f.npy" "$T/r.npy"
    expect_status 0 "True True"
}

@test "matstat: --rows writes the column means and standard deviations, in the order listed" {
    # columns: 1 2 3 6 (mean 3, sd sqrt(3.5)), constant 5, -4 4 -4 4 (mean 0, sd 4)
    mat '1 5 -4\n2 5 4\n3 5 -4\n6 5 4\n' "$BATS_TEST_TMPDIR/m.npy"
    run sh -c "matstat --rows=mean,std '$BATS_TEST_TMPDIR/m.npy' | mat2txt -p 12"
    expect_status 0
    [ "$output" = $'3 5 0\n1.87082869339 0 4' ]
    run sh -c "matstat --rows=std,mean '$BATS_TEST_TMPDIR/m.npy' | mat2txt -p 12"
    [ "$output" = $'1.87082869339 0 4\n3 5 0' ]
    run sh -c "matstat --rows=std '$BATS_TEST_TMPDIR/m.npy' | mat2txt -p 12"
    [ "$output" = "1.87082869339 0 4" ]
    # the default is mean,std; a rank-1 input is fine (it needs no principal axis)
    [ "$(matstat "$BATS_TEST_TMPDIR/m.npy" | od -An -tx1)" = "$(matstat --rows=mean,std "$BATS_TEST_TMPDIR/m.npy" | od -An -tx1)" ]
    run sh -c "matstat -r mean '$P/line.npy' | mat2txt -p 12"
    expect_status 0 "3.5 5.33333333333"
}

@test "matstat: --rows errors: unknown, empty or repeated names, zero rows" {
    run matstat --rows=mean,median "$P/line.npy"
    expect_status 2 "matstat: --rows takes a comma list of mean, std and drms, or dirhist alone, not 'mean,median'."
    run matstat --rows= "$P/line.npy"
    expect_status 2 "matstat: --rows takes a comma list of mean, std and drms, or dirhist alone, not ''."
    run matstat --rows=mean, "$P/line.npy"
    expect_status 2 "matstat: --rows takes a comma list of mean, std and drms, or dirhist alone, not 'mean,'."
    run matstat --rows=std,mean,std "$P/line.npy"
    expect_status 2 "matstat: --rows lists 'std' twice in 'std,mean,std'."
    run matstat --rows=axes "$P/line.npy"
    expect_status 2 "matstat: --rows takes a comma list of mean, std and drms, or dirhist alone, not 'axes'."
    mat '1 -1\n-1 1\n' "$BATS_TEST_TMPDIR/z.npy"
    run matstat --rows=mean -o "$BATS_TEST_TMPDIR/out.npy" "$BATS_TEST_TMPDIR/z.npy"
    expect_error 1 "matstat: $BATS_TEST_TMPDIR/z.npy: Every column mean of the 2 x 2 input is 0; a zero mean row has no direction to index."
    [ ! -e "$BATS_TEST_TMPDIR/out.npy" ]
    mat '1 2\n1 2\n1 2\n' "$BATS_TEST_TMPDIR/c.npy"
    run matstat --rows=mean,std "$BATS_TEST_TMPDIR/c.npy"
    expect_error 1 "matstat: $BATS_TEST_TMPDIR/c.npy: All 3 rows of the input are equal; their spread is a zero row, which has no direction to index."
    mat '1 2\n' "$BATS_TEST_TMPDIR/one.npy"
    run matstat --rows=std "$BATS_TEST_TMPDIR/one.npy"
    expect_error 1 "matstat: $BATS_TEST_TMPDIR/one.npy: The input has a single row, so its spread is a zero row, which has no direction to index."
    run sh -c "matstat --rows=mean '$BATS_TEST_TMPDIR/one.npy' | mat2txt"
    expect_status 0 "1 2"
}

@test "matstat: --anchor=C adds a column of C to every row, and a zero row is then a row" {
    mat '1 5 -4\n2 5 4\n3 5 -4\n6 5 4\n' "$BATS_TEST_TMPDIR/m.npy"
    run sh -c "matstat --rows=mean,std --anchor=0.5 '$BATS_TEST_TMPDIR/m.npy' | mat2txt -p 12"
    expect_status 0 $'3 5 0 0.5\n1.87082869339 0 4 0.5'
    run sh -c "matstat --rows=drms --fps 2 --anchor 1e-9 '$BATS_TEST_TMPDIR/m.npy' | mat2txt -p 12"
    expect_status 0 "3.82970843103 0 16 1e-09"
    # without the anchor the rows are the same bytes of data, one column short
    [ "$(matstat --anchor=2 "$BATS_TEST_TMPDIR/m.npy" | mat2txt -p 17 | cut -d' ' -f1-3)" = "$(matstat "$BATS_TEST_TMPDIR/m.npy" | mat2txt -p 17)" ]
    # a take standing still: its zero rows are an error without the anchor, the anchor's axis with it
    mat '0 0\n0 0\n' "$BATS_TEST_TMPDIR/still.npy"
    run matstat "$BATS_TEST_TMPDIR/still.npy"
    expect_error 1 "matstat: $BATS_TEST_TMPDIR/still.npy: Every column mean of the 2 x 2 input is 0; a zero mean row has no direction to index."
    run sh -c "matstat --anchor=0.5 '$BATS_TEST_TMPDIR/still.npy' | mat2txt"
    expect_status 0 $'0 0 0.5\n0 0 0.5'
    # a stream gets the column on every array's rows
    cat "$BATS_TEST_TMPDIR/m.npy" "$BATS_TEST_TMPDIR/still.npy" > "$BATS_TEST_TMPDIR/s.npy"
    run sh -c "matstat -r mean --anchor=3 '$BATS_TEST_TMPDIR/s.npy' | mat2txt"
    expect_status 0 $'3 5 0 3\n\n0 0 3'
}

@test "matstat: --anchor errors: not a positive number, with dirhist" {
    for bad in 0 -1 x 1e10 nan; do
        run matstat --anchor="$bad" "$P/line.npy"
        [ "$status" -eq 2 ]
        [ "${lines[0]}" = "matstat: --anchor must be between 1e-09 and 1e+09, not '$bad'." ] ||
            [ "${lines[0]}" = "matstat: --anchor takes a number, not '$bad'." ]
        [ "${lines[1]}" = "Try 'matstat --help' for more information." ]
    done
    run matstat --anchor=1 --rows=dirhist "$P/line.npy"
    expect_status 2
    [ "${lines[0]}" = "matstat: --anchor adds a column to the mean, std and drms rows; --rows=dirhist has none." ]
}

@test "matstat: --rows=drms is the size of the row-to-row differences, per row or per second with -t" {
    # differences: 1 1 3 (root mean square sqrt(11/3)), 0 0 0, 8 -8 8 (8)
    mat '1 5 -4\n2 5 4\n3 5 -4\n6 5 4\n' "$BATS_TEST_TMPDIR/m.npy"
    run sh -c "matstat --rows=drms '$BATS_TEST_TMPDIR/m.npy' | mat2txt -p 12"
    expect_status 0
    [ "$output" = "1.91485421551 0 8" ]
    # -t: seconds between rows; the row becomes per second (here x 2)
    run sh -c "matstat --rows=mean,drms,std -t 0.5 '$BATS_TEST_TMPDIR/m.npy' | mat2txt -p 12"
    expect_status 0
    [ "$output" = $'3 5 0\n3.82970843103 0 16\n1.87082869339 0 4' ]
    run sh -c "matstat --rows=drms --frame-time=2 '$BATS_TEST_TMPDIR/m.npy' | mat2txt -p 12"
    [ "$output" = "0.957427107756 0 4" ]
    # a steady drift is movement: a ramp's std is its spread, its drms its step
    mat '1 2\n2 4\n3 6\n' "$BATS_TEST_TMPDIR/ramp.npy"
    run sh -c "matstat --rows=drms '$BATS_TEST_TMPDIR/ramp.npy' | mat2txt -p 12"
    [ "$output" = "1 2" ]
    # two rows are enough
    mat '1 2\n4 -2\n' "$BATS_TEST_TMPDIR/r2.npy"
    run sh -c "matstat --rows=drms '$BATS_TEST_TMPDIR/r2.npy' | mat2txt -p 12"
    [ "$output" = "3 4" ]
    # one result per matrix of a stream, as for the other rows
    cat "$BATS_TEST_TMPDIR/m.npy" "$BATS_TEST_TMPDIR/m.npy" > "$BATS_TEST_TMPDIR/two.npy"
    [ "$(matstat --rows=drms "$BATS_TEST_TMPDIR/two.npy" | mat2txt -p 12)" = $'1.91485421551 0 8\n\n1.91485421551 0 8' ]
}

@test "matstat: --fps N is --frame-time 1/N; giving both is a usage error" {
    mat '1 5 -4\n2 5 4\n3 5 -4\n6 5 4\n' "$BATS_TEST_TMPDIR/m.npy"
    run sh -c "matstat --rows=drms --fps 2 '$BATS_TEST_TMPDIR/m.npy' | mat2txt -p 12"
    expect_status 0 "3.82970843103 0 16"
    run sh -c "matstat --rows=drms --fps=4 '$BATS_TEST_TMPDIR/m.npy' | mat2txt -p 12"
    expect_status 0 "7.65941686205 0 32"
    run matstat --rows=drms --fps 30 -t 0.1 "$BATS_TEST_TMPDIR/m.npy"
    expect_status 2 "matstat: --fps and --frame-time both set the time between rows; give one."
    run matstat --rows=drms -t 0.1 --frame-time 0.2 "$BATS_TEST_TMPDIR/m.npy"
    expect_status 2 "matstat: --frame-time and --frame-time both set the time between rows; give one."
    run matstat --rows=drms --fps 0 "$BATS_TEST_TMPDIR/m.npy"
    expect_status 2 "matstat: --fps must be between 0.000277778 and 1e+09, not '0'."
    run matstat --rows=drms --fps fast "$BATS_TEST_TMPDIR/m.npy"
    expect_status 2 "matstat: --fps takes a number, not 'fast'."
}

@test "matstat: --rows=drms and --frame-time errors: a single row, equal rows, -t without drms" {
    run matstat -t 0.5 --rows=mean,std "$P/line.npy"
    expect_status 2 "matstat: --frame-time scales the drms row; it needs drms in --rows."
    run matstat -t 0.5 "$P/line.npy"
    expect_status 2 "matstat: --frame-time scales the drms row; it needs drms in --rows."
    run matstat --fps 30 --rows=std "$P/line.npy"
    expect_status 2 "matstat: --fps scales the drms row; it needs drms in --rows."
    run matstat --rows=drms -t 0 "$P/line.npy"
    expect_status 2 "matstat: --frame-time must be between 1e-09 and 3600, not '0'."
    run matstat --rows=drms -t fast "$P/line.npy"
    expect_status 2 "matstat: --frame-time takes a number, not 'fast'."
    mat '1 2\n' "$BATS_TEST_TMPDIR/one.npy"
    run matstat --rows=mean,drms -o "$BATS_TEST_TMPDIR/out.npy" "$BATS_TEST_TMPDIR/one.npy"
    expect_error 1 "matstat: $BATS_TEST_TMPDIR/one.npy: The input has a single row; drms, the size of the differences between successive rows, needs two or more."
    [ ! -e "$BATS_TEST_TMPDIR/out.npy" ]
    mat '1 2\n1 2\n1 2\n' "$BATS_TEST_TMPDIR/c.npy"
    run matstat --rows=mean,drms "$BATS_TEST_TMPDIR/c.npy"
    expect_error 1 "matstat: $BATS_TEST_TMPDIR/c.npy: All 3 rows of the input are equal; their change from row to row is a zero row, which has no direction to index."
}

@test "matstat: --rows=dirhist: each direction's soft histogram over the lattice, by hand" {
    # --bins 2: the lattice points are at heights y = 0.5 and -0.5, so (0 1 0)
    # has dot products 0.5 and -0.5 with them; with --kappa 1 its weights are
    # 1 and e^-1 over their sum, and the row holds their square roots:
    # sqrt(1 / (1 + e^-1)) = 0.8550196364, sqrt(1 / (1 + e)) = 0.5185956241.
    mat '0 1 0 0 -1 0\n' "$BATS_TEST_TMPDIR/u.npy"
    run sh -c "matstat --rows=dirhist --bins 2 --kappa 1 '$BATS_TEST_TMPDIR/u.npy' | mat2txt -p 10"
    expect_status 0
    [ "$output" = "0.8550196364 0.5185956241 0.5185956241 0.8550196364" ]
    # over two frames the weights are averaged: up then down is half each
    mat '0 1 0\n0 -1 0\n' "$BATS_TEST_TMPDIR/ud.npy"
    run sh -c "matstat --rows=dirhist --bins 2 --kappa 1 '$BATS_TEST_TMPDIR/ud.npy' | mat2txt -p 12"
    [ "$output" = "0.707106781187 0.707106781187" ]
    # the defaults are 64 points and kappa 25: 1 x 64 per triple, each
    # triple's squares summing to 1, its largest bin the point it is nearest
    mat '0 1 0 0.6 0 0.8\n0 0.6 0.8 1 0 0\n' "$BATS_TEST_TMPDIR/m.npy"
    [ "$(matstat --rows=dirhist "$BATS_TEST_TMPDIR/m.npy" | od -An -tx1)" = "$(matstat --rows=dirhist --bins 64 --kappa 25 "$BATS_TEST_TMPDIR/m.npy" | od -An -tx1)" ]
    run sh -c "matstat --rows=dirhist '$BATS_TEST_TMPDIR/m.npy' | mat2txt -p 17 | awk '{ print NF; for (g = 0; g < 2; g++) { s = 0; for (k = 1; k <= 64; k++) s += \$(64 * g + k) ^ 2; printf \"%.12f\\n\", s } }'"
    expect_status 0
    [ "$output" = $'128\n1.000000000000\n1.000000000000' ]
    # a stream gives one histogram per matrix
    cat "$BATS_TEST_TMPDIR/u.npy" "$BATS_TEST_TMPDIR/ud.npy" > "$BATS_TEST_TMPDIR/two.npy"
    run sh -c "matstat --rows=dirhist --bins 2 --kappa 1 '$BATS_TEST_TMPDIR/two.npy' | mat2txt -p 6"
    [ "$output" = $'0.85502 0.518596 0.518596 0.85502\n\n0.707107 0.707107' ]
    # a large kappa gives a hard histogram, never a NaN, even far from
    # every point
    run sh -c "matstat --rows=dirhist --bins 2 --kappa 10000 '$BATS_TEST_TMPDIR/u.npy' | mat2txt"
    [ "$output" = "1 0 0 1" ]
}

@test "matstat: --rows=dirhist agrees with numpy on CMU bone directions" {
    need_cmu
    need_numpy
    bvh2pos --bones --fps 30 "$CMU/09_01.bvh.gz" -o "$BATS_TEST_TMPDIR/b.npy"
    matstat --rows=dirhist --bins 40 --kappa 12 "$BATS_TEST_TMPDIR/b.npy" -o "$BATS_TEST_TMPDIR/h.npy"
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

@test "matstat: --rows=dirhist errors: not directions, not triples, no rows, other options" {
    run matstat --rows=mean,dirhist "$P/line.npy"
    expect_status 2 "matstat: --rows=dirhist writes a row of another width than the other summaries; it must be alone."
    run matstat --bins 10 "$P/line.npy"
    expect_status 2 "matstat: --bins sets dirhist's histogram; it needs --rows=dirhist."
    run matstat --rows=mean --kappa 3 "$P/line.npy"
    expect_status 2 "matstat: --kappa sets dirhist's histogram; it needs --rows=dirhist."
    run matstat --rows=dirhist --bins 1 "$P/line.npy"
    expect_status 2 "matstat: --bins must be between 2 and 4096, not 1."
    run matstat --rows=dirhist --bins 5000 "$P/line.npy"
    expect_status 2 "matstat: --bins must be between 2 and 4096, not 5000."
    run matstat --rows=dirhist --kappa 0 "$P/line.npy"
    expect_status 2 "matstat: --kappa must be between 0.001 and 10000, not '0'."
    run matstat --rows=dirhist --kappa nan "$P/line.npy"
    expect_status 2 "matstat: --kappa takes a number, not 'nan'."
    run matstat --rows=dirhist -t 0.5 "$P/line.npy"
    expect_status 2 "matstat: --frame-time scales the drms row; it needs drms in --rows."
    mat '0 1 0\n1 2 2\n' "$BATS_TEST_TMPDIR/pos.npy"
    run matstat --rows=dirhist -o "$BATS_TEST_TMPDIR/out.npy" "$BATS_TEST_TMPDIR/pos.npy"
    expect_error 1 "matstat: $BATS_TEST_TMPDIR/pos.npy: Frame 2, columns 1-3: (1, 2, 2) has length 3, not 1; dirhist summarises unit directions (bvh2pos --bones)."
    [ ! -e "$BATS_TEST_TMPDIR/out.npy" ]
    mat '0 1 0 0 0 0\n' "$BATS_TEST_TMPDIR/zero.npy"
    run matstat --rows=dirhist "$BATS_TEST_TMPDIR/zero.npy"
    expect_error 1 "Frame 1, columns 4-6: (0, 0, 0) has length 0, not 1;"
    mat '0 1 0 0\n' "$BATS_TEST_TMPDIR/four.npy"
    run matstat --rows=dirhist "$BATS_TEST_TMPDIR/four.npy"
    expect_error 1 "matstat: $BATS_TEST_TMPDIR/four.npy: The input has 4 columns, not a multiple of 3; dirhist reads them as x y z triples of unit directions (bvh2pos --bones)."
    # the row's size is checked before it is allocated
    awk 'BEGIN { for (i = 0; i < 300000; i++) printf "0 1 0 "; print "" }' | txt2mat -o "$BATS_TEST_TMPDIR/wide.npy"
    run matstat --rows=dirhist --bins 4096 "$BATS_TEST_TMPDIR/wide.npy"
    expect_error 1 "matstat: $BATS_TEST_TMPDIR/wide.npy: The histogram of 300000 directions over 4096 points would exceed the limit of 1073741824 elements."
    run matstat --rows=dirhist "$DATA/npy/empty-0x3.npy"
    expect_error 1 "The input is a 0 x 3 matrix; a histogram of directions needs rows and columns."
}

@test "matstat: a 0 x 3 matrix and bad or empty input are errors" {
    run matstat "$DATA/npy/empty-0x3.npy"
    expect_error 1 "matstat: $DATA/npy/empty-0x3.npy: The input is a 0 x 3 matrix; a summary needs rows and columns."
    run matstat "$DATA/npy/nan.npy"
    expect_error 1 "matstat: $DATA/npy/nan.npy: The array holds NaN"
    run sh -c ": | matstat"
    expect_error 1 "matstat: (standard input): The input is empty; a .npy matrix was expected."
    run matstat "$BATS_TEST_TMPDIR/missing.npy"
    expect_error 1 "Cannot open the file: No such file or directory."
    run matstat "$DATA/bvh/small.bvh"
    expect_error 1 "matstat: $DATA/bvh/small.bvh: This is a BVH file, not a .npy matrix; convert it first with bvh2ang (or scripts/pipeline)."
}

@test "matstat: a stream of arrays gives one result each, in order; a bad one is named by position" {
    T=$BATS_TEST_TMPDIR
    matstat -r mean,drms "$P/line.npy" > "$T/r1.npy"
    matstat -r mean,drms "$P/som10x10.npy" > "$T/r2.npy"
    cat "$P/line.npy" "$P/som10x10.npy" "$P/line.npy" | matstat -r mean,drms | cmp - <(cat "$T/r1.npy" "$T/r2.npy" "$T/r1.npy")
    cat "$P/line.npy" "$DATA/npy/nan.npy" > "$T/bad2.npy"
    run matstat -o "$T/out.npy" "$T/bad2.npy"
    expect_error 1 "matstat: $T/bad2.npy: Array 2 of the stream: The array holds NaN"
    [ ! -e "$T/out.npy" ]
    mat '1 2\n' "$T/one.npy"
    cat "$P/line.npy" "$T/one.npy" > "$T/short2.npy"
    run matstat -r drms -o "$T/out.npy" "$T/short2.npy"
    expect_error 1 "matstat: $T/short2.npy: Array 2 of the stream: The input has a single row; drms"
    [ ! -e "$T/out.npy" ]
}

@test "matstat: reads stdin ('-' or none) and gzip input; -o is atomic; same input, same bytes" {
    T=$BATS_TEST_TMPDIR
    want=$(matstat "$P/som10x10.npy" | od -An -tx1)
    [ "$(matstat < "$P/som10x10.npy" | od -An -tx1)" = "$want" ]
    [ "$(matstat - < "$P/som10x10.npy" | od -An -tx1)" = "$want" ]
    [ "$(gzip -c "$P/som10x10.npy" | matstat | od -An -tx1)" = "$want" ]
    [ "$(matstat "$P/som10x10.npy" | od -An -tx1)" = "$want" ]
    matstat --output="$T/o.npy" "$P/som10x10.npy"
    [ "$(od -An -tx1 "$T/o.npy")" = "$want" ]
    mat '1 2\n' "$T/one.npy"
    run matstat -r drms -o "$T/o.npy" "$T/one.npy"
    expect_error 1 "needs two or more"
    [ "$(od -An -tx1 "$T/o.npy")" = "$want" ]
    [ "$(ls -A "$T")" = "$(printf 'o.npy\none.npy')" ]
}

@test "matstat: a write error (disk full) is reported, exit 1" {
    [ -w /dev/full ] || skip "/dev/full not available"
    run sh -c "matstat '$P/som10x10.npy' > /dev/full"
    expect_error 1 "matstat: Cannot write to standard output: No space left on device."
}
