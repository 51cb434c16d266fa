#!/usr/bin/env bats
# examples.bats - the Makefile-driven index build of examples/ (what
# `make demo` runs) with the recommended pipeline (scripts/pipeline) and
# the paper's (PIPELINE=paper), its determinism under make -j, the GNU
# parallel scale-out script, the evaluation script and the gnuplot figure.
load common

setup() {
    EX="$MOCAPIDX_SRCDIR/examples"
    T=$BATS_TEST_TMPDIR
    BIN="$MOCAPIDX_BUILDDIR/"
}

# Build the example index into $1 with make -j$2.
build_examples() {
    make -s -j"$2" -f "$EX/Makefile" BIN="$BIN" OUT="$1" all
}

@test "examples: the Makefile indexes the 18 bundled motions with their labels" {
    need_path_without_space examples/Makefile
    not_under_valgrind
    run build_examples "$T/out" 2
    expect_status 0
    run idxbuild --list "$T/out/motions.idx"
    expect_status 0
    [ "$(printf '%s\n' "$output" | wc -l)" -eq 18 ]
    [ "$(printf '%s\n' "$output" | cut -f2 | sort | uniq -c | awk '{print $1 $2}' | tr '\n' ' ')" = "6dance 6run 6walk " ]
    [[ "$output" == *$'09_01\trun'* ]]
}

# Four of the bundled motions (two runs, two walks) with their labels, in $T/m.
few_motions() {
    mkdir -p "$T/m"
    cp "$EX"/motions/09_0[12].bvh.gz "$EX"/motions/07_0[12].bvh.gz "$T/m/"
    awk -F'\t' '/^#/ || $1 ~ /^(09_0[12]|07_0[12])/' "$EX/motions/labels.tsv" > "$T/m/labels.tsv"
}

@test "examples: pipeline -I prints the idxbuild options on one line; misuse exits 2" {
    run "$SCRIPTS/pipeline" -I
    expect_status 0
    [ "${#lines[@]}" -eq 1 ]
    [[ "$output" == -* ]]
    # idxbuild accepts them.
    printf '1 0 0\n' | txt2mat -o "$T/a.npy"
    printf '0 1 0\n' | txt2mat -o "$T/b.npy"
    # shellcheck disable=SC2086
    idxbuild $output -o "$T/db.idx" -l x "$T/a.npy" -l y "$T/b.npy"
    run "$SCRIPTS/pipeline" -I "$EX/motions/09_01.bvh.gz"
    expect_status 2 "Usage:"
    run "$SCRIPTS/pipeline"
    expect_status 2 "Usage:"
    run "$SCRIPTS/pipeline" -h
    expect_status 0 "pipeline - the recommended"
    [[ "$output" == *"-I prints"* ]]
}

@test "examples: the default pipeline is scripts/pipeline, indexed with the options of pipeline -I" {
    need_path_without_space examples/Makefile
    not_under_valgrind
    few_motions
    run make -s -f "$EX/Makefile" BIN="$BIN" OUT="$T/out" MOTIONS="$T/m" all
    expect_status 0
    "$SCRIPTS/pipeline" -B "$MOCAPIDX_BUILDDIR" "$T/m/09_01.bvh.gz" > "$T/09_01.vec"
    cmp "$T/09_01.vec" "$T/out/vec/09_01.vec"
    # The similarity of -I's "-s SIM" is the one the index records.
    sim=$("$SCRIPTS/pipeline" -I | sed -n 's/.*-s \([a-z0-9]*\).*/\1/p')
    [ -n "$sim" ]
    run idxbuild --info "$T/out/motions.idx"
    [[ "$output" == *$'sim\t'"$sim"* ]]
    [ -z "$(find "$T/out" -name '*.tmp')" ]
}

