# common.bash - loaded by every bats file (load common).
#
# run --separate-stderr and run's exit-status flags need bats 1.5.
bats_require_minimum_version 1.5.0

# Environment from Makefile.am: PATH starts with the build directory,
# MOCAPIDX_SRCDIR and MOCAPIDX_BUILDDIR are absolute.  Run one file by hand:
#   MOCAPIDX_SRCDIR=$PWD MOCAPIDX_BUILDDIR=$PWD/_build PATH=$PWD/_build:$PATH bats tests/npy.bats

: "${MOCAPIDX_SRCDIR:=$(cd "$BATS_TEST_DIRNAME/.." && pwd)}"
: "${MOCAPIDX_BUILDDIR:=$MOCAPIDX_SRCDIR}"
DATA="$MOCAPIDX_SRCDIR/tests/data"
SCRIPTS="$MOCAPIDX_SRCDIR/scripts"
EVAL="$MOCAPIDX_SRCDIR/eval"
UNIT="$MOCAPIDX_BUILDDIR/tests/unit"
# The shared development data (CMU motions, BVH edge cases), when present.
: "${MOCAPIDX_SHARED:=$MOCAPIDX_SRCDIR/../shared}"
CMU="$MOCAPIDX_SHARED/data/cmu"
EDGE="$MOCAPIDX_SHARED/data/bvh-edge"

# The path of man page NAME.SECTION: the one configure's date and version
# went into (built from man/NAME.SECTION.in), else the source's own.
man_page() {
    if [ -f "$MOCAPIDX_SRCDIR/man/$1.in" ]; then
        echo "$MOCAPIDX_BUILDDIR/man/$1"
    else
        echo "$MOCAPIDX_SRCDIR/man/$1"
    fi
}

