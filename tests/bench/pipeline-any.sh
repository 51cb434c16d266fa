#!/bin/sh
# pipeline-any.sh - benchmark (not a test): the 98 CMU motions to index
# vectors through scripts/pipeline (6d rotations) and through
# scripts/pipeline-any (canonical bone directions), 2 jobs (xargs -P 2),
# against bvh2ang alone on the same files with 2 jobs (output to
# /dev/null): the target is at most 5x bvh2ang.  Wall and CPU seconds
# (user + system of every process started); the machine may be shared, so
# the runs are interleaved $BENCH_REPEAT times (default 3) and each figure
# is the minimum.  Ratios are given from wall and from CPU.  It never
# fails on a time.
set -eu
shared="${MOCAPIDX_SHARED:-${MOCAPIDX_SRCDIR:-.}/../shared}"
cmu="$shared/data/cmu"
repeat="${BENCH_REPEAT:-3}"
if ! ls "$cmu"/*.bvh.gz >/dev/null 2>&1; then
    echo "pipeline-any bench: skipped: no CMU motions in $cmu"
    exit 0
fi
ex="${MOCAPIDX_SRCDIR:-.}/scripts"
command -v bvh2ang >/dev/null 2>&1 || { echo "pipeline-any bench: bvh2ang is not on PATH" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT INT TERM
n=$(ls "$cmu"/*.bvh.gz | wc -l)

now() { date +%s.%N; }

# Run "$@": print its wall seconds and the CPU seconds (user + system) of
# the processes it started.
timed() {
    t0=$(now)
    cpu=$( ("$@" >/dev/null; times) | awk '
        END { split($1, u, /[ms]/); split($2, s, /[ms]/); print u[1] * 60 + u[2] + s[1] * 60 + s[2] }')
    t1=$(now)
    awk -v a="$t0" -v b="$t1" -v c="$cpu" 'BEGIN { print b - a, c }'
}

# Every CMU file through "$@" FILE, 2 at a time, each output to a file of
# its own under $tmp/out (bvh2ang's to /dev/null).  The sh -c that does the
# redirection names the output without basename and execs the script, so
# each motion starts the script alone, as in a user's loop (for f in ...;
# do pipeline-any "$f" > ...; done).
each2() {
    rm -rf "$tmp/out"; mkdir "$tmp/out"
    ls "$cmu"/*.bvh.gz | xargs -P 2 -I '{}' sh -c 'f="{}"; f=${f##*/}; exec "$@" "{}" > "$0/${f%.bvh.gz}.vec"' "$tmp/out" "$@"
}
ang2() {
    ls "$cmu"/*.bvh.gz | xargs -P 2 -n 1 bvh2ang > /dev/null
}

: > "$tmp/times"
i=0
while [ "$i" -lt "$repeat" ]; do
    {
        timed ang2
        timed each2 sh "$ex/pipeline"
        timed each2 sh "$ex/pipeline-any"
    } | tr '\n' ' ' >> "$tmp/times"
    echo >> "$tmp/times"
    i=$((i + 1))
done
set -- $(awk '{ for (k = 1; k <= NF; k++) if (NR == 1 || $k < m[k]) m[k] = $k; n = NF }
              END { for (k = 1; k <= n; k++) printf "%s ", m[k]; print "" }' "$tmp/times")
echo "pipeline-any bench: $n CMU motions, 2 jobs, best of $repeat interleaved runs: wall s (CPU s), ratio to bvh2ang from wall [from CPU]"
awk -v n="$n" -v a="$*" 'BEGIN {
    split(a, t, " ")
    printf "  bvh2ang alone:          %6.2f s (%6.2f)\n", t[1], t[2]
    printf "  scripts/pipeline:      %6.2f s (%6.2f)  %5.1fx [%5.1fx]  %.3f s per motion\n", t[3], t[4], t[3] / t[1], t[4] / t[2], t[3] / n
    printf "  scripts/pipeline-any:  %6.2f s (%6.2f)  %5.1fx [%5.1fx]  %.3f s per motion   <- target <= 5x\n", t[5], t[6], t[5] / t[1], t[6] / t[2], t[5] / n
}'
