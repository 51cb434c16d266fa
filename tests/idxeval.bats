#!/usr/bin/env bats
# idxeval: leave-one-out and held-out precision, recall, F1, precision at
# K, mAP and hubness on indexes whose numbers are known by hand; every
# option and error path.
load common

# Six 2-D unit vectors at these angles from the x axis (|cos| of two is
# |cos| of the angle between them):
#   a1 0   a2 10   a3 80   (class a)    b1 90   b2 86 (class b)   c1 45 (class c)
# With eps 0.02 (angles up to 11.48 degrees) the retrieved sets are
#   a1 {a2}  a2 {a1}  a3 {b1, b2}  b1 {b2, a3}  b2 {b1, a3}
# so a: P = (1 + 1 + 0)/3, R = (1/2 + 1/2 + 0)/3; b: P = 1/2, R = 1.
# Rankings: a1 a2 c1 a3 b2 b1 -> AP (1 + 2/3)/2; a2 the same; a3 b2 b1 c1
# a2 a1 -> (1/4 + 2/5)/2; b1 and b2 find each other first -> 1.
setup() {
    T=$BATS_TEST_TMPDIR
    args=()
    args2=()
    for e in a1:a:0 a2:a:10 a3:a:80 b1:b:90 b2:b:86 c1:c:45; do
        IFS=: read -r name label deg <<<"$e"
        read -r x y < <(awk -v d="$deg" 'BEGIN { r = d * atan2(0, -1) / 180; printf "%.17g %.17g\n", cos(r), sin(r) }')
        args+=("$name" "$label" "$x" "$y")
        # a second axis that is the same for everyone: kwas with equal
        # weights is then (1 + |cos|) / 2, i.e. 1 - sim is halved
        args2+=("$name" "$label" "$x" "$y" 0 1)
    done
    "$UNIT/test_query" mkindex "$T/six.idx" first 1 2 0 "${args[@]}"
    "$UNIT/test_query" mkindex "$T/six2.idx" kwas 2 2 0 "${args2[@]}"
}

@test "unit: leave-one-out numbers on a hand-made index" { run "$UNIT/test_query" check eval; expect_status 0 ok; }
@test "unit: epsilon sweeps and lists" { run "$UNIT/test_query" check parse; expect_status 0 ok; }

@test "idxeval --help and --version" {
    run idxeval --help
    expect_status 0 "Usage: idxeval [OPTION]... [INDEX]"
    [[ "$output" == *"--min-class=N"* ]]
    run idxeval --version
    expect_status 0 "idxeval (mocapidx)"
}

@test "idxeval: the whole output at one epsilon, known by hand" {
    run idxeval --sweep -e 0.02 "$T/six.idx"
    expect_status 0
    expected=$(printf '%s\n' \
        $'kind\teps\tlabel\tprecision\trecall\tf1' \
        $'sweep\t0.02\ta\t0.666667\t0.333333\t0.444444' '' \
        $'sweep\t0.02\tb\t0.500000\t1.000000\t0.666667' '' \
        $'sweep\t0.02\tmacro\t0.583333\t0.666667\t0.555556' '' '' \
        $'kind\teps\tlabel\tprecision\trecall\tf1' \
        $'best\t0.02\ta\t0.666667\t0.333333\t0.444444' \
        $'best\t0.02\tb\t0.500000\t1.000000\t0.666667' \
        $'best\t0.02\tmacro\t0.583333\t0.666667\t0.555556' '' '' \
        $'kind\tlabel\tqueries\tmap' \
        $'map\ta\t3\t0.663889' \
        $'map\tb\t2\t1.000000' \
        $'map\tmacro\t5\t0.831944' \
        $'map\tall\t5\t0.798333' '' '')
    # then the hubness section (its numbers: idxeval --queries below)
    [ "$(sed -n '1,/^map\tall/p' <<<"$output")" = "$expected" ]
    [ "$(tail -n 3 <<<"$output" | head -n 1)" = "$(printf 'kind\tname\tlabel\ttop_hits\tqueries\tshare')" ]
    [[ "$(tail -n 2 <<<"$output" | head -n 1)" == hubness$'\t'* ]]
    [[ "$(tail -n 1 <<<"$output")" == wronghub$'\t'* ]]
}

