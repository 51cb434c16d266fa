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
# walk, run and dance at their best-F1 epsilon (the paper's Table 2); then,
# held out, precision at 5 and mAP (means over the scored queries, idxeval's
# "all" row) and hubness (the largest share of queries with one and the same
# top hit, and that entry) of queries from outside the index (idxeval
# --queries, every held-out label with at least 2 motions in the index).
#
# The held-out split, from the CMU names SUBJECT_TAKE: a class whose
# motions all come from one subject is split by take (odd takes in the
# index, even takes are queries); any other class by subject (odd subjects
# in the index, even subjects' motions are queries).  The same vectors
# serve every evaluation; nothing is recomputed.  The last two columns are
# precision at 5 and hubness of a second split, the first one with sides
# swapped (even subjects or takes in the index, odd ones query), except
# that a class whose swapped index would hold fewer than 2 motions keeps
# its first sides (on CMU: run, whose swapped index would be 02_03
# alone); a hub on one split only is a hub of that split's actors.
#
# A configuration line has tab-separated fields:
#   NAME  BVH2ANG_FLAGS  SOMTRAIN_FLAGS  SUMMARY_FLAGS  IDXBUILD_FLAGS  IDXEVAL_FLAGS
# ('-' for none; SOMTRAIN_FLAGS 'nomap' leaves somtrain out, so the last
# stage summarises the frames: examples/Makefile MAP=no; SUMMARY_FLAGS
# are matstat's when they start with --rows (examples/Makefile
# MATSTAT_FLAGS), else pcavec's (PCAVEC_FLAGS); '#' starts a comment).  Indexes built for a configuration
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

# split LIST WANT [swapped]: the lines of the idxbuild list LIST
# (VEC<TAB>LABEL) that go into the held-out index (WANT "index") or are
# its queries ("queries"); with "swapped", of the second split (split.awk).
split() {
    awk -F'\t' -v want="$2" -v swapped="${3:-}" -f "$here/split.awk" "$1"
}

# held_out PREFIX [swapped]: the held-out evaluation of one split of the
# configuration's vectors ($out/list.tsv, idxbuild flags $ib, idxeval
# flags $ie): $out/PREFIX-index.tsv and -queries.tsv, their indexes, and
# idxeval --queries' output in $out/PREFIX-out.tsv (empty when no query
# has a class of the index).
held_out() {
    split "$out/list.tsv" index "${2:-}" > "$out/$1-index.tsv"
    split "$out/list.tsv" queries "${2:-}" > "$out/$1-queries.tsv"
    # shellcheck disable=SC2046
    "${bin}idxbuild" $(dash "$ib") -o "$out/$1-index.idx" -f "$out/$1-index.tsv"
    # shellcheck disable=SC2046
    "${bin}idxbuild" $(dash "$ib") -o "$out/$1-queries.idx" -f "$out/$1-queries.tsv"
    # shellcheck disable=SC2046
    "${bin}idxeval" --min-class 2 $(dash "$ie") --queries "$out/$1-queries.idx" \
        "$out/$1-index.idx" > "$out/$1-out.tsv" || : > "$out/$1-out.tsv"
}

echo "| configuration | macro-F1 | mAP | walk P/R | run P/R | dance P/R | held-out P@5 | held-out mAP | hubness | seconds | split 2 P@5 | split 2 hubness |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|"
while IFS=$'\t' read -r name b2a som pca ib ie; do
    case $name in ''|'#'*) continue ;; esac
    out=$work/$name
    start=$(date +%s.%N)
    map=yes
    if [ "$som" = nomap ]; then map=no som=-; fi
    mst=-
    case $pca in --rows*) mst=$pca pca=- ;; esac
    make -s -j"$jobs" -f "$here/../examples/Makefile" PIPELINE=paper MOTIONS="$motions" OUT="$out" BIN="$bin" \
        MAP="$map" BVH2ANG_FLAGS="$(dash "$b2a")" SOMTRAIN_FLAGS="$(dash "$som")" \
        PCAVEC_FLAGS="$(dash "$pca")" MATSTAT_FLAGS="$(dash "$mst")" IDXBUILD_FLAGS="$(dash "$ib")" >&2
    end=$(date +%s.%N)
    # shellcheck disable=SC2046
    "${bin}idxeval" --sweep --min-class "$minclass" -e 0:1:0.005 $(dash "$ie") "$out/motions.idx" > "$out/eval.tsv"
    # held out: the same vectors, split into an index and its queries,
    # both ways
    held_out held
    held_out held2 swapped
    awk -F'\t' -v name="$name" -v secs="$(awk -v a="$start" -v b="$end" 'BEGIN { print b - a }')" '
        FILENAME ~ /eval.tsv$/ && $1 == "best" { p[$3] = sprintf("%.2f/%.2f", $4, $5); if ($3 == "macro") f1 = $6 }
        FILENAME ~ /eval.tsv$/ && $1 == "map" && $2 == "macro" { map = $4 }
        FILENAME ~ /held-out.tsv$/ && $1 == "all" { hp = sprintf("%.3f", $8); hm = sprintf("%.3f", $9) }
        FILENAME ~ /held-out.tsv$/ && $1 == "hubness" { hub = sprintf("%.3f (%s)", $6, $2) }
        FILENAME ~ /held2-out.tsv$/ && $1 == "all" { hp2 = sprintf("%.3f", $8) }
        FILENAME ~ /held2-out.tsv$/ && $1 == "hubness" { hub2 = sprintf("%.3f (%s)", $6, $2) }
        END { printf "| %s | %.3f | %.3f | %s | %s | %s | %s | %s | %s | %.1f | %s | %s |\n", name, f1, map,
                     p["walk"], p["run"], p["dance"], hp == "" ? "-" : hp, hm == "" ? "-" : hm,
                     hub == "" ? "-" : hub, secs, hp2 == "" ? "-" : hp2, hub2 == "" ? "-" : hub2 }' \
        "$out/eval.tsv" "$out/held-out.tsv" "$out/held2-out.tsv"
done < "$configs"
