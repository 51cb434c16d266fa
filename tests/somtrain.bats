#!/usr/bin/env bats
# somtrain: the paper's SOM, its options, edge cases and error paths.
load common

setup() {
    T=$BATS_TEST_TMPDIR
    U=$UNIT/test_som
}

# Write synthetic inputs: uniform ROWS x COLS (seed) to FILE.
uniform() { "$U" uniform "$2" "$3" "${4:-1}" > "$T/$1"; }

# "ROWS COLS MIN MAX" of a .npy file.
stats() { "$U" stats < "$1"; }

# Field of the -v line "after ..." (qe or te) from $output / stderr file.
after_qe() { sed -n 's/.*after .*quantization error \([^,]*\),.*/\1/p' "$1"; }
after_te() { sed -n 's/.*after .*topographic error \(.*\)$/\1/p' "$1"; }
before_qe() { sed -n 's/.*before training: quantization error \([^,]*\),.*/\1/p' "$1"; }

# Succeed when two files differ (a plain "! cmp" would not fail a test).
differ() { if cmp -s "$1" "$2"; then echo "$1 and $2 are identical"; return 1; fi; }

# awk comparison: succeed when the expression holds.
holds() { awk "BEGIN { exit !($1) }"; }

@test "somtrain: library checks: schedule formulas" {
    run "$U" schedule
    expect_status 0 ok
}

@test "somtrain: library checks: BMU search equals a full scan, ties go low" {
    run "$U" bmu
    expect_status 0 ok
}

@test "somtrain: library checks: online training equals the formula exactly" {
    run "$U" online
    expect_status 0 ok
}

@test "somtrain: library checks: batch training equals the direct weighted means" {
    run "$U" batch
    expect_status 0 ok
}

@test "somtrain: library checks: midpoint init exact, random init within range" {
    run "$U" init
    expect_status 0 ok
}

@test "somtrain: library checks: linear init spans the principal plane" {
    run "$U" linear
    expect_status 0 ok
}

@test "somtrain: library checks: normalisations, constant columns, zero rows" {
    run "$U" normalize
    expect_status 0 ok
}

@test "somtrain: library checks: quantization and topographic error" {
    run "$U" errors
    expect_status 0 ok
}

@test "somtrain: --help documents every option on stdout" {
    run somtrain --help
    expect_status 0 "Usage: somtrain"
    for o in -x -y -e -t --order --seed --init --normalize --batch -v -o -h --version; do
        [[ "$output" == *" $o"* ]] || { echo "help lacks $o"; return 1; }
    done
    run somtrain -h
    expect_status 0 "Usage: somtrain"
}

@test "somtrain: --version" {
    run somtrain --version
    expect_status 0 "somtrain (mocapidx)"
}

@test "somtrain: default map is 10 x 10 with the input's columns" {
    uniform in.npy 300 5
    somtrain "$T/in.npy" > "$T/w.npy"
    run stats "$T/w.npy"
    [[ "$output" == "100 5 "* ]]
}

@test "somtrain: -x -y set the grid; long options too" {
    uniform in.npy 50 3
    somtrain -x 4 -y 3 "$T/in.npy" > "$T/w.npy"
    run stats "$T/w.npy"
    [[ "$output" == "12 3 "* ]]
    somtrain --width=2 --height=7 "$T/in.npy" > "$T/w.npy"
    run stats "$T/w.npy"
    [[ "$output" == "14 3 "* ]]
}

@test "somtrain: same input and seed give byte-identical output" {
    uniform in.npy 400 4
    somtrain "$T/in.npy" > "$T/a.npy"
    somtrain "$T/in.npy" > "$T/b.npy"
    cmp "$T/a.npy" "$T/b.npy"
    somtrain --seed 7 --batch --init random "$T/in.npy" > "$T/a.npy"
    somtrain --seed 7 --batch --init random "$T/in.npy" > "$T/b.npy"
    cmp "$T/a.npy" "$T/b.npy"
}

@test "somtrain: --seed changes a shuffled map, not a sequential one" {
    uniform in.npy 400 4
    somtrain --order shuffled --seed 1 "$T/in.npy" > "$T/a.npy"
    somtrain --order shuffled --seed 2 "$T/in.npy" > "$T/b.npy"
    differ "$T/a.npy" "$T/b.npy"
    somtrain --seed 1 "$T/in.npy" > "$T/c.npy"
    cmp "$T/a.npy" "$T/c.npy"       # shuffled is the default
    somtrain --order sequential --seed 1 "$T/in.npy" > "$T/a.npy"
    somtrain --order sequential --seed 2 "$T/in.npy" > "$T/b.npy"
    cmp "$T/a.npy" "$T/b.npy"
    differ "$T/a.npy" "$T/c.npy"
}

