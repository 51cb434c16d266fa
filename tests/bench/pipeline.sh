#!/bin/sh
# pipeline.sh - benchmark (not a test): the time to turn every CMU motion
# into its index vector with examples/Makefile and make -j2, then to build
# the index and evaluate it, for the paper's default pipeline (bvh2ang |
# somtrain | pcavec, the defaults) and for the recommended one
# (scripts/pipeline's stages: bvh2ang | pcavec, MAP=no).  Best of $BENCH_REPEAT runs (default 2).
set -eu
shared="${MOCAPIDX_SHARED:-${MOCAPIDX_SRCDIR:-.}/../shared}"
cmu="$shared/data/cmu"
repeat="${BENCH_REPEAT:-2}"
if [ ! -f "$cmu/labels.tsv" ]; then
    echo "pipeline bench: skipped: no CMU motions in $cmu"
    exit 0
fi
ex="${MOCAPIDX_SRCDIR:-.}/examples"
bin=$(dirname "$(command -v bvh2ang)")/
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT INT TERM
n=$(ls "$cmu"/*.bvh.gz | wc -l)

now() { date +%s.%N; }

# Best-of-$repeat seconds of a full rebuild of the vectors with make -j2.
time_build() {
    best=
    i=0
    while [ "$i" -lt "$repeat" ]; do
        rm -rf "$tmp/out"
        t0=$(now)
        make -s -j2 -f "$ex/Makefile" MOTIONS="$cmu" OUT="$tmp/out" BIN="$bin" "$@" \
            $(ls "$cmu"/*.bvh.gz | sed "s|.*/\(.*\)\.bvh\.gz|$tmp/out/vec/\1.vec|") >/dev/null
        t1=$(now)
        best=$(awk -v a="$t0" -v b="$t1" -v m="$best" 'BEGIN { t = b - a; if (m == "" || t < m) m = t; print m }')
        i=$((i + 1))
    done
    echo "$best"
}

t_paper=$(time_build)
t0=$(now)
make -s -f "$ex/Makefile" MOTIONS="$cmu" OUT="$tmp/out" BIN="$bin" >/dev/null
t1=$(now)
idxeval --min-class 3 "$tmp/out/motions.idx" > "$tmp/eval.tsv"
t2=$(now)
t_rec=$(time_build BVH2ANG_FLAGS='--no-root-rotation --repr 6d --stride 4' MAP=no \
    PCAVEC_FLAGS='--summary=mean,std,drms --frame-time 0.0333332')

echo "pipeline bench: $n CMU motions -> index vectors, make -j2 (best of $repeat)"
awk -v t="$t_paper" -v n="$n" 'BEGIN { printf "  paper default (bvh2ang | somtrain | pcavec): %6.2f s  (%.3f s per motion)\n", t, t / n }'
awk -v t="$t_rec" -v n="$n" 'BEGIN { printf "  recommended (scripts/pipeline options):     %6.2f s  (%.3f s per motion)\n", t, t / n }'
awk -v a="$t0" -v b="$t1" -v c="$t2" 'BEGIN { printf "  idxbuild of the %s-entry index: %.3f s; idxeval leave-one-out: %.3f s\n", "'"$n"'", b - a, c - b }'
