#!/usr/bin/env bats
# idxquery: similarities, matching, ordering, output, every option and error.
load common

# Five 2-D entries at |cos| 1, 0.75 (sign flipped), 0.5, 0.75, 0 from (1, 0).
setup() {
    T=$BATS_TEST_TMPDIR
    "$UNIT/test_query" mkindex "$T/five.idx" first 1 2 0 \
        e0 walk 1 0 \
        e1 walk -0.75 0.66143782776614768 \
        e2 run 0.5 0.86602540378443860 \
        e3 run 0.75 0.66143782776614768 \
        e4 dance 0 1
    "$UNIT/test_query" npy "$T/q.npy" 1 2 1 0
}

# A two-axis index with shares, recorded similarity kwas (the pair of
# test_query check kwas): |cos| 0.8 and 0.5 against q = e1, e2.
mk_kwas() {
    "$UNIT/test_query" mkindex "$T/k2.idx" kwas 2 3 1 \
        v walk 0.8 0.6 0 0 -0.5 0.86602540378443860 0.4 0.1 \
        w run 1 0 0 0 1 0 0.3 0.3
    "$UNIT/test_query" npy "$T/q2.npy" 2 3 1 0 0 0 1 0
    "$UNIT/test_query" npy "$T/q2s.npy" 1 2 0.6 0.2
}

@test "unit: first similarity" { run "$UNIT/test_query" check first; expect_status 0 ok; }
@test "unit: kwas similarity, with and without shares" { run "$UNIT/test_query" check kwas; expect_status 0 ok; }
@test "unit: eros similarity and its data-set weights" { run "$UNIT/test_query" check eros; expect_status 0 ok; }
@test "unit: epsilon matching at the boundary" { run "$UNIT/test_query" check scan; expect_status 0 ok; }
@test "unit: angle matching at the boundary" { run "$UNIT/test_query" check angle; expect_status 0 ok; }
@test "unit: top K alone and with a threshold" { run "$UNIT/test_query" check topk; expect_status 0 ok; }
@test "unit: ties and the top-K heap agree with the full sort" { run "$UNIT/test_query" check ties; expect_status 0 ok; }
@test "unit: query streams become queries" { run "$UNIT/test_query" check list; expect_status 0 ok; }

@test "idxquery --help and --version" {
    run idxquery --help
    expect_status 0 "Usage: idxquery [OPTION]... INDEX [QUERY]..."
    [[ "$output" == *"--sim=NAME"* ]]
    run idxquery --version
    expect_status 0 "idxquery (mocapidx)"
}

@test "idxquery: header and rows, best first, ties in entry order" {
    run idxquery -H -e 0.5 "$T/five.idx" "$T/q.npy"
    expect_status 0
    [ "$output" = "$(printf 'query\trank\tname\tlabel\tcos\tangle_deg\nq\t1\te0\twalk\t1.000000\t0.000\nq\t2\te1\twalk\t0.750000\t41.410\nq\t3\te3\trun\t0.750000\t41.410\nq\t4\te2\trun\t0.500000\t60.000')" ]
}

@test "idxquery: default epsilon is 0.05" {
    run idxquery "$T/five.idx" "$T/q.npy"
    expect_status 0
    [ "$output" = "$(printf 'q\t1\te0\twalk\t1.000000\t0.000')" ]
    "$UNIT/test_query" npy "$T/q95.npy" 1 2 0.95 0.31224989991991992
    # 1 - 0.95 = 0.05000000000000004 > 0.05 for e0; nothing else is near
    run idxquery "$T/five.idx" "$T/q95.npy"
    expect_status 0
    [ -z "$output" ]
    run idxquery -e 0.0500001 "$T/five.idx" "$T/q95.npy"
    [ "${lines[0]}" = "$(printf 'q95\t1\te0\twalk\t0.950000\t18.195')" ]
}

