#!/bin/sh
# bvh2ang.sh - benchmark (not a test): bvh2ang over the whole shared CMU set
# against numpy.loadtxt on the same MOTION sections, like for like.
#
# Run by `make bench` (PATH starts with the build directory, MOCAPIDX_SRCDIR
# is set); by hand:
#   MOCAPIDX_SRCDIR=/work/main PATH=/tmp/build:$PATH sh tests/bench/bvh2ang.sh
#
# Every MB/s is of uncompressed text.  bvh2ang reads whole BVH files
# (hierarchy included) and is charged for all of their bytes; numpy.loadtxt
# reads only the MOTION sections (extracted beforehand) and is credited with
# their bytes, and only its calls are timed (not the interpreter start or
# the numpy import).  Figures:
#   (a) bvh2ang, one process per .bvh.gz file, as users run it;
#   (b) the same on the files decompressed beforehand;
#   (c) process start-up: as many runs of bvh2ang --version and /bin/true
#       (exec, dynamic linking, exit; no input);
#   (d) the results stored: (b) again with each output written to a new
#       .npy file, against numpy.save(new file, numpy.loadtxt(...));
#   numpy.loadtxt on the plain MOTION sections and on gzip-compressed ones
#   (loadtxt opens .gz paths itself; compressed here with gzip -9, as the
#   CMU files are); zlib alone inflating the .bvh.gz files (one process,
#   tests/bench/zlib_inflate: the floor under any zlib-based reader); one
#   process on one large file (all the motions under one hierarchy, plain
#   and gzip), against one loadtxt call on its MOTION section.
# In (a), (b) and the large-file runs bvh2ang's output goes to /dev/null,
# as numpy.loadtxt's array stays in memory: both are charged for parsing,
# not for storing.  Storing is (d), on both sides, in a fresh directory:
# rewriting one file over and over would time ext4's flush on truncate
# (auto_da_alloc), 2 ms a file here, not the programs.
# Ratios compare plain with plain and gzip with gzip.  The target
# comparison is "start-up excluded": bvh2ang's time minus (c) (the
# bvh2ang --version runs), since numpy's start-up is excluded too.
# The runs are interleaved (bvh2ang, then numpy) $BENCH_REPEAT times
# (default 5) and each figure is the minimum: the machine may
# be shared, and the minimum is the least disturbed measurement.  It never
# fails on a time.
set -eu

shared="${MOCAPIDX_SHARED:-${MOCAPIDX_SRCDIR:-.}/../shared}"
cmu="$shared/data/cmu"
repeat="${BENCH_REPEAT:-5}"
if ! ls "$cmu"/*.bvh.gz >/dev/null 2>&1; then
    echo "bvh2ang bench: skipped: no CMU motions in $cmu"
    exit 0
fi
command -v bvh2ang >/dev/null 2>&1 || { echo "bvh2ang bench: bvh2ang is not on PATH" >&2; exit 1; }

python=
for p in python3 /usr/bin/python3; do
    if command -v "$p" >/dev/null 2>&1 && "$p" -c 'import numpy' 2>/dev/null; then
        python=$p
        break
    fi
done

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT INT TERM
mkdir "$tmp/plain" "$tmp/motion" "$tmp/motiongz"

# Plain copies and MOTION sections (the lines after "Frame Time:"), plain
# and gzipped.
for f in "$cmu"/*.bvh.gz; do
    b=$(basename "$f" .bvh.gz)
    gzip -dc "$f" > "$tmp/plain/$b.bvh"
    sed -n '/^[[:space:]]*Frame Time/,$p' "$tmp/plain/$b.bvh" | tail -n +2 > "$tmp/motion/$b.txt"
    gzip -9 -c "$tmp/motion/$b.txt" > "$tmp/motiongz/$b.txt.gz"
done
nfiles=$(ls "$cmu"/*.bvh.gz | wc -l)
bvh_bytes=$(cat "$tmp"/plain/*.bvh | wc -c)
motion_bytes=$(cat "$tmp"/motion/*.txt | wc -c)

# One large file: the first file's hierarchy, then every motion's frames
# (all CMU files here share one skeleton of 96 channels).
first=$(ls "$tmp"/plain/*.bvh | head -n 1)
nch=$(awk '/CHANNELS/ { n += $2 } /^MOTION/ { print n; exit }' "$first")
cat "$tmp"/motion/*.txt | awk -v n="$nch" 'NF && NF != n { bad = 1 } END { exit bad }' || {
    echo "bvh2ang bench: the CMU files do not share one skeleton; no large file" >&2; exit 1; }
cat "$tmp"/motion/*.txt > "$tmp/big.txt"
{
    sed -n '1,/^MOTION/p' "$first"
    echo "Frames: $(grep -c . "$tmp/big.txt")"
    echo "Frame Time: 0.008333"
    cat "$tmp/big.txt"
} > "$tmp/big.bvh"
gzip -9 -c "$tmp/big.bvh" > "$tmp/big.bvh.gz"
gzip -9 -c "$tmp/big.txt" > "$tmp/big.txt.gz"
big_bytes=$(wc -c < "$tmp/big.bvh")
bigm_bytes=$(wc -c < "$tmp/big.txt")

now() { date +%s.%N; }

# Run "$@": prints its wall seconds and the CPU seconds (user + system)
# of the processes it started.  Its own output must be redirected.
timed() {
    t0=$(now)
    cpu=$( ("$@"; times) | awk '
        END { split($1, u, /[ms]/); split($2, s, /[ms]/); print u[1] * 60 + u[2] + s[1] * 60 + s[2] }')
    t1=$(now)
    awk -v a="$t0" -v b="$t1" -v c="$cpu" 'BEGIN { print b - a, c }'
}

# "$1 FILE" for each of the files $2 (a pattern), the output to /dev/null
# or, with $3 set, to a new file per input in the directory $3.
each_file() {
    for f in $2; do
        if [ -n "${3:-}" ]; then $1 "$f" > "$3/${f##*/}.npy"; else $1 "$f" > /dev/null; fi
    done
}

