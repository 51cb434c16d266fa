#!/usr/bin/env bats
# cli.bats - the conventions every program shares (mocapidx(7), HACKING.md):
# --help and --version, usage errors with exit 2 and a hint, unreadable
# input with exit 1 and a one-line message naming the file, write errors,
# and man pages that lint clean and document every option --help lists.
load common

PROGRAMS="bvh2ang bvh2pos pos2dir somtrain pcavec matstat idxbuild idxquery idxeval mat2txt txt2mat pos2svg idxsheet matwin bvh2root pos2limb idxexport idxsplit"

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
    for cmd in "bvh2ang $missing" "bvh2pos $missing" "pos2dir $missing" "somtrain $missing" "pcavec $missing" "matstat $missing" \
               "mat2txt $missing" "txt2mat $missing" "matwin $missing" "idxquery $missing" \
               "idxeval $missing" "idxbuild -o $BATS_TEST_TMPDIR/x.idx $missing" \
               "pos2svg $missing" "idxsheet -d $BATS_TEST_TMPDIR $missing"; do
        run $cmd
        expect_error 1 "${cmd%% *}: $missing: " || { echo "command: $cmd"; return 1; }
        [[ "$output" == *"No such file or directory"* ]] || { echo "$cmd: $output"; return 1; }
    done
    [ ! -e "$BATS_TEST_TMPDIR/x.idx" ]
}

@test "cli: a directory as input is an error, exit 1" {
    for p in bvh2ang bvh2pos pos2dir somtrain pcavec mat2txt txt2mat pos2svg matwin bvh2root pos2limb; do
        run "$p" "$BATS_TEST_TMPDIR"
        expect_error 1 "$p: $BATS_TEST_TMPDIR: " || return 1
    done
}

@test "cli: more than one input operand is a usage error" {
    for p in bvh2ang bvh2pos pos2dir somtrain pcavec mat2txt txt2mat pos2svg matwin bvh2root pos2limb; do
        run "$p" a b
        expect_status 2 "Try '$p --help'" || { echo "program: $p"; return 1; }
    done
}

@test "cli: man pages lint clean with groff and mandoc" {
    command -v groff >/dev/null || skip "groff not installed"
    local m out
    local pages; mapfile -t pages < <(all_man_pages)   # one a line: a path may hold a space
    for m in "${pages[@]}"; do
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
        local m
        m=$(man_page "$p.1")
        [ -f "$m" ] || { echo "missing $m"; return 1; }
        for s in NAME SYNOPSIS DESCRIPTION OPTIONS "EXIT STATUS" EXAMPLES "SEE ALSO"; do
            grep -q "^\.SH \"\?$s\"\?" "$m" || { echo "$m lacks section $s"; return 1; }
        done
    done
}

@test "cli: every long option in --help is documented in the man page" {
    for p in $PROGRAMS; do
        local page opts o
        page=$(sed -e 's/\\-/-/g' -e 's/\\f[BIRP]//g' -e 's/\\(em//g' "$(man_page "$p.1")")
        opts=$("$p" --help | grep -oE -- '--[a-z][a-z0-9-]+' | sort -u)
        for o in $opts; do
            grep -qF -- "$o" <<<"$page" || { echo "$p: $o is in --help but not in man/$p.1"; return 1; }
        done
    done
}

@test "cli: every number --help gives as a default is the default the man page gives" {
    # Programs whose pages are generated from man/*.in; anim2bvh when it is built.
    local progs="bvh2ang somtrain pcavec mat2txt txt2mat matwin idxbuild idxquery idxeval bvh2pos pos2dir pos2svg idxsheet"
    [ -x "$MOCAPIDX_BUILDDIR/anim2bvh" ] && progs="$progs anim2bvh"
    for p in $progs; do
        local page
        page=$(sed -e 's/\\-/-/g' -e 's/\\f[BIRP]//g' -e 's/\\(em//g' "$(man_page "$p.1")")
        "$p" --help | PAGE=$page awk -v prog="$p" '
            # The entry of option OPT in the OPTIONS section: from the
            # line naming it to the next .TP or .SH.
            function entry(opt,   n, i, l, out, on, inopt) {
                n = split(ENVIRON["PAGE"], l, "\n")
                for (i = 1; i <= n; i++) {
                    if (l[i] ~ /^\.SH/) { if (inopt) break; inopt = l[i] ~ /^\.SH OPTIONS/; continue }
                    if (!inopt) continue
                    if (on && l[i] ~ /^\.TP/) { if (out != "") break; continue }
                    if (!on && index(l[i], "--" opt) && l[i] ~ /^\.(B|BI|BR|IP|TP)/) on = 1
                    if (on) out = out " " l[i]
                }
                return out
            }
            match($0, /^ +(-[A-Za-z], )?--[a-z][a-z0-9-]*/) {
                opt = substr($0, RSTART, RLENGTH); sub(/.*--/, "", opt)
            }
            match($0, /default:? [0-9][0-9.:]*/) {
                v = substr($0, RSTART, RLENGTH); sub(/default:? /, "", v); sub(/[.:]$/, "", v)
                e = entry(opt)
                if (e == "") { printf "%s: --%s: no entry in the man page\n", prog, opt; bad = 1 }
                else if (!match(e, "default[^0-9]*" v "([^0-9]|$)")) {
                    printf "%s: --%s: --help says default %s, the man page does not\n", prog, opt, v; bad = 1
                }
            }
            END { exit bad }' || return 1
    done
}

@test "cli: every man page has its sections in one order, and configure's date and version" {
    local order="NAME SYNOPSIS DESCRIPTION OPTIONS EXIT_STATUS LIMITS NOTES EXAMPLES SEE_ALSO"
    local pages; mapfile -t pages < <(all_man_pages)   # one a line: a path may hold a space
    for m in "${pages[@]}"; do
        case $m in "$MOCAPIDX_SRCDIR"/man/*) continue ;; esac   # not generated (yet)
        local got last=-1 s i
        got=$(sed -n 's/^\.SH "\{0,1\}\([^"]*\)"\{0,1\}$/\1/p' "$m" | tr ' ' _)
        for s in $got; do
            i=$(tr ' ' '\n' <<<"$order" | grep -nx -- "$s" | cut -d: -f1)
            [ -n "$i" ] || continue      # a page's own section (FORMAT, THE INDEX ...)
            [ "$i" -gt "$last" ] || { echo "$m: section $s out of order: $(echo $got)"; return 1; }
            last=$i
        done
        head -n 1 "$m" | grep -q " $(sed -n 's/.*MAN_DATE = //p' "$MOCAPIDX_BUILDDIR/Makefile") \"mocapidx $(somtrain --version | sed -n '1s/.* //p')\" " ||
            { echo "$m: $(head -n 1 "$m")"; return 1; }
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
