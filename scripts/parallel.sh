#!/usr/bin/env bash
# parallel.sh - build one motion index on several machines with GNU parallel.
#
# Usage: parallel.sh [-S HOSTS] [-j SHARDS] [-B BINDIR] -o INDEX LIST
#
# LIST holds "BVHFILE<TAB>LABEL" lines ('#' starts a comment).  The motions
# are dealt round-robin into SHARDS shard lists (default 4); GNU parallel
# runs one job per shard on the hosts of -S (its own syntax: ':' is this
# machine, 'user@host' a remote one, '4/host' four jobs there; default ':').
# Each job turns its motions into index vectors and builds a shard index
# with idxbuild; the shards are then merged into INDEX with idxbuild, in
# shard order, atomically.  Remote hosts must have mocapidx installed and
# see the same paths (a shared file system): nothing is copied.  Any
# failing motion fails the whole build and INDEX is left as it was.
#
# The pipeline, as for examples/Makefile: the environment variable PIPELINE
# is "recommended" (the default: the pipeline script beside this one, its
# shards built with the idxbuild options of `pipeline -I`) or "paper"
# (bvh2ang | somtrain | pcavec, with the options of the environment
# variables BVH2ANG_FLAGS, SOMTRAIN_FLAGS and PCAVEC_FLAGS).  `make install`
# installs this script as mocapidx-parallel, beside mocapidx-pipeline.
set -euo pipefail
# Where the programs are: empty here (found on PATH); `make install` writes
# the installed bindir on this line, and the package's version on the next.
# -B overrides it.
bindir=
version=
bin=${bindir:+${bindir%/}/}
if [ -n "$bindir" ]; then
    pipeline=${bindir%/}/mocapidx-pipeline
else
    pipeline=$(cd "$(dirname "$0")" && pwd)/pipeline
fi

# The conventions of the programs (mocapidx(7)): -h and --help print the
# comment above (scripts/parallel.sh made the name it runs as) on stdout,
# --version the version, and a usage error the usage and a hint, exit 2.
prog=${0##*/}
usage() {
    if [ "${1:-2}" -eq 0 ]; then
        sed -n '2,/^set -euo pipefail$/{/^set -euo pipefail$/d; s/^# \{0,1\}//
            s/^parallel\.sh - /'"$prog"' - /; s/^Usage: parallel\.sh /Usage: '"$prog"' /; p;}' "$0"
        exit 0
    fi
    echo "Usage: $prog [-S HOSTS] [-j SHARDS] [-B BINDIR] -o INDEX LIST" >&2
    echo "Try '$prog --help' for more information." >&2
    exit 2
}
for arg in "$@"; do
    case $arg in
    --) break ;;
    --help) usage 0 ;;
    --version) [ -n "$version" ] || version=$("${bin}idxbuild" --version 2>/dev/null | sed -n '1s/.* //p') || true
               echo "$prog (mocapidx) ${version:-unknown}"; exit 0 ;;
    --*) echo "$prog: unknown option '$arg'." >&2; usage 2 ;;
    esac
done

hosts=: shards=4 out=
while getopts ':S:j:o:B:h' opt; do
    case $opt in
    S) hosts=$OPTARG ;;
    j) shards=$OPTARG ;;
    o) out=$OPTARG ;;
    B) bin=${OPTARG%/}/ ;;
    h) usage 0 ;;
    :) echo "$prog: option '-$OPTARG' needs an argument." >&2; usage 2 ;;
    *) echo "$prog: unknown option '-$OPTARG'." >&2; usage 2 ;;
    esac
done
shift $((OPTIND - 1))
[ $# -eq 1 ] && [ -n "$out" ] || usage 2
list=$1
[[ "$shards" =~ ^[1-9][0-9]*$ ]] || { echo "$0: -j takes a positive whole number, not '$shards'." >&2; exit 2; }
case ${PIPELINE:=recommended} in
recommended) vector="$(printf '%q ' "$pipeline" ${bin:+-B "$bin"})\"\$file\" > \"\$dir/\$name.vec\""
             shard_opts="$("$pipeline" -I) --pipeline recommended" ;;
paper) vector="${bin}bvh2ang ${BVH2ANG_FLAGS:-} \"\$file\" | ${bin}somtrain ${SOMTRAIN_FLAGS:-} | ${bin}pcavec ${PCAVEC_FLAGS:-} -o \"\$dir/\$name.vec\""
       # The pipeline's record, as examples/Makefile writes it: "paper", or
       # with stage flags the stages, their blanks collapsed (make's strip).
       record=paper
       if [ -n "${BVH2ANG_FLAGS:-}${SOMTRAIN_FLAGS:-}${PCAVEC_FLAGS:-}" ]; then
           # shellcheck disable=SC2086
           record=$(echo paper bvh2ang ${BVH2ANG_FLAGS:-} '|' somtrain ${SOMTRAIN_FLAGS:-} '|' pcavec ${PCAVEC_FLAGS:-})
       fi
       shard_opts="--pipeline '$record'" ;;
*) echo "$0: PIPELINE is 'recommended' (the default) or 'paper', not '$PIPELINE'." >&2; exit 2 ;;
esac
[ -r "$list" ] || { echo "$0: $list: cannot read the list." >&2; exit 1; }
command -v parallel >/dev/null || { echo "$0: GNU parallel is not installed (Debian package parallel)." >&2; exit 1; }

# Scratch space beside the index, so remote hosts on the shared file
# system see it too.
work=$(mktemp -d "$(dirname "$out")/.$(basename "$out").shards.XXXXXX")
trap 'rm -rf "$work"' EXIT
case $work in /*) ;; *) work=$PWD/$work ;; esac

awk -F'\t' -v n="$shards" -v w="$work" '
    /^#/ || NF == 0 { next }
    NF < 2 { printf "%s: line %d: expected FILE<TAB>LABEL\n", FILENAME, FNR > "/dev/stderr"; bad = 1; exit 1 }
    { printf "%s\t%s\n", $1, $2 > sprintf("%s/shard%04d.list", w, k++ % n) }
    END { exit bad }' "$list"

# The job one host runs for one shard: vectors, then the shard index.
cat > "$work/job.sh" <<EOF
set -euo pipefail
shard=\$1
dir=\${shard%.list}.vec
mkdir -p "\$dir"
while IFS=\$'\\t' read -r file label; do
    name=\$(basename "\$file"); name=\${name%.gz}; name=\${name%.bvh}
    $vector
    printf '%s\\t%s\\n' "\$dir/\$name.vec" "\$label"
done < "\$shard" > "\${shard%.list}.vecs"
${bin}idxbuild $shard_opts -o "\${shard%.list}.idx" -f "\${shard%.list}.vecs"
EOF

ls "$work"/shard*.list | parallel --will-cite --halt now,fail=1 -S "$hosts" bash "$work/job.sh" {}
"${bin}idxbuild" -o "$out" "$work"/shard*.idx