@test "somtrain: -v: training brings the quantization error far below the initial map's" {
    uniform in.npy 1000 3
    somtrain -v "$T/in.npy" 2> "$T/err" > /dev/null
    [ "$(wc -l < "$T/err")" -eq 2 ]
    q0=$(before_qe "$T/err")
    q1=$(after_qe "$T/err")
    echo "QE $q0 -> $q1"
    holds "$q1 < $q0 / 4"
    grep -q "after 20000 presentations" "$T/err"    # 10 epochs, at least 20000
}

@test "somtrain: an ordered map (low topographic error) on uniform 2-D input, online and batch" {
    uniform in.npy 2000 2 5
    somtrain -v --normalize none "$T/in.npy" 2> "$T/err" > "$T/w.npy"
    te=$(after_te "$T/err")
    echo "online TE $te"
    holds "$te < 0.1"
    somtrain -v --batch --normalize none "$T/in.npy" 2> "$T/err" > "$T/w.npy"
    te=$(after_te "$T/err")
    echo "batch TE $te"
    holds "$te < 0.1"
    # the map spreads over the unit square
    read -r rows cols lo hi < <(stats "$T/w.npy")
    holds "$lo < 0.1 && $hi > 0.9"
}

@test "somtrain: a disordered map has a high topographic error (the measure can fail)" {
    uniform in.npy 2000 2 5
    somtrain -v --init random -e 0 --normalize none "$T/in.npy" 2> "$T/err" > /dev/null
    te=$(after_te "$T/err")
    echo "random map TE $te"
    holds "$te > 0.3"
}

@test "somtrain: the default length is 10 epochs but at least 20000 presentations" {
    uniform in.npy 3000 2
    somtrain -v "$T/in.npy" 2> "$T/err" > /dev/null
    grep -q "after 30000 presentations" "$T/err"
    uniform in.npy 1999 2
    somtrain -v "$T/in.npy" 2> "$T/err" > /dev/null
    grep -q "after 20000 presentations" "$T/err"
    somtrain -v --batch "$T/in.npy" 2> "$T/err" > /dev/null
    grep -q "after 10 epochs" "$T/err"
}

@test "somtrain: --batch starts from --init linear unless told; midpoint warns" {
    uniform in.npy 300 3
    somtrain --batch "$T/in.npy" > "$T/a.npy"
    somtrain --batch --init linear "$T/in.npy" > "$T/b.npy"
    cmp "$T/a.npy" "$T/b.npy"
    run somtrain --batch --init midpoint -o "$T/c.npy" "$T/in.npy"
    expect_error 0 "somtrain: warning: --batch from --init midpoint starts with every node equal"
    differ "$T/a.npy" "$T/c.npy"
}

@test "somtrain: -e and -t set the training length; -e 0 and -t 0 leave the initial map" {
    uniform in.npy 100 3
    somtrain -v -e 3 "$T/in.npy" 2> "$T/err" > /dev/null
    grep -q "after 300 presentations" "$T/err"
    somtrain -v -t 1234 "$T/in.npy" 2> "$T/err" > /dev/null
    grep -q "after 1234 presentations" "$T/err"
    somtrain -v --steps=250 --batch "$T/in.npy" 2> "$T/err" > /dev/null
    grep -q "after 3 epochs" "$T/err"
    somtrain -e 0 --normalize none "$T/in.npy" > "$T/a.npy"
    somtrain -t 0 --normalize none "$T/in.npy" > "$T/b.npy"
    cmp "$T/a.npy" "$T/b.npy"
    # the untrained midpoint map: every weight is a column midpoint in [0, 1)
    read -r rows cols lo hi < <(stats "$T/a.npy")
    holds "$lo > 0.3 && $hi < 0.7"
    somtrain -e 1 "$T/in.npy" > "$T/c.npy"
    differ "$T/a.npy" "$T/c.npy"
}