@test "idxeval: the default summary, known by hand" {
    run idxeval -e 0.02 "$T/six.idx"
    expect_status 0
    expected=$(printf '%s\n' \
        $'kind\tlabel\tqueries\teps\tprecision\trecall\tf1\tp_at_5\tmap' \
        $'class\ta\t3\t0.02\t0.666667\t0.333333\t0.444444\t0.400000\t0.663889' \
        $'class\tb\t2\t0.02\t0.500000\t1.000000\t0.666667\t0.200000\t1.000000' \
        $'macro\tmacro\t5\t0.02\t0.583333\t0.666667\t0.555556\t0.300000\t0.831944' \
        $'all\tall\t5\t-\t-\t-\t-\t0.320000\t0.798333' '' '' \
        $'kind\tname\tlabel\ttop_hits\tqueries\tshare')
    [ "$(head -n 8 <<<"$output")" = "$expected" ]
    [ "${#lines[@]}" -eq 8 ]
    # precision at K: every query has 5 others, so P@5 is the relevant
    # share; the first two of a1 are a2 c1, of a2 a1 c1, of a3 b2 b1
    run idxeval -k 2 -e 0.02 "$T/six.idx"
    [ "${lines[0]}" = $'kind\tlabel\tqueries\teps\tprecision\trecall\tf1\tp_at_2\tmap' ]
    [ "$(cut -f8 <<<"${lines[1]}")" = 0.333333 ]
    run idxeval --at=1 -e 0.02 "$T/six.idx"
    [ "$(cut -f8 <<<"${lines[1]}")" = 0.666667 ]
    run idxeval -k 0 "$T/six.idx"
    expect_status 2 "idxeval: -k must be between 1 and"
}

@test "idxeval: hubness, the entry that is the top hit of the most queries" {
    # x1 (1,0) x2 (0.8,0.6) y (0.96,0.28): y is the top hit of x1 (0.96)
    # and of x2 (0.936), x1 that of y
    "$UNIT/test_query" mkindex "$T/un2.idx" first 1 2 0 x1 a 1 0 x2 a 0.8 0.6 y - 0.96 0.28
    run idxeval "$T/un2.idx"
    expect_status 0
    [ "${lines[-2]}" = "$(printf 'hubness\ty\t-\t2\t3\t0.666667')" ]
    # the wrong hub: y tops x1 and x2, both of another label (a) than its
    # own; x1 tops y, whose label '-' is no class, so that does not count
    [ "${lines[-1]}" = "$(printf 'wronghub\ty\t-\t2\t3\t0.666667')" ]
}

# Held out: queries at 3 degrees (label a), 89 (b) and 45 (z, no class of
# six.idx) against six.idx.  qa ranks a1 a2 c1 a3 b2 b1: AP (1 + 1 + 3/4)/3,
# P@5 3/5; qb ranks b1 b2 a3 c1 a2 a1: AP 1, P@5 2/5.  At eps 0.02 (11.48
# degrees) qa retrieves a1 a2 (P 1, R 2/3), qb b1 b2 a3 (P 2/3, R 1).  Top
# hits a1, b1, c1: one each, so the hub is the first, a1, 1 of 3.
mk_queries() {
    args=()
    for e in qa:a:3 qb:b:89 qz:z:45; do
        IFS=: read -r name label deg <<<"$e"
        read -r x y < <(awk -v d="$deg" 'BEGIN { r = d * atan2(0, -1) / 180; printf "%.17g %.17g\n", cos(r), sin(r) }')
        args+=("$name" "$label" "$x" "$y")
    done
    "$UNIT/test_query" mkindex "$T/q.idx" first 1 2 0 "${args[@]}"
}

