#!/usr/bin/env bash
# tests/bench/scale.sh - the index at scale: synthetic entries of 128 random
# values (tests/bench/genwindows: window files for idxbuild -W, no motion
# needed), at 1M and 10M entries: the build time (idxbuild -W of 1M-entry
# window files, merged by idxbuild beyond 1M), the index size, the time of
# one query (idxquery -k 10, whole process: zcos, the recorded similarity,
# and --sim first), and the same split in 4 shards (idxsplit): the slowest
# shard's query, mocapidx-shards' wall time (the shards two at a time on
# this machine's cores) and the merge alone (sort and awk over the shards'
# answers).  The sharded answer is checked to be the index's, byte for byte.
# Each size is measured twice: stored as float32 (idxbuild --float32 of the
# float64 index) and as float64.
# A benchmark, not a test: it never fails on a time.
#
# BENCH_SCALE_SIZES (default "1000000 10000000") picks the sizes; a size
# whose files would not fit in the free space of TMPDIR (about 3.5 times
# the index), or whose build would not fit in the available memory (about
# 1.2 times the index), is skipped with a note.  BENCH_RUNS (default 3):
# runs per query time, the best kept.
set -u
BUILD=${MOCAPIDX_BUILDDIR:-$(pwd)}
SRC=${MOCAPIDX_SRCDIR:-$(cd "$(dirname "$0")/../.." && pwd)}
RUNS=${BENCH_RUNS:-3}
SIZES=${BENCH_SCALE_SIZES:-1000000 10000000}
N=128
CHUNK=1000000
gen=$BUILD/tests/bench/genwindows
if [ ! -x "$gen" ]; then
    make -s -C "$BUILD" tests/bench/genwindows >/dev/null || { echo "cannot build $gen"; exit 1; }
fi
for p in idxbuild idxquery idxsplit; do
    command -v "$p" >/dev/null || { echo "$p is not on PATH"; exit 1; }
done
command -v parallel >/dev/null || echo "GNU parallel not installed: the shard figures are skipped"

tmp=$(mktemp -d "${TMPDIR:-/tmp}/scale.XXXXXX")
trap 'rm -rf "$tmp"' EXIT

# Seconds (3 decimals) of one run of the command given as arguments.
time_of() {
    local t0 t1
    t0=$(date +%s%N)
    "$@" >/dev/null || { echo "failed: $*" >&2; echo NaN; return; }
    t1=$(date +%s%N)
    awk -v ns="$((t1 - t0))" 'BEGIN { printf "%.3f", ns / 1e9 }'
}

# The best of RUNS runs.
best_of() {
    local best= t i
    for ((i = 0; i < RUNS; i++)); do
        t=$(time_of "$@")
        if [ -z "$best" ] || awk -v a="$t" -v b="$best" 'BEGIN { exit !(a < b) }'; then best=$t; fi
    done
    echo "$best"
}

# Free kilobytes of the file system under $tmp, and available memory.
free_kb() { df -Pk "$tmp" | awk 'NR == 2 { print $4 }'; }
mem_kb() { awk '$1 == "MemAvailable:" { print $2 }' /proc/meminfo; }