@test "somtrain: --init random and linear differ from midpoint before training" {
    uniform in.npy 200 3
    somtrain -e 0 --init midpoint "$T/in.npy" > "$T/m.npy"
    somtrain -e 0 --init random "$T/in.npy" > "$T/r.npy"
    somtrain -e 0 --init linear "$T/in.npy" > "$T/l.npy"
    differ "$T/m.npy" "$T/r.npy"
    differ "$T/m.npy" "$T/l.npy"
    differ "$T/r.npy" "$T/l.npy"
    somtrain -e 0 --init random --seed 3 "$T/in.npy" > "$T/r3.npy"
    differ "$T/r.npy" "$T/r3.npy"
    somtrain --init linear "$T/in.npy" > /dev/null
}

@test "somtrain: --normalize: weights live in the normalised space" {
    uniform in.npy 500 3
    "$U" uniform 500 3 1 > "$T/in.npy"
    # scale the data up: range maps it back to [0, 1]
    somtrain -e 0 --normalize none "$T/in.npy" > "$T/n.npy"
    somtrain --normalize range "$T/in.npy" > "$T/r.npy"
    read -r rows cols lo hi < <(stats "$T/r.npy")
    holds "$lo >= 0 && $hi <= 1"
    somtrain --normalize zscore "$T/in.npy" > "$T/z.npy"
    read -r rows cols lo hi < <(stats "$T/z.npy")
    holds "$lo < -1 && $hi > 1"          # uniform data: |z| up to sqrt(3)
    somtrain "$T/in.npy" > "$T/d.npy"
    cmp "$T/z.npy" "$T/d.npy"            # zscore is the default
    somtrain --normalize unit "$T/in.npy" > "$T/u.npy"
    read -r rows cols lo hi < <(stats "$T/u.npy")
    holds "$lo >= 0 && $hi <= 1"
    differ "$T/u.npy" "$T/r.npy"
    somtrain --normalize none "$T/in.npy" > "$T/n.npy"
    differ "$T/n.npy" "$T/r.npy"
}

@test "somtrain: -o writes the file atomically; reads stdin, - and gzip" {
    uniform in.npy 100 3
    somtrain -o "$T/w.npy" "$T/in.npy"
    somtrain < "$T/in.npy" > "$T/s.npy"
    cmp "$T/w.npy" "$T/s.npy"
    somtrain - < "$T/in.npy" > "$T/s.npy"
    cmp "$T/w.npy" "$T/s.npy"
    gzip -c "$T/in.npy" > "$T/in.npy.gz"
    somtrain --output="$T/g.npy" "$T/in.npy.gz"
    cmp "$T/w.npy" "$T/g.npy"
    # an error leaves no output file behind
    run somtrain -o "$T/bad.npy" "$DATA/som/zero-rows.npy"
    expect_error 1 "no rows"
    [ ! -e "$T/bad.npy" ]
    [ -z "$(ls "$T" | grep -v -e '^in\.npy' -e '^[wsg]\.npy$')" ]
}

@test "somtrain: fewer frames than nodes, and a single frame" {
    uniform in.npy 5 4
    run somtrain -v "$T/in.npy" -o "$T/w.npy"
    expect_status 0 "after 20000 presentations"
    run somtrain -v -e 10 "$T/in.npy" -o "$T/w.npy"
    expect_status 0 "after 50 presentations"
    run stats "$T/w.npy"
    [[ "$output" == "100 4 "* ]]
    uniform one.npy 1 4
    run somtrain -v -e 10 --normalize none "$T/one.npy" -o "$T/w.npy"
    expect_status 0 "after 10 presentations"
    # every node sits at the frame (midpoint of a one-row column is the row)
    read -r rows cols lo hi < <(stats "$T/w.npy")
    read -r r1 c1 lo1 hi1 < <(stats "$T/one.npy")
    [ "$lo" = "$lo1" ]
    [ "$hi" = "$hi1" ]
    for o in --batch "--init linear" "--init random"; do
        somtrain $o "$T/one.npy" > /dev/null
    done
}

@test "somtrain: constant columns do not divide by zero" {
    "$U" constant 30 3 2.5 > "$T/c.npy"
    for n in zscore range unit none; do
        run somtrain -v --normalize $n "$T/c.npy" -o "$T/w.npy"
        expect_status 0 "after 20000"
        [[ "$output" != *nan* ]]
        read -r rows cols lo hi < <(stats "$T/w.npy")
        case $n in
            zscore|range) holds "$lo == 0 && $hi == 0" ;;
            none) holds "$lo == 2.5 && $hi == 2.5" ;;
            unit) holds "$lo > 0.577 && $hi < 0.578" ;;
        esac
    done
    somtrain --init linear "$T/c.npy" > /dev/null
    somtrain --batch "$T/c.npy" > /dev/null
}