@test "examples: PIPELINE=paper is bvh2ang | somtrain | pcavec; switching PIPELINE remakes the vectors" {
    need_path_without_space examples/Makefile
    not_under_valgrind
    few_motions
    run make -s -f "$EX/Makefile" BIN="$BIN" OUT="$T/out" MOTIONS="$T/m" PIPELINE=paper all
    expect_status 0
    bvh2ang "$T/m/09_01.bvh.gz" | somtrain | pcavec > "$T/paper.vec"
    cmp "$T/paper.vec" "$T/out/vec/09_01.vec"
    run idxbuild --info "$T/out/motions.idx"
    [[ "$output" != *$'sim\tzcos'* ]]
    # The stage flags apply to the paper pipeline, and changing them remakes.
    run make -s -f "$EX/Makefile" BIN="$BIN" OUT="$T/out" MOTIONS="$T/m" PIPELINE=paper SOMTRAIN_FLAGS='-x 4 -y 4' all
    expect_status 0
    bvh2ang "$T/m/09_01.bvh.gz" | somtrain -x 4 -y 4 | pcavec > "$T/paper4.vec"
    cmp "$T/paper4.vec" "$T/out/vec/09_01.vec"
    # Back to the default in the same OUT: the recommended vectors, not stale ones.
    run make -s -f "$EX/Makefile" BIN="$BIN" OUT="$T/out" MOTIONS="$T/m" all
    expect_status 0
    "$SCRIPTS/pipeline" -B "$MOCAPIDX_BUILDDIR" "$T/m/09_01.bvh.gz" > "$T/rec.vec"
    cmp "$T/rec.vec" "$T/out/vec/09_01.vec"
}