@test "idxeval --queries: held-out queries, known by hand" {
    mk_queries
    run idxeval -e 0.02 --queries "$T/q.idx" "$T/six.idx"
    expect_status 0
    expected=$(printf '%s\n' \
        $'kind\tlabel\tqueries\teps\tprecision\trecall\tf1\tp_at_5\tmap' \
        $'class\ta\t1\t0.02\t1.000000\t0.666667\t0.800000\t0.600000\t0.916667' \
        $'class\tb\t1\t0.02\t0.666667\t1.000000\t0.800000\t0.400000\t1.000000' \
        $'macro\tmacro\t2\t0.02\t0.833333\t0.833333\t0.800000\t0.500000\t0.958333' \
        $'all\tall\t2\t-\t-\t-\t-\t0.500000\t0.958333' '' '' \
        $'kind\tname\tlabel\ttop_hits\tqueries\tshare' \
        $'hubness\ta1\ta\t1\t3\t0.333333' \
        $'wronghub\t-\t-\t0\t3\t0.000000')
    [ "$output" = "$expected" ]
    # the sweep form, the queries from standard input
    run bash -c "idxeval --sweep -e 0.02 -q - '$T/six.idx' < '$T/q.idx'"
    expect_status 0
    [[ "$output" == *$'map\ta\t1\t0.916667\nmap\tb\t1\t1.000000\nmap\tmacro\t2\t0.958333'* ]]
    [ "${lines[-2]}" = $'hubness\ta1\ta\t1\t3\t0.333333' ]
    [ "${lines[-1]}" = $'wronghub\t-\t-\t0\t3\t0.000000' ]
    # --min-class counts the index's entries: with 3, only a is a class
    run idxeval --min-class 3 -e 0.02 --queries "$T/q.idx" "$T/six.idx"
    [ "$(cut -f1,2 <<<"$output" | head -n 4 | tr '\t\n' ': ')" = "kind:label class:a macro:macro all:all " ]
}

@test "idxeval --queries: errors" {
    mk_queries
    "$UNIT/test_query" mkindex "$T/q3.idx" first 1 3 0 q a 1 0 0
    run idxeval --queries "$T/q3.idx" "$T/six.idx"
    expect_error 1 "idxeval: $T/six.idx: The query index holds 1 x 3 axes vectors, the index 1 x 2 axes; the queries and the index must come from the same pipeline and skeleton."
    "$UNIT/test_query" mkindex "$T/qs.idx" first/summary 1 2 0 q a 1 0
    run idxeval --queries "$T/qs.idx" "$T/six.idx"
    expect_error 1 "The query index holds 1 x 2 summary vectors, the index 1 x 2 axes"
    "$UNIT/test_query" mkindex "$T/qn.idx" first 1 2 0 q z 1 0 r - 0 1
    run idxeval --queries "$T/qn.idx" "$T/six.idx"
    expect_error 1 "idxeval: $T/six.idx: No query carries the label of a class of the index (a label with at least 2 entries there); there is nothing to evaluate."
    run idxeval --queries "$T/missing.idx" "$T/six.idx"
    expect_error 1 "idxeval: $T/missing.idx: Cannot open the index"
    run idxeval --queries - - < "$T/q.idx"
    expect_status 2 "idxeval: INDEX and QUERIES cannot both be standard input."
    run idxeval -q -
    expect_status 2 "idxeval: INDEX and QUERIES cannot both be standard input."
}

