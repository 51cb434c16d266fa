#!/usr/bin/env bats
# installed.bats - the installed product alone: make install into a
# temporary prefix, then only its bin (and /usr/bin:/bin) on PATH, no
# build or source directory: mocapidx-index over a folder tree of the
# bundled motions (installed under share/mocapidx), mocapidx-search, the
# incremental rerun, failing motions, the conventions of every installed
# command and man -M finding every page; and a DESTDIR install.
load common

# make in the build directory, without the variables of a make check around us.
build_make() {
    env -u MAKEFLAGS -u MFLAGS -u MAKELEVEL make -s -C "$MOCAPIDX_BUILDDIR" "$@"
}

# One install for the file (bats 1.8 cannot skip in setup_file: setup
# skips the tests under valgrind or from a path with a space).
setup_file() {
    if path_has_space || [ -n "${MOCAPIDX_VALGRIND:-}" ]; then return 0; fi
    build_make install prefix="$BATS_FILE_TMPDIR/p" > "$BATS_FILE_TMPDIR/install.log"
}

setup() {
    not_under_valgrind
    need_path_without_space 'make install (the installed Makefile route)'
    P=$BATS_FILE_TMPDIR/p
    T=$BATS_TEST_TMPDIR
    M=$P/share/mocapidx/motions
    cd "$T"
}

# Run a command with only the prefix's bin on PATH.
inst() {
    env PATH="$P/bin:/usr/bin:/bin" "$@"
}

# The tree $T/lib: four bundled motions in label folders, and two files
# of one name (take) in two folders of extra/.
tree() {
    mkdir -p lib/walk lib/run lib/extra/a lib/extra/b
    cp "$M"/07_0[12].bvh.gz lib/walk/
    cp "$M"/09_0[12].bvh.gz lib/run/
    cp "$M"/09_03.bvh.gz lib/extra/a/take.bvh.gz
    cp "$M"/07_01.bvh.gz lib/extra/b/take.bvh.gz
}

COMMANDS="mocapidx-index mocapidx-search mocapidx-pipeline mocapidx-pipeline-any mocapidx-windows mocapidx-parallel mocapidx-shards"