# The query, split and shard figures of index $1 (then removed): one row,
# storage $2, build time $3.
measure() {
    local idx=$1 storage=$2 build=$3 gb tz tf split=- shard=- shards=- merge=- same=- k t
    gb=$(awk -v b="$(stat -c %s "$idx")" 'BEGIN { printf "%.2f", b / 1e9 }')
    tz=$(best_of idxquery -k 10 "$idx" "$tmp/q.npy")
    tf=$(best_of idxquery -k 10 --sim first "$idx" "$tmp/q.npy")
    if command -v parallel >/dev/null; then
        split=$(time_of idxsplit --cut-takes -n 4 -o "$tmp/sh" "$idx")
        idxquery -k 10 "$idx" "$tmp/q.npy" > "$tmp/one.tsv"
        rm -f "$idx"      # room for the shards' answers at 10M
        shard=0
        for k in 1 2 3 4; do
            t=$(best_of idxquery -k 10 "$tmp/sh.$k.idx" "$tmp/q.npy")
            shard=$(awk -v a="$shard" -v b="$t" 'BEGIN { print (b > a ? b : a) }')
            idxquery --merge-key -k 10 "$tmp/sh.$k.idx" "$tmp/q.npy" >> "$tmp/answers"
        done
        shards=$(best_of bash "$SRC/scripts/shards" -k 10 "$tmp/sh" "$tmp/q.npy")
        # The merge alone: what mocapidx-shards does after the jobs.
        merge=$(best_of bash -c "grep -v '^#shard' '$tmp/answers' | LC_ALL=C sort -t \"\$(printf '\\t')\" -k1,1n -k2,2gr -k3,3n |
            awk -F'\\t' 'BEGIN { OFS = \"\\t\" } \$1 != q { q = \$1; r = 0 } { r++ } r > 10 { next } { print \$4, r, \$6, \$7, \$8, \$9 }'")
        if bash "$SRC/scripts/shards" -k 10 "$tmp/sh" "$tmp/q.npy" | cmp -s - "$tmp/one.tsv"; then
            same=yes
        else
            same=NO
        fi
        rm -f "$tmp"/sh.*.idx "$tmp/answers"
    fi
    rm -f "$idx"
    printf '%-9s %-8s %-8s %-8s %-8s %-8s %-8s %-8s %-9s %-8s %s\n' "$size" "$storage" "$build" \
        "$gb" "$tz" "$tf" "$split" "$shard" "$shards" "$merge" "$same"
}

printf '%-9s %-8s %-8s %-8s %-8s %-8s %-8s %-8s %-9s %-8s %s\n' entries storage build_s \
    size_GB zcos_s first_s split_s shard_s shards_s merge_s same
for size in $SIZES; do
    index_kb=$((size * (N * 8 + 48) / 1024))
    if [ "$(free_kb)" -lt $((index_kb * 35 / 10)) ]; then
        echo "$size: skipped: $(($(free_kb) / 1048576)) GB free in $tmp, about $((index_kb * 35 / 10 / 1048576)) GB needed"
        continue
    fi
    if [ "$(mem_kb)" -lt $((index_kb * 12 / 10)) ]; then
        echo "$size: skipped: $(($(mem_kb) / 1048576)) GB of memory available, about $((index_kb * 12 / 10 / 1048576)) GB needed"
        continue
    fi
    # The window files of CHUNK entries, built one by one, merged.
    build=0 parts=() left=$size c=0
    while [ "$left" -gt 0 ]; do
        c=$((c + 1))
        n=$((left < CHUNK ? left : CHUNK))
        "$gen" "$n" "$N" "$c" "$tmp/c$c.vec" "$tmp/q.npy" || exit 1
        t=$(time_of idxbuild -s zcos -W -o "$tmp/c$c.idx" "$tmp/c$c.vec")
        rm -f "$tmp/c$c.vec"
        build=$(awk -v a="$build" -v b="$t" 'BEGIN { print a + b }')
        parts+=("$tmp/c$c.idx")
        left=$((left - n))
    done
    if [ "${#parts[@]}" -gt 1 ]; then
        t=$(time_of idxbuild -o "$tmp/s.idx" "${parts[@]}")
        build=$(awk -v a="$build" -v b="$t" 'BEGIN { print a + b }')
        rm -f "${parts[@]}"
    else
        mv "${parts[0]}" "$tmp/s.idx"
    fi
    # float32: the float64 index rounded (idxbuild --float32 of it).
    b32=$(time_of idxbuild --float32 -o "$tmp/s32.idx" "$tmp/s.idx")
    measure "$tmp/s32.idx" float32 "$b32"
    measure "$tmp/s.idx" float64 "$build"
done
echo "entries of $N values; times in seconds, whole processes, best of $RUNS for queries"
echo "build_s: float64 from window files (merged beyond 1M); float32: idxbuild --float32 of the float64 index"
echo "shard_s: the slowest of the 4 shards' queries; shards_s: mocapidx-shards -k 10, 4 jobs on $(nproc) cores"
echo "targets: 10M entries, one query at most 1.0 s (float32); the merge at most 10% of the slowest shard"
