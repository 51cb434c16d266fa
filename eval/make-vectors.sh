#!/usr/bin/env bash
# make-vectors.sh - one pipeline's vectors of every labelled motion of a
# library, and their idxbuild list, for the eval scripts.
#
# Usage: make-vectors.sh [-B BINDIR] [-j JOBS] MOTIONS OUT SCRIPT [OPTIONS]
#
# MOTIONS holds NAME.bvh[.gz] files and a labels.tsv (FILE<TAB>LABEL).  Each
# labelled motion goes through scripts/SCRIPT with OPTIONS (one argument,
# split at spaces: "-b -R"), JOBS at a time (default 2), into
# OUT/vec/NAME.vec; a vector already there is kept, so a rerun redoes
# nothing.  OUT/list.tsv is then the idxbuild list (VECTOR<TAB>LABEL), in
# labels.tsv's order.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
bin='' jobs=2
usage() { echo "Usage: $0 [-B BINDIR] [-j JOBS] MOTIONS OUT SCRIPT [OPTIONS]" >&2; exit 2; }
while getopts 'B:j:' opt; do
    case $opt in
    B) bin=${OPTARG%/} ;;
    j) jobs=$OPTARG ;;
    *) usage ;;
    esac
done
shift $((OPTIND - 1))
[ $# -ge 3 ] || usage
motions=$1 out=$2 script=$3 opts=${4:-}
mkdir -p "$out/vec"
awk -F'\t' '!/^#/ && NF >= 2 { print $1 }' "$motions/labels.tsv" |
    while read -r f; do
        n=${f%.gz}; n=${n%.bvh}
        [ -s "$out/vec/$n.vec" ] || printf '%s\n' "$f"
    done |
    xargs -r -P "$jobs" -I{} sh -c 'n=${1%.gz}; n=${n%.bvh}
        "$2/$3" ${4:+$4} ${5:+-B "$5"} "$6/$1" > "$7/$n.vec.tmp" && mv "$7/$n.vec.tmp" "$7/$n.vec"' \
        sh {} "$here/../scripts" "$script" "$opts" "$bin" "$motions" "$out/vec"
awk -F'\t' -v dir="$out/vec" '!/^#/ && NF >= 2 { n = $1; sub(/\.gz$/, "", n); sub(/\.bvh$/, "", n)
    print dir "/" n ".vec\t" $2 }' "$motions/labels.tsv" > "$out/list.tsv"
