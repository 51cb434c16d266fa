#!/usr/bin/env bats
# cli.bats - the conventions every program shares (DESIGN.md, HACKING.md):
# --help and --version, usage errors with exit 2 and a hint, unreadable
# input with exit 1 and a one-line message naming the file, write errors,
# and man pages that lint clean and document every option --help lists.
load common

PROGRAMS="bvh2ang bvh2pos pos2dir somtrain pcavec idxbuild idxquery idxeval mat2txt txt2mat"

@test "cli: --help prints usage to stdout, nothing to stderr, exit 0" {
    for p in $PROGRAMS; do
        run --separate-stderr "$p" --help
        expect_status 0 "Usage: $p" || { echo "program: $p"; return 1; }
        [ -z "$stderr" ] || { echo "$p --help wrote to stderr: $stderr"; return 1; }
    done
}

@test "cli: -h is --help" {
    for p in $PROGRAMS; do
        diff <("$p" -h) <("$p" --help) || { echo "program: $p"; return 1; }
    done
}

@test "cli: --version names the program and the package" {
    for p in $PROGRAMS; do
        run "$p" --version
        expect_status 0 "$p (mocapidx) " || return 1
    done
}

@test "cli: --version to a full disk is a write error, exit 1" {
    [ -w /dev/full ] || skip "no /dev/full"
    for p in $PROGRAMS; do
        run bash -c "$p --version > /dev/full"
        expect_status 1 "write error" || { echo "program: $p"; return 1; }
    done
}

@test "cli: an unknown option is a usage error with a hint, exit 2" {
    for p in $PROGRAMS; do
        run --separate-stderr "$p" --no-such-option
        [ "$status" -eq 2 ] || { echo "$p: status $status"; return 1; }
        [ -z "$output" ] || { echo "$p wrote to stdout: $output"; return 1; }
        [[ "$stderr" == *"Try '$p --help' for more information."* ]] || { echo "$p: $stderr"; return 1; }
    done
}

# An input that does not exist: exit 1, one line, "PROGRAM: FILE: ...".
@test "cli: a missing input file is named in a one-line error, exit 1" {
    local missing=$BATS_TEST_TMPDIR/no-such-file
    for cmd in "bvh2ang $missing" "bvh2pos $missing" "pos2dir $missing" "somtrain $missing" "pcavec $missing" \
               "mat2txt $missing" "txt2mat $missing" "idxquery $missing" \
               "idxeval $missing" "idxbuild -o $BATS_TEST_TMPDIR/x.idx $missing"; do
        run $cmd
        expect_error 1 "${cmd%% *}: $missing: " || { echo "command: $cmd"; return 1; }
        [[ "$output" == *"No such file or directory"* ]] || { echo "$cmd: $output"; return 1; }
    done
    [ ! -e "$BATS_TEST_TMPDIR/x.idx" ]
}

@test "cli: a directory as input is an error, exit 1" {
    for p in bvh2ang bvh2pos pos2dir somtrain pcavec mat2txt txt2mat; do
        run "$p" "$BATS_TEST_TMPDIR"
        expect_error 1 "$p: $BATS_TEST_TMPDIR: " || return 1
    done
}

@test "cli: more than one input operand is a usage error" {
    for p in bvh2ang bvh2pos pos2dir somtrain pcavec mat2txt txt2mat; do
        run "$p" a b
        expect_status 2 "Try '$p --help'" || { echo "program: $p"; return 1; }
    done
}

@test "cli: man pages lint clean with groff and mandoc" {
    command -v groff >/dev/null || skip "groff not installed"
    local m out
    for m in "$MOCAPIDX_SRCDIR"/man/*.[15]; do
        out=$(groff -man -ww -z "$m" 2>&1)
        [ -z "$out" ] || { echo "groff: $m: $out"; return 1; }
        if command -v mandoc >/dev/null; then
            out=$(mandoc -Tlint -W warning "$m" 2>&1)
            [ -z "$out" ] || { echo "mandoc: $m: $out"; return 1; }
        fi
    done
}

@test "cli: every program has a man page with the standard sections" {
    for p in $PROGRAMS; do
        local m="$MOCAPIDX_SRCDIR/man/$p.1"
        [ -f "$m" ] || { echo "missing $m"; return 1; }
        for s in NAME SYNOPSIS DESCRIPTION OPTIONS "EXIT STATUS" EXAMPLES "SEE ALSO"; do
            grep -q "^\.SH \"\?$s\"\?" "$m" || { echo "$m lacks section $s"; return 1; }
        done
    done
}

@test "cli: every long option in --help is documented in the man page" {
    for p in $PROGRAMS; do
        local page opts o
        page=$(sed -e 's/\\-/-/g' -e 's/\\f[BIRP]//g' -e 's/\\(em//g' "$MOCAPIDX_SRCDIR/man/$p.1")
        opts=$("$p" --help | grep -oE -- '--[a-z][a-z0-9-]+' | sort -u)
        for o in $opts; do
            grep -qF -- "$o" <<<"$page" || { echo "$p: $o is in --help but not in man/$p.1"; return 1; }
        done
    done
}

@test "cli: long options behave as their short forms (somtrain --epochs, idxquery --header)" {
    local t=$BATS_TEST_TMPDIR
    printf '0 0\n1 0\n0 1\n1 1\n0.5 0.5\n' | txt2mat -o "$t/f.npy"
    somtrain -x 2 -y 2 -e 3 "$t/f.npy" > "$t/short.npy"
    somtrain -x 2 -y 2 --epochs=3 "$t/f.npy" > "$t/long.npy"
    cmp "$t/short.npy" "$t/long.npy"
    somtrain -x 2 -y 2 --epochs=1 "$t/f.npy" > "$t/one.npy"
    ! cmp -s "$t/one.npy" "$t/long.npy"
    printf '1 0 0\n' | txt2mat -o "$t/v.npy"
    idxbuild -o "$t/db.idx" -l x "$t/v.npy"
    diff <(idxquery -H "$t/db.idx" "$t/v.npy") <(idxquery --header "$t/db.idx" "$t/v.npy")
    run idxquery --header "$t/db.idx" "$t/v.npy"
    [ "${lines[0]}" = $'query\trank\tname\tlabel\tcos\tangle_deg' ]
}