@test "idxquery -e: the boundary 1 - sim = eps matches" {
    run idxquery -e 0.25 "$T/five.idx" "$T/q.npy"
    expect_status 0
    [ "$(cut -f3 <<<"$output" | tr '\n' ' ')" = "e0 e1 e3 " ]
    run idxquery -e 0.2499999 "$T/five.idx" "$T/q.npy"
    [ "$(cut -f3 <<<"$output" | tr '\n' ' ')" = "e0 " ]
    run idxquery --epsilon=1 "$T/five.idx" "$T/q.npy"
    [ "$(cut -f3 <<<"$output" | tr '\n' ' ')" = "e0 e1 e3 e2 e4 " ]
}

@test "idxquery -a: angle limit, at the boundary" {
    run idxquery -a 41.40962210927087 "$T/five.idx" "$T/q.npy"
    expect_status 0
    [ "$(cut -f3 <<<"$output" | tr '\n' ' ')" = "e0 e1 e3 " ]
    run idxquery -a 41.4096221092708 "$T/five.idx" "$T/q.npy"
    [ "$(cut -f3 <<<"$output" | tr '\n' ' ')" = "e0 " ]
    run idxquery --angle=90 "$T/five.idx" "$T/q.npy"
    [ "${#lines[@]}" -eq 5 ]
    [ "${lines[4]}" = "$(printf 'q\t5\te4\tdance\t0.000000\t90.000')" ]
    run idxquery -a 89.999 "$T/five.idx" "$T/q.npy"
    [ "${#lines[@]}" -eq 4 ]
}

@test "idxquery -k: alone the K best whatever epsilon, with -e the best K matches" {
    run idxquery -k 2 "$T/five.idx" "$T/q.npy"
    expect_status 0
    [ "$(cut -f2,3 <<<"$output" | tr '\n\t' ' :')" = "1:e0 2:e1 " ]
    run idxquery -k 4 "$T/five.idx" "$T/q.npy"
    [ "$(cut -f3 <<<"$output" | tr '\n' ' ')" = "e0 e1 e3 e2 " ]
    run idxquery --top=99 "$T/five.idx" "$T/q.npy"
    [ "${#lines[@]}" -eq 5 ]
    run idxquery -k 2 -e 0.3 "$T/five.idx" "$T/q.npy"
    [ "$(cut -f3 <<<"$output" | tr '\n' ' ')" = "e0 e1 " ]
    run idxquery -k 5 -e 0.3 "$T/five.idx" "$T/q.npy"
    [ "$(cut -f3 <<<"$output" | tr '\n' ' ')" = "e0 e1 e3 " ]
    run idxquery -k 5 -a 50 "$T/five.idx" "$T/q.npy"
    [ "$(cut -f3 <<<"$output" | tr '\n' ' ')" = "e0 e1 e3 " ]
}

@test "idxquery: no match prints nothing and exits 0" {
    "$UNIT/test_query" npy "$T/q68.npy" 1 2 0.6 0.8
    run idxquery -e 0 "$T/five.idx" "$T/q68.npy"
    expect_status 0
    [ -z "$output" ]
    run idxquery -H -a 0 "$T/five.idx" "$T/q68.npy"
    [ "$output" = "$(printf 'query\trank\tname\tlabel\tcos\tangle_deg')" ]
}

@test "idxquery: every row a query, streams of arrays, numbering" {
    "$UNIT/test_query" npy "$T/qq.npy" 2 2 1 0 0 1
    "$UNIT/test_query" npy "$T/qr.npy" 1 2 0.5 0.86602540378443860
    cat "$T/qq.npy" "$T/qr.npy" >"$T/stream.npy"
    run idxquery -k 1 "$T/five.idx" "$T/stream.npy"
    expect_status 0
    [ "$output" = "$(printf 'stream:1\t1\te0\twalk\t1.000000\t0.000\nstream:2\t1\te4\tdance\t1.000000\t0.000\nstream:3\t1\te2\trun\t1.000000\t0.000')" ]
    # from standard input the queries are numbered
    run sh -c "idxquery -k 1 '$T/five.idx' < '$T/stream.npy' | cut -f1 | tr '\n' ' '"
    [ "$output" = "1 2 3 " ]
}

@test "idxquery: query rows are normalised" {
    "$UNIT/test_query" npy "$T/q34.npy" 1 2 3 -4
    run idxquery -k 1 "$T/five.idx" "$T/q34.npy"
    [ "$output" = "$(printf 'q34\t1\te1\twalk\t0.979150\t11.720')" ]
}

