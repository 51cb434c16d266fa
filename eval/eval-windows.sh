#!/usr/bin/env bash
# eval-windows.sh - where in a long take: segment mAP and hit@1 of scripts/windows.
#
# Usage: eval-windows.sh [-d MOTIONS] [-w WORKDIR] [-B BINDIR] [-j JOBS] [-b] [-l LEN] [-p HOP] [-m MINUTES]
#
# Builds long takes with ground truth from the labelled clips of MOTIONS
# (default ../shared/data/cmu) with splice-takes: every 4th clip of each
# label with at least 3 clips is held out as a query, the others are
# spliced end to end into 4 takes (WORKDIR/segments.tsv: where each clip
# lies).  Each take goes through scripts/windows (window length LEN, hop
# HOP: its defaults unless given), into one index built with
# `idxbuild $(scripts/windows -I)`; each query clip goes through
# scripts/windows -q and `idxquery --suppress` ranks every window of the
# takes against it (-b: scripts/windows -b, with its blocks).
# score-windows scores the ranked lists: a hit is right when it overlaps a
# segment of the query's label by at least half of the shorter of the two,
# right hits on a segment already found are skipped.
# Prints segment AP and hit@1 per label and over all queries (TSV).
#
# Then it splices a take of MINUTES minutes (default 10; 0: skip) and
# prints how long scripts/windows and idxbuild take to index it.
# WORKDIR (default ./eval-windows-out) keeps everything; a rerun redoes it.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
motions=$here/../../shared/data/cmu work=eval-windows-out bin= jobs=2 minutes=10 wopts=()
usage() {
    echo "Usage: $0 [-d MOTIONS] [-w WORKDIR] [-B BINDIR] [-j JOBS] [-b] [-l LEN] [-p HOP] [-m MINUTES]" >&2
    exit 2
}
while getopts 'd:w:B:j:bl:p:m:h' opt; do
    case $opt in
    d) motions=$OPTARG ;;
    w) work=$OPTARG ;;
    B) bin=${OPTARG%/}/ ;;
    j) jobs=$OPTARG ;;
    b) wopts+=(-b) ;;
    l) wopts+=(-l "$OPTARG") ;;
    p) wopts+=(-p "$OPTARG") ;;
    m) minutes=$OPTARG ;;
    *) usage ;;
    esac
done
shift $((OPTIND - 1))
[ $# -eq 0 ] || usage
[ -f "$motions/labels.tsv" ] || { echo "$0: $motions/labels.tsv: no labelled motions there." >&2; exit 1; }
python=$(for p in python3 /usr/bin/python3; do command -v "$p" && break; done) ||
    { echo "$0: needs python3." >&2; exit 1; }
win=("$here/../scripts/windows" ${bin:+-B "$bin"} "${wopts[@]}")
rm -rf "$work" && mkdir -p "$work/q"

"$python" "$here/splice-takes" "$motions" "$work"
# The takes' window vectors, JOBS at a time.
# xargs appends the file to scripts/windows' words: run them, output beside it.
printf '%s\n' "$work"/take*.bvh | xargs -P "$jobs" -n 1 bash -c \
    'f=${!#}; "${@:1:$#-1}" "$f" > "${f%.bvh}.vec"' bash "${win[@]}"
cut -f1 "$work/queries.tsv" | xargs -P "$jobs" -n 1 bash -c \
    'f=${!#}; b=${f##*/}; "${@:1:$#-1}" -q "$f" > "$0/${b%.gz}.vec"' "$work/q" "${win[@]}"
# shellcheck disable=SC2046
"${bin}idxbuild" $("${win[@]}" -I) -o "$work/takes.idx" -l take "$work"/take*.vec
: > "$work/results.tsv"
while IFS=$'\t' read -r clip label; do
    "${bin}idxquery" --suppress -k 1000000 "$work/takes.idx" "$work/q/$(basename "$clip" .gz).vec" |
        sed "s|^|$clip	|" >> "$work/results.tsv"
done < "$work/queries.tsv"
"$python" "$here/score-windows" "$work/segments.tsv" "$work/queries.tsv" "$work/results.tsv"

if [ "$minutes" != 0 ]; then
    "$python" "$here/splice-takes" -m "$minutes" "$motions" "$work"
    frames=$(sed -n 's/^Frames: //p' "$work/long.bvh")
    t0=$(date +%s.%N)
    "${win[@]}" "$work/long.bvh" > "$work/long.vec"
    t1=$(date +%s.%N)
    "${bin}idxbuild" $("${win[@]}" -I) -o "$work/long.idx" -l take "$work/long.vec"
    t2=$(date +%s.%N)
    windows=$("${bin}idxbuild" --info "$work/long.idx" | awk -F'\t' '$1 == "entries" { print $2 }')
    awk -v a="$t0" -v b="$t1" -v c="$t2" -v f="$frames" -v w="$windows" -v m="$minutes" 'BEGIN {
        printf "long-take\t%s min, %d frames, %d windows\tscripts/windows %.2f s\tidxbuild %.2f s\n",
               m, f, w, b - a, c - b }'
fi