@test "examples: another version of the pipeline script remakes the vectors; the same one remakes nothing" {
    need_path_without_space examples/Makefile
    not_under_valgrind
    few_motions
    mkdir "$T/s"
    cp "$SCRIPTS/pipeline" "$T/s/pipeline"
    run make -s -f "$EX/Makefile" BIN="$BIN" SCRIPTS="$T/s" OUT="$T/out" MOTIONS="$T/m" all
    expect_status 0
    [ "$(cat "$T/out/pipeline.id")" = "recommended $(cksum < "$T/s/pipeline" | cut -d' ' -f1)" ]
    # the motions and the stamp from 2000, the vector from 2001: up to date
    touch -d '2000-01-01' "$T"/m/*.bvh.gz "$T/out/pipeline.id"
    touch -d '2001-01-01' "$T/out/vec/09_01.vec"
    run make -s -f "$EX/Makefile" BIN="$BIN" SCRIPTS="$T/s" OUT="$T/out" MOTIONS="$T/m" all
    expect_status 0
    [ "$(stat -c %Y "$T/out/vec/09_01.vec")" = "$(date -d '2001-01-01' +%s)" ]
    # an edited (upgraded) script: the stamp is rewritten and the vector made again
    echo '# another version' >> "$T/s/pipeline"
    run make -s -f "$EX/Makefile" BIN="$BIN" SCRIPTS="$T/s" OUT="$T/out" MOTIONS="$T/m" all
    expect_status 0
    [ "$(stat -c %Y "$T/out/vec/09_01.vec")" != "$(date -d '2001-01-01' +%s)" ]
    [ "$(cat "$T/out/pipeline.id")" = "recommended $(cksum < "$T/s/pipeline" | cut -d' ' -f1)" ]
}

@test "examples: pipeline resamples to 30 frames a second (bvh2ang --fps 30), with drms per second (matstat --fps 30)" {
    need_edge
    # 120 fps takes keep every 4th frame, 24 and 25 fps ones are
    # interpolated up to 30; a tab and CRLF around the Frame Time are read
    for f in pybvh-yxz_crlf.bvh pybvh-full_precision_frame_time.bvh pybvh-rotation_first_root.bvh bvhpython-mocapbank_crlf.bvh; do
        "$SCRIPTS/pipeline" -B "$MOCAPIDX_BUILDDIR" "$EDGE/$f" > "$T/a.vec"
        bvh2ang --no-root-rotation --repr 6d --fps 30 "$EDGE/$f" |
            matstat --rows=mean,std,drms --fps 30 > "$T/b.vec"
        cmp "$T/a.vec" "$T/b.vec" || { echo "$f"; return 1; }
    done
    cmp <(bvh2ang --no-root-rotation --repr 6d --fps 30 "$EDGE/pybvh-yxz_crlf.bvh") <(bvh2ang --no-root-rotation --repr 6d --stride 4 "$EDGE/pybvh-yxz_crlf.bvh")
    # A CMU take (120 fps) and its every 4th frame written as a 30 fps file
    # (Frame Time 4 x .0083333) give the same vector, byte for byte: the
    # same frames and the same seconds between them.
    need_cmu
    gzip -dc "$CMU/09_01.bvh.gz" | awk '
        /^Frames:/ { part = 1; next }
        part == 1 && /^Frame Time:/ { part = 2; next }
        part == 2 { if (n++ % 4 == 0) kept[++k] = $0; next }
        { print }
        END { print "Frames: " k; print "Frame Time: .0333332"
              for (i = 1; i <= k; i++) print kept[i] }' > "$T/30fps.bvh"
    "$SCRIPTS/pipeline" -B "$MOCAPIDX_BUILDDIR" "$T/30fps.bvh" > "$T/q.vec"
    "$SCRIPTS/pipeline" -B "$MOCAPIDX_BUILDDIR" "$CMU/09_01.bvh.gz" > "$T/c.vec"
    cmp "$T/q.vec" "$T/c.vec"
}

@test "examples: MAP=no leaves somtrain out: PIPELINE=paper MAP=no with the pipeline's flags is scripts/pipeline" {
    need_path_without_space examples/Makefile
    not_under_valgrind
    few_motions
    run make -s -f "$EX/Makefile" BIN="$BIN" OUT="$T/out" MOTIONS="$T/m" PIPELINE=paper MAP=no \
        BVH2ANG_FLAGS='--no-root-rotation --repr 6d --fps 30' \
        MATSTAT_FLAGS='--rows=mean,std,drms --fps 30' IDXBUILD_FLAGS='-s zcos' all
    expect_status 0
    "$SCRIPTS/pipeline" -B "$MOCAPIDX_BUILDDIR" "$T/m/09_01.bvh.gz" > "$T/rec.vec"
    cmp "$T/rec.vec" "$T/out/vec/09_01.vec"
    bvh2ang --no-root-rotation --repr 6d --fps 30 "$T/m/07_02.bvh.gz" |
        matstat --rows=mean,std,drms --fps 30 > "$T/nomap.vec"
    cmp "$T/nomap.vec" "$T/out/vec/07_02.vec"
    # the frames' summary, not a map's: 3 rows of 6 x 30 joints
    [ "$(mat2txt "$T/out/vec/07_02.vec" | awk '{ print NF }' | tr '\n' ' ')" = "180 180 180 " ]
    run make -s -f "$EX/Makefile" BIN="$BIN" OUT="$T/out2" MOTIONS="$T/m" PIPELINE=paper MAP=maybe all
    [ "$status" -ne 0 ]
    [[ "$output" == *"MAP is 'yes' (the default) or 'no', not 'maybe'"* ]]
    [ ! -e "$T/out2" ]
}

@test "examples: an unknown PIPELINE is an error naming the choices" {
    run make -s -f "$EX/Makefile" BIN="$BIN" OUT="$T/out" PIPELINE=fast all
    [ "$status" -ne 0 ]
    [[ "$output" == *"PIPELINE is 'recommended' (the default), 'paper', 'any', 'studio' or 'studio-any', not 'fast'"* ]]
    [ ! -e "$T/out" ]
}

@test "examples: the demo uses the recommended pipeline; its dance query finds dances" {
    need_path_without_space examples/Makefile
    not_under_valgrind
    run make -s -f "$EX/Makefile" BIN="$BIN" OUT="$T/out" demo
    expect_status 0 "Indexed 18 motions into $T/out/motions.idx with the recommended pipeline"
    # The five best matches of the held-out dance (05_10) are dances.
    dance=$(printf '%s\n' "$output" | sed -n '/^== query 05_10 (dance)/,/^==/p' | awk -F'\t' '$2 ~ /^[1-5]$/ { print $4 }' | sort | uniq -c | awk '{ print $1 $2 }')
    [ "$dance" = 5dance ] || { echo "top 5 of the dance query: $dance"; return 1; }
}

@test "examples: make -j2 and make -j1 build byte-identical indexes" {
    need_path_without_space examples/Makefile
    not_under_valgrind
    build_examples "$T/a" 1
    build_examples "$T/b" 2
    cmp "$T/a/motions.idx" "$T/b/motions.idx"
}

@test "examples: query ranks the held-out motions, best first, with a header" {
    need_path_without_space examples/Makefile
    not_under_valgrind
    run make -s -f "$EX/Makefile" BIN="$BIN" OUT="$T/out" query
    expect_status 0 "== query 08_03 (walk)"
    [[ "$output" == *$'query\trank\tname\tlabel\tcos\tangle_deg'* ]]
    # Five matches for each of the three queries, each named by its file.
    [ "$(printf '%s\n' "$output" | grep -cE $'^[0-9]+_[0-9]+\t[1-5]\t')" -eq 15 ]
}

@test "examples: a motion without a label line is an error, no index" {
    need_path_without_space examples/Makefile
    not_under_valgrind
    mkdir -p "$T/m"
    cp "$EX/motions/09_01.bvh.gz" "$EX/motions/09_02.bvh.gz" "$T/m/"
    printf '09_01.bvh.gz\trun\n' > "$T/m/labels.tsv"
    run make -s -f "$EX/Makefile" BIN="$BIN" OUT="$T/out" MOTIONS="$T/m" all
    [ "$status" -ne 0 ]
    [[ "$output" == *"no label for 09_02"* ]]
    [ ! -e "$T/out/motions.idx" ]
}

@test "examples: a failing stage fails the pipeline and leaves no vector" {
    need_path_without_space examples/Makefile
    not_under_valgrind
    mkdir -p "$T/m"
    printf 'HIERARCHY\nROOT a\n{\n' | gzip > "$T/m/broken.bvh.gz"
    printf 'broken.bvh.gz\tx\n' > "$T/m/labels.tsv"
    run make -s -f "$EX/Makefile" BIN="$BIN" OUT="$T/out" MOTIONS="$T/m" all
    [ "$status" -ne 0 ]
    [[ "$output" == *"bvh2ang: $T/m/broken.bvh.gz:"* ]]
    [ ! -e "$T/out/vec/broken.vec" ]
    [ ! -e "$T/out/vec/broken.vec.tmp" ]
    run make -s -f "$EX/Makefile" BIN="$BIN" OUT="$T/paper" MOTIONS="$T/m" PIPELINE=paper all
    [ "$status" -ne 0 ]
    [[ "$output" == *"bvh2ang: $T/m/broken.bvh.gz:"* ]]
    [ ! -e "$T/paper/vec/broken.vec" ]
}

@test "examples: a take of one frame at 30 a second: one line naming the take, nothing on stdout" {
    # 02_01 cut to 3 frames at 120 fps: one row at 30 fps, no drms.
    zcat "$EX/motions/02_01.bvh.gz" |
        awk '/^Frames:/ { print "Frames: 3"; f = 1; next } f && /^Frame Time/ { print; g = 1; next }
             g { if (m++ < 3) print; next } { print }' > "$T/short.bvh"
    for o in "" -b; do
        run --separate-stderr "$SCRIPTS/pipeline" $o "$T/short.bvh"
        [ "$status" -eq 1 ] && [ -z "$output" ]
        [ "$stderr" = "pipeline: $T/short.bvh: The input has a single row; drms, the size of the differences between successive rows, needs two or more." ]
    done
    # Five frames make two rows (frames 0 and 4): a vector, and no message.
    zcat "$EX/motions/02_01.bvh.gz" |
        awk '/^Frames:/ { print "Frames: 5"; f = 1; next } f && /^Frame Time/ { print; g = 1; next }
             g { if (m++ < 5) print; next } { print }' > "$T/five.bvh"
    run --separate-stderr "$SCRIPTS/pipeline" "$T/five.bvh"
    [ "$status" -eq 0 ] && [ -z "$stderr" ]
}

@test "examples: parallel.sh over local job slots gives the same entries as the Makefile" {
    need_path_without_space 'examples/Makefile (and scripts/parallel.sh)'
    not_under_valgrind
    command -v parallel >/dev/null || skip "GNU parallel not installed"
    build_examples "$T/out" 2
    awk -F'\t' -v d="$EX/motions" '!/^#/ && NF { print d "/" $1 "\t" $2 }' "$EX/motions/labels.tsv" > "$T/list.tsv"
    run "$SCRIPTS/parallel.sh" -S 2/: -j 3 -B "$MOCAPIDX_BUILDDIR" -o "$T/par.idx" "$T/list.tsv"
    expect_status 0
    run idxbuild --info "$T/par.idx"
    [[ "$output" == *$'entries\t18'* ]]
    # Same names and labels; same vectors, so every motion finds itself first.
    diff <(idxbuild --list "$T/par.idx" | sort) <(idxbuild --list "$T/out/motions.idx" | sort)
    for q in 02_01 09_03 05_11; do
        run idxquery -k 1 "$T/par.idx" "$T/out/vec/$q.vec"
        [[ "$output" == *$'\t1\t'"$q"$'\t'* ]] || { echo "$q: $output"; return 1; }
    done
    # No shard scratch directory is left beside the index.
    [ -z "$(find "$T" -maxdepth 1 -name '.par.idx.shards.*')" ]
}

@test "examples: parallel.sh with PIPELINE=paper gives the paper pipeline's vectors" {
    need_path_without_space 'examples/Makefile (and scripts/parallel.sh)'
    not_under_valgrind
    command -v parallel >/dev/null || skip "GNU parallel not installed"
    few_motions
    make -s -f "$EX/Makefile" BIN="$BIN" OUT="$T/out" MOTIONS="$T/m" PIPELINE=paper SOMTRAIN_FLAGS='-x 4 -y 4' all
    awk -F'\t' -v d="$T/m" '!/^#/ && NF { print d "/" $1 "\t" $2 }' "$T/m/labels.tsv" > "$T/list.tsv"
    PIPELINE=paper SOMTRAIN_FLAGS='-x 4 -y 4' run "$SCRIPTS/parallel.sh" -S : -j 2 -B "$MOCAPIDX_BUILDDIR" -o "$T/par.idx" "$T/list.tsv"
    expect_status 0
    diff <(idxbuild --list "$T/par.idx" | sort) <(idxbuild --list "$T/out/motions.idx" | sort)
    diff <(idxbuild --info "$T/par.idx") <(idxbuild --info "$T/out/motions.idx")
    run idxquery -k 1 "$T/par.idx" "$T/out/vec/09_02.vec"
    [[ "$output" == *$'\t1\t09_02\t'* ]]
}

@test "examples: parallel.sh fails as a whole when one motion fails, index untouched" {
    need_path_without_space scripts/parallel.sh
    not_under_valgrind
    command -v parallel >/dev/null || skip "GNU parallel not installed"
    printf '%s\trun\n%s\trun\n' "$EX/motions/09_01.bvh.gz" "$T/missing.bvh" > "$T/list.tsv"
    echo old > "$T/par.idx"
    run "$SCRIPTS/parallel.sh" -S : -j 2 -B "$MOCAPIDX_BUILDDIR" -o "$T/par.idx" "$T/list.tsv"
    [ "$status" -ne 0 ]
    [[ "$output" == *"$T/missing.bvh"* ]]
    [ "$(cat "$T/par.idx")" = old ]
}

@test "examples: parallel.sh usage errors exit 2" {
    run "$SCRIPTS/parallel.sh" -o x
    expect_status 2 "Usage:"
    run "$SCRIPTS/parallel.sh" -j 0 -o x list
    expect_status 2 "-j takes a positive whole number"
    PIPELINE=fast run "$SCRIPTS/parallel.sh" -o x list
    expect_status 2 "PIPELINE is 'recommended' (the default) or 'paper', not 'fast'"
}

@test "examples: the precision/recall figure is a PNG (gnuplot)" {
    need_path_without_space examples/Makefile
    not_under_valgrind
    command -v gnuplot >/dev/null || skip "gnuplot not installed"
    run make -s -f "$EX/Makefile" BIN="$BIN" OUT="$T/out" figure
    expect_status 0
    [ "$(head -c 4 "$T/out/pr.png" | od -An -c | tr -d ' ')" = '211PNG' ]
}

@test "examples: evaluate.sh prints one table row per configuration" {
    need_path_without_space 'eval/evaluate.sh (examples/Makefile)'
    not_under_valgrind
    mkdir -p "$T/m"
    cp "$EX"/motions/09_0[1-4].bvh.gz "$EX"/motions/07_0[12].bvh.gz "$EX"/motions/08_0[12].bvh.gz "$T/m/"
    awk -F'\t' '/^#/ || $1 ~ /^(09_0[1-4]|07_0[12]|08_0[12])/' "$EX/motions/labels.tsv" > "$T/m/labels.tsv"
    printf 'a\t-\t-\t-\t-\t-\nb\t--no-root-rotation\t-x 4 -y 4\t-\t-\t-\n' > "$T/configs.tsv"
    run "$EVAL/evaluate.sh" -d "$T/m" -w "$T/w" -B "$MOCAPIDX_BUILDDIR" "$T/configs.tsv"
    expect_status 0 "| configuration | macro-F1 | mAP |"
    [ "$(printf '%s\n' "$output" | grep -c '^| [ab] | 0\.[0-9]')" -eq 2 ] || [ "$(printf '%s\n' "$output" | grep -c '^| [ab] | 1\.000')" -ge 1 ]
}

# make in the build directory, without the variables of the make check
# that runs this file.
build_make() {
    env -u MAKEFLAGS -u MFLAGS -u MAKELEVEL make -s -C "$MOCAPIDX_BUILDDIR" "$@"
}

@test "install: make install puts mocapidx-pipeline and mocapidx-parallel in bindir, running the installed programs" {
    not_under_valgrind
    build_make install prefix="$T/inst" > "$T/install.log"
    [ -x "$T/inst/bin/mocapidx-pipeline" ] && [ -x "$T/inst/bin/mocapidx-parallel" ]
    few_motions
    # With no mocapidx directory on PATH it runs the installed programs.
    PATH=/usr/bin:/bin "$T/inst/bin/mocapidx-pipeline" "$T/m/09_01.bvh.gz" > "$T/09_01.vec"
    "$SCRIPTS/pipeline" -B "$MOCAPIDX_BUILDDIR" "$T/m/09_01.bvh.gz" | cmp - "$T/09_01.vec"
    # The README's recommended pipeline, from the prefix alone.
    run env PATH="$T/inst/bin:/usr/bin:/bin" bash -c '
        set -e
        cd "$1"
        for f in *.bvh.gz; do mocapidx-pipeline "$f" > "${f%.bvh.gz}.vec"; done
        idxbuild $(mocapidx-pipeline -I) -o db.idx -l run 09_0[12].vec -l walk 07_0[12].vec
        mocapidx-pipeline 09_02.bvh.gz | idxquery -k 1 db.idx
        idxbuild --info db.idx' _ "$T/m"
    expect_status 0
    [[ "$output" == *$'\t1\t09_02\trun\t'* ]]
    [[ "$output" == *$'sim\t'"$("$SCRIPTS/pipeline" -I | sed -n 's/.*-s \([a-z0-9]*\).*/\1/p')"* ]]
    if command -v parallel >/dev/null; then
        awk -F'\t' -v d="$T/m" '!/^#/ && NF { print d "/" $1 "\t" $2 }' "$T/m/labels.tsv" > "$T/list.tsv"
        PATH="$T/inst/bin:/usr/bin:/bin" mocapidx-parallel -S : -j 2 -o "$T/par.idx" "$T/list.tsv"
        run idxquery -k 1 "$T/par.idx" "$T/m/09_01.vec"
        [[ "$output" == *$'\t1\t09_01\t'* ]]
    fi
    # make uninstall takes the scripts away with the programs.
    build_make uninstall prefix="$T/inst" > "$T/uninstall.log"
    [ -z "$(find "$T/inst" ! -type d)" ]
}