@test "idxquery: query from standard input, '-', and gzip" {
    expected=$(idxquery -e 0.5 "$T/five.idx" "$T/q.npy")
    [ "$(cut -f1 <<<"$expected" | sort -u)" = q ]
    # from standard input the query is numbered instead of named
    run bash -c "idxquery -e 0.5 '$T/five.idx' < '$T/q.npy'"
    [ "$output" = "$(sed 's/^q\t/1\t/' <<<"$expected")" ]
    run bash -c "idxquery -e 0.5 '$T/five.idx' - < '$T/q.npy'"
    [ "$output" = "$(sed 's/^q\t/1\t/' <<<"$expected")" ]
    gzip -c "$T/q.npy" >"$T/q.npy.gz"
    run idxquery -e 0.5 "$T/five.idx" "$T/q.npy.gz"
    [ "$output" = "$expected" ]
}

@test "idxquery: several query files, each query named by its file's stem" {
    "$UNIT/test_query" npy "$T/walk02.vec" 1 2 1 0
    "$UNIT/test_query" npy "$T/two.npy" 2 2 0 1 1 0
    gzip -c "$T/walk02.vec" >"$T/run07.vec.gz"
    run idxquery -k 1 "$T/five.idx" "$T/walk02.vec" "$T/two.npy" "$T/run07.vec.gz"
    expect_status 0
    [ "$output" = "$(printf 'walk02\t1\te0\twalk\t1.000000\t0.000\ntwo:1\t1\te4\tdance\t1.000000\t0.000\ntwo:2\t1\te0\twalk\t1.000000\t0.000\nrun07\t1\te0\twalk\t1.000000\t0.000')" ]
    # standard input among them: numbered
    run bash -c "idxquery -k 1 '$T/five.idx' '$T/walk02.vec' - < '$T/two.npy' | cut -f1 | tr '\n' ' '"
    [ "$output" = "walk02 1 2 " ]
    # a bad file anywhere: an error and no output at all
    run idxquery -k 1 "$T/five.idx" "$T/walk02.vec" "$T/missing.npy"
    expect_error 1 "idxquery: $T/missing.npy: Cannot open the file"
}

@test "idxquery: frames, map weights and the wrong kind of vector are refused" {
    # an axes index takes the orthogonal axes of one motion: rows that are
    # not orthogonal are frames or map weights
    "$UNIT/test_query" npy "$T/frames.npy" 3 2 1 0.1 0.9 0.2 1 0.3
    run idxquery "$T/five.idx" "$T/frames.npy"
    expect_error 1 "idxquery: $T/frames.npy: Query array 1 is 3 x 2 and its rows are not orthogonal, so they are not the principal axes the index holds (frames, map weights or summary rows?); make the query with the same pipeline and skeleton as the index."
    # a summary index takes exactly its rows per query, not orthogonal ones
    mk_zcos
    run idxquery "$T/z.idx" "$T/frames.npy"
    expect_error 1 "idxquery: $T/frames.npy: Query array 1 is 3 x 2, but the index holds 2 x 2 summary vectors (one motion each, not frames or map weights); make the query with the same pipeline and skeleton as the index."
    "$UNIT/test_query" npy "$T/axes.npy" 2 2 1 0 0 1
    run idxquery "$T/z.idx" "$T/axes.npy"
    expect_error 1 "Query array 1 has orthogonal rows, principal axes (pcavec), but the index holds summary rows (matstat)"
    # an index of format 1.0 records no kind: zcos means summary rows
    run idxbuild --info "$BATS_TEST_DIRNAME/data/index/three.idx"
    [ "${lines[6]}" = "$(printf 'kind\taxes (not recorded: format 1)')" ]
}

@test "unit: a near-constant column cannot make one entry everybody's top hit" { run "$UNIT/test_query" check zcos-hijack; expect_status 0 ok; }

