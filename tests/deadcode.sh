#!/bin/sh
# deadcode.sh - fail on an external symbol of the libraries that nothing
# else uses.
#
# Usage: tests/deadcode.sh [BUILDDIR [EXTRA.o...]]
#
# Lists the external symbols that the objects of BUILDDIR's
# lib/libmocapidx.a and prog/libprog.a define (nm --defined-only -g), and
# those that every object file under BUILDDIR's cmd/, lib/, prog/ and
# tests/ leaves undefined (nm -u): the programs (anim2bvh's objects among
# them), the test drivers (tests/unit, tests/fuzz) and the library objects
# themselves.  A defined symbol that no object uses is named, one line
# each, and the exit status is 1.  A function that only its own file calls
# shows up here too: make it static.  EXTRA objects count as library
# objects (their symbols must be used as well), which is how
# tests/deadcode.bats proves the check can fail.  BUILDDIR defaults to
# the current directory; it may or may not be the source tree.  NM
# overrides nm.  Run by `make check-dead` after the test drivers are
# built, and by .ci/run.
set -eu
build=${1:-.}
[ $# -eq 0 ] || shift
nm=${NM:-nm}
for a in lib/libmocapidx.a prog/libprog.a; do
    [ -f "$build/$a" ] || { echo "$0: $build/$a: not built; run make first." >&2; exit 2; }
done
[ -d "$build/tests/unit" ] || { echo "$0: $build/tests/unit: the test drivers are not built; run make check TESTS= first." >&2; exit 2; }
tmp=$(mktemp -d "${TMPDIR:-/tmp}/deadcode.XXXXXX")
trap 'rm -rf "$tmp"' EXIT

# The defined external symbols: code (T), data (D, B, R) and common (C),
# with the object that defines them.  Only C identifiers: names with a
# dot are the compiler's own (clang's NAME.resolver for target_clones).
"$nm" --defined-only -g -A "$build/lib/libmocapidx.a" "$build/prog/libprog.a" "$@" |
    awk 'NF >= 3 && $(NF - 1) ~ /^[TDBRC]$/ && $NF ~ /^[A-Za-z_][A-Za-z0-9_]*$/ { sub(/:[0-9a-fA-F]*$/, "", $1); print $NF "\t" $1 }' | sort -u > "$tmp/defined"
# Every symbol some object leaves undefined.
find "$build/cmd" "$build/lib" "$build/prog" "$build/tests" -name '*.o' -type f 2>/dev/null |
    sort > "$tmp/objects"
{
    [ -s "$tmp/objects" ] && tr '\n' '\0' < "$tmp/objects" | xargs -0 "$nm" -u
    [ $# -eq 0 ] || "$nm" -u "$@"
} | awk 'NF >= 2 && $(NF - 1) == "U" { print $NF }' | sort -u > "$tmp/used"

cut -f1 "$tmp/defined" | sort -u | comm -23 - "$tmp/used" > "$tmp/unused"
if [ -s "$tmp/unused" ]; then
    n=$(wc -l < "$tmp/unused")
    while read -r sym; do
        where=$(awk -F'\t' -v s="$sym" '$1 == s { print $2; exit }' "$tmp/defined")
        echo "$0: $sym ($where) is external but no program, test driver or other library object uses it; remove it or make it static."
    done < "$tmp/unused"
    echo "$0: $n unused external symbol(s)." >&2
    exit 1
fi
echo "deadcode: $(wc -l < "$tmp/defined") external symbols of lib/libmocapidx.a and prog/libprog.a, every one used."
