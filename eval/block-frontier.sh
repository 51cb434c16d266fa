#!/usr/bin/env bash
# block-frontier.sh - what the rotation rows' weight trades between a
# library like CMU's and a studio's: scripts/pipeline -b, its blocks
# weighed W,0.5,0.5,0.5 for several W, measured on both.
#
# Usage: block-frontier.sh [-c CMU] [-d STUDIO] [-w WORKDIR] [-B BINDIR] [-j JOBS] [W...]
#
# CMU (default ../shared/data/cmu) and STUDIO (default
# ../shared/data/bandai2-dev) hold NAME.bvh.gz files and a labels.tsv
# (FILE<TAB>LABEL); STUDIO's names end in _STYLE_ID.  Every motion goes
# through scripts/pipeline -b once (kept under WORKDIR, default
# ./eval-frontier).  For each rotation-block weight W (default 0.1 0.25 0.5
# 1 2 4 16; 1 is what scripts/pipeline -b -I prints) one table row: CMU
# leave-one-out macro mAP and held-out P@5 (eval/split.awk's first split),
# the studio's leave-one-out mAP and its style-held-out mAP (styles active,
# elderly, exhausted, feminine indexed, the others querying), all unlearned.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
cmu=$here/../../shared/data/cmu studio=$here/../../shared/data/bandai2-dev
work=eval-frontier bin='' jobs=2
while getopts 'c:d:w:B:j:h' opt; do
    case $opt in
    c) cmu=$OPTARG ;;
    d) studio=$OPTARG ;;
    w) work=$OPTARG ;;
    B) bin=${OPTARG%/}/ ;;
    j) jobs=$OPTARG ;;
    *) echo "Usage: $0 [-c CMU] [-d STUDIO] [-w WORKDIR] [-B BINDIR] [-j JOBS] [W...]" >&2; exit 2 ;;
    esac
done
shift $((OPTIND - 1))
[ $# -gt 0 ] || set -- 0.1 0.25 0.5 1 2 4 16
for lib in "$cmu" "$studio"; do
    [ -f "$lib/labels.tsv" ] || { echo "$0: $lib/labels.tsv: no labelled motions there." >&2; exit 1; }
done

"$here/make-vectors.sh" ${bin:+-B "$bin"} -j "$jobs" "$cmu" "$work/cmu" pipeline -b
"$here/make-vectors.sh" ${bin:+-B "$bin"} -j "$jobs" "$studio" "$work/studio" pipeline -b
awk -F'\t' -v want=index -f "$here/split.awk" "$work/cmu/list.tsv" > "$work/cmu/index.tsv"
awk -F'\t' -v want=queries -f "$here/split.awk" "$work/cmu/list.tsv" > "$work/cmu/queries.tsv"
awk -F'\t' -f "$here/style-split.awk" "$work/studio/list.tsv" > "$work/studio/index.tsv" \
    2> "$work/studio/queries.tsv"

# column FILE KIND FIELD: field FIELD of the KIND line (macro, all) of
# idxeval's output FILE, to 3 decimals.
column() {
    awk -F'\t' -v kind="$2" -v f="$3" '$1 == kind { printf "%.3f", $f }' "$1"
}
echo "| rotation weight W (-b W,0.5,0.5,0.5) | CMU leave-one-out mAP | CMU held-out P@5 | studio leave-one-out mAP | studio style-held-out mAP |"
echo "|---|---|---|---|---|"
for w in "$@"; do
    for lib in cmu studio; do
        for part in list index queries; do
            "${bin}idxbuild" -b "$w,0.5,0.5,0.5" -o "$work/$lib/$part.idx" -f "$work/$lib/$part.tsv"
        done
        "${bin}idxeval" "$work/$lib/list.idx" > "$work/$lib/loo.tsv"
        "${bin}idxeval" --queries "$work/$lib/queries.idx" "$work/$lib/index.idx" > "$work/$lib/held.tsv"
    done
    printf '| %s | %s | %s | %s | %s |\n' "$w" "$(column "$work/cmu/loo.tsv" macro 9)" \
        "$(column "$work/cmu/held.tsv" all 8)" "$(column "$work/studio/loo.tsv" all 9)" \
        "$(column "$work/studio/held.tsv" all 9)"
done