@test "idxquery: zcos, a near-constant column, queries that differ only there" {
    # six entries; the last column varies by 2e-8 across the index
    "$UNIT/test_query" mkindex "$T/h.idx" zcos 1 4 0 \
        a x 0.9 0.1 0.2 0.30000001   b x 0.1 0.8 0.3 0.29999999 \
        c y 0.2 0.2 0.9 0.30000001   d y 0.7 0.6 0.1 0.29999999 \
        e z 0.3 0.9 0.7 0.30000001   f z 0.6 0.2 0.6 0.29999999
    names=""
    for e in a:0.9:0.1:0.2 b:0.1:0.8:0.3 c:0.2:0.2:0.9 d:0.7:0.6:0.1 e:0.3:0.9:0.7 f:0.6:0.2:0.6; do
        IFS=: read -r n x y z <<<"$e"
        "$UNIT/test_query" npy "$T/q$n.npy" 1 4 "$x" "$y" "$z" 0.35
        names="$names $T/q$n.npy"
    done
    # shellcheck disable=SC2086
    run idxquery -k 1 "$T/h.idx" $names
    expect_status 0
    [ "$(cut -f1,3 <<<"$output" | tr '\t\n' ': ')" = "qa:a qb:b qc:c qd:d qe:e qf:f " ]
}

@test "idxquery: index from a gzip file and from standard input" {
    expected=$(idxquery -e 0.5 "$T/five.idx" "$T/q.npy")
    gzip -c "$T/five.idx" >"$T/five.idx.gz"
    run idxquery -e 0.5 "$T/five.idx.gz" "$T/q.npy"
    expect_status 0
    [ "$output" = "$expected" ]
    run bash -c "idxquery -e 0.5 - '$T/q.npy' < '$T/five.idx.gz'"
    expect_status 0
    [ "$output" = "$expected" ]
    run bash -c "idxquery -e 0.5 - '$T/q.npy' < '$T/five.idx'"
    [ "$output" = "$expected" ]
}

@test "idxquery: index built by idxbuild" {
    idxbuild --help >/dev/null 2>&1 || skip "idxbuild not ready"
    "$UNIT/test_query" npy "$T/a.npy" 1 2 1 0
    "$UNIT/test_query" npy "$T/b.npy" 1 2 0.75 0.66143782776614768
    idxbuild -o "$T/b.idx" -l walk "$T/a.npy" -l run "$T/b.npy"
    run idxquery -H -e 0.3 "$T/b.idx" "$T/q.npy"
    expect_status 0
    [ "$output" = "$(printf 'query\trank\tname\tlabel\tcos\tangle_deg\nq\t1\ta\twalk\t1.000000\t0.000\nq\t2\tb\trun\t0.750000\t41.410')" ]
}

@test "idxquery: the recorded similarity is the default; --sim overrides" {
    mk_kwas
    cat "$T/q2.npy" "$T/q2s.npy" >"$T/q2all.npy"
    # kwas: (0.75,0.25) and (0.8,0.2) -> w (0.775, 0.225): 0.7325
    run idxquery -e 1 "$T/k2.idx" "$T/q2all.npy"
    expect_status 0
    [ "${lines[0]}" = "$(printf 'q2all\t1\tw\trun\t1.000000\t0.000')" ]
    [ "${lines[1]}" = "$(printf 'q2all\t2\tv\twalk\t0.732500\t42.904')" ]
    # no query shares: (0.5,0.5) with (0.8,0.2) -> (0.65, 0.35): 0.695
    run idxquery -e 1 "$T/k2.idx" "$T/q2.npy"
    [ "${lines[1]}" = "$(printf 'q2\t2\tv\twalk\t0.695000\t45.973')" ]
    run idxquery -e 1 --sim first "$T/k2.idx" "$T/q2all.npy"
    [ "${lines[1]}" = "$(printf 'q2all\t2\tv\twalk\t0.800000\t36.870')" ]
    # eros: weights = mean of (0.8,0.2) and (0.5,0.5) = (0.65, 0.35): 0.695
    run idxquery -e 1 --sim=eros "$T/k2.idx" "$T/q2all.npy"
    [ "${lines[1]}" = "$(printf 'q2all\t2\tv\twalk\t0.695000\t45.973')" ]
    run idxquery -e 1 --sim kwas "$T/five.idx" "$T/q.npy"
    [ "${lines[1]}" = "$(printf 'q\t2\te1\twalk\t0.750000\t41.410')" ]
}

