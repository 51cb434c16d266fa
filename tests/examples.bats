#!/usr/bin/env bats
# examples.bats - the Makefile-driven index build of examples/ (what
# `make demo` runs), its determinism under make -j, the GNU parallel
# scale-out script, the evaluation script and the gnuplot figure.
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
    not_under_valgrind
    run build_examples "$T/out" 2
    expect_status 0
    run idxbuild --list "$T/out/motions.idx"
    expect_status 0
    [ "$(printf '%s\n' "$output" | wc -l)" -eq 18 ]
    [ "$(printf '%s\n' "$output" | cut -f2 | sort | uniq -c | awk '{print $1 $2}' | tr '\n' ' ')" = "6dance 6run 6walk " ]
    [[ "$output" == *$'09_01\trun'* ]]
}

@test "examples: make -j2 and make -j1 build byte-identical indexes" {
    not_under_valgrind
    build_examples "$T/a" 1
    build_examples "$T/b" 2
    cmp "$T/a/motions.idx" "$T/b/motions.idx"
}

@test "examples: query ranks the held-out motions, best first, with a header" {
    not_under_valgrind
    run make -s -f "$EX/Makefile" BIN="$BIN" OUT="$T/out" query
    expect_status 0 "== query 08_03 (walk)"
    [[ "$output" == *$'query\trank\tname\tlabel\tcos\tangle_deg'* ]]
    # Five matches for each of the three queries, each named by its file.
    [ "$(printf '%s\n' "$output" | grep -cE $'^[0-9]+_[0-9]+\t[1-5]\t')" -eq 15 ]
}

@test "examples: a motion without a label line is an error, no index" {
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
    not_under_valgrind
    mkdir -p "$T/m"
    printf 'HIERARCHY\nROOT a\n{\n' | gzip > "$T/m/broken.bvh.gz"
    printf 'broken.bvh.gz\tx\n' > "$T/m/labels.tsv"
    run make -s -f "$EX/Makefile" BIN="$BIN" OUT="$T/out" MOTIONS="$T/m" all
    [ "$status" -ne 0 ]
    [[ "$output" == *"bvh2ang: $T/m/broken.bvh.gz:"* ]]
    [ ! -e "$T/out/vec/broken.vec" ]
}

@test "examples: parallel.sh over local job slots gives the same entries as the Makefile" {
    not_under_valgrind
    command -v parallel >/dev/null || skip "GNU parallel not installed"
    build_examples "$T/out" 2
    awk -F'\t' -v d="$EX/motions" '!/^#/ && NF { print d "/" $1 "\t" $2 }' "$EX/motions/labels.tsv" > "$T/list.tsv"
    run "$EX/parallel.sh" -S 2/: -j 3 -B "$MOCAPIDX_BUILDDIR" -o "$T/par.idx" "$T/list.tsv"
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

@test "examples: parallel.sh fails as a whole when one motion fails, index untouched" {
    not_under_valgrind
    command -v parallel >/dev/null || skip "GNU parallel not installed"
    printf '%s\trun\n%s\trun\n' "$EX/motions/09_01.bvh.gz" "$T/missing.bvh" > "$T/list.tsv"
    echo old > "$T/par.idx"
    run "$EX/parallel.sh" -S : -j 2 -B "$MOCAPIDX_BUILDDIR" -o "$T/par.idx" "$T/list.tsv"
    [ "$status" -ne 0 ]
    [[ "$output" == *"$T/missing.bvh"* ]]
    [ "$(cat "$T/par.idx")" = old ]
}

@test "examples: parallel.sh usage errors exit 2" {
    run "$EX/parallel.sh" -o x
    expect_status 2 "Usage:"
    run "$EX/parallel.sh" -j 0 -o x list
    expect_status 2 "-j takes a positive whole number"
}

@test "examples: the precision/recall figure is a PNG (gnuplot)" {
    not_under_valgrind
    command -v gnuplot >/dev/null || skip "gnuplot not installed"
    run make -s -f "$EX/Makefile" BIN="$BIN" OUT="$T/out" figure
    expect_status 0
    [ "$(head -c 4 "$T/out/pr.png" | od -An -c | tr -d ' ')" = '211PNG' ]
}

@test "examples: evaluate.sh prints one table row per configuration" {
    not_under_valgrind
    mkdir -p "$T/m"
    cp "$EX"/motions/09_0[1-4].bvh.gz "$EX"/motions/07_0[12].bvh.gz "$EX"/motions/08_0[12].bvh.gz "$T/m/"
    awk -F'\t' '/^#/ || $1 ~ /^(09_0[1-4]|07_0[12]|08_0[12])/' "$EX/motions/labels.tsv" > "$T/m/labels.tsv"
    printf 'a\t-\t-\t-\t-\t-\nb\t--no-root-rotation\t-x 4 -y 4\t-\t-\t-\n' > "$T/configs.tsv"
    run "$EX/evaluate.sh" -d "$T/m" -w "$T/w" -B "$MOCAPIDX_BUILDDIR" "$T/configs.tsv"
    expect_status 0 "| configuration | macro-F1 | mAP |"
    [ "$(printf '%s\n' "$output" | grep -c '^| [ab] | 0\.[0-9]')" -eq 2 ] || [ "$(printf '%s\n' "$output" | grep -c '^| [ab] | 1\.000')" -ge 1 ]
}
