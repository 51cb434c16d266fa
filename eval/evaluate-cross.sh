#!/usr/bin/env bash
# evaluate-cross.sh - retrieval across skeletons, exporters, units, headings
# and frame rates: one index of a labelled BVH set and transformed copies.
#
# Usage: evaluate-cross.sh [-d MOTIONS] [-E EDGE] [-w WORKDIR] [-B BINDIR]
#                          [-j JOBS] [-m MINCLASS] [-p PIPELINE]
#
# The labelled motions of MOTIONS (default ../shared/data/cmu: NAME.bvh.gz
# files, CMU BVH joint names, and labels.tsv) are the source "cmu"; four
# more sources are copies of every motion written by tests/bvhvariant.py:
#   daz     joints renamed to DAZ/Poser names, offsets and positions x 2.54
#   mb      MotionBuilder/Bandai names, a static joint_Root above the hips
#   mixamo  mixamorig: names, the whole take turned 90 degrees about y
#   asf     CMU ASF names, resampled from 120 to 30 frames per second
# Every motion of every source goes through PIPELINE (default
# scripts/pipeline-any beside this script; it must take -B BINDIR and
# print its idxbuild options with -I) to one vector, all vectors into one
# index, and every vector queries that index (idxquery).  The scores are
# mean average precision over the labels with at least MINCLASS motions
# (default 3; the others stay in as wrong answers), macro (the mean of the
# labels' mAPs), for each source's queries:
#   within   ranking only the entries of the query's own source (itself
#            left out): what a single-source index gives;
#   cross    ranking only the entries of the other sources, leaving out the
#            query's own copies there (the same take transformed): a walk
#            of one source must find the other takes' walks in the others;
#   +copies  the same with the copies kept (they should come first).
# Then the same learned (idxbuild --learn), honestly: each take's copies
# query a model fitted on the other takes of every source (the take's
# own copies left out of the fit and of the index; no +copies column).
# Then the first source alone (its own index, leave-one-out with idxeval:
# macro-F1 at the best epsilon and mAP, as eval/evaluate.sh reports;
# then held out on eval/evaluate.sh's two splits, split.awk: P@5, mAP
# and hubness of the queries; then all of it learned),
# and the mixed library: the files of EDGE (default
# ../shared/data/bvh-edge; other exporters' skeletons) that bvh2pos maps
# join the index (label "edge"), which is rebuilt and answers each of them
# (its best three entries are printed); a file bvh2pos cannot map is
# listed as skipped with bvh2pos's message.
# Files are kept under WORKDIR (default ./eval-cross), so a rerun only
# redoes what is missing (the variants are kept across pipelines; remove
# WORKDIR/vec to score another PIPELINE).  Needs python3 (for tests/bvhvariant.py).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
motions=$here/../../shared/data/cmu edge=$here/../../shared/data/bvh-edge
work=eval-cross bin='' jobs=2 minclass=3 pipeline=$here/../scripts/pipeline-any
usage() {
    echo "Usage: $0 [-d MOTIONS] [-E EDGE] [-w WORKDIR] [-B BINDIR] [-j JOBS] [-m MINCLASS] [-p PIPELINE]" >&2
    exit 2
}
while getopts 'd:E:w:B:j:m:p:h' opt; do
    case $opt in
    d) motions=$OPTARG ;;
    E) edge=$OPTARG ;;
    w) work=$OPTARG ;;
    B) bin=${OPTARG%/}/ ;;
    j) jobs=$OPTARG ;;
    m) minclass=$OPTARG ;;
    p) pipeline=$OPTARG ;;
    h) sed -n '2,/^set -euo/{/^set -euo/d; s/^# \{0,1\}//p;}' "$0"; exit 0 ;;
    *) usage ;;
    esac