@test "idxquery: a multi-axis query needs enough axes" {
    mk_kwas
    "$UNIT/test_query" npy "$T/q1.npy" 1 3 1 0 0
    run idxquery "$T/k2.idx" "$T/q1.npy"
    expect_error 1 "idxquery: $T/q1.npy: Query array 1 has 1 axis, but the similarity compares 2 axes per entry."
    run idxquery -e 1 --sim first "$T/k2.idx" "$T/q1.npy"
    expect_status 0
    [ "${lines[1]}" = "$(printf 'q1\t2\tv\twalk\t0.800000\t36.870')" ]
}

@test "idxquery -o writes the file; a bad -o leaves nothing" {
    run idxquery -o "$T/out.tsv" -e 0.5 "$T/five.idx" "$T/q.npy"
    expect_status 0
    [ -z "$output" ]
    [ "$(wc -l <"$T/out.tsv")" -eq 4 ]
    run idxquery -o "$T/nodir/out.tsv" "$T/five.idx" "$T/q.npy"
    expect_error 1 "idxquery: $T/nodir/out.tsv:"
    [ ! -e "$T/nodir" ]
}

@test "idxquery: dimension mismatch names both sizes" {
    "$UNIT/test_query" npy "$T/q3.npy" 1 3 1 0 0
    run idxquery "$T/five.idx" "$T/q3.npy"
    expect_error 1 "idxquery: $T/q3.npy: Query array 1 is 1 x 3: a query must have 2 columns (the index dimension), not 3; the index and the query must come from the same pipeline and skeleton."
}

@test "idxquery: an array that is neither a query nor its shares" {
    cat "$T/q.npy" >"$T/qx.npy"
    "$UNIT/test_query" npy - 2 1 0.5 0.5 >>"$T/qx.npy"
    run idxquery "$T/five.idx" "$T/qx.npy"
    expect_error 1 "Query array 2 is 2 x 1: a query must have 2 columns (the index dimension), or be the 1 x 1 variance shares of the query before it."
}

@test "idxquery: bad queries" {
    run idxquery "$T/five.idx" /dev/null
    expect_error 1 "idxquery: /dev/null: The query input is empty; a .npy matrix of query vectors was expected."
    printf '1 0\n' >"$T/text.npy"
    run idxquery "$T/five.idx" "$T/text.npy"
    expect_error 1 "idxquery: $T/text.npy:"
    "$UNIT/test_query" npy "$T/z.npy" 1 2 0 0
    run idxquery "$T/five.idx" "$T/z.npy"
    expect_error 1 "Query array 1, row 1, is a zero vector; a query axis needs a direction."
    mk_kwas
    "$UNIT/test_query" npy "$T/neg.npy" 1 2 0.5 -0.25
    cat "$T/q2.npy" "$T/neg.npy" >"$T/qneg.npy"
    run idxquery "$T/k2.idx" "$T/qneg.npy"
    expect_error 1 "Query array 2 holds a negative variance share, -0.25."
    run idxquery "$T/five.idx" "$T/missing.npy"
    expect_error 1 "idxquery: $T/missing.npy:"
}

@test "idxquery: missing and corrupt indexes" {
    run idxquery "$T/none.idx" "$T/q.npy"
    expect_error 1 "idxquery: $T/none.idx: Cannot open the index"
    head -c 100 "$T/five.idx" >"$T/short.idx"
    run idxquery "$T/short.idx" "$T/q.npy"
    expect_error 1 "idxquery: $T/short.idx:"
    cp "$T/five.idx" "$T/flip.idx"
    size=$(wc -c <"$T/flip.idx")
    printf '\377' | dd of="$T/flip.idx" bs=1 seek=$((size - 20)) conv=notrunc status=none
    run idxquery "$T/flip.idx" "$T/q.npy"
    expect_error 1 "idxquery: $T/flip.idx:"
    run idxquery "$T/q.npy" "$T/q.npy"
    expect_error 1 "idxquery: $T/q.npy:"
}