# One timed run of each_file; the directory $3, if any, is made afresh
# (empty) before the clock starts.
run_once() {
    if [ -n "${3:-}" ]; then rm -rf "$3"; mkdir "$3"; fi
    timed each_file "$@"
}

# zlib alone inflating every .bvh.gz file in one process (built by make
# bench; "-1 -1" without it): wall and CPU seconds.
zlib_once() {
    if [ ! -x "${MOCAPIDX_ZLIB_INFLATE:-}" ]; then echo "-1 -1"; return; fi
    timed sh -c '"$0" "$@" > /dev/null' "$MOCAPIDX_ZLIB_INFLATE" "$cmu"/*.bvh.gz
}

# numpy.loadtxt once over each file set (the MOTION sections plain and
# gzipped, then plain again with numpy.save to a new file each, the large
# section plain and gzipped): wall and CPU seconds of those calls only.
loadtxt_once() {
    rm -rf "$tmp/npsave"; mkdir "$tmp/npsave"
    "$python" - "$tmp" <<'EOF'
import glob, os, sys, time
import numpy
d = sys.argv[1]
out = []
def timed(fn, files):
    w, c = time.perf_counter(), time.process_time()
    for f in files:
        fn(f)
    out.extend(["%.6f" % (time.perf_counter() - w), "%.6f" % (time.process_time() - c)])
def save(f):
    numpy.save(d + "/npsave/" + os.path.basename(f) + ".npy", numpy.loadtxt(f))
for pattern in ("/motion/*.txt", "/motiongz/*.txt.gz"):
    timed(numpy.loadtxt, sorted(glob.glob(d + pattern)))
timed(save, sorted(glob.glob(d + "/motion/*.txt")))
for pattern in ("/big.txt", "/big.txt.gz"):
    timed(numpy.loadtxt, [d + pattern])
print(" ".join(out))
EOF
}

# The runs are interleaved, bvh2ang then numpy, $repeat times, so both
# meet the same load on a shared machine; each figure is the minimum.
: > "$tmp/times"
i=0
while [ "$i" -lt "$repeat" ]; do
    {
        run_once bvh2ang "$cmu/*.bvh.gz"
        run_once bvh2ang "$tmp/plain/*.bvh"
        # "bvh2ang --version FILE" and "/bin/true FILE" ignore FILE.
        run_once "bvh2ang --version" "$tmp/plain/*.bvh"
        run_once /bin/true "$tmp/plain/*.bvh"
        run_once bvh2ang "$tmp/big.bvh"
        run_once bvh2ang "$tmp/big.bvh.gz"
        run_once bvh2ang "$tmp/plain/*.bvh" "$tmp/stored"
        zlib_once
        [ -z "$python" ] || loadtxt_once
    } | tr '\n' ' ' >> "$tmp/times"
    echo >> "$tmp/times"
    i=$((i + 1))
done
# Column minima: $1/$2 wall/CPU of (a), $3/$4 (b), $5/$6 start-up,
# $7/$8 /bin/true, $9/$10 large plain, $11/$12 large gzip, $13/$14 (d),
# $15/$16 zlib alone (-1 when not measured); then numpy's plain, gzip,
# plain with numpy.save, large plain, large gzip (wall and CPU each, $17
# to $26).
set -- $(awk '{ for (k = 1; k <= NF; k++) if (NR == 1 || $k < m[k]) m[k] = $k; n = NF }
              END { for (k = 1; k <= n; k++) printf "%s ", m[k]; print "" }' "$tmp/times")

echo "bvh2ang bench: $nfiles CMU motions, $bvh_bytes bytes of BVH text ($motion_bytes of MOTION numbers)"
echo "  best of $repeat interleaved runs: wall seconds (CPU seconds), MB/s from wall [from CPU]"
awk -v n="$bvh_bytes" -v k="$nfiles" -v nb="$big_bytes" -v a="$*" 'BEGIN {
    split(a, t, " ")
    printf "  (a) bvh2ang, %d .bvh.gz files, a process each:   %6.3f s (%.3f)  %6.1f MB/s, without start-up %6.1f [%6.1f]\n", k, t[1], t[2], n / t[1] / 1e6, n / (t[1] - t[5]) / 1e6, n / (t[2] - t[6]) / 1e6
    printf "  (b) bvh2ang, %d plain .bvh files, a process each: %6.3f s (%.3f)  %6.1f MB/s, without start-up %6.1f [%6.1f]\n", k, t[3], t[4], n / t[3] / 1e6, n / (t[3] - t[5]) / 1e6, n / (t[4] - t[6]) / 1e6
    printf "  (c) start-up: %d x bvh2ang --version %.3f s (%.3f), %d x /bin/true %.3f s (%.3f)\n", k, t[5], t[6], k, t[7], t[8]
    printf "  (d) (b) with every result stored in a new file:   %6.3f s (%.3f)  %6.1f MB/s, without start-up %6.1f [%6.1f]\n", t[13], t[14], n / t[13] / 1e6, n / (t[13] - t[5]) / 1e6, n / (t[14] - t[6]) / 1e6
    if (t[15] > 0)
        printf "  zlib alone, one process inflating the %d bytes of the .bvh.gz files: %.3f s (%.3f)  %.1f MB/s [%.1f]\n", n, t[15], t[16], n / t[15] / 1e6, n / t[16] / 1e6
    else
        printf "  zlib alone: skipped (tests/bench/zlib_inflate is built by make bench)\n"
    printf "  one process, one %d-byte file: plain %.3f s (%.3f) %.1f MB/s [%.1f], gzip %.3f s (%.3f) %.1f MB/s [%.1f]\n", nb, t[9], t[10], nb / t[9] / 1e6, nb / t[10] / 1e6, t[11], t[12], nb / t[11] / 1e6, nb / t[12] / 1e6
}'
if [ -z "$python" ]; then
    echo "  numpy.loadtxt: skipped (no python3 with numpy)"
    exit 0
fi
np_version=$("$python" -c 'import numpy; print(numpy.__version__)')
awk -v n="$motion_bytes" -v nbvh="$bvh_bytes" -v nb="$bigm_bytes" -v v="$np_version" -v a="$*" 'BEGIN {
    split(a, t, " ")
    printf "  numpy %s loadtxt, MOTION sections, plain: %6.3f s (%.3f)  %6.1f MB/s [%6.1f]\n", v, t[17], t[18], n / t[17] / 1e6, n / t[18] / 1e6
    printf "  numpy %s loadtxt, MOTION sections, gzip:  %6.3f s (%.3f)  %6.1f MB/s [%6.1f]\n", v, t[19], t[20], n / t[19] / 1e6, n / t[20] / 1e6
    printf "  numpy loadtxt + numpy.save to a new file, plain: %6.3f s (%.3f)  %6.1f MB/s [%6.1f]\n", t[21], t[22], n / t[21] / 1e6, n / t[22] / 1e6
    printf "  numpy loadtxt, one large MOTION section: plain %.3f s (%.3f) %.1f MB/s, gzip %.3f s (%.3f) %.1f MB/s\n", t[23], t[24], nb / t[23] / 1e6, t[25], t[26], nb / t[25] / 1e6
}'
awk -v nb="$bvh_bytes" -v nm="$motion_bytes" -v bb="$big_bytes" -v bm="$bigm_bytes" -v a="$*" 'BEGIN {
    split(a, t, " ")
    # bvh2ang MB/s over numpy MB/s; w = 0 from wall seconds, 1 from CPU.
    for (w = 0; w <= 1; w++) {
        p = nm / t[17 + w]; g = nm / t[19 + w]; ps = nm / t[21 + w]
        inc_p[w] = nb / t[3 + w] / p; inc_g[w] = nb / t[1 + w] / g
        exc_p[w] = nb / (t[3 + w] - t[5 + w]) / p; exc_g[w] = nb / (t[1 + w] - t[5 + w]) / g
        sto_p[w] = nb / (t[13 + w] - t[5 + w]) / ps
        big_p[w] = bb / t[9 + w] / (bm / t[23 + w]); big_g[w] = bb / t[11 + w] / (bm / t[25 + w])
        zceil[w] = t[15] > 0 ? nb / t[15 + w] / g : 0
    }
    printf "  ratio bvh2ang/loadtxt in MB/s, from wall [from CPU]:\n"
    printf "    a process per file, start-up included: plain %.2fx [%.2fx], gzip %.2fx [%.2fx]\n", inc_p[0], inc_p[1], inc_g[0], inc_g[1]
    printf "    a process per file, start-up excluded: plain %.2fx [%.2fx], gzip %.2fx [%.2fx]   <- the target comparison (>= 3x)\n", exc_p[0], exc_p[1], exc_g[0], exc_g[1]
    printf "    the same, both storing every result:   plain %.2fx [%.2fx]\n", sto_p[0], sto_p[1]
    printf "    one large file, one process:           plain %.2fx [%.2fx], gzip %.2fx [%.2fx]\n", big_p[0], big_p[1], big_g[0], big_g[1]
    if (zceil[0] > 0)
        printf "    ceiling for gzip with zlib (zlib alone over loadtxt on gzip): %.2fx [%.2fx]\n", zceil[0], zceil[1]
}'