@test "idxeval: no progress line when standard error is not a terminal" {
    run bash -c "idxeval '$T/six.idx' 2>&1 >/dev/null"
    expect_status 0 ""
    if command -v script >/dev/null 2>&1; then
        # on a terminal, short work shows no progress line either
        run script -qec "idxeval -o '$T/out.tsv' '$T/six.idx'" /dev/null
        expect_status 0
        [ -z "$(tr -d '\r\n' <<<"$output")" ]
        # whatever goes to the terminal, the output is the same (1500
        # entries: too slow under valgrind)
        [ -z "${MOCAPIDX_VALGRIND:-}" ] || return 0
        "$UNIT/test_query" random "$T/big.idx" "$T/big.npy" 1500 20 3
        idxeval -o "$T/plain.tsv" "$T/big.idx"
        run script -qec "idxeval -o '$T/tty.tsv' '$T/big.idx'" /dev/null
        expect_status 0
        cmp "$T/plain.tsv" "$T/tty.tsv"
        # a progress line, when there is one, is erased at the end
        [[ "$output" != *"% done" ]]
    fi
}

@test "idxeval: a sweep, the best-F1 epsilon per label, empty results" {
    # eps 0.01 (8.1 degrees): a retrieves nothing relevant; b1 {b2},
    # b2 {b1, a3}: P = 3/4, R = 1, F1 = 6/7.  eps 0: nothing retrieved,
    # precision 0 by definition.
    run idxeval --sweep -e 0:0.02:0.01 "$T/six.idx"
    expect_status 0
    [ "$(awk -F'\t' '$1 == "sweep" && $3 == "b"' <<<"$output")" = "$(printf 'sweep\t0\tb\t0.000000\t0.000000\t0.000000\nsweep\t0.01\tb\t0.750000\t1.000000\t0.857143\nsweep\t0.02\tb\t0.500000\t1.000000\t0.666667')" ]
    [ "$(awk -F'\t' '$1 == "sweep" && $3 == "a" && $2 == "0.01"' <<<"$output")" = "$(printf 'sweep\t0.01\ta\t0.000000\t0.000000\t0.000000')" ]
    [ "$(awk -F'\t' '$1 == "best"' <<<"$output")" = "$(printf 'best\t0.02\ta\t0.666667\t0.333333\t0.444444\nbest\t0.01\tb\t0.750000\t1.000000\t0.857143\nbest\t0.02\tmacro\t0.583333\t0.666667\t0.555556')" ]
    # the macro row at 0.01: mean of (0, 0.75), (0, 1), (0, 6/7)
    [ "$(awk -F'\t' '$1 == "sweep" && $3 == "macro" && $2 == "0.01"' <<<"$output")" = "$(printf 'sweep\t0.01\tmacro\t0.375000\t0.500000\t0.428571')" ]
}

@test "idxeval -e: a comma list keeps its order" {
    run idxeval --sweep --epsilon=0.02,0,0.01 "$T/six.idx"
    expect_status 0
    [ "$(awk -F'\t' '$1 == "sweep" && $3 == "macro" { print $2 }' <<<"$output" | tr '\n' ' ')" = "0.02 0 0.01 " ]
}

@test "idxeval: the default sweep is 0:1:0.005" {
    run idxeval --sweep "$T/six.idx"
    expect_status 0
    [ "$(awk -F'\t' '$1 == "sweep" && $3 == "a"' <<<"$output" | wc -l)" -eq 201 ]
    [ "$(awk -F'\t' '$1 == "sweep" && $3 == "a" { print $2 }' <<<"$output" | sed -n '1p;2p;61p;201p' | tr '\n' ' ')" = "0 0.005 0.3 1 " ]
    # at eps 1 everything is retrieved: recall 1, precision = relevant share
    [ "$(awk -F'\t' '$1 == "sweep" && $3 == "b" && $2 == "1"' <<<"$output")" = "$(printf 'sweep\t1\tb\t0.200000\t1.000000\t0.333333')" ]
}