@test "idxquery: the vectors are checked in the first scan, as on open, before anything is printed" {
    # idxquery checks the vectors section (CRC, unit lengths) in the pass
    # of its first query's scan, not in one of its own; every message is
    # index_open's, and nothing reaches the output, even --merge-key's head.
    cp "$T/five.idx" "$T/bad.idx"
    "$UNIT/test_index" flip "$T/bad.idx" vectors
    run idxquery --merge-key -H "$T/bad.idx" "$T/q.npy"
    expect_error 1 "idxquery: $T/bad.idx: The vectors section is corrupt: its CRC-32 is "
    [ "${#lines[@]}" -eq 1 ]
    run idxquery -o "$T/out.tsv" "$T/bad.idx" "$T/q.npy"
    expect_status 1 "The vectors section is corrupt"
    [ ! -e "$T/out.tsv" ]
    cp "$T/five.idx" "$T/bad.idx"
    "$UNIT/test_index" poke "$T/bad.idx" vectors 23 64    # e1's second value: 2.05
    run idxquery "$T/bad.idx" "$T/q.npy"
    expect_error 1 "idxquery: $T/bad.idx: The vectors section is invalid: entry e1's axis 1 has length "
    # with no query to scan, the check runs on its own
    python3 -c 'import sys; sys.stdout.buffer.write(b"\x93NUMPY\x01\x00v\x00" + b"{\x27descr\x27: \x27<f8\x27, \x27fortran_order\x27: False, \x27shape\x27: (0, 2), }".ljust(117) + b"\n")' > "$T/none.npy"
    run idxquery "$T/five.idx" "$T/none.npy"
    expect_status 0
    run idxquery "$T/bad.idx" "$T/none.npy"
    expect_error 1 "The vectors section is invalid: entry e1's axis 1 has length "
    # a learned index's scan reads the projections: the check runs first
    "$UNIT/test_query" random-labelled "$T/l.idx" 300 2 3 4 learn
    run idxquery -k 1 "$T/l.idx" "$T/q.npy"
    expect_status 0 "q	1	m"
    "$UNIT/test_index" flip "$T/l.idx" vectors
    run idxquery -k 1 "$T/l.idx" "$T/q.npy"
    expect_error 1 "idxquery: $T/l.idx: The vectors section is corrupt: its CRC-32 is "
    # 200,000 entries: the scan and the check on two cores, in halves
    # (the second half from entry 100,000), the halves' CRCs joined
    "$UNIT/test_query" random "$T/big.idx" "$T/big.npy" 200000 4 7 "$T/bq.npy"
    run idxquery -k 2 "$T/big.idx" "$T/bq.npy"
    expect_status 0 "bq	1	m0000000	even	"
    # refused SECTION HOW [OFFSET BYTE] MESSAGE: bad.idx with one more
    # byte changed (test_index flip or poke) is refused with MESSAGE
    refused() {
        "$UNIT/test_index" "$2" "$T/bad.idx" "$1" "${@:3:$#-3}"
        run idxquery -k 2 "$T/bad.idx" "$T/bq.npy"
        expect_error 1 "${@: -1}"
    }
    cp "$T/big.idx" "$T/bad.idx"
    refused vectors flip "The vectors section is corrupt: its CRC-32 is "   # entry 100,000
    cp "$T/big.idx" "$T/bad.idx"
    refused vectors poke $((150000 * 32 + 7)) 64 "The vectors section is invalid: entry m0150000's axis 1 has length "
    refused vectors poke $((70000 * 32 + 7)) 64 "The vectors section is invalid: entry m0070000's axis 1 has length "
    # and the names and labels, also checked in halves: the lower bad one
    cp "$T/big.idx" "$T/bad.idx"
    refused entries poke $((150000 * 24 + 17)) 255 "The entries section is invalid: entry 150001's name is 65288 bytes long; the limit is 4096."
    refused entries poke $((3 * 24 + 21)) 255 "The entries section is invalid: entry 4's label is 65283 bytes long; the limit is 4096."
}