done
shift $((OPTIND - 1))
[ $# -eq 0 ] || usage
[ -f "$motions/labels.tsv" ] || { echo "$0: $motions/labels.tsv: no labelled motions there." >&2; exit 1; }
variant=$here/../tests/bvhvariant.py
[ -f "$variant" ] || { echo "$0: $variant: the variant writer is missing." >&2; exit 1; }
python=
for p in python3 /usr/bin/python3; do
    command -v "$p" >/dev/null 2>&1 && { python=$p; break; }
done
[ -n "$python" ] || { echo "$0: python3 is needed to write the variants." >&2; exit 1; }
pipe=("$pipeline")
[ -z "$bin" ] || pipe+=(-B "$bin")
ib=$("${pipe[@]}" -I)   # the idxbuild options of the pipeline's vectors
mkdir -p "$work/bvh" "$work/vec"

# source name, then the bvhvariant.py options ("-": the files as they are).
sources='cmu	-
daz	--rename daz --scale 2.54
mb	--rename mb --static-root
mixamo	--rename mixamo --turn 90
asf	--rename asf --fps 30'

# The labelled takes: NAME<TAB>LABEL.
awk -F'\t' '!/^#/ && NF >= 2 { f = $1; sub(/\.bvh(\.gz)?$/, "", f); print f "\t" $2 }' \
    "$motions/labels.tsv" > "$work/labels.tsv"

# One job line per source and take: SOURCE NAME OPTIONS...; the job writes
# the variant (unless the source is cmu) and the vector, if missing.
job() {
    local src=$1 name=$2; shift 2
    local in=$motions/$name.bvh.gz out=$work/vec/$src-$name.vec
    [ -f "$in" ] || in=$motions/$name.bvh
    [ -s "$out" ] && return 0
    if [ "$1" != - ]; then
        if [ ! -s "$work/bvh/$src-$name.bvh" ]; then
            "$python" "$variant" "$@" "$in" "$work/bvh/$src-$name.bvh.tmp"
            mv "$work/bvh/$src-$name.bvh.tmp" "$work/bvh/$src-$name.bvh"
        fi
        in=$work/bvh/$src-$name.bvh
    fi
    "${pipe[@]}" "$in" > "$out.tmp" && mv "$out.tmp" "$out"
}
export -f job
export motions work python variant
export PIPE_ARGS="${pipe[*]}"
while IFS=$'\t' read -r src opts; do
    cut -f1 "$work/labels.tsv" | sed "s|^|$src\t|; s|\$|\t$opts|"
done <<< "$sources" > "$work/jobs.tsv"
# shellcheck disable=SC2016
tr '\t' ' ' < "$work/jobs.tsv" | xargs -P "$jobs" -L 1 bash -c \
    'pipe=($PIPE_ARGS); job "$@"' job >&2

# The index of all sources: SOURCE-NAME entries labelled as NAME is.
while IFS=$'\t' read -r src _; do
    awk -F'\t' -v s="$src" -v d="$work/vec" '{ print d "/" s "-" $1 ".vec\t" $2 }' "$work/labels.tsv"
done <<< "$sources" > "$work/list.tsv"
# shellcheck disable=SC2086
"${bin}idxbuild" $ib -o "$work/cross.idx" -f "$work/list.tsv"
n=$(wc -l < "$work/list.tsv")
cut -f1 "$work/list.tsv" | xargs cat > "$work/queries.vec"
"${bin}idxquery" -k "$n" -o "$work/ranks.tsv" "$work/cross.idx" "$work/queries.vec"

echo "cross-source retrieval: $n entries ($(wc -l < "$work/labels.tsv") takes x $(wc -l <<< "$sources") sources), pipeline $(basename "$pipeline") ($ib), mAP over labels with >= $minclass takes"
echo
# score RANKS [learned]: the table rows (within, cross, cross with copies
# kept) of idxquery's rankings RANKS, queries named "queries:N" (N the row
# of list.tsv); with "learned", the copies-kept column is "-" (the take's
# copies are not in the index that ranks it).
score() {
    echo "| source | variant | within mAP | cross mAP | cross mAP, copies kept |"
    echo "|---|---|---|---|---|"
    awk -F'\t' -v minclass="$minclass" -v sources="$sources" -v learned="${2:-}" '
    # Entry name SOURCE-NAME: its source and its take.
    function src(e) { return substr(e, 1, index(e, "-") - 1) }
    function take(e) { return substr(e, index(e, "-") + 1) }
    FNR == 1 { file++ }
    file == 1 { lab[$1] = $2; count[$2]++; next }
    file == 2 { e = $1; sub(/.*\//, "", e); sub(/\.vec$/, "", e); qname[FNR] = e; nq = FNR; next }
    # ranks.tsv: query rank name label cos angle, best first; idxquery
    # names the queries of queries.vec "queries:N", N its row in list.tsv.
    {
        q = $1; sub(/.*:/, "", q); e = $3; l = $4; me = qname[q]; ql = lab[take(me)]
        if (count[ql] < minclass || e == me) next
        for (k = 1; k <= 3; k++) {
            if (k == 1 && src(e) != src(me)) continue
            if (k > 1 && src(e) == src(me)) continue
            if (k == 2 && take(e) == take(me)) continue
            key = q SUBSEP k
            seen[key]++
            if (l == ql) { hits[key]++; ap[key] += hits[key] / seen[key] }
        }
    }
    END {
        n = split(sources, sl, "\n")
        for (q = 1; q <= nq; q++) {
            me = qname[q]; ql = lab[take(me)]
            if (count[ql] < minclass) continue
            s = src(me)
            for (k = 1; k <= 3; k++) {
                key = q SUBSEP k
                a = hits[key] > 0 ? ap[key] / hits[key] : 0
                sum[s, ql, k] += a; num[s, ql, k]++
                sum["all", ql, k] += a; num["all", ql, k]++
            }
            labs[ql] = 1
        }
        sl[n + 1] = "all\tall sources"
        for (i = 1; i <= n + 1; i++) {
            split(sl[i], f, "\t"); s = f[1]
            desc = f[2] == "-" ? "the files as they are" : f[2]
            line = "| " s " | " desc
            for (k = 1; k <= 3; k++) {
                if (k == 3 && learned) { line = line " | -"; continue }
                m = 0; c = 0
                for (l in labs) if (num[s, l, k]) { m += sum[s, l, k] / num[s, l, k]; c++ }
                line = line sprintf(" | %.3f", c ? m / c : 0)
            }
            print line " |"
        }
    }' "$work/labels.tsv" "$work/list.tsv" "$1"
}

score "$work/ranks.tsv"

# Learned (idxbuild --learn), honestly: for each take, a fit over the
# other takes of every source (its own copies left out, so that no copy of
# the query shapes the space that ranks it), queried by its copies.
: > "$work/ranks-learn.tsv"
while IFS=$'\t' read -r name _; do
    awk -F'\t' -v t="$name" '{ e = $1; sub(/.*\//, "", e); sub(/\.vec$/, "", e) }
        substr(e, index(e, "-") + 1) != t' "$work/list.tsv" > "$work/lo.tsv"
    # shellcheck disable=SC2086
    "${bin}idxbuild" $ib --learn -o "$work/lo.idx" -f "$work/lo.tsv"
    awk -F'\t' -v t="$name" '{ e = $1; sub(/.*\//, "", e); sub(/\.vec$/, "", e) }
        substr(e, index(e, "-") + 1) == t { print NR "\t" $1 }' "$work/list.tsv" > "$work/lo-rows.tsv"
    cut -f2 "$work/lo-rows.tsv" | xargs cat > "$work/lo-queries.vec"
    "${bin}idxquery" -k "$n" "$work/lo.idx" "$work/lo-queries.vec" 2> /dev/null |
        awk -F'\t' -v OFS='\t' 'FNR == NR { row[FNR] = $1; next }
            { q = $1; sub(/.*:/, "", q); $1 = "queries:" row[q]; print }' "$work/lo-rows.tsv" - \
        >> "$work/ranks-learn.tsv"
done < "$work/labels.tsv"
echo
echo "learned (idxbuild --learn), each take left out of the fit with its copies:"
echo
score "$work/ranks-learn.tsv" learned

# The first source alone, leave-one-out (idxeval), as eval/evaluate.sh
# scores a single-source index; then learned (idxbuild --learn; idxeval
# refits without each query).
first=$(head -n 1 <<< "$sources" | cut -f1)
grep "/$first-[^/]*\.vec	" "$work/list.tsv" > "$work/single.tsv"
for learn in '' --learn; do
    tag=${learn:+, learned}
    # shellcheck disable=SC2086
    "${bin}idxbuild" $ib $learn -o "$work/single.idx" -f "$work/single.tsv"
    "${bin}idxeval" --sweep --min-class "$minclass" -e 0:1:0.005 "$work/single.idx" > "$work/single-eval.tsv"
    awk -F'\t' -v s="$first" -v n="$(wc -l < "$work/single.tsv")" -v tag="$tag" '
        $1 == "best" && $3 == "macro" { f1 = $6 } $1 == "map" && $2 == "macro" { map = $4 }
        END { printf "\nsource %s alone (%d entries%s), leave-one-out: macro-F1 %.3f, mAP %.3f\n", s, n, tag, f1, map }' \
        "$work/single-eval.tsv"
    # ... and held out, on eval/evaluate.sh's two splits (split.awk): the
    # queries' precision at 5, mAP and hubness.
    for split in 1 2; do
        swapped=; [ "$split" = 1 ] || swapped=1
        for want in index queries; do
            awk -F'\t' -v want="$want" -v swapped="$swapped" -f "$here/split.awk" "$work/single.tsv" \
                > "$work/held$split-$want.tsv"
        done
        # shellcheck disable=SC2086
        "${bin}idxbuild" $ib $learn -o "$work/held$split-index.idx" -f "$work/held$split-index.tsv"
        # shellcheck disable=SC2086
        "${bin}idxbuild" $ib -o "$work/held$split-queries.idx" -f "$work/held$split-queries.tsv"
        "${bin}idxeval" --min-class 2 --queries "$work/held$split-queries.idx" "$work/held$split-index.idx" \
            > "$work/held$split-out.tsv" 2> /dev/null || : > "$work/held$split-out.tsv"
        awk -F'\t' -v s="$first" -v part="$split" -v nq="$(wc -l < "$work/held$split-queries.tsv")" -v tag="$tag" '
            $1 == "all" { p5 = $8; m = $9 } $1 == "hubness" { hub = sprintf("%.3f (%s)", $6, $2) }
            END { printf "source %s held out%s, split %d (%d queries): P@5 %.3f, mAP %.3f, hubness %s\n",
                         s, tag, part, nq, p5, m, hub }' "$work/held$split-out.tsv"
    done
done

# The mixed library: other exporters' files join the index.
echo
if [ ! -d "$edge" ]; then
    echo "mixed library: skipped: no $edge"
    exit 0
fi
cp "$work/list.tsv" "$work/mixed.tsv"
for f in "$edge"/*.bvh "$edge"/*.bvh.gz; do
    [ -f "$f" ] || continue
    b=$(basename "$f"); b=${b%.gz}; b=edge-${b%.bvh}
    if "${pipe[@]}" "$f" > "$work/vec/$b.vec" 2> "$work/vec/$b.err"; then
        printf '%s\tedge\n' "$work/vec/$b.vec" >> "$work/mixed.tsv"
    else
        echo "mixed library: skipped $(basename "$f"): $(head -c 160 "$work/vec/$b.err")..."
        rm -f "$work/vec/$b.vec"
    fi
done
# shellcheck disable=SC2086
"${bin}idxbuild" $ib -o "$work/mixed.idx" -f "$work/mixed.tsv"
echo "mixed library: $(wc -l < "$work/mixed.tsv") entries in one index ($(grep -c 'edge$' "$work/mixed.tsv") files of other exporters); each of those queries it:"
for v in $(grep 'edge$' "$work/mixed.tsv" | cut -f1); do
    b=$(basename "$v" .vec)
    echo "  ${b#edge-}: $("${bin}idxquery" -k 4 "$work/mixed.idx" "$v" | awk -F'\t' -v me="$b" '$3 != me { printf "%s%s (%s, %.2f)", n++ ? ", " : "", $3, $4, $5 }')"
done