@test "somtrain: 1 x n, n x 1 and 1 x 1 maps" {
    uniform in.npy 300 2 3
    for g in "-x 1 -y 8" "-x 8 -y 1" "-x 1 -y 1"; do
        run somtrain -v $g --normalize none "$T/in.npy" -o "$T/w.npy"
        expect_status 0 "topographic error"
        [[ "$output" != *nan* ]]
        somtrain --batch $g "$T/in.npy" > /dev/null
        somtrain --init linear $g "$T/in.npy" > /dev/null
    done
    run stats "$T/w.npy"
    [[ "$output" == "1 2 "* ]]
    # a 1 x 1 map: only the BMU moves, with alpha(t): it ends near the mean
    somtrain -x 1 -y 1 -e 50 --normalize none "$T/in.npy" > "$T/w.npy"
    read -r rows cols lo hi < <(stats "$T/w.npy")
    holds "$lo > 0.35 && $hi < 0.65"
    # a chain on 1-D input orders itself
    uniform line.npy 300 1 3
    somtrain -v -x 8 -y 1 --normalize none "$T/line.npy" 2> "$T/err" > /dev/null
    holds "$(after_te "$T/err") < 0.05"
    somtrain -v -x 1 -y 8 --normalize none "$T/line.npy" 2> "$T/err" > /dev/null
    holds "$(after_te "$T/err") < 0.05"
}

@test "somtrain: the node limit" {
    uniform in.npy 3 2
    somtrain -x 65536 -y 1 -e 1 "$T/in.npy" > "$T/w.npy"
    run stats "$T/w.npy"
    [[ "$output" == "65536 2 "* ]]
    run somtrain -x 257 -y 256 "$T/in.npy"
    expect_status 2 "at most 65536"
    run somtrain -x 65537 "$T/in.npy"
    expect_status 2 "-x must be between 1 and 65536"
}

@test "somtrain: bad option values are usage errors (exit 2)" {
    uniform in.npy 10 2
    local cases=(
        "-x 0|-x must be between 1 and"
        "-x abc|-x takes a whole number, not 'abc'"
        "-y -3|-y must be between 1 and"
        "-e -1|-e must be between 0 and"
        "-e 1.5|-e takes a whole number"
        "-t x|-t takes a whole number, not 'x'"
        "--order random|--order must be sequential or shuffled, not 'random'"
        "--init pca|--init must be midpoint, random or linear, not 'pca'"
        "--normalize max|--normalize must be none, zscore, range or unit, not 'max'"
        "--seed -1|--seed must be between 0 and"
        "--seed 1x|--seed takes a whole number"
        "-e 2 -t 5|-e and -t both set the training length"
        "--bogus|unrecognized option"
        "-q|invalid option"
    )
    for c in "${cases[@]}"; do
        run somtrain ${c%%|*} "$T/in.npy"
        echo "case: $c"
        expect_status 2 "${c#*|}"
        [[ "$output" == *"Try 'somtrain --help' for more information."* ]]
        [ "$(printf '%s\n' "$output" | wc -l)" -le 2 ]
    done
    run somtrain "$T/in.npy" "$T/in.npy"
    expect_status 2 "Too many operands: "
}

@test "somtrain: bad input is an error naming the file (exit 1)" {
    run somtrain "$T/missing.npy"
    expect_error 1 "somtrain: $T/missing.npy:"
    printf 'not a matrix\n' > "$T/text.npy"
    run somtrain "$T/text.npy"
    expect_error 1 "somtrain: $T/text.npy:"
    run somtrain "$DATA/som/zero-rows.npy"
    expect_error 1 "somtrain: $DATA/som/zero-rows.npy: The input has no rows; at least one frame is needed to train a map."
    run somtrain "$DATA/som/zero-cols.npy"
    expect_error 1 "zero-cols.npy: The input has no columns"
    run somtrain < /dev/null
    expect_error 1 "somtrain: (standard input): The input is empty"
    : > "$T/empty.npy"
    run somtrain -o "$T/out.npy" "$T/empty.npy"
    expect_error 1 "empty.npy: The input is empty"
    [ ! -e "$T/out.npy" ]
}

