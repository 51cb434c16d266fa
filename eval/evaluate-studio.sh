#!/usr/bin/env bash
# evaluate-studio.sh - retrieval quality of the pipelines on a studio
# library whose actions come in several styles (bandai2-dev).
#
# Usage: evaluate-studio.sh [-d MOTIONS] [-w WORKDIR] [-B BINDIR] [-j JOBS] [PIPELINE...]
#
# MOTIONS (default ../shared/data/bandai2-dev) holds NAME.bvh.gz files named
# PREFIX_ACTION_STYLE_ID and a labels.tsv (FILE<TAB>ACTION).  Each PIPELINE
# is a script of scripts/ with its options ("pipeline", "pipeline -b",
# "pipeline-any"; default: those three and "pipeline-any -b"): every
# motion goes through it once (JOBS at a time, default 2; kept under
# WORKDIR, default ./eval-studio, so a rerun redoes nothing), the index is
# built with the options the script prints with -I, and idxeval measures:
#   leave-one-out: mAP over all queries and per action;
#   held out by style: the styles active, elderly, exhausted and feminine
#   in the index, the queries from masculine, normal and youthful: P@1,
#   P@5, mAP and hubness (the largest share of queries with one and the
#   same top hit of another action than theirs, idxeval's wronghub line,
#   then the plain share, its hubness line);
# then the same with the similarity learned from the labels (idxbuild
# --learn on the index side: leave-one-out honest, idxeval(1)).
# It prints a markdown table row per pipeline, then the per-action mAPs.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
motions=$here/../../shared/data/bandai2-dev work=eval-studio bin= jobs=2
while getopts 'd:w:B:j:h' opt; do
    case $opt in
    d) motions=$OPTARG ;;
    w) work=$OPTARG ;;
    B) bin=${OPTARG%/}/ ;;
    j) jobs=$OPTARG ;;
    *) echo "Usage: $0 [-d MOTIONS] [-w WORKDIR] [-B BINDIR] [-j JOBS] [PIPELINE...]" >&2; exit 2 ;;
    esac
done
shift $((OPTIND - 1))
[ $# -gt 0 ] || set -- pipeline "pipeline -b" pipeline-any "pipeline-any -b"
[ -f "$motions/labels.tsv" ] || { echo "$0: $motions/labels.tsv: no labelled motions there." >&2; exit 1; }
mkdir -p "$work"

# measure NAME IDXBUILD_OPTS SUFFIX: the indexes of $out with those options
# (SUFFIX tells their files apart), idxeval's figures, one table row.
measure() {
    local part list sfx=$3
    for part in motions index queries; do
        list=$out/list.tsv; [ $part = motions ] || list=$out/$part.tsv
        # shellcheck disable=SC2086
        "${bin}idxbuild" $2 -o "$out/$part$sfx.idx" -f "$list"
    done
    "${bin}idxeval" "$out/motions$sfx.idx" > "$out/loo$sfx.tsv"
    "${bin}idxeval" --queries "$out/queries$sfx.idx" "$out/index$sfx.idx" > "$out/held$sfx.tsv"
    "${bin}idxeval" -k 1 --queries "$out/queries$sfx.idx" "$out/index$sfx.idx" > "$out/held1$sfx.tsv"
    awk -F'\t' -v name="$1" '
        FILENAME ~ /loo[^\/]*$/ && $1 == "all" { loo = $9 }
        FILENAME ~ /held[^1\/]*$/ && $1 == "all" { p5 = $8; map = $9 }
        FILENAME ~ /held[^1\/]*$/ && $1 == "hubness" { hub = sprintf("%.3f", $6) }
        FILENAME ~ /held[^1\/]*$/ && $1 == "wronghub" { whub = sprintf("%.3f (%s)", $6, $2) }
        FILENAME ~ /held1[^\/]*$/ && $1 == "all" { p1 = $8 }
        END { printf "| %s | %.3f | %.3f | %.3f | %.3f | %s | %s |\n", name, loo, p1, p5, map, whub, hub }' \
        "$out/loo$sfx.tsv" "$out/held$sfx.tsv" "$out/held1$sfx.tsv"
}

echo "| pipeline | LOO mAP | style-held-out P@1 | P@5 | mAP | wrong-hub share | hub share |"
echo "|---|---|---|---|---|---|---|"
for p in "$@"; do
    read -r script opts <<< "$p"
    name=$(printf '%s' "$p" | tr -c 'A-Za-z0-9\n-' '_')
    out=$work/$name
    # The vectors, JOBS at a time; a vector already made is kept.
    "$here/make-vectors.sh" ${bin:+-B "$bin"} -j "$jobs" "$motions" "$out" "$script" "${opts:-}"
    # shellcheck disable=SC2086
    ib=$("$here/../scripts/$script" $opts -I)
    awk -F'\t' -f "$here/style-split.awk" "$out/list.tsv" > "$out/index.tsv" 2> "$out/queries.tsv"
    measure "$p" "$ib" ""
    measure "$p --learn" "$ib --learn" -learn
done
echo
echo "Per action, leave-one-out mAP / style-held-out mAP:"
for p in "$@"; do
  for sfx in "" -learn; do
    out=$work/$(printf '%s' "$p" | tr -c 'A-Za-z0-9\n-' '_')
    awk -F'\t' -v name="$p${sfx:+ --learn}" '
        FNR == 1 { f++ } $1 != "class" { next }
        f == 1 { loo[$2] = $9; order[++n] = $2 } f == 2 { held[$2] = $9 }
        END { printf "%s:", name; for (i = 1; i <= n; i++) printf " %s %.2f/%s", order[i], loo[order[i]],
                     (order[i] in held) ? sprintf("%.2f", held[order[i]]) : "-"; print "" }' \
        "$out/loo$sfx.tsv" "$out/held$sfx.tsv"
  done
done
