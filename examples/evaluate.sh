#!/usr/bin/env bash
# evaluate.sh - measure retrieval quality of pipeline configurations.
#
# Usage: evaluate.sh [-d MOTIONS] [-w WORKDIR] [-B BINDIR] [-j JOBS] [-m MINCLASS] [CONFIGS]
#
# For every configuration line of CONFIGS (default: eval-configs.tsv beside
# this script) it builds the index of the labelled BVH directory MOTIONS
# (default ../shared/data/cmu; it needs NAME.bvh.gz files and labels.tsv)
# with examples/Makefile (PIPELINE=paper, the stages' flags from CONFIGS)
# and evaluates it with idxeval (leave-one-out over
# the labels with at least MINCLASS motions, default 3; the other motions
# stay in the index as distractors).  It prints one markdown table row per
# configuration: macro-F1 at the best epsilon, mAP, and precision/recall of
# walk, run and dance at their best-F1 epsilon (the paper's Table 2).
#
# A configuration line has tab-separated fields:
#   NAME  BVH2ANG_FLAGS  SOMTRAIN_FLAGS  PCAVEC_FLAGS  IDXBUILD_FLAGS  IDXEVAL_FLAGS
# ('-' for none; '#' starts a comment).  Indexes built for a configuration
# are kept under WORKDIR/NAME (default ./eval-out), so a rerun only redoes
# what changed.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
motions=$here/../../shared/data/cmu work=eval-out bin= jobs=2 minclass=3
while getopts 'd:w:B:j:m:h' opt; do
    case $opt in
    d) motions=$OPTARG ;;
    w) work=$OPTARG ;;
    B) bin=${OPTARG%/}/ ;;
    j) jobs=$OPTARG ;;
    m) minclass=$OPTARG ;;
    *) echo "Usage: $0 [-d MOTIONS] [-w WORKDIR] [-B BINDIR] [-j JOBS] [-m MINCLASS] [CONFIGS]" >&2; exit 2 ;;
    esac
done
shift $((OPTIND - 1))
configs=${1:-$here/eval-configs.tsv}
[ -f "$motions/labels.tsv" ] || { echo "$0: $motions/labels.tsv: no labelled motions there." >&2; exit 1; }
mkdir -p "$work"

dash() { [ "$1" = - ] && echo "" || echo "$1"; }

echo "| configuration | macro-F1 | mAP | walk P/R | run P/R | dance P/R | seconds |"
echo "|---|---|---|---|---|---|---|"
while IFS=$'\t' read -r name b2a som pca ib ie; do
    case $name in ''|'#'*) continue ;; esac
    out=$work/$name
    start=$(date +%s.%N)
    make -s -j"$jobs" -f "$here/Makefile" PIPELINE=paper MOTIONS="$motions" OUT="$out" BIN="$bin" \
        BVH2ANG_FLAGS="$(dash "$b2a")" SOMTRAIN_FLAGS="$(dash "$som")" \
        PCAVEC_FLAGS="$(dash "$pca")" IDXBUILD_FLAGS="$(dash "$ib")" >&2
    end=$(date +%s.%N)
    # shellcheck disable=SC2046
    "${bin}idxeval" --min-class "$minclass" -e 0:1:0.005 $(dash "$ie") "$out/motions.idx" > "$out/eval.tsv"
    awk -F'\t' -v name="$name" -v secs="$(awk -v a="$start" -v b="$end" 'BEGIN { print b - a }')" '
        $1 == "best" { p[$3] = sprintf("%.2f/%.2f", $4, $5); if ($3 == "macro") f1 = $6 }
        $1 == "map" && $2 == "macro" { map = $4 }
        END { printf "| %s | %.3f | %.3f | %s | %s | %s | %.1f |\n", name, f1, map,
                     p["walk"], p["run"], p["dance"], secs }' "$out/eval.tsv"
done < "$configs"
