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