@test "idxeval --min-class: smaller classes are left out of the macro rows" {
    run idxeval --sweep --min-class 3 -e 0.02 "$T/six.idx"
    expect_status 0
    [ "$(awk -F'\t' '$1 == "best" { print $3 }' <<<"$output" | tr '\n' ' ')" = "a macro " ]
    [ "$(awk -F'\t' '$1 == "map"' <<<"$output")" = "$(printf 'map\ta\t3\t0.663889\nmap\tmacro\t3\t0.663889\nmap\tall\t3\t0.663889')" ]
    run idxeval --min-class=4 "$T/six.idx"
    expect_error 1 "idxeval: $T/six.idx: No label has at least 4 entries; there is nothing to evaluate."
}

@test "idxeval: the recorded similarity is the default; --sim overrides" {
    # six2 records kwas; kwas = (1 + |cos|)/2 halves 1 - sim: kwas at 0.01
    # is first at 0.02
    run idxeval --sweep -e 0.01 "$T/six2.idx"
    expect_status 0
    [ "$(awk -F'\t' '$1 == "best" && $3 == "macro"' <<<"$output")" = "$(printf 'best\t0.01\tmacro\t0.583333\t0.666667\t0.555556')" ]
    run idxeval --sweep -e 0.01 --sim first "$T/six2.idx"
    [ "$(awk -F'\t' '$1 == "best" && $3 == "a"' <<<"$output")" = "$(printf 'best\t0.01\ta\t0.000000\t0.000000\t0.000000')" ]
    run idxeval --sweep -e 0.02 --sim=kwas "$T/six.idx"
    [ "$(awk -F'\t' '$1 == "best" && $3 == "macro"' <<<"$output")" = "$(printf 'best\t0.02\tmacro\t0.583333\t0.666667\t0.555556')" ]
    run idxeval --sweep -e 0.01 --sim eros "$T/six2.idx"
    [ "$(awk -F'\t' '$1 == "map" && $2 == "all"' <<<"$output")" = "$(printf 'map\tall\t5\t0.798333')" ]
}

@test "idxeval: index from standard input, '-', gzip; -o FILE" {
    expected=$(idxeval -e 0.02 "$T/six.idx")
    run bash -c "idxeval -e 0.02 < '$T/six.idx'"
    [ "$output" = "$expected" ]
    gzip -c "$T/six.idx" >"$T/six.idx.gz"
    run bash -c "idxeval -e 0.02 - < '$T/six.idx.gz'"
    [ "$output" = "$expected" ]
    run idxeval -e 0.02 "$T/six.idx.gz"
    [ "$output" = "$expected" ]
    run idxeval -e 0.02 -o "$T/out.tsv" "$T/six.idx"
    expect_status 0
    [ -z "$output" ]
    [ "$(cat "$T/out.tsv")" = "$expected" ]
    run idxeval -o "$T/nodir/x.tsv" "$T/six.idx"
    expect_error 1 "idxeval: $T/nodir/x.tsv:"
}

@test "idxeval: unlabelled entries compete but never query" {
    "$UNIT/test_query" mkindex "$T/un2.idx" first 1 2 0 x1 a 1 0 x2 a 0.8 0.6 y - 0.96 0.28
    # x1: x2 (0.8) y (0.96) -> at eps 0.25 both retrieved: P 1/2; y never queries
    run idxeval --sweep -e 0.25 "$T/un2.idx"
    expect_status 0
    [ "$(awk -F'\t' '$1 == "best"' <<<"$output")" = "$(printf 'best\t0.25\ta\t0.500000\t1.000000\t0.666667\nbest\t0.25\tmacro\t0.500000\t1.000000\t0.666667')" ]
    [ "$(awk -F'\t' '$1 == "map" && $2 == "all"' <<<"$output")" = "$(printf 'map\tall\t2\t0.500000')" ]
}