@test "somtrain: a stream of arrays is a stream of motions: one map each, in order" {
    uniform a.npy 40 3 1
    uniform b.npy 25 3 2
    uniform c.npy 30 5 3
    for f in a b c; do somtrain -x 3 -y 2 -e 2 "$T/$f.npy" > "$T/$f.w"; done
    cat "$T/a.npy" "$T/b.npy" > "$T/two.npy"
    run somtrain -x 3 -y 2 -e 2 -o "$T/two.w" "$T/two.npy"
    expect_status 0
    [ -z "$output" ]
    cat "$T/a.w" "$T/b.w" | cmp - "$T/two.w"
    # Three, of different widths, from standard input; the same seed each.
    cat "$T/c.npy" "$T/a.npy" "$T/c.npy" | somtrain -x 3 -y 2 -e 2 > "$T/three.w"
    cat "$T/c.w" "$T/a.w" "$T/c.w" | cmp - "$T/three.w"
    # -v reports each map, in order.
    run --separate-stderr somtrain -v -x 3 -y 2 -e 2 "$T/two.npy"
    [ "${#stderr_lines[@]}" -eq 4 ]
    [ "${stderr_lines[2]}" = "$(somtrain -v -x 3 -y 2 -e 2 "$T/b.npy" 2>&1 >/dev/null | head -n 1)" ]
}

@test "somtrain: a bad array after the first is named by its position; no output file" {
    uniform a.npy 40 3
    cat "$T/a.npy" "$DATA/npy/nan.npy" > "$T/bad2.npy"
    run somtrain -e 1 -o "$T/out.npy" "$T/bad2.npy"
    expect_error 1 "somtrain: $T/bad2.npy: Array 2 of the stream: The array holds NaN"
    [ ! -e "$T/out.npy" ]
    cat "$T/a.npy" "$T/a.npy" "$DATA/som/zero-rows.npy" > "$T/bad3.npy"
    run somtrain -e 1 -o "$T/out.npy" "$T/bad3.npy"
    expect_error 1 "somtrain: $T/bad3.npy: Array 3 of the stream: The input has no rows"
    [ ! -e "$T/out.npy" ]
    cat "$T/a.npy" "$DATA/npy/truncated-header.npy" > "$T/cut.npy"
    run somtrain -e 1 -o "$T/out.npy" "$T/cut.npy"
    expect_error 1 "somtrain: $T/cut.npy: Array 2 of the stream: The .npy header is truncated."
    [ ! -e "$T/out.npy" ]
}

@test "somtrain: a BVH file where a .npy is expected says to run bvh2ang first" {
    msg="This is a BVH file, not a .npy matrix; convert it first with bvh2ang (or scripts/pipeline)."
    run somtrain "$DATA/bvh/small.bvh"
    expect_error 1 "somtrain: $DATA/bvh/small.bvh: $msg"
    run sh -c 'gzip -c "$1" | somtrain' sh "$DATA/bvh/small-crlf.bvh"
    expect_error 1 "somtrain: (standard input): $msg"
    printf '\357\273\277  \thierarchy\n' > "$T/bom.bvh"
    run somtrain -o "$T/out.npy" "$T/bom.bvh"
    expect_error 1 "$msg"
    [ ! -e "$T/out.npy" ]
}

@test "somtrain: a write error is reported" {
    [ -w /dev/full ] || skip "/dev/full not available"
    uniform in.npy 10 2
    run sh -c 'somtrain "$1" > /dev/full' sh "$T/in.npy"
    expect_status 1 "somtrain:"
}

@test "somtrain: real CMU frames (python parses the BVH), online and batch" {
    need_cmu
    need_numpy
    "$PYTHON" - "$CMU/01_01.bvh.gz" "$T/f.npy" <<'EOF'
import gzip, sys, numpy as np
rows, motion = [], False
for line in gzip.open(sys.argv[1], 'rt'):
    if motion:
        if line.split():
            rows.append([float(v) for v in line.split()[3:]])
    elif line.startswith('Frame Time'):
        motion = True
np.save(sys.argv[2], np.array(rows))
EOF
    somtrain -v "$T/f.npy" -o "$T/w.npy" 2> "$T/err"
    cat "$T/err"
    holds "$(after_qe "$T/err") < $(before_qe "$T/err") / 4"
    run stats "$T/w.npy"
    [[ "$output" == "100 93 "* ]]
    somtrain -v --batch "$T/f.npy" -o "$T/b.npy" 2> "$T/err"
    cat "$T/err"
    holds "$(after_qe "$T/err") < $(before_qe "$T/err") / 2"    # from the linear init
    # numpy reads the weights
    "$PYTHON" -c "import numpy as np, sys; w = np.load(sys.argv[1]); assert w.shape == (100, 93) and np.isfinite(w).all()" "$T/w.npy"
}
