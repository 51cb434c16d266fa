#!/usr/bin/env bash
# tests/bench/learn.sh - the learned similarity (idxbuild --learn): idxeval's
# honest leave-one-out over 1,000 entries (a refit without each query's
# label; target at most 10 s), and one query against an index of 100,000
# entries learned and unlearned, whole idxquery process (target: learned
# at most 1.2x unlearned).  Entries are random 1 x N summary rows about 10
# label centres (tests/unit/test_query random-labelled).  Best wall time of
# BENCH_RUNS runs (default 5).  A benchmark, not a test: it never fails on
# a time.
set -u
BUILD=${MOCAPIDX_BUILDDIR:-$(pwd)}
RUNS=${BENCH_RUNS:-5}
gen=$BUILD/tests/unit/test_query
if [ ! -x "$gen" ]; then
    make -s -C "$BUILD" tests/unit/test_query >/dev/null || { echo "cannot build $gen"; exit 1; }
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# best CMD...: the least wall time of RUNS runs, in seconds, to the
# millisecond (bash's EPOCHREALTIME: /usr/bin/time's 0.01 s is a third of
# a 100,000-entry query).
best() {
    local b= t0 t1
    for _ in $(seq "$RUNS"); do
        t0=$EPOCHREALTIME
        "$@" > /dev/null
        t1=$EPOCHREALTIME
        b=$(awk -v a="$b" -v t0="$t0" -v t1="$t1" 'BEGIN { t = t1 - t0; printf "%.3f", (a == "" || t < a) ? t : a }')
    done
    echo "$b"
}

for n in 400 1536; do
    "$gen" random-labelled "$tmp/loo$n.idx" 1000 "$n" 7 10 learn || exit 1
    printf 'idxeval leave-one-out, 1000 learned entries of %d values: %s s (target <= 10)\n' \
        "$n" "$(best idxeval "$tmp/loo$n.idx")"
done
"$gen" random-labelled "$tmp/u.idx" 100000 128 11 10 || exit 1
"$gen" random-labelled "$tmp/l.idx" 100000 128 11 10 learn || exit 1
# the query: one random unit row of 128 values (test_query random's query file)
"$gen" random "$tmp/r.idx" "$tmp/r.npy" 1 128 11 "$tmp/q.npy" || exit 1
u=$(best idxquery -k 10 "$tmp/u.idx" "$tmp/q.npy")
l=$(best idxquery -k 10 "$tmp/l.idx" "$tmp/q.npy")
printf 'idxquery, 100000 entries of 128 values: unlearned (zcos) %s s, learned %s s, ratio %s (target <= 1.2)\n' \
    "$u" "$l" "$(awk -v u="$u" -v l="$l" 'BEGIN { printf "%.2f", (u > 0 ? l / u : 0) }')"