@test "idxeval: bad indexes" {
    run idxeval "$T/none.idx"
    expect_error 1 "idxeval: $T/none.idx: Cannot open the index"
    head -c 64 "$T/six.idx" >"$T/short.idx"
    run idxeval "$T/short.idx"
    expect_error 1 "idxeval: $T/short.idx:"
    run bash -c "idxeval < /dev/null"
    expect_error 1 "idxeval: (standard input):"
    "$UNIT/test_query" mkindex "$T/one.idx" first 1 2 0 x a 1 0
    run idxeval "$T/one.idx"
    expect_error 1 "idxeval: $T/one.idx: The index has 1 entries; leave-one-out needs at least 2."
}

@test "idxeval: usage errors exit 2 with the hint" {
    for args in "-e x" "-e 0.3:0.1:0.1" "-e 0:1:0" "-e 2" "-e 0.1,,0.2" "--min-class 1" \
                "--min-class x" "--sim cosine" "--bogus" "-k x" "--at=-1"; do
        run idxeval $args "$T/six.idx"
        expect_status 2 "Try 'idxeval --help' for more information."
    done
    run idxeval -e x "$T/six.idx"
    expect_status 2 "idxeval: -e: 'x' is not a number."
    run idxeval -e 0.3:0.1:0.1 "$T/six.idx"
    expect_status 2 "idxeval: -e '0.3:0.1:0.1': TO is smaller than FROM."
    run idxeval --min-class 1 "$T/six.idx"
    expect_status 2 "idxeval: --min-class must be between 2 and"
    run idxeval "$T/six.idx" extra
    expect_status 2 "idxeval: Too many operands: 'extra'; give at most one INDEX."
}

@test "idxeval: an index recorded zcos is evaluated by zcos, negative similarities ranked last" {
    # test_query check zcos's index: zcos(e0, e1) = -0.029 (row 0 scaled by
    # the shrunk deviations), zcos(e0, e2) = -0.47, zcos(e0, e3) = -0.5 ...
    # so every query ranks its own label first: mAP 1.
    "$UNIT/test_query" mkindex "$BATS_TEST_TMPDIR/z.idx" zcos 2 2 0 \
        e0 walk 0.6 0.8 1 0   e1 walk 0.6 -0.8 0 1   e2 run -0.6 0.8 -1 0   e3 run -0.6 -0.8 0 -1
    run idxeval --sweep -e 0,1 "$BATS_TEST_TMPDIR/z.idx"
    expect_status 0
    [[ "$output" == *$'map\tmacro\t4\t1.000000'* ]]
    # at eps 1 (zcos >= 0) nothing is retrieved: every zcos is negative
    [[ "$output" == *$'sweep\t1\tmacro\t0.000000\t0.000000\t0.000000'* ]]
    run idxeval --sweep --sim first -e 0,1 "$BATS_TEST_TMPDIR/z.idx"
    [[ "$output" != *$'map\tmacro\t4\t1.000000'* ]]
    run idxeval --sim zcos2 "$BATS_TEST_TMPDIR/z.idx"
    expect_status 2 "idxeval: Unknown similarity 'zcos2' for --sim; use first, kwas, eros or zcos."
}