@test "idxquery: a NaN in the vectors is refused before it is ranked or feeds zcos's statistics" {
    need_python
    "$UNIT/test_query" mkindex "$T/z.idx" zcos 1 2 0 a x 1 0 b y 0 1 c x 0.6 0.8 d y 0.8 0.6
    # without the stats record (tag 5), zcos computes its statistics from
    # the vectors: they are checked before that
    py_ext -c 'import sys, extpatch as x; x.save(sys.argv[2], x.strip(x.load(sys.argv[1]), 5))' \
        "$T/z.idx" "$T/zn.idx"
    for f in z zn; do
        run idxquery "$T/$f.idx" "$T/q.npy"
        expect_status 0 "q	1	a	x	1.000000	0.000"
        cp "$T/$f.idx" "$T/bad.idx"
        "$UNIT/test_index" poke "$T/bad.idx" vectors 23 0x7f   # entry b's second value:
        "$UNIT/test_index" poke "$T/bad.idx" vectors 22 0xf8   # a quiet NaN
        run idxquery "$T/bad.idx" "$T/q.npy"
        expect_error 1 "idxquery: $T/bad.idx: The vectors section is invalid: entry b's axis 1 has length nan, not 1."
    done
}

@test "idxquery: usage errors exit 2 with the hint" {
    for args in "-e 2" "-e x" "-e -0.1" "-a 91" "-a y" "-k 0" "-k 1.5" "--sim cosine" \
                "-e 0.1 -a 10" "--bogus" "-Z"; do
        run idxquery $args "$T/five.idx" "$T/q.npy"
        expect_status 2 "Try 'idxquery --help' for more information."
    done
    run idxquery -e 2 "$T/five.idx" "$T/q.npy"
    expect_status 2 "idxquery: -e must be between 0 and 1, not '2'."
    run idxquery --sim cosine "$T/five.idx" "$T/q.npy"
    expect_status 2 "Unknown similarity 'cosine' for --sim; use first, kwas, eros or zcos."
    run idxquery -e 0.1 -a 10 "$T/five.idx"
    expect_status 2 "-e and -a both set a match limit"
    run idxquery
    expect_status 2 "idxquery: No INDEX given; name the index to search (or '-')."
    run idxquery - -
    expect_status 2 "INDEX and QUERY cannot both be standard input."
    run idxquery -
    expect_status 2 "INDEX and QUERY cannot both be standard input."
    run idxquery "$T/five.idx" - "$T/q.npy" -
    expect_status 2 "idxquery: Standard input can be only one of the QUERY files."
}

@test "unit: zcos similarity, column statistics, constant columns, one entry" { run "$UNIT/test_query" check zcos; expect_status 0 ok; }

# The four-entry, two-row index of test_query check zcos, recorded zcos:
# against q the zcos are 0.743001 (e1), 0.643001 (e0), -0.643001, -0.743001:
# row 0 is scaled by sqrt(0.6^2 + 0.35^2) and sqrt(0.8^2 + 0.35^2) (the
# deviations shrunk towards half their median), so the row-0 cosine of q
# with e0 and e1 is 0.686002, and row 1 adds 0.6 or 0.8.
mk_zcos() {
    "$UNIT/test_query" mkindex "$T/z.idx" zcos 2 2 0 \
        e0 walk 0.6 0.8 1 0 \
        e1 walk 0.6 -0.8 0 1 \
        e2 run -0.6 0.8 -1 0 \
        e3 run -0.6 -0.8 0 -1
    "$UNIT/test_query" npy "$T/qz.npy" 2 2 1 0 0.6 0.8
}