@test "installed: every command, the Makefile route and every man page are under the prefix" {
    for c in $COMMANDS bvh2ang idxbuild idxquery idxsheet; do
        [ -x "$P/bin/$c" ] || { echo "no $P/bin/$c"; return 1; }
    done
    grep -qx "BIN ?= $P/bin/" "$P/share/mocapidx/Makefile"
    grep -qx "SCRIPTS ?= $P/bin" "$P/share/mocapidx/Makefile"
    [ -f "$M/labels.tsv" ] && [ -f "$P/share/mocapidx/queries/labels.tsv" ]
    command -v man >/dev/null || skip "man (man-db) not installed"
    # every page of the source, in its section; anim2bvh's only when it was built
    local page n=0
    for f in "$MOCAPIDX_SRCDIR"/man/*.[157].in; do
        page=$(basename "${f%.in}")
        [ "$page" != anim2bvh.1 ] || [ -x "$P/bin/anim2bvh" ] || continue
        run man -M "$P/share/man" -w "${page##*.}" "${page%.*}"
        expect_status 0 "$P/share/man/man${page##*.}/$page" || { echo "page: $page"; return 1; }
        n=$((n + 1))
    done
    [ "$n" -ge 25 ]
    # the two pages named mocapidx-index: the command and the format
    [ "$(man -M "$P/share/man" -aw mocapidx-index | wc -l)" -eq 2 ]
    MANWIDTH=80 inst man -M "$P/share/man" 1 mocapidx-index 2>/dev/null | grep -q 'mocapidx-index(5)'
}

@test "installed: every command: --help on stdout, -h the same, --version, a bad option exits 2 with the hint" {
    for c in $COMMANDS; do
        run --separate-stderr inst "$c" --help
        expect_status 0 "Usage: $c" || { echo "command: $c"; return 1; }
        [ -z "$stderr" ] || { echo "$c --help wrote to stderr: $stderr"; return 1; }
        [[ "$output" == "$c - "* ]] || { echo "$c: ${lines[0]}"; return 1; }
        diff <(inst "$c" -h) <(inst "$c" --help) || { echo "command: $c"; return 1; }
        run inst "$c" --version
        expect_status 0 "$c (mocapidx) $(inst idxbuild --version | sed -n '1s/.* //p')" || return 1
        [ "${#lines[@]}" -eq 1 ]
        for bad in --no-such-option -Z; do
            run --separate-stderr inst "$c" "$bad"
            [ "$status" -eq 2 ] || { echo "$c $bad: status $status"; return 1; }
            [ -z "$output" ] || { echo "$c $bad wrote to stdout: $output"; return 1; }
            [[ "$stderr" == "$c: unknown option '$bad'."* ]] || { echo "$c: $stderr"; return 1; }
            [[ "$stderr" == *"Try '$c --help' for more information." ]] || { echo "$c: $stderr"; return 1; }
        done
    done
    # the man page of each: the standard sections, every long option of
    # --help's option lines
    for c in $COMMANDS; do
        local page
        page=$(sed -e 's/\\-/-/g' -e 's/\\f[BIRP]//g' "$P/share/man/man1/$c.1")
        for sec in NAME SYNOPSIS DESCRIPTION OPTIONS "EXIT STATUS" EXAMPLES "SEE ALSO"; do
            grep -q "^\.SH \"\{0,1\}$sec\"\{0,1\}$" <<<"$page" || { echo "$c.1 lacks $sec"; return 1; }
        done
        for o in --help --version $(inst "$c" --help | grep -E '^ +(-[A-Za-z], )?--[a-z]' | grep -oE -- '--[a-z][a-z0-9-]+' | sort -u); do
            grep -qF -- "$o" <<<"$page" || { echo "$c: $o is in --help but not in its man page"; return 1; }
        done
    done
    # the version is the one make install wrote, not looked up
    grep -qx "version='$(inst idxbuild --version | sed -n '1s/.* //p')'" "$P/bin/mocapidx-index"
}

@test "installed: mocapidx-index names entries by path and labels them by folder; mocapidx-search finds a motion first" {
    tree
    run inst mocapidx-index -j 2 -o lib.idx lib
    expect_status 0
    [ -z "$output" ]
    run inst idxbuild --list lib.idx
    expect_status 0
    [ "$(printf '%s\n' "$output" | cut -f1,2 | tr '\t\n' ' |')" = \
      "extra:a:take extra/a|extra:b:take extra/b|run:09_01 run|run:09_02 run|walk:07_01 walk|walk:07_02 walk|" ]
    run inst idxbuild --info lib.idx
    [[ "$output" == *$'pipeline\trecommended'* ]] && [[ "$output" == *$'sim\tzcos'* ]]
    # the vectors are mocapidx-pipeline's, kept in the cache beside the index
    inst mocapidx-pipeline lib/extra/a/take.bvh.gz | cmp - .lib.idx.d/vec/extra/a/take.vec
    # a motion of the library finds itself first, and the sheet draws it
    run --separate-stderr inst mocapidx-search -k 2 -H --sheet sheet.html lib.idx lib/run/09_02.bvh.gz "$M/07_01.bvh.gz"
    expect_status 0
    [ "${lines[0]}" = $'query\trank\tname\tlabel\tcos\tangle_deg' ]
    [[ "${lines[1]}" == $'09_02\t1\trun:09_02\trun\t1.000000\t'* ]]
    [[ "${lines[3]}" == $'07_01\t1\t'*$':07_01\twalk\t1.000000\t'* || "${lines[3]}" == $'07_01\t1\textra:b:take\textra/b\t1.000000\t'* ]]
    [ "${#lines[@]}" -eq 5 ]
    grep -q 'run:09_02' sheet.html
    ! grep -qi 'not found\|not looked up' sheet.html
    [ "$(grep -c '<svg' sheet.html)" -ge 6 ]
}

@test "installed: DIR/labels.tsv labels the tree by relative path; -L labels '-' without one" {
    tree
    printf '# FILE\tLABEL\nwalk/07_01.bvh.gz\tgait\n./walk/07_02.bvh.gz\tgait\nrun/09_01.bvh.gz\tfast\nrun/09_02.bvh.gz\tfast\nextra/a/take.bvh.gz\tart\nextra/b/take.bvh.gz\tart\n' > lib/labels.tsv
    inst mocapidx-index -j 2 -o lib.idx lib
    [ "$(inst idxbuild --list lib.idx | cut -f2 | sort | uniq -c | awk '{ print $1 $2 }' | tr '\n' ' ')" = "2art 2fast 2gait " ]
    # a motion without a line is an error naming labels.tsv and the motion
    cp "$M/08_01.bvh.gz" lib/walk/
    run inst mocapidx-index -j 2 -o lib.idx lib
    expect_status 1 "lib/labels.tsv: no label for walk/08_01"
    [[ "$output" == *"mocapidx-index: no index written"* ]]
    rm lib/labels.tsv lib/walk/08_01.bvh.gz
    inst mocapidx-index -L -j 2 -o lib.idx lib
    [ "$(inst idxbuild --list lib.idx | cut -f2 | sort -u)" = - ]
    # and back to the folders, the vectors kept
    touch mark
    inst mocapidx-index -j 2 -o lib.idx lib
    [ "$(inst idxbuild --list lib.idx | cut -f2 | sort -u | tr '\n' ' ')" = "extra/a extra/b run walk " ]
    [ -z "$(find .lib.idx.d/vec -newer mark -name '*.vec')" ]
}

@test "installed: a rerun redoes only the motion touched, and nothing when nothing changed" {
    tree
    inst mocapidx-index -j 2 -o lib.idx lib
    # nothing changed: no vector and no index rewritten
    touch mark
    run inst mocapidx-index -v -j 2 -o lib.idx lib
    expect_status 0 "mocapidx-index: 0 of 6 motions redone; $T/lib.idx: 6 entries, pipeline recommended."
    [ -z "$(find . -newer mark ! -type d ! -name redone ! -name make.status ! -name failed.names ! -name motions.dir)" ]
    # one motion touched: exactly its vector is remade (observed as the one
    # vector newer than the mark), then the index
    sleep 0.01
    touch lib/run/09_01.bvh.gz mark
    run inst mocapidx-index -v -j 2 -o lib.idx lib
    expect_status 0 "mocapidx-index: 1 of 6 motions redone"
    [ "$(find .lib.idx.d/vec -newer mark -name '*.vec')" = .lib.idx.d/vec/run/09_01.vec ]
    [ lib.idx -nt mark ]
    # the same cache for another folder (copies of the motions, older than
    # their vectors): every motion redone
    cp -rp lib lib2
    touch -d '2000-01-01' lib2/*/*.bvh.gz lib2/extra/*/*.bvh.gz
    run inst mocapidx-index -v -j 2 -c .lib.idx.d -o lib.idx lib2
    expect_status 0 "mocapidx-index: 6 of 6 motions redone"
    inst mocapidx-index -j 2 -o lib.idx lib
    # a motion added: only it
    touch mark
    cp "$M/08_01.bvh.gz" lib/walk/
    run inst mocapidx-index -v -j 2 -o lib.idx lib
    expect_status 0 "mocapidx-index: 1 of 7 motions redone; $T/lib.idx: 7 entries"
    [ "$(find .lib.idx.d/vec -newer mark -name '*.vec')" = .lib.idx.d/vec/walk/08_01.vec ]
}

@test "installed: a failing motion is an error naming it, no index; --keep-going indexes the others and lists it" {
    tree
    printf 'HIERARCHY\nROOT a\n{\n' | gzip > lib/run/broken.bvh.gz
    run --separate-stderr inst mocapidx-index -j 2 -o lib.idx lib
    [ "$status" -eq 1 ]
    [[ "$stderr" == *"bvh2ang: $T/lib/run/broken.bvh.gz:"* ]]
    [[ "$stderr" == *"mocapidx-index: $T/lib/run/broken.bvh.gz: its pipeline failed (the message above); no index written."* ]]
    [[ "$stderr" != *'***'* ]]
    [ ! -e lib.idx ]
    [ ! -e .lib.idx.d/vec/run/broken.vec ]
    run --separate-stderr inst mocapidx-index -k -j 2 -o lib.idx lib
    [ "$status" -eq 1 ]
    [[ "$stderr" == *"mocapidx-index: left out of $T/lib.idx, as their pipelines failed (1):"* ]]
    [[ "$stderr" == *"mocapidx-index:   $T/lib/run/broken.bvh.gz"* ]]
    [ "$(inst idxbuild --info lib.idx | sed -n 's/^entries\t//p')" -eq 6 ]
    # without --keep-going again: the old index stays as it was
    cp lib.idx before.idx
    run inst mocapidx-index -j 2 -o lib.idx lib
    [ "$status" -eq 1 ]
    cmp before.idx lib.idx
    # mended: the motion is indexed
    cp "$M/09_04.bvh.gz" lib/run/broken.bvh.gz
    inst mocapidx-index -j 2 -o lib.idx lib
    inst idxbuild --list lib.idx | grep -q $'^run:broken\trun\t'
}

@test "installed: mocapidx-index usage and path errors" {
    tree
    run inst mocapidx-index lib
    expect_status 2 "mocapidx-index: no output given; name the index to write with -o INDEX."
    [[ "$output" == *"Try 'mocapidx-index --help' for more information."* ]]
    run inst mocapidx-index -o x.idx
    expect_status 2 "give one DIR"
    run inst mocapidx-index -j 0 -o x.idx lib
    expect_status 2 "-j takes a whole number of jobs from 1 to 9999, not '0'."
    run inst mocapidx-index -p fast -o x.idx lib
    expect_status 2 "unknown pipeline 'fast'; the pipelines are recommended, paper, any, studio, studio-any."
    run inst mocapidx-index -o x.idx missing
    expect_status 1 "mocapidx-index: missing: not a folder"
    mkdir -p 'lib/with space'
    cp "$M/09_05.bvh.gz" 'lib/with space/'
    run inst mocapidx-index -o x.idx lib
    expect_error 1 "mocapidx-index: $T/lib/with space: a path holding a space or one of : # \$ % * ? [ \\ ' cannot be indexed"
    [ ! -e x.idx ]
}

@test "installed: -p chooses the pipeline by name, recorded in the index and used by mocapidx-search" {
    mkdir -p lib/run lib/walk
    cp "$M/09_01.bvh.gz" lib/run/
    cp "$M/07_01.bvh.gz" lib/walk/
    inst mocapidx-index -p any -j 2 -o any.idx lib
    [ "$(inst idxbuild --info any.idx | sed -n 's/^pipeline\t//p')" = any ]
    inst mocapidx-pipeline-any lib/run/09_01.bvh.gz | cmp - .any.idx.d/vec/run/09_01.vec
    run inst mocapidx-search -k 1 any.idx lib/walk/07_01.bvh.gz
    expect_status 0 $'07_01\t1\twalk:07_01\twalk\t1.000000'
    inst mocapidx-index -p studio -j 2 -o studio.idx lib
    run inst idxbuild --info studio.idx
    [[ "$output" == *$'pipeline\tstudio'* ]] && [[ "$output" == *$'blocks\t'* ]]
    run inst mocapidx-search -k 1 studio.idx lib/run/09_01.bvh.gz
    expect_status 0 $'09_01\t1\trun:09_01\trun\t1.000000'
    # switching the pipeline of one cache redoes every motion
    inst mocapidx-index -p paper -j 2 -c studio.cache -o p.idx lib
    inst bvh2ang lib/run/09_01.bvh.gz | inst somtrain | inst pcavec | cmp - studio.cache/vec/run/09_01.vec
    touch mark
    inst mocapidx-index -p recommended -j 2 -c studio.cache -o p.idx lib
    [ "$(find studio.cache/vec -newer mark -name '*.vec' | wc -l)" -eq 2 ]
    [ "$(inst idxbuild --info p.idx | sed -n 's/^pipeline\t//p')" = recommended ]
}

@test "installed: mocapidx-search refuses an index without a pipeline record, or another -p; -p names it" {
    mkdir -p lib/run
    cp "$M/09_01.bvh.gz" "$M/09_02.bvh.gz" lib/run/
    inst mocapidx-index -j 2 -o lib.idx lib
    inst idxbuild -s zcos -o bare.idx .lib.idx.d/vec/run/*.vec
    run inst mocapidx-search bare.idx lib/run/09_01.bvh.gz
    expect_error 1 "mocapidx-search: bare.idx: the index records no pipeline, so its queries cannot be made with the pipeline that made it; rebuild it with mocapidx-index (or idxbuild --pipeline), or name its pipeline with -p PIPELINE."
    run inst mocapidx-search -p recommended -k 1 bare.idx lib/run/09_01.bvh.gz
    expect_status 0 $'09_01\t1\t09_01\t-\t1.000000'
    run inst mocapidx-search -p any lib.idx lib/run/09_01.bvh.gz
    expect_error 1 "mocapidx-search: lib.idx: the index was made by pipeline 'recommended', not 'any'; leave -p out to use the index's own."
    run inst mocapidx-search lib.idx missing.bvh
    expect_error 1 "mocapidx-search: missing.bvh: cannot read the clip"
    run inst mocapidx-search lib.idx
    expect_status 2 "give the INDEX and one or more CLIPs"
    run inst mocapidx-search -k x lib.idx lib/run/09_01.bvh.gz
    expect_status 2 "-k takes a positive whole number, not 'x'."
    # an index of the paper's method with stage flags is not run
    inst idxbuild --pipeline 'paper bvh2ang | somtrain -x 4 -y 4 | pcavec' -o staged.idx .lib.idx.d/vec/run/09_01.vec -s zcos
    run inst mocapidx-search staged.idx lib/run/09_01.bvh.gz
    expect_error 1 "which mocapidx-search does not run; make the query vectors with those stages and rank them with idxquery."
}

@test "installed: the Makefile route from share/mocapidx runs directly and builds mocapidx-index's index" {
    tree
    inst mocapidx-index -j 2 -o lib.idx lib
    run inst make -s -j2 -f "$P/share/mocapidx/Makefile" MOTIONS="$T/lib" OUT="$T/out" all
    expect_status 0
    cmp lib.idx out/motions.idx
    # the demo of the bundled motions, from the prefix alone
    run inst make -s -f "$P/share/mocapidx/Makefile" OUT="$T/demo" query
    expect_status 0 "== query 05_10 (dance)"
}

@test "installed: a progress line on a terminal, none elsewhere" {
    command -v script >/dev/null || skip "script (util-linux) not installed"
    tree
    run script -qec "env PATH='$P/bin:/usr/bin:/bin' mocapidx-index -j 2 -o lib.idx lib" /dev/null
    expect_status 0 "mocapidx-index: 1 of 6 motions redone: "
    [[ "$output" == *"6 of 6 motions redone: "* ]]
    rm -r .lib.idx.d
    run --separate-stderr inst mocapidx-index -j 2 -o lib.idx lib
    [ -z "$stderr" ] && [ -z "$output" ]
}

@test "installed: make install DESTDIR=... stages every command set to the final prefix; uninstall removes it all" {
    build_make install DESTDIR="$T/stage" prefix=/opt/mocapidx > install.log
    local s=$T/stage/opt/mocapidx
    for c in $COMMANDS; do
        grep -qx "bindir='/opt/mocapidx/bin'" "$s/bin/$c" || { echo "$c"; return 1; }
    done
    grep -qx "pkgdatadir='/opt/mocapidx/share/mocapidx'" "$s/bin/mocapidx-index"
    grep -qx "BIN ?= /opt/mocapidx/bin/" "$s/share/mocapidx/Makefile"
    [ -f "$s/share/man/man1/mocapidx-search.1" ] && [ -f "$s/share/mocapidx/motions/labels.tsv" ]
    build_make uninstall DESTDIR="$T/stage" prefix=/opt/mocapidx > uninstall.log
    [ -z "$(find "$T/stage" ! -type d)" ]
}

@test "source tree: scripts/index and scripts/search run uninstalled with -B, long options, -c and -d" {
    tree
    rm -r lib/extra
    run "$SCRIPTS/index" --jobs=2 --bindir="$MOCAPIDX_BUILDDIR" --cache=c --output=lib.idx lib
    expect_status 0
    [ -d c/vec/walk ] && [ ! -e .lib.idx.d ]
    "$SCRIPTS/pipeline" -B "$MOCAPIDX_BUILDDIR" lib/walk/07_02.bvh.gz | cmp - c/vec/walk/07_02.vec
    # the cache named by -c: the sheet finds the matches' files through it
    run "$SCRIPTS/search" --bindir="$MOCAPIDX_BUILDDIR" --top=1 --cache=c --sheet=s.html lib.idx lib/run/09_02.bvh.gz
    expect_status 0 $'09_02\t1\trun:09_02\trun\t1.000000'
    grep -q 'run:09_02' s.html
    ! grep -qi 'not found' s.html
    # an index without a cache: -d names the folder of its motions' files
    mkdir flat
    cp lib/run/*.bvh.gz flat/
    idxbuild --pipeline recommended -s zcos -o flat.idx c/vec/run/*.vec
    cp flat/09_01.bvh.gz q.bvh.gz
    "$SCRIPTS/search" -B "$MOCAPIDX_BUILDDIR" -k 1 --sheet nodir.html flat.idx q.bvh.gz
    grep -qi 'not found' nodir.html
    run "$SCRIPTS/search" -B "$MOCAPIDX_BUILDDIR" -k 1 -d flat --sheet dir.html flat.idx q.bvh.gz
    expect_status 0 $'q\t1\t09_01\t-\t1.000000'
    ! grep -qi 'not found' dir.html
    [ "$("$SCRIPTS/index" --version)" = "index (mocapidx) $(idxbuild --version | sed -n '1s/.* //p')" ]
}

@test "installed: a .glb motion in the tree goes through anim2bvh, and a .glb clip searches" {
    [ -x "$P/bin/anim2bvh" ] || skip "anim2bvh not built (no libassimp)"
    command -v assimp >/dev/null || skip "assimp (assimp-utils) not installed"
    mkdir -p lib/run/glb lib/walk
    cp "$M/07_01.bvh.gz" lib/walk/
    gzip -dc "$M/09_03.bvh.gz" > x.bvh
    assimp export x.bvh lib/run/glb/x.glb > /dev/null 2>&1
    cp lib/run/glb/x.glb clip.glb
    inst mocapidx-index -j 2 -o lib.idx lib
    [ "$(inst idxbuild --list lib.idx | cut -f1,2 | tr '\t\n' ' |')" = "run:glb:x run/glb|walk:07_01 walk|" ]
    run inst mocapidx-search -k 1 --sheet s.html lib.idx clip.glb
    expect_status 0 $'clip\t1\trun:glb:x\trun/glb\t1.000000'
    ! grep -qi 'not found' s.html
}