# Every man page, one path a line.
all_man_pages() {
    local f
    for f in "$MOCAPIDX_SRCDIR"/man/*.[157] "$MOCAPIDX_SRCDIR"/man/*.[157].in; do
        [ -f "$f" ] && man_page "$(basename "${f%.in}")"
    done
}

# Skip the test unless the shared CMU set is there.
need_cmu() {
    [ -f "$CMU/labels.tsv" ] || skip "shared CMU data not present ($CMU)"
}

# Skip a slow test (the whole CMU set, hundreds of runs) under
# make check-valgrind, where every program runs 20-50 times slower.
not_under_valgrind() {
    [ -z "${MOCAPIDX_VALGRIND:-}" ] || skip "too slow under valgrind"
}

# Skip the test when the source or build tree's path holds a space: the
# examples cannot run from there (examples/Makefile: make splits file names
# at spaces; scripts/parallel.sh writes its -B directory unquoted into the
# job script).  Those are the examples' bugs, not the test's.
path_has_space() {
    case "$MOCAPIDX_SRCDIR:$MOCAPIDX_BUILDDIR" in
    *[[:space:]]*) return 0 ;;
    esac
    return 1
}
need_path_without_space() {
    if path_has_space; then skip "$1 cannot run from a path with a space"; fi
}

# Skip the test unless the shared BVH edge cases are there.
need_edge() {
    [ -d "$EDGE" ] || skip "shared bvh-edge data not present ($EDGE)"
}

# Print the first python3 (on PATH, then /usr/bin/python3) that can import
# every module named as an argument; fail when there is none.  The Debian
# python3-numpy package installs into /usr/bin/python3, which may not be
# the first python3 on PATH.
find_python() {
    local p m ok
    for p in python3 /usr/bin/python3; do
        command -v "$p" >/dev/null 2>&1 || continue
        ok=1
        for m in "$@"; do
            "$p" -c "import $m" 2>/dev/null || { ok=; break; }
        done
        [ -n "$ok" ] && { echo "$p"; return 0; }
    done
    return 1
}

# Set $PYTHON to a python3 that has numpy, or skip the test.
need_numpy() {
    PYTHON=$(find_python numpy) || skip "python3 with numpy not available"
}

# Run python ($PY, else $PYTHON) with tests/extpatch.py importable: the
# scripts that patch an index's fields and reseal its CRCs.
py_ext() {
    PYTHONPATH="$MOCAPIDX_SRCDIR/tests${PYTHONPATH:+:$PYTHONPATH}" "${PY:-$PYTHON}" "$@"
}

# Set $PY to a python3 (numpy not needed), or skip the test.
need_python() {
    PY=$(find_python) || skip "python3 not available"
}

# Assert the last `run` exited with status $1 and, when $2 is given, that
# its output (stdout and stderr together) contains $2.
expect_status() {
    if [ "$status" -ne "$1" ]; then
        echo "expected exit status $1, got $status; output:" >&2
        echo "$output" >&2
        return 1
    fi
    if [ $# -ge 2 ] && [[ "$output" != *"$2"* ]]; then
        echo "output lacks: $2" >&2
        echo "output was: $output" >&2
        return 1
    fi
}

# An error: exit status $1, output has exactly one line and contains $2.
expect_error() {
    expect_status "$@" || return 1
    local n
    n=$(printf '%s\n' "$output" | wc -l)
    if [ "$n" -ne 1 ]; then
        echo "expected a one-line error, got $n lines:" >&2
        echo "$output" >&2
        return 1
    fi
}

# ------------------------------------------------------------ matrices

# The matrix that the command "$@" writes (a program and its arguments),
# as text: values within 1e-9 of 0 printed as 0, others with %g (6
# significant digits), so hand-computed values compare as text.
rounded_matrix() {
    "$@" | mat2txt | awk '{ for (i = 1; i <= NF; i++) printf "%s%g", (i > 1 ? " " : ""), (($i < 1e-9 && $i > -1e-9) ? 0 : $i); print "" }'
}

# The largest absolute difference between the text matrices in files $1
# and $2 over the rows both have, each value of $1 first multiplied by
# its column's factor in $4 (one number per column, the list repeated
# along the row; default 1); fails, saying why, when the column counts
# differ or the row counts by more than $3 (default 0).
text_maxdiff() {
    awk -v slack="${3:-0}" -v factors="${4:-1}" '
        BEGIN { nf = split(factors, f, " ") }
        NR == FNR { a[FNR] = $0; na = FNR; next }
        { nb = FNR
          if (FNR <= na) {
              n = split(a[FNR], x, " ")
              if (n != NF) { print "columns differ: " n " and " NF; bad = 1; exit 1 }
              for (i = 1; i <= NF; i++) { d = x[i] * f[(i - 1) % nf + 1] - $i; if (d < 0) d = -d; if (d > m) m = d }
          } }
        END { if (bad) exit 1
              if (na - nb > slack || nb - na > slack) { print "rows differ: " na " and " nb; exit 1 }
              printf "%.17g\n", m }' "$1" "$2"
}

# text_maxdiff of the .npy matrices $1 and $2 (row slack $3, factors $4).
npy_maxdiff() {
    mat2txt "$1" > "$BATS_TEST_TMPDIR/maxdiff-a.txt" || return 1
    mat2txt "$2" > "$BATS_TEST_TMPDIR/maxdiff-b.txt" || return 1
    text_maxdiff "$BATS_TEST_TMPDIR/maxdiff-a.txt" "$BATS_TEST_TMPDIR/maxdiff-b.txt" "$3" "$4"
}

# Assert that npy_maxdiff $1 $2 (row slack $4, factors $5) is at most $3;
# the difference goes to stderr.
expect_npy_close() {
    local d
    d=$(npy_maxdiff "$1" "$2" "${4:-0}" "${5:-1}") || { echo "$d" >&2; return 1; }
    echo "max difference $d (tolerance $3)" >&2
    awk -v d="$d" -v t="$3" 'BEGIN { exit !(d + 0 <= t + 0) }'
}

# Write variant $2 of the BVH file $4 (tests/bvhvariant.py options $3,
# split into words) as $BATS_TEST_TMPDIR/$2.bvh, and run program $1 on it
# (its options $5) into $BATS_TEST_TMPDIR/$2.npy.  Needs need_python or
# need_numpy.
bvh_variant() {
    "${PY:-$PYTHON}" "$MOCAPIDX_SRCDIR/tests/bvhvariant.py" $3 "$4" "$BATS_TEST_TMPDIR/$2.bvh" || return 1
    "$1" $5 -o "$BATS_TEST_TMPDIR/$2.npy" "$BATS_TEST_TMPDIR/$2.bvh"
}

# The number of nodes that XPath $1 selects in the XML file $2.
xpath_count() {
    xmllint --xpath "count($1)" "$2"
}

# The recommended pipeline's vectors of the bundled motions into $1/z and
# of the bundled queries into $1/q, one NAME.vec each (setup_file of the
# index tests).
pipeline_examples() {
    local m ex="$MOCAPIDX_SRCDIR/examples"
    mkdir -p "$1/z" "$1/q"
    for m in "$ex"/motions/*.bvh.gz; do
        "$SCRIPTS/pipeline" -B "$MOCAPIDX_BUILDDIR" "$m" > "$1/z/$(basename "$m" .bvh.gz).vec"
    done
    for m in "$ex"/queries/*.bvh.gz; do
        "$SCRIPTS/pipeline" -B "$MOCAPIDX_BUILDDIR" "$m" > "$1/q/$(basename "$m" .bvh.gz).vec"
    done
}
