#!/usr/bin/env bats
# readme.bats - every ```sh (```shell, ```console) block of README.md runs
# as written, with bash -e, against the bundled motions.
#
# The blocks run in README order in one working directory, as a reader
# would type them: a copy of examples/ and scripts/ in a temporary
# directory (the source tree is only read), the build directory's programs
# first on PATH.  A block that cannot run as written (it installs packages,
# needs other data or machines) has `<!-- not run: REASON -->` on the line
# before it and is skipped with that reason.
#
# Bats 1.8 (Debian 12) finds tests by reading this file, so there is one
# test line per block below, each named by its block's first line at run
# time; the first test fails when README.md has more or fewer blocks.
load common

README="$MOCAPIDX_SRCDIR/README.md"

# Print FIELD of README block N (1-based): text (the commands; a console
# block's "$ " lines without the prompt), skip (the not-run reason, empty
# when it runs), name (its first line), line (the line of its fence); with
# N 0 and FIELD count, the number of blocks.
readme_block() {
    awk -v n="$1" -v field="$2" '
        function finish() {
            if (k != n) return
            if (field == "text") printf "%s", text
            else if (field == "skip") print reason
            else if (field == "name") print name
            else if (field == "line") print start
        }
        !inside && /^```(sh|shell|console)[ \t]*$/ {
            k++; inside = 1; console = /console/; start = NR; text = ""; name = ""
            reason = ""
            if (prev ~ /^<!-- not run:.*-->[ \t]*$/) {
                reason = prev
                sub(/^<!-- not run:[ \t]*/, "", reason); sub(/[ \t]*-->[ \t]*$/, "", reason)
            }
            next
        }
        inside && /^```[ \t]*$/ { inside = 0; finish(); prev = $0; next }
        inside {
            line = $0
            if (console) { if (line !~ /^\$ /) next; sub(/^\$ /, "", line) }
            text = text line "\n"
            if (name == "" && line ~ /[^ \t]/) name = substr(line, 1, 72)
            next
        }
        { prev = $0 }
        END { if (field == "count") print k }
    ' "$README"
}

setup_file() {
    # The blocks build on each other: they must run one after another.
    export BATS_NO_PARALLELIZE_WITHIN_FILE=true
    mkdir -p "$BATS_FILE_TMPDIR/work"
    cp -R "$MOCAPIDX_SRCDIR/examples" "$MOCAPIDX_SRCDIR/scripts" "$BATS_FILE_TMPDIR/work/"
}

# Run README block N in the shared working directory, or skip it with its
# reason; a failure shows the block and what it printed.
run_block() {
    local reason text
    reason=$(readme_block "$1" skip)
    [ -z "$reason" ] || skip "$reason"
    text=$(readme_block "$1" text)
    [ -n "$text" ] || { echo "README.md has no block $1" >&2; return 1; }
    cd "$BATS_FILE_TMPDIR/work"
    # make check's jobserver and flags are not the reader's.
    run env -u MAKEFLAGS -u MFLAGS -u MAKELEVEL bash -e -c "$text"
    if [ "$status" -ne 0 ]; then
        echo "README.md block $1 (line $(readme_block "$1" line)) failed with status $status:"
        printf '%s\n' "$text" | sed 's/^/    /'
        echo "its output:"
        printf '%s\n' "$output" | sed 's/^/    /'
        return 1
    fi
}

@test "README.md: one test here per shell block, each not-run mark before a block, at most 200 lines" {
    bad=0
    blocks=$(readme_block 0 count)
    tests=$(grep -c '^@test .*{ run_block [0-9]* ; }$' "$BATS_TEST_FILENAME")
    if [ "$blocks" -ne "$tests" ]; then
        echo "README.md has $blocks shell blocks, tests/readme.bats $tests tests of them: add or remove test lines"
        bad=1
    fi
    # A mark must be followed by its block, or it marks nothing.
    awk 'marked && !/^```(sh|shell|console)[ \t]*$/ { print "README.md:" NR - 1 ": a not-run mark not before a shell block"; bad = 1 }
         { marked = /^<!-- not run:/ }
         /^<!-- not run:[ \t]*-->/ { print "README.md:" NR ": a not-run mark without a reason"; bad = 1 }
         END { exit bad }' "$README" || bad=1
    lines=$(wc -l < "$README")
    if [ "$lines" -gt 200 ]; then
        echo "README.md has $lines lines, more than 200"
        bad=1
    fi
    [ "$bad" -eq 0 ]
}

@test "README.md: every file it names under examples/ exists" {
    missing=
    for p in $(grep -o 'examples/[A-Za-z0-9_.*/-]*' "$README" | sed 's/[.]$//' | sort -u); do
        compgen -G "$MOCAPIDX_SRCDIR/$p" > /dev/null || missing="$missing $p"
    done
    [ -z "$missing" ] || { echo "README.md names what is not in the tree:$missing"; return 1; }
}

@test "README.md block 1: $(readme_block 1 name)" { run_block 1 ; }
@test "README.md block 2: $(readme_block 2 name)" { run_block 2 ; }
@test "README.md block 3: $(readme_block 3 name)" { run_block 3 ; }
@test "README.md block 4: $(readme_block 4 name)" { run_block 4 ; }
@test "README.md block 5: $(readme_block 5 name)" { run_block 5 ; }
@test "README.md block 6: $(readme_block 6 name)" { run_block 6 ; }
@test "README.md block 7: $(readme_block 7 name)" { run_block 7 ; }
@test "README.md block 8: $(readme_block 8 name)" { run_block 8 ; }
@test "README.md block 9: $(readme_block 9 name)" { run_block 9 ; }
@test "README.md block 10: $(readme_block 10 name)" { run_block 10 ; }
@test "README.md block 11: $(readme_block 11 name)" { run_block 11 ; }