# The CMU development set held out (eval/evaluate.sh's split: by
# subject for walk and run, by take within the one-subject classes) with
# the recommended pipeline: no entry may be the top hit of more than a
# third of the queries, and the figures are printed.
@test "idxeval --queries: the recommended pipeline on the CMU set held out, no hub" {
    need_path_without_space 'eval/evaluate.sh (examples/Makefile)'
    need_cmu
    not_under_valgrind
    # the configuration is scripts/pipeline's stages
    grep -q 'bvh2ang" --no-root-rotation --repr 6d --fps 30 ' "$SCRIPTS/pipeline"
    ! grep -q '"${bin}somtrain"' "$SCRIPTS/pipeline"
    grep -q 'matstat" --rows=mean,std,drms --fps 30 ' "$SCRIPTS/pipeline"
    printf 'recommended\t--no-root-rotation --repr 6d --fps 30\tnomap\t--rows=mean,std,drms --fps 30\t-s zcos\t-\n' > "$T/c.tsv"
    run "$EVAL/evaluate.sh" -d "$CMU" -w "$T/w" -B "$MOCAPIDX_BUILDDIR" "$T/c.tsv"
    expect_status 0
    row=$(grep '^| recommended |' <<<"$output")
    echo "$row" >&3
    IFS='|' read -r _ _ _ _ _ _ _ p5 map hub _ <<<"$row"
    # the queries are the motions of even subjects (even takes of the
    # one-subject classes); the index holds the others
    [ "$(cut -f1 "$T/w/recommended/held-queries.tsv" | sed 's|.*/||' | tr '\n' ' ' | cut -c1-24)" = "01_02.vec 01_04.vec 01_0" ]
    [ "$(wc -l < "$T/w/recommended/held-queries.tsv")" -eq 44 ]
    awk -v p="$p5" -v m="$map" 'BEGIN { exit !(p + 0 > 0 && m + 0 > 0) }'
    share=${hub%% (*}
    awk -v s="$share" 'BEGIN { exit !(s + 0 <= 1 / 3) }'
    # the same figure from idxeval's hubness line
    [ "$(awk -F'\t' '$1 == "hubness" { printf "%.3f", $6 }' "$T/w/recommended/held-out.tsv")" = "$(tr -d ' ' <<<"$share")" ]
    # The second split swaps the sides (subject 07's walks query, 08's are
    # indexed) except for run, whose swapped index would be 02_03 alone:
    # 02_03 is a query of both splits.
    w=$T/w/recommended
    [ "$(grep -c '/07_' "$w/held2-queries.tsv")" -eq 12 ] && [ "$(grep -c '/08_' "$w/held2-index.tsv")" -eq 11 ]
    grep -q '/02_03\.vec' "$w/held-queries.tsv" && grep -q '/02_03\.vec' "$w/held2-queries.tsv"
    [ "$(cat "$w/held-index.tsv" "$w/held-queries.tsv" | sort | md5sum)" = "$(cat "$w/held2-index.tsv" "$w/held2-queries.tsv" | sort | md5sum)" ]
    IFS='|' read -r _ _ _ _ _ _ _ _ _ _ _ p5b hubb _ <<<"$row"
    [ "$(awk -F'\t' '$1 == "all" { printf "%.3f", $8 }' "$w/held2-out.tsv")" = "$(tr -d ' ' <<<"$p5b")" ]
    [ "$(awk -F'\t' '$1 == "hubness" { printf "%.3f (%s)", $6, $2 }' "$w/held2-out.tsv")" = "$(sed 's/^ //; s/ $//' <<<"$hubb")" ]
}

# eval/split.awk, shared by eval/evaluate.sh and evaluate-cross.sh.
@test "eval/split.awk: sides by subject or by take, the second split swapped, a SOURCE- prefix ignored" {
    A=$BATS_TEST_DIRNAME/../eval/split.awk
    for p in "" cmu-; do
        printf "d/${p}%s.vec\t%s\n" 01_01 playground 01_02 playground 07_01 walk 08_01 walk 08_02 walk \
            02_03 run 09_01 run > "$T/list.tsv"
        sides() { awk -F'\t' -v want="$1" -v swapped="${2:-}" -f "$A" "$T/list.tsv" | sed "s|^d/$p||; s|\.vec.*||" | tr '\n' ' '; }
        # one subject: by take; several: by subject (odd ones indexed)
        [ "$(sides index)" = "01_01 07_01 09_01 " ]
        [ "$(sides queries)" = "01_02 08_01 08_02 02_03 " ]
        # swapped, but playground and run would index 1 motion: they keep their sides
        [ "$(sides index 1)" = "01_01 08_01 08_02 09_01 " ]
        [ "$(sides queries 1)" = "01_02 07_01 02_03 " ]
    done
}
