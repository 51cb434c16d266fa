#!/bin/sh
# makefile-scale.sh - benchmark (not a test): examples/Makefile's whole
# route, make -j2 all from nothing, over libraries of N motions (N from
# $BENCH_MAKEFILE_SIZES, default "2000 20000"; the larger takes about 20
# minutes on two cores): links take_1.bvh ... take_N.bvh to three tiny
# takes, labelled by labels.tsv, each one through the default pipeline.
# Per size: the whole build, its time per motion, the list step alone
# (labels.tsv touched), the index step alone (list.tsv touched) and an
# unchanged rerun.  Target: no step grows faster than N (the last line: each
# step's time per motion at the largest size over that at the smallest).
# tests/makefile-scale.bats checks what the route does at 20,000.
set -eu
src="${MOCAPIDX_SRCDIR:-.}"
sizes="${BENCH_MAKEFILE_SIZES:-2000 20000}"
bin=$(dirname "$(command -v bvh2ang)")/
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT INT TERM
now() { date +%s.%N; }
since() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.2f", b - a }'; }

# The three tiny takes every link points to.
. "$src/tests/tiny-takes.sh"
mkdir -p "$tmp/takes"
tiny_takes "$tmp/takes"

mk() {
    env -u MAKEFLAGS -u MFLAGS -u MAKELEVEL make -s -j2 -f "$src/examples/Makefile" BIN="$bin" \
        MOTIONS="$tmp/lib" OUT="$tmp/out" all > /dev/null
}
echo "motions	build_s	ms_per_motion	list_s	index_s	rerun_s"
for n in $sizes; do
    rm -rf "${tmp:?}/lib" "${tmp:?}/out" && mkdir -p "$tmp/lib"
    awk -v n="$n" -v d="$tmp/lib" 'BEGIN { for (i = 1; i <= n; i++) {
        print "ln -s ../takes/" substr("abc", i % 3 + 1, 1) ".bvh " d "/take_" i ".bvh"
        print "take_" i ".bvh\tc" i % 7 > (d "/labels.tsv") } }' | sh
    t0=$(now); mk; build=$(since "$t0")
    touch "$tmp/lib/labels.tsv"
    t0=$(now); mk; list=$(since "$t0")
    touch "$tmp/out/list.tsv"
    t0=$(now); mk; index=$(since "$t0")
    t0=$(now); mk; rerun=$(since "$t0")
    [ "$(idxbuild --list "$tmp/out/motions.idx" | wc -l)" -eq "$n" ] ||
        { echo "makefile-scale bench: the index of $n motions has another count" >&2; exit 1; }
    printf '%s\t%s\t%s\t%s\t%s\t%s\n' "$n" "$build" \
        "$(awk -v t="$build" -v n="$n" 'BEGIN { printf "%.2f", 1000 * t / n }')" \
        "$list" "$index" "$rerun" | tee -a "$tmp/figures"
done
# Each step's time per motion at the last size over that at the first.
awk -F'\t' 'NR == 1 { n0 = $1; for (i = 4; i <= 6; i++) t0[i] = $i; b0 = $2 }
    { n = $1; b = $2; for (i = 4; i <= 6; i++) t[i] = $i }
    function r(a, a0) { return a0 > 0 ? sprintf("%.2fx", (a / n) / (a0 / n0)) : "-" }
    END { if (NR > 1) printf "per motion, %d against %d: build %s, list %s, index %s, rerun %s (target: at most about 1)\n",
              n, n0, r(b, b0), r(t[4], t0[4]), r(t[5], t0[5]), r(t[6], t0[6]) }' "$tmp/figures"
