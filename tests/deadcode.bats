#!/usr/bin/env bats
# deadcode.bats - tests/deadcode.sh, the check that every external symbol
# of lib/libmocapidx.a and prog/libprog.a has a user: it passes on this
# build, and it fails, naming the symbol, on a function nothing uses.
load common

DEADCODE="$MOCAPIDX_SRCDIR/tests/deadcode.sh"

# Compile the C source $2 into the object $1 with the build's compiler.
compile() {
    local cc=${MOCAPIDX_CC:-cc}
    printf '%s\n' "$2" > "${1%.o}.c"
    $cc -c -o "$1" "${1%.o}.c"
}

@test "deadcode: every external symbol of this build's libraries is used" {
    run sh "$DEADCODE" "$MOCAPIDX_BUILDDIR"
    expect_status 0 "every one used."
}

@test "deadcode: an external function that nothing uses fails the check, named with its object" {
    T=$BATS_TEST_TMPDIR
    compile "$T/scratch.o" 'static int helper(int x) { return x + 1; }
int deadcode_scratch_unused(int x) { return helper(x); }'
    run sh "$DEADCODE" "$MOCAPIDX_BUILDDIR" "$T/scratch.o"
    expect_status 1 "deadcode_scratch_unused ($T/scratch.o) is external but no program, test driver or other library object uses it"
    [[ "$output" == *"1 unused external symbol(s)."* ]]
    # the static helper is no external symbol, and nothing else is named
    [[ "$output" != *helper* ]]
    [ "$(grep -c 'is external but' <<<"$output")" -eq 1 ]
}

@test "deadcode: a function that another library object calls counts as used" {
    T=$BATS_TEST_TMPDIR
    compile "$T/a.o" 'int deadcode_scratch_b(void);
int deadcode_scratch_a(void) { return deadcode_scratch_b(); }'
    compile "$T/b.o" 'int deadcode_scratch_a(void);
int deadcode_scratch_b(void) { return 2; }
int deadcode_scratch_c(void) { return deadcode_scratch_a(); }'
    run sh "$DEADCODE" "$MOCAPIDX_BUILDDIR" "$T/a.o" "$T/b.o"
    # a and b call each other; only c has no caller
    expect_status 1 "deadcode_scratch_c ($T/b.o) is external"
    [ "$(grep -c 'is external but' <<<"$output")" -eq 1 ]
}

@test "deadcode: a build without the libraries or the test drivers is an error saying what to run" {
    run sh "$DEADCODE" "$BATS_TEST_TMPDIR"
    expect_status 2 "$BATS_TEST_TMPDIR/lib/libmocapidx.a: not built; run make first."
    mkdir -p "$BATS_TEST_TMPDIR/b/lib" "$BATS_TEST_TMPDIR/b/prog"
    cp "$MOCAPIDX_BUILDDIR/lib/libmocapidx.a" "$BATS_TEST_TMPDIR/b/lib/"
    cp "$MOCAPIDX_BUILDDIR/prog/libprog.a" "$BATS_TEST_TMPDIR/b/prog/"
    run sh "$DEADCODE" "$BATS_TEST_TMPDIR/b"
    expect_status 2 "the test drivers are not built; run make check TESTS= first."
}
