#!/bin/sh
# index.sh - benchmark (not a test): mocapidx-index (scripts/index) over
# the 241 bandai2-dev motions from scratch with -j 2, against the
# recommended pipeline over the same motions in a plain shell loop of 2
# jobs (xargs -P 2) and one idxbuild, their ratio (target: at most 1.2),
# and a rerun with nothing changed (target: at most 1 s).  Best of
# $BENCH_REPEAT runs (default 2).
set -eu
src="${MOCAPIDX_SRCDIR:-.}"
shared="${MOCAPIDX_SHARED:-$src/../shared}"
lib="$shared/data/bandai2-dev"
repeat="${BENCH_REPEAT:-2}"
if [ ! -f "$lib/labels.tsv" ]; then
    echo "index bench: skipped: no bandai2-dev motions in $lib"
    exit 0
fi
bin=$(dirname "$(command -v bvh2ang)")/
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT INT TERM
n=$(ls "$lib"/*.bvh.gz | wc -l)

now() { date +%s.%N; }
# best T0 T1 BEST: the smaller of BEST (empty at first) and T1 - T0.
best() { awk -v a="$1" -v b="$2" -v m="$3" 'BEGIN { t = b - a; if (m == "" || t < m) m = t; print m }'; }

t_loop= t_index= t_rerun=
i=0
while [ "$i" -lt "$repeat" ]; do
    # The plain loop: the pipeline per motion, 2 at a time, then idxbuild.
    rm -rf "$tmp/loop" && mkdir -p "$tmp/loop"
    t0=$(now)
    ls "$lib"/*.bvh.gz | xargs -P 2 -I{} sh -c \
        'f=$1; b=${f##*/}; "$2/pipeline" -B "$3" "$f" > "$4/${b%.bvh.gz}.vec"' _ {} "$src/scripts" "$bin" "$tmp/loop"
    awk -F'\t' -v d="$tmp/loop" '!/^#/ && NF { sub(/\.bvh\.gz$/, "", $1); print d "/" $1 ".vec\t" $2 }' \
        "$lib/labels.tsv" > "$tmp/loop.tsv"
    "${bin}idxbuild" $("$src/scripts/pipeline" -I) --pipeline recommended -o "$tmp/loop.idx" -f "$tmp/loop.tsv"
    t1=$(now)
    t_loop=$(best "$t0" "$t1" "$t_loop")
    # mocapidx-index from scratch, then rerun with nothing changed.
    rm -rf "$tmp/.db.idx.d" "$tmp/db.idx"
    t0=$(now)
    "$src/scripts/index" -j 2 -B "$bin" -o "$tmp/db.idx" "$lib"
    t1=$(now)
    "$src/scripts/index" -j 2 -B "$bin" -o "$tmp/db.idx" "$lib"
    t2=$(now)
    t_index=$(best "$t0" "$t1" "$t_index")
    t_rerun=$(best "$t1" "$t2" "$t_rerun")
    i=$((i + 1))
done
# The same entries either way.
cmp -s "$tmp/loop.idx" "$tmp/db.idx" || echo "index bench: the two indexes differ"

echo "index bench: $n bandai2-dev motions, 2 jobs (best of $repeat)"
awk -v t="$t_loop" 'BEGIN { printf "  shell loop (xargs -P 2 scripts/pipeline, idxbuild): %6.2f s\n", t }'
awk -v t="$t_index" -v l="$t_loop" 'BEGIN { printf "  mocapidx-index -j 2 from scratch:                   %6.2f s  (%.2fx the loop; target 1.2x)\n", t, t / l }'
awk -v t="$t_rerun" 'BEGIN { printf "  mocapidx-index rerun, nothing changed:              %6.2f s  (target 1 s)\n", t }'