@test "install: make install DESTDIR=... stages the scripts, set to run from the final bindir" {
    not_under_valgrind
    build_make install DESTDIR="$T/stage" > "$T/install.log"
    script=$(find "$T/stage" -name mocapidx-pipeline)
    [ -n "$script" ] && [ -x "$script" ]
    dir=$(dirname "$script")
    [ -x "$dir/bvh2ang" ] && [ -x "$dir/mocapidx-parallel" ]
    grep -qx "bindir='${dir#"$T/stage"}'" "$script"
    grep -qx "bindir='${dir#"$T/stage"}'" "$dir/mocapidx-parallel"
    build_make uninstall DESTDIR="$T/stage" > "$T/uninstall.log"
    [ -z "$(find "$T/stage" ! -type d)" ]
}

@test "demo: make demo PIPELINE=paper shows the paper's method, make demo the recommended one" {
    need_path_without_space 'make demo (examples/Makefile)'
    not_under_valgrind
    run build_make demo PIPELINE=paper
    expect_status 0
    [[ "$output" == *"motions.idx with the paper's method (PIPELINE=paper)."* ]]
    [ "$(head -n 1 "$MOCAPIDX_BUILDDIR/examples-out/pipeline.id")" = "paper bvh2ang  | somtrain  | pcavec " ]
    run build_make demo
    expect_status 0
    [[ "$output" == *"motions.idx with the recommended pipeline"* ]]
    # the script's name and checksum: another version of it remakes the vectors
    [ "$(cat "$MOCAPIDX_BUILDDIR/examples-out/pipeline.id")" = "recommended $(cksum < "$MOCAPIDX_SRCDIR/scripts/pipeline" | cut -d' ' -f1)" ]
}

# CI builds and tests in the source tree of a fresh clone (the README's
# quick start); whatever that leaves must be ignored by git.
@test "clean tree: an in-tree build and test run leave no untracked file" {
    [ "$MOCAPIDX_SRCDIR" -ef "$MOCAPIDX_BUILDDIR" ] || skip "not built in the source tree"
    command -v git >/dev/null || skip "git not installed"
    git -C "$MOCAPIDX_SRCDIR" rev-parse --is-inside-work-tree >/dev/null 2>&1 || skip "not a git checkout"
    run git -C "$MOCAPIDX_SRCDIR" status --porcelain --untracked-files=all
    expect_status 0
    untracked=$(printf '%s\n' "$output" | grep '^??' || true)
    [ -z "$untracked" ] || { echo "untracked after the build (add them to .gitignore):"; echo "$untracked"; return 1; }
}