@test "idxquery: an index recorded zcos is ranked by zcos, default epsilon 0.7" {
    mk_zcos
    run idxquery "$T/z.idx" "$T/qz.npy"
    expect_status 0
    [ "$output" = $'qz\t1\te1\twalk\t0.743001\t42.012\nqz\t2\te0\twalk\t0.643001\t49.984' ]
    # -e below 1 - 0.643001 drops e0; -k alone ranks all, negatives last
    run idxquery -e 0.3 "$T/z.idx" "$T/qz.npy"
    [ "$output" = $'qz\t1\te1\twalk\t0.743001\t42.012' ]
    run idxquery -k 4 "$T/z.idx" "$T/qz.npy"
    [ "${lines[2]}" = $'qz\t3\te2\trun\t-0.643001\t130.016' ]
    [ "${lines[3]}" = $'qz\t4\te3\trun\t-0.743001\t137.988' ]
    # --sim overrides the record both ways; with first the default epsilon is 0.05
    run idxquery --sim first -k 1 "$T/z.idx" "$T/qz.npy"
    [ "$output" = $'qz\t1\te0\twalk\t0.600000\t53.130' ]
    run idxquery --sim first "$T/z.idx" "$T/qz.npy"
    expect_status 0 ""
    "$UNIT/test_query" mkindex "$T/zf.idx" first/summary 2 2 0 \
        e0 walk 0.6 0.8 1 0   e1 walk 0.6 -0.8 0 1   e2 run -0.6 0.8 -1 0   e3 run -0.6 -0.8 0 -1
    [ "$(idxquery --sim zcos "$T/zf.idx" "$T/qz.npy")" = "$(idxquery "$T/z.idx" "$T/qz.npy")" ]
    # a query needs both rows
    "$UNIT/test_query" npy "$T/q1.npy" 1 2 1 0
    run idxquery "$T/z.idx" "$T/q1.npy"
    expect_error 1 "idxquery: $T/q1.npy: Query array 1 is 1 x 2, but the index holds 2 x 2 summary vectors (one motion each, not frames or map weights); make the query with the same pipeline and skeleton as the index."
    run idxquery --sim cosine "$T/z.idx" "$T/qz.npy"
    expect_status 2 "idxquery: Unknown similarity 'cosine' for --sim; use first, kwas, eros or zcos."
}

@test "scripts/pipeline: vectors of bundled motions, an index by zcos, queries ranked with no flags" {
    P=$BATS_TEST_DIRNAME/../scripts/pipeline
    M=$BATS_TEST_DIRNAME/../examples/motions
    [ -x "$P" ]
    : > "$T/list.tsv"
    for m in 02_01:walk 07_01:walk 08_01:walk 02_03:run 09_01:run 09_02:run 05_03:dance 05_08:dance 05_11:dance; do
        "$P" -B "$MOCAPIDX_BUILDDIR" "$M/${m%:*}.bvh.gz" > "$T/${m%:*}.vec"
        printf '%s\t%s\n' "$T/${m%:*}.vec" "${m#*:}" >> "$T/list.tsv"
    done
    # three rows (means, standard deviations, drms) of 6 numbers for 30 joints
    [ "$(mat2txt "$T/02_01.vec" | awk '{ print NF }' | uniq -c | tr -s ' ')" = " 3 180" ]
    idxbuild -s zcos -o "$T/db.idx" -f "$T/list.tsv"
    [ "$(idxbuild --info "$T/db.idx" | grep sim)" = "$(printf 'sim\tzcos')" ]
    # the best match of a walk and of a run not in the index has their label
    Q=$BATS_TEST_DIRNAME/../examples/queries
    "$P" -B "$MOCAPIDX_BUILDDIR" "$Q/08_03.bvh.gz" | idxquery -k 1 "$T/db.idx" > "$T/walk.tsv"
    [ "$(cut -f4 "$T/walk.tsv")" = walk ]
    run sh -c "'$P' -B '$MOCAPIDX_BUILDDIR' '$Q/09_06.bvh.gz' | idxquery '$T/db.idx' | cut -f4 | sort -u"
    expect_status 0 run
    # deterministic: the same motion, the same bytes
    [ "$("$P" -B "$MOCAPIDX_BUILDDIR" "$M/02_01.bvh.gz" | od -An -tx1)" = "$(od -An -tx1 < "$T/02_01.vec")" ]
    # errors: usage (exit 2), a stage's failure (exit 1, nothing on stdout)
    run "$P"
    expect_status 2 "Usage:"
    run sh -c "'$P' -B '$MOCAPIDX_BUILDDIR' '$T/nonexistent.bvh' 2>/dev/null"
    expect_status 1 ""
    printf 'HIERARCHY\n' > "$T/bad.bvh"
    run sh -c "'$P' -B '$MOCAPIDX_BUILDDIR' '$T/bad.bvh' 2>&1 >/dev/null"
    expect_status 1 "bvh2ang: $T/bad.bvh:"
}
