#!/usr/bin/env bats
# idxbuild and the index file format (lib/index*.c, through tests/unit/test_index).
load common

setup() {
    cd "$BATS_TEST_TMPDIR"
    T="$UNIT/test_index"
    # Small vector files: k x n .npy arrays, optionally with 1 x k shares.
    "$T" vec walk01.vec "1,2,2"
    "$T" vec walk02.vec "2,1,2"
    "$T" vec run01.npy "0,3,4"
    "$T" vec run02.vec "4,3,0"
    gzip -c run02.vec > run02.vec.gz
    rm run02.vec
}

# The index's entries as "name label shares" lines.
list() {
    idxbuild --list "$1"
}

# ------------------------------------------------------------ options

@test "idxbuild: '-' reads an index from standard input, to merge, --list or --info" {
    idxbuild -o a.idx -l walk walk01.vec walk02.vec
    idxbuild -o b.idx -l run run01.npy
    idxbuild -o ab.idx a.idx b.idx
    idxbuild -o piped.idx - b.idx < a.idx
    cmp ab.idx piped.idx
    gzip -c a.idx | idxbuild -o gz.idx - b.idx
    cmp ab.idx gz.idx
    [ "$(idxbuild --list - < ab.idx)" = "$(list ab.idx)" ]
    [ "$(idxbuild --info - < a.idx)" = "$(idxbuild --info a.idx)" ]
    [ "$(gzip -c a.idx | idxbuild --info - | grep compressed)" = "$(printf 'compressed\tyes')" ]
    # a vector file on standard input is not an index: an entry needs a file name
    run idxbuild -o x.idx - < walk01.vec
    expect_error 1 'idxbuild: (standard input): This is not a mocapidx index: it does not start with "MOCAPIDX".'
    [ ! -e x.idx ]
    run idxbuild --list - < /dev/null
    expect_status 1 "idxbuild: (standard input): "
}

@test "idxbuild: --help documents every option and exits 0" {
    run idxbuild --help
    expect_status 0 "Usage: idxbuild -o INDEX"
    for opt in --output --label --files --append --replace --sim --kind --gzip --list --info --help --version; do
        [[ "$output" == *"$opt"* ]] || { echo "help lacks $opt"; return 1; }
    done
}

@test "idxbuild: --version" {
    run idxbuild --version
    expect_status 0 "idxbuild (mocapidx)"
}

@test "idxbuild: usage errors exit 2 with the hint" {
    run idxbuild walk01.vec
    expect_status 2 "No output given; name the index to write with -o INDEX."
    [[ "$output" == *"Try 'idxbuild --help' for more information."* ]]
    run idxbuild -o db.idx
    expect_status 2 "No input files"
    run idxbuild -o - walk01.vec
    expect_status 2 "must be a file (-o INDEX), not standard output"
    run idxbuild -o db.idx - - < /dev/null
    expect_status 2 "Standard input can be read only once; give '-' once, as an index or as the list of -f."
    printf 'walk01.vec\twalk\n' > list.tsv
    run idxbuild -o db.idx -f - - < list.tsv
    expect_status 2 "Standard input can be read only once"
    run idxbuild -o db.idx -s cosine walk01.vec
    expect_status 2 "Unknown similarity 'cosine' for --sim; use first, kwas, eros or zcos."
    run idxbuild -o db.idx -l '' walk01.vec
    expect_status 2 "The label given to -l is empty."
    run idxbuild --bogus
    expect_status 2 "Try 'idxbuild --help'"
    run idxbuild --list
    expect_status 2 "--list takes exactly one INDEX."
    run idxbuild --info a b
    expect_status 2 "--info takes exactly one INDEX."
    run idxbuild --list --info x
    expect_status 2 "Give --list or --info, not both."
    run idxbuild --list -o x.idx walk01.vec
    expect_status 2 "--list takes one INDEX and no other option."
    [ ! -e db.idx ] && [ ! -e x.idx ]
}

# ------------------------------------------------------------ building

@test "idxbuild: labels, default label, names without suffixes, command-line order" {
    "$T" vec a.b.vec "1,0,0"
    run idxbuild -o db.idx a.b.vec -l walk walk01.vec walk02.vec -l run run01.npy run02.vec.gz
    expect_status 0
    [ -z "$output" ]
    run list db.idx
    expect_status 0
    [ "$output" = "$(printf 'a.b\t-\t-\nwalk01\twalk\t-\nwalk02\twalk\t-\nrun01\trun\t-\nrun02\trun\t-')" ]
    run idxbuild --info db.idx
    [ "$output" = "$(printf 'entries\t5\naxes\t1\ndim\t3\nsim\tfirst\nshares\tno\ncompressed\tno\nkind\taxes\nstorage\tfloat64')" ]
}

@test "idxbuild DIR: a directory stands for its vector files, in byte order" {
    mkdir vecs empty
    "$T" vec vecs/b.vec "0,1,0"
    "$T" vec vecs/a.npy "1,0,0"
    "$T" vec vecs/C.vec "0,0,1"
    gzip -c vecs/b.vec > vecs/d.vec.gz
    "$T" vec vecs/.hidden.vec "1,1,0"
    echo notes > vecs/README
    cp walk01.vec vecs/e.npy.gz
    run idxbuild -o db.idx -l walk vecs/ -l run run01.npy
    expect_status 0
    [ "$(list db.idx | cut -f1,2 | tr '\t\n' ': ')" = "C:walk a:walk b:walk d:walk e:walk run01:run " ]
    [ "$(idxbuild -o db2.idx -l walk vecs && list db2.idx | cut -f1 | tr '\n' ' ')" = "C a b d e " ]
    run idxbuild -o db.idx empty
    expect_error 1 "idxbuild: empty: The directory holds no vector files (names ending in .vec, .npy, .vec.gz or .npy.gz); name the files, or list them with -f LIST."
    chmod 000 empty
    if [ ! -r empty ]; then
        run idxbuild -o db.idx empty
        expect_error 1 "idxbuild: empty: Cannot read the directory: Permission denied."
    fi
    chmod 755 empty
}

@test "idxbuild --kind: the kind is recorded, checked against the vectors and other indexes" {
    "$T" vec ax.vec "1,0,0/0,1,0"
    "$T" vec sum.vec "0.6,0.8,0/0.5,0.5,0.1"
    "$T" vec one.vec "0.6,0.8,0"
    # the default is axes, summary with -s zcos
    idxbuild -o a.idx ax.vec
    [ "$(idxbuild --info a.idx | grep kind)" = "$(printf 'kind\taxes')" ]
    idxbuild -s zcos -o s.idx sum.vec
    [ "$(idxbuild --info s.idx | grep kind)" = "$(printf 'kind\tsummary')" ]
    idxbuild --kind summary -o s1.idx one.vec
    [ "$(idxbuild --info s1.idx | grep -E '^(kind|sim)' | tr '\t\n' ': ')" = "sim:first kind:summary " ]
    # summary rows are not orthogonal, principal axes are
    run idxbuild -o x.idx sum.vec
    expect_error 1 "idxbuild: sum.vec: The 2 rows are not orthogonal, so they are summary rows (matstat), not principal axes; build with --kind summary (or -s zcos)."
    run idxbuild -s zcos -o x.idx ax.vec
    expect_error 1 "idxbuild: ax.vec: The 2 rows are orthogonal: they are principal axes (pcavec), not summary rows; build with --kind axes and -s first, kwas or eros."
    # zcos on principal axes is refused
    run idxbuild -s zcos --kind axes -o x.idx ax.vec
    expect_status 2 "idxbuild: -s zcos compares summary rows by their signed, standardised values; principal axes have no meaningful sign, so --kind axes takes first, kwas or eros."
    # indexes of another kind do not merge; the first index read decides
    run idxbuild -o x.idx s1.idx a.idx
    expect_error 1 "idxbuild: a.idx: The index holds axes vectors, but this build holds summary (the kind of s1.idx); an index holds one kind: its vectors must come from the same pipeline."
    run idxbuild -s zcos -o x.idx a.idx
    expect_error 1 "idxbuild: a.idx: The index holds axes vectors, but this build holds summary (the default of -s zcos)"
    run idxbuild --kind axes -o x.idx s.idx
    expect_error 1 "idxbuild: s.idx: The index holds summary vectors, but this build holds axes (--kind)"
    cp sum.vec sum2.vec
    idxbuild --kind summary -o s2.idx sum2.vec
    idxbuild -s zcos -o m.idx s.idx s2.idx
    [ "$(idxbuild --info m.idx | grep -E '^(kind|sim)' | tr '\t\n' ': ')" = "sim:zcos kind:summary " ]
    run idxbuild -a -o s.idx ax.vec
    expect_error 1 "idxbuild: ax.vec: The 2 rows are orthogonal: they are principal axes"
    # an index that records zcos over axes (only a hand-made one can) is refused
    "$UNIT/test_query" mkindex za.idx zcos/axes 1 2 0 a x 1 0
    run idxbuild -o x.idx za.idx
    expect_error 1 "idxbuild: za.idx: The index records similarity zcos, which compares summary rows, but this build holds principal axes (the kind of za.idx); choose first, kwas or eros with -s."
    idxbuild -s first -o x.idx za.idx
    run idxbuild --kind rows -o x.idx ax.vec
    expect_status 2 "Unknown kind 'rows' for --kind; use axes or summary."
    run idxbuild --info --kind axes a.idx
    expect_status 2 "--info takes one INDEX and no other option."
    # an index of format 1 (no kind recorded) opens as the kind of its similarity
    run idxbuild --info "$BATS_TEST_DIRNAME/data/index/three.idx"
    expect_status 0
    [ "${lines[6]}" = "$(printf 'kind\taxes (not recorded: format 1)')" ]
}

@test "idxbuild: vectors are stored normalised to unit length" {
    idxbuild -o db.idx walk01.vec run01.npy
    run "$T" dump db.idx
    expect_status 0
    [[ "${lines[5]}" == "walk01	-	0.33333333333333331,0.66666666666666663,0.66666666666666663" ]]
    [[ "${lines[6]}" == "run01	-	0,0.59999999999999998,0.80000000000000004" ]]
}

@test "idxbuild: output bytes are deterministic, plain and -z" {
    idxbuild -o a.idx -l walk walk01.vec walk02.vec
    idxbuild -o b.idx -l walk walk01.vec walk02.vec
    cmp a.idx b.idx
    idxbuild -z -o a.idz -l walk walk01.vec walk02.vec
    sleep 1
    idxbuild -z -o b.idz -l walk walk01.vec walk02.vec
    cmp a.idz b.idz
}

@test "idxbuild: -z writes the same content gzip-compressed, and every reader takes it" {
    idxbuild -o plain.idx -l walk walk01.vec walk02.vec -l run run01.npy
    idxbuild -z -o packed.idx -l walk walk01.vec walk02.vec -l run run01.npy
    [ "$(head -c 2 packed.idx | od -An -tx1 | tr -d ' ')" = 1f8b ]
    gzip -dc packed.idx > unpacked.idx
    cmp plain.idx unpacked.idx
    [ "$(idxbuild --info packed.idx | grep compressed)" = "$(printf 'compressed\tyes')" ]
    [ "$(list packed.idx)" = "$(list plain.idx)" ]
    [ "$("$T" dump packed.idx)" = "$("$T" dump plain.idx)" ]
    # merging a compressed index
    idxbuild -o again.idx packed.idx
    cmp again.idx plain.idx
}

@test "idxbuild: merging indexes keeps their names, labels and order; -l applies to vector files only" {
    idxbuild -o a.idx -l walk walk01.vec walk02.vec
    idxbuild -z -o b.idx -l run run01.npy
    run idxbuild -o m.idx -l other b.idx a.idx run02.vec.gz
    expect_status 0
    [ "$(list m.idx)" = "$(printf 'run01\trun\t-\nwalk01\twalk\t-\nwalk02\twalk\t-\nrun02\tother\t-')" ]
    # an index is known by content, not by name
    cp a.idx shard.vec
    idxbuild -o n.idx shard.vec
    cmp n.idx a.idx
}

@test "idxbuild: -a appends to an existing index, or starts one" {
    idxbuild -o db.idx -l walk walk01.vec
    idxbuild -a -o db.idx -l walk walk02.vec
    idxbuild -a -o db.idx -l run run01.npy
    [ "$(list db.idx)" = "$(printf 'walk01\twalk\t-\nwalk02\twalk\t-\nrun01\trun\t-')" ]
    idxbuild -o all.idx -l walk walk01.vec walk02.vec -l run run01.npy
    cmp db.idx all.idx
    run idxbuild -a -o new.idx walk01.vec
    expect_status 0
    [ "$(list new.idx)" = "$(printf 'walk01\t-\t-')" ]
    # appending a name already there is an error that leaves the index alone
    cp db.idx before.idx
    run idxbuild -a -o db.idx walk01.vec
    expect_error 1 "idxbuild: walk01.vec: The name walk01 from walk01.vec is already taken by the entry from db.idx; rename a file or use --replace."
    cmp db.idx before.idx
}

@test "idxbuild: -a on a path that cannot be examined is an error naming it, no output" {
    ln -s loop loop
    run idxbuild -a -o loop walk01.vec
    expect_error 1 "idxbuild: loop: Cannot read the index to append to: Too many levels of symbolic links."
    [ "$(readlink loop)" = loop ]
    [ "$(ls)" = "$(printf 'loop\nrun01.npy\nrun02.vec.gz\nwalk01.vec\nwalk02.vec')" ]
}

@test "idxbuild: -a on a corrupt index is an error naming it" {
    echo junk > db.idx
    run idxbuild -a -o db.idx walk01.vec
    expect_error 1 "idxbuild: db.idx: This is not a mocapidx index"
    [ "$(cat db.idx)" = junk ]
}

@test "idxbuild: a duplicate name is an error naming both files" {
    mkdir other
    "$T" vec other/walk01.vec "0,0,1"
    run idxbuild -o db.idx walk01.vec walk02.vec other/walk01.vec
    expect_error 1 "idxbuild: other/walk01.vec: The name walk01 from other/walk01.vec is already taken by the entry from walk01.vec; rename a file or use --replace."
    [ ! -e db.idx ]
}

@test "idxbuild: --replace puts the new entry in the old one's place" {
    mkdir other
    "$T" vec other/walk01.vec "0,0,1"
    run idxbuild -o db.idx --replace -l walk walk01.vec walk02.vec -l fixed other/walk01.vec
    expect_status 0
    [ "$(list db.idx)" = "$(printf 'walk01\tfixed\t-\nwalk02\twalk\t-')" ]
    [[ "$("$T" dump db.idx | sed -n 6p)" == "walk01	fixed	0,0,1" ]]
    # and in a merge
    idxbuild -o a.idx -l walk walk01.vec walk02.vec
    idxbuild -o b.idx -l new walk02.vec
    idxbuild -o m.idx --replace a.idx b.idx
    [ "$(list m.idx)" = "$(printf 'walk01\twalk\t-\nwalk02\tnew\t-')" ]
    run idxbuild -o m2.idx a.idx b.idx
    expect_error 1 "idxbuild: b.idx: The name walk02 from b.idx is already taken by the entry from a.idx"
}

@test "idxbuild: mixing dimensions is an error naming both files and both sizes" {
    "$T" vec n4.vec "1,0,0,0"
    "$T" vec k2.vec "1,0,0/0,1,0"
    run idxbuild -o db.idx walk01.vec walk02.vec n4.vec
    expect_error 1 "idxbuild: n4.vec: Entry n4 has 1 x 4 axes (k x n), but entry walk01 from walk01.vec has 1 x 3; an index holds one size: its vectors must come from the same pipeline and skeleton."
    run idxbuild -o db.idx walk01.vec k2.vec
    expect_error 1 "idxbuild: k2.vec: Entry k2 has 2 x 3 axes (k x n), but entry walk01 from walk01.vec has 1 x 3"
    idxbuild -o four.idx n4.vec
    run idxbuild -o db.idx walk01.vec four.idx
    expect_error 1 "idxbuild: four.idx: Entry n4 has 1 x 4 axes (k x n), but entry walk01 from walk01.vec has 1 x 3"
    [ ! -e db.idx ]
}

@test "idxbuild: variance shares travel with the axes; mixing is an error" {
    "$T" vec s1.vec "1,0,0/0,1,0" "0.7,0.2"
    "$T" vec s2.vec "0,0,1/0,1,0" "0.5,0.25"
    "$T" vec s3.vec "0,0,1/0,1,0"
    idxbuild -o db.idx -l a s1.vec s2.vec
    [ "$(list db.idx)" = "$(printf 's1\ta\t0.7,0.2\ns2\ta\t0.5,0.25')" ]
    [ "$(idxbuild --info db.idx | grep -E '^(shares|axes)')" = "$(printf 'axes\t2\nshares\tyes')" ]
    run idxbuild -o x.idx s1.vec s3.vec
    expect_error 1 "idxbuild: s3.vec: Entry s3 has no variance shares, but entry s1 from s1.vec has; give every entry shares (pcavec -s) or none."
    run idxbuild -o x.idx s3.vec s1.vec
    expect_error 1 "idxbuild: s1.vec: Entry s1 has variance shares, but entry s3 from s3.vec has none"
    # merging keeps the shares
    idxbuild -o m.idx db.idx
    cmp m.idx db.idx
}

@test "idxbuild: a malformed shares array is an error" {
    "$T" vec shape.vec "1,0,0/0,1,0" "0.7,0.2,0.1"
    run idxbuild -o x.idx shape.vec
    expect_error 1 "idxbuild: shape.vec: The second array is 1 x 3; after 2 axes it must be the 1 x 2 variance shares."
    "$T" vec range.vec "1,0,0/0,1,0" "0.7,1.5"
    run idxbuild -o x.idx range.vec
    expect_error 1 "idxbuild: range.vec: Entry range's axis 2 has variance share 1.5, outside [0, 1]."
    "$T" vec three.vec "1,0,0" "0.5"
    "$T" vec extra.vec "1"
    cat extra.vec >> three.vec
    run idxbuild -o x.idx three.vec
    expect_error 1 "idxbuild: three.vec: The file holds a third array"
    [ ! -e x.idx ]
}

@test "idxbuild: -s records the similarity; merges keep it or must agree" {
    idxbuild -o db.idx walk01.vec
    [ "$(idxbuild --info db.idx | grep sim)" = "$(printf 'sim\tfirst')" ]
    idxbuild -s eros -o e.idx walk01.vec
    [ "$(idxbuild --info e.idx | grep sim)" = "$(printf 'sim\teros')" ]
    idxbuild -s kwas -o k.idx walk02.vec
    # without -s the first index's similarity is kept, by merge and by -a
    idxbuild -o m.idx e.idx walk02.vec
    [ "$(idxbuild --info m.idx | grep sim)" = "$(printf 'sim\teros')" ]
    idxbuild -a -o e.idx run01.npy
    [ "$(idxbuild --info e.idx | grep sim)" = "$(printf 'sim\teros')" ]
    run idxbuild -o x.idx e.idx k.idx
    expect_error 1 "idxbuild: k.idx: The index records similarity kwas, but e.idx records eros; choose one with -s."
    idxbuild -s first -o x.idx e.idx k.idx
    [ "$(idxbuild --info x.idx | grep sim)" = "$(printf 'sim\tfirst')" ]
}

@test "idxbuild: -f reads FILE<TAB>LABEL lines, mixed with operands" {
    printf '# motions\n\nwalk01.vec\twalk\nrun01.npy\trun\n' > list.tsv
    idxbuild -o db.idx -l other walk02.vec -f list.tsv run02.vec.gz
    [ "$(list db.idx)" = "$(printf 'walk02\tother\t-\nwalk01\twalk\t-\nrun01\trun\t-\nrun02\tother\t-')" ]
    printf 'walk01.vec\twalk\n' | idxbuild -o s.idx -f -
    [ "$(list s.idx)" = "$(printf 'walk01\twalk\t-')" ]
}

@test "idxbuild: -f errors carry the list's line number" {
    printf 'walk01.vec\twalk\nrun01.npy\n' > l1
    run idxbuild -o db.idx -f l1
    expect_error 1 "idxbuild: l1:2: The line 'run01.npy' has no tab; expected FILE<TAB>LABEL."
    printf '# c\nwalk01.vec\t\n' > l2
    run idxbuild -o db.idx -f l2
    expect_error 1 "idxbuild: l2:2: The label '' is empty or holds a tab"
    printf 'walk01.vec\ta\tb\tc\n' > l3
    run idxbuild -o db.idx -f l3
    expect_error 1 "idxbuild: l3:1: The name 'b\\tc' is empty or holds a tab"
    printf '\twalk\n' > l4
    run idxbuild -o db.idx -f l4
    expect_error 1 "idxbuild: l4:1: The line has an empty FILE before its tab."
    run idxbuild -o db.idx -f missing.tsv
    expect_error 1 "idxbuild: missing.tsv: Cannot open the file: No such file or directory."
    printf 'gone.vec\twalk\n' > l5
    run idxbuild -o db.idx -f l5
    expect_error 1 "idxbuild: gone.vec: Cannot open the file: No such file or directory."
    [ ! -e db.idx ]
}

@test "idxbuild: bad vector files are one-line errors naming the file" {
    run idxbuild -o db.idx nothere.vec
    expect_error 1 "idxbuild: nothere.vec: Cannot open the file: No such file or directory."
    : > empty.vec
    run idxbuild -o db.idx empty.vec
    expect_error 1 "idxbuild: empty.vec: The file is empty; expected a .npy vector file or an index."
    echo hello > text.vec
    run idxbuild -o db.idx text.vec
    expect_error 1 "idxbuild: text.vec: The file is neither a .npy vector file nor a mocapidx index (it starts with 'hello\\x0a')."
    "$T" vec zero.vec "0,0,0"
    run idxbuild -o db.idx zero.vec
    expect_error 1 "idxbuild: zero.vec: Entry zero's axis 1 is a zero vector; it has no direction."
    "$T" vec nan.vec "1,nan,0"
    run idxbuild -o db.idx nan.vec
    expect_error 1 "idxbuild: nan.vec: The array holds NaN"
    head -c 140 walk01.vec > cut.vec
    run idxbuild -o db.idx cut.vec
    expect_error 1 "idxbuild: cut.vec:"
    mkdir novec
    run idxbuild -o db.idx novec
    expect_error 1 "idxbuild: novec: The directory holds no vector files"
    [ ! -e db.idx ]
}

@test "idxbuild: entries beyond the index limits are refused" {
    rows=$(for i in $(seq 65); do printf '1,0/'; done)
    "$T" vec many.vec "${rows%/}"
    run idxbuild -o db.idx many.vec
    expect_error 1 "idxbuild: many.vec: The vectors are 65 x 2; an index allows at most 64 axes of 65536 values."
    mkdir -p 'tab	dir'
    cp walk01.vec 'tab	dir/we	ird.vec'
    run idxbuild -o db.idx 'tab	dir/we	ird.vec'
    expect_error 1 "holds a control character (tab, newline ...), which would break TSV output."
}

# ------------------------------------------------------------ atomicity

@test "idxbuild: a failing input after valid ones leaves the old index byte-identical" {
    idxbuild -o db.idx -l walk walk01.vec walk02.vec
    cp db.idx before.idx
    echo junk > bad.vec
    run idxbuild -o db.idx -l run run01.npy run02.vec.gz bad.vec
    expect_error 1 "idxbuild: bad.vec:"
    cmp db.idx before.idx
    [ -z "$(ls -A | grep '^\.db\.idx\.')" ]
    run idxbuild -z -a -o db.idx bad.vec
    expect_status 1
    cmp db.idx before.idx
    [ -z "$(ls -A | grep '^\.db\.idx\.')" ]
}

@test "idxbuild: a build killed with SIGKILL leaves the old index; a later run ignores the leftover" {
    idxbuild -o db.idx -l walk walk01.vec walk02.vec
    cp db.idx before.idx
    mkfifo slow.vec
    # idxbuild blocks reading the FIFO, its temporary file already open.
    idxbuild -o db.idx -l run run01.npy slow.vec 3>&- &
    pid=$!
    for i in $(seq 100); do
        [ -n "$(ls -A | grep '^\.db\.idx\.')" ] && break
        sleep 0.05
    done
    kill -9 "$pid"
    wait "$pid" || true
    cmp db.idx before.idx
    leftover=$(ls -A | grep '^\.db\.idx\.')
    [ -n "$leftover" ]
    rm slow.vec
    idxbuild -o db.idx -l run run01.npy
    [ "$(list db.idx)" = "$(printf 'run01\trun\t-')" ]
    [ -e "$leftover" ]
    [ "$(ls -A | grep -c '^\.db\.idx\.')" -eq 1 ]
}

@test "idxbuild: an unwritable output directory is an error, not a partial file" {
    run idxbuild -o nodir/db.idx walk01.vec
    expect_error 1 "idxbuild: nodir/db.idx: Cannot create a file beside the output: No such file or directory."
}

# ------------------------------------------------------------ the format

@test "index: unit self-test (build, write, reopen plain/gzip/memory, merge reproduces bytes)" {
    run "$T" selftest "$BATS_TEST_TMPDIR"
    expect_status 0 "selftest ok"
}

@test "index: builder error messages" {
    run "$T" builder
    expect_status 0
    [ "${lines[0]}" = "The index would be empty." ]
    [ "${lines[1]}" = "Entry z's axis 1 is a zero vector; it has no direction." ]
    [ "${lines[2]}" = "Entry n's axis 1 holds nan." ]
    [ "${lines[3]}" = "An entry's name is empty." ]
    [ "${lines[4]}" = "The name 'a\\tb' holds a control character (tab, newline ...), which would break TSV output." ]
    [ "${lines[5]}" = "The label of entry a is empty." ]
    [ "${lines[6]}" = "Entry a's axis 1 has variance share 1.5, outside [0, 1]." ]
    [ "${lines[7]}" = "Entry a has 0 axes; the limit is 1 to 64." ]
    [ "${lines[8]}" = "Entry a has vectors of 0 values; the limit is 1 to 65536." ]
    [ "${lines[9]}" = "Entry b has 1 x 4 axes (k x n), but entry a from a.vec has 1 x 3; an index holds one size: its vectors must come from the same pipeline and skeleton." ]
    [ "${lines[10]}" = "Entry b has no variance shares, but entry a from a.vec has; give every entry shares (pcavec -s) or none." ]
    [ "${lines[11]}" = "The name a from b.vec is already taken by the entry from a.vec; rename a file or use --replace." ]
}

@test "index: a flipped byte in any section is a CRC error naming the section" {
    "$T" vec s1.vec "1,0,0/0,1,0" "0.7,0.2"
    "$T" vec s2.vec "0,0,1/0,1,0" "0.5,0.25"
    idxbuild -o good.idx -l a s1.vec s2.vec
    for section in header entries shares vectors strings; do
        cp good.idx bad.idx
        "$T" flip bad.idx "$section"
        run idxbuild --info bad.idx
        expect_error 1 "idxbuild: bad.idx: The $section "
        [[ "$output" == *"is corrupt: its CRC-32 is "*", the header says "* ]]
        run "$T" memory bad.idx
        expect_error 1 "The $section "
        run idxbuild -o m.idx bad.idx
        expect_status 1 "is corrupt"
        # and compressed
        gzip -c bad.idx > bad.idz
        run idxbuild --list bad.idz
        expect_error 1 "idxbuild: bad.idz: The $section "
    done
    [ ! -e m.idx ]
}

@test "index: the vectors' check in parts: any cut gives open's verdict; parts that miss entries are refused" {
    "$T" random r.idx 2 3 100 5
    run "$T" pieces r.idx
    expect_status 0
    [ "${lines[0]}" = unchecked ]
    [ "${lines[1]}" = ok ] && [ "${lines[2]}" = ok ] && [ "${lines[3]}" = ok ]
    [ "${lines[4]}" = "Internal error: the vectors' check parts do not follow each other." ]
    [ "${lines[5]}" = "Internal error: the vectors' check stops at entry 99 of 100." ]
    # a flipped vector byte: every cut finds it
    "$T" flip r.idx vectors
    run "$T" pieces r.idx
    [ "${lines[1]}" = "${lines[3]}" ]
    [[ "${lines[1]}" == "The vectors section is corrupt: its CRC-32 is "* ]]
    [[ "${lines[2]}" == "The vectors section is corrupt: its CRC-32 is "* ]]
}

@test "index: truncation at any point is a clear error" {
    idxbuild -o good.idx -l walk walk01.vec walk02.vec run01.npy
    size=$(wc -c < good.idx)
    for n in 0 1 8 100 143 144 200 300 $((size - 20)) $((size - 1)); do
        head -c "$n" good.idx > cut.idx
        run idxbuild --info cut.idx
        expect_error 1 "idxbuild: cut.idx: The index is truncated: "
        gzip -c cut.idx > cut.idz
        run idxbuild --info cut.idz
        expect_error 1 "idxbuild: cut.idz: The index is truncated: "
    done
    # a truncated gzip stream
    gzip -c good.idx | head -c 60 > cut.gz
    run idxbuild --info cut.gz
    expect_error 1 "idxbuild: cut.gz: The gzip data is truncated"
    # junk after the last section, plain and compressed
    { cat good.idx; printf 'xx'; } > long.idx
    run idxbuild --info long.idx
    expect_error 1 "idxbuild: long.idx: The index has 2 bytes of junk after its last section."
    gzip -c long.idx > long.idz
    run idxbuild --info long.idz
    expect_error 1 "idxbuild: long.idz: The index has junk after its last section."
}

@test "index: wrong magic, wrong version, header fields that lie" {
    idxbuild -o good.idx -l walk walk01.vec walk02.vec run01.npy
    { printf 'MOCAPIDY'; tail -c +9 good.idx; } > magic.idx
    run "$T" open magic.idx
    expect_error 1 "This is not a mocapidx index: it does not start with \"MOCAPIDX\"."
    check() {   # FIELD VALUE MESSAGE
        cp good.idx bad.idx
        "$T" set bad.idx "$1" "$2"
        run idxbuild --info bad.idx
        expect_error 1 "$3"
        [[ "$output" == "idxbuild: bad.idx: "* ]]
    }
    check major 3 "The index has format version 3.0; this program reads versions 1.x and 2.x."
    check count 4 "The header says the index holds 4 entries (k = 1, n = 3), so the entries section should be 96 bytes, but it is 72."
    check count 2 "so the entries section should be 48 bytes, but it is 72."
    check count 0 "The header says the index holds 0 entries; the limit is 1 to 4294967296."
    check count 1099511627776 "The header says the index holds 1099511627776 entries; the limit is 1 to 4294967296."
    check dim 0 "The header says the vectors have 0 values; the limit is 1 to 65536."
    check dim 4 "so the vectors section should be 96 bytes, but it is 72."
    check axes 65 "The header says each entry has 65 axes; the limit is 1 to 64."
    check sim 3 "The header records an unknown similarity 3."
    check flags 1 "so the shares section should be 24 bytes, but it is 0."
    check flags 8 "The header has unknown flags 0x8; a later mocapidx may have written it (this program reads format 2.2)."
    check flags 2 "The header of a version 2.0 index has the extensions flag, which version 2.1 introduced."
    check hsize 128 "The header says it is 128 bytes long; version 1 and 2 headers are 144."
    check reserved 7 "The header records an unknown kind of vector 7; 1 (axes) and 2 (summary) are known."
    check reserved 0 "The header records an unknown kind of vector 0; 1 (axes) and 2 (summary) are known."
    # format 1: the field was reserved (zero); the kind is then not recorded
    cp good.idx old.idx
    "$T" set old.idx major 1
    "$T" set old.idx reserved 5
    run idxbuild --info old.idx
    expect_error 1 "idxbuild: old.idx: The header's reserved field is not zero."
    "$T" set old.idx reserved 0
    run idxbuild --info old.idx
    expect_status 0
    [ "${lines[6]}" = "$(printf 'kind\taxes (not recorded: format 1)')" ]
    check entries.off 100 "The entries section starts at byte 100, inside what comes before it (which ends at byte 144)."
    check entries.off 148 "The entries section starts at byte 148, which is not a multiple of 8."
    check vectors.off 248 "The vectors section starts at byte 248, which is not a multiple of 64."
    check vectors.off 512 "The vectors section starts at byte 512, 296 bytes after the previous one ends; at most 63 bytes of padding are allowed."
    check strings.off 18446744073709551615 "The strings section starts at byte 18446744073709551615"
    check strings.size 18446744073709551615 "The strings section is 18446744073709551615 bytes; 3 entries need 4 to 24582."
    check strings.size 40 "The index is truncated: the strings section ends at byte"
    check entries.size 18446744073709551615 "the entries section should be 72 bytes, but it is 18446744073709551615."
    # a later minor version is read (minor versions add nothing a reader must know)
    cp good.idx minor.idx
    "$T" set minor.idx minor 3
    run idxbuild --info minor.idx
    expect_status 0 "entries	3"
}

@test "index: content checks behind valid CRCs: string references and vector norms" {
    idxbuild -o good.idx -l walk walk01.vec walk02.vec
    # poke sets one byte of a section and reseals its CRC and the header's
    # an entry whose name offset points past the strings section
    cp good.idx bad.idx
    "$T" poke bad.idx entries 0 255
    "$T" poke bad.idx entries 1 255
    run idxbuild --info bad.idx
    expect_error 1 "idxbuild: bad.idx: The entries section is invalid: entry 1's name (offset 65535, length 6) lies outside the strings section"
    # a name whose NUL is missing
    cp good.idx bad.idx
    "$T" poke bad.idx strings 6 65
    run idxbuild --info bad.idx
    expect_error 1 "The strings section is invalid: entry 1's name at offset 0 is not a 6-byte NUL-terminated string."
    # a control character inside a name
    cp good.idx bad.idx
    "$T" poke bad.idx strings 2 9
    run idxbuild --info bad.idx
    expect_error 1 "The strings section is invalid: the name 'wa\\tk01' holds a control character"
    # a name length beyond the limit
    cp good.idx bad.idx
    "$T" poke bad.idx entries 17 255
    run idxbuild --info bad.idx
    expect_error 1 "The entries section is invalid: entry 1's name is 65286 bytes long; the limit is 4096."
    # a vector that is not of unit length
    cp good.idx bad.idx
    "$T" poke bad.idx vectors 7 64
    run idxbuild --info bad.idx
    expect_error 1 "The vectors section is invalid: entry walk01's axis 1 has length"
    [[ "$output" == *", not 1." ]]
}

@test "index: shares outside [0, 1] behind a valid CRC" {
    "$T" vec s1.vec "1,0,0" "0.5"
    idxbuild -o good.idx s1.vec
    cp good.idx bad.idx
    "$T" poke bad.idx shares 7 191   # 0xbfe0...: -0.5
    run idxbuild --info bad.idx
    expect_error 1 "The shares section is invalid: entry s1's axis 1 has variance share -0.5, outside [0, 1]."
}

@test "index: a large random index round-trips through a merge" {
    "$T" random big.idx 1 93 5000 7
    run idxbuild --info big.idx
    expect_status 0 "entries	5000"
    idxbuild -z -o big.idz big.idx
    idxbuild -o again.idx big.idz
    cmp big.idx again.idx
    run "$T" memory big.idx
    expect_status 0 "count 5000"
}

@test "idxbuild: the index's CRC-32 (carry-less multiply where the CPU has it) equals zlib's" {
    run "$UNIT/test_crc"
    expect_status 0 "crc32_fast agrees with zlib in"
}

@test "idxbuild: an index's CRCs agree with an independent CRC-32 (python's zlib)" {
    need_python
    printf '1 0 0\n' | txt2mat -o "$BATS_TEST_TMPDIR/v.npy"
    idxbuild -o "$BATS_TEST_TMPDIR/db.idx" -l x "$BATS_TEST_TMPDIR/v.npy"
    "$PY" - "$BATS_TEST_TMPDIR/db.idx" <<'PY'
import struct, sys, zlib
b = open(sys.argv[1], 'rb').read()
assert struct.unpack('<I', b[140:144])[0] == zlib.crc32(b[:140]) & 0xffffffff, "header CRC"
for s in range(4):
    off, size, crc = struct.unpack('<QQI', b[40 + 24 * s: 40 + 24 * s + 20])
    assert zlib.crc32(b[off:off + size]) & 0xffffffff == crc, "section %d CRC" % s
PY
}

# ------------------------------------------------------------ the pipeline record

@test "idxbuild: --pipeline records the pipeline (format 2.1, tag 3), shown by --info; merges keep it" {
    idxbuild -o plain.idx -l walk walk01.vec
    idxbuild --pipeline recommended -o rec.idx -l walk walk01.vec
    run idxbuild --info rec.idx
    expect_status 0 $'pipeline\trecommended'
    [ "$(idxbuild --info plain.idx | grep -c '^pipeline')" -eq 0 ]
    # an index without a record stays 2.0; with one it is 2.1, its extension area one record of tag 3
    [ "$(od -An -tu2 -j10 -N2 plain.idx | tr -d ' ')" = 0 ]
    [ "$(od -An -tu2 -j10 -N2 rec.idx | tr -d ' ')" = 1 ]
    # the area: CRC, count 1; tag 3, zero, size 11; the name and 5 zeros
    [ "$(tail -c 40 rec.idx | od -An -tu4 -j4 -N16 | tr -s ' ')" = " 1 3 0 11" ]
    [ "$(tail -c 16 rec.idx | head -c 11)" = recommended ]
    [ "$(tail -c 5 rec.idx | od -An -tx1 | tr -d ' ')" = 0000000000 ]
    plain=$(stat -c %s plain.idx)
    [ "$(stat -c %s rec.idx)" -eq $(( (plain + 7) / 8 * 8 + 40 )) ]
    # the record changes nothing else: the same matches, scores and evaluation
    idxbuild --pipeline recommended -s zcos -o zrec.idx -l walk walk01.vec walk02.vec -l run run01.npy
    idxbuild -s zcos -o zplain.idx -l walk walk01.vec walk02.vec -l run run01.npy
    diff <(idxquery -k 3 zrec.idx walk01.vec) <(idxquery -k 3 zplain.idx walk01.vec)
    [[ "$(idxquery -k 1 zrec.idx walk01.vec)" == *$'\t1\twalk01\twalk\t1.0'* ]]
    diff <(idxeval zrec.idx) <(idxeval zplain.idx)
    diff <(idxquery -k 3 rec.idx walk02.vec) <(idxquery -k 3 plain.idx walk02.vec)
    # deterministic; a merge or an append keeps the record, and a vector file added does not change it
    idxbuild --pipeline recommended -o again.idx -l walk walk01.vec
    cmp rec.idx again.idx
    idxbuild -o merged.idx rec.idx -l run run01.npy
    [ "$(idxbuild --info merged.idx | grep '^pipeline')" = $'pipeline\trecommended' ]
    idxbuild -o rec.idx -a -l walk walk02.vec
    [ "$(idxbuild --info rec.idx | grep '^pipeline')" = $'pipeline\trecommended' ]
    # an index without a record merges with one that has it (the record is kept, wherever it comes)
    idxbuild -o m2.idx plain.idx merged.idx --replace
    [ "$(idxbuild --info m2.idx | grep '^pipeline')" = $'pipeline\trecommended' ]
    # a name of 256 printable bytes, spaces and punctuation included
    long=$(printf 'p%.0s' $(seq 256))
    idxbuild --pipeline "$long" -o long.idx walk01.vec
    [ "$(idxbuild --info long.idx | grep '^pipeline')" = "pipeline	$long" ]
    idxbuild --pipeline 'paper bvh2ang | somtrain -x 4 -y 4 | pcavec' -o spaced.idx walk01.vec
    [ "$(idxbuild --info spaced.idx | grep '^pipeline')" = $'pipeline\tpaper bvh2ang | somtrain -x 4 -y 4 | pcavec' ]
}

@test "idxbuild: indexes of different pipelines do not merge; --pipeline must agree with the indexes read" {
    idxbuild --pipeline recommended -o rec.idx -l walk walk01.vec
    idxbuild --pipeline any -o any.idx -l run run01.npy
    run idxbuild -o both.idx rec.idx any.idx
    expect_error 1 "idxbuild: any.idx: The index records pipeline 'any', but this build's is 'recommended' (from rec.idx); an index holds the vectors of one pipeline."
    run idxbuild --pipeline paper -o both.idx rec.idx
    expect_error 1 "idxbuild: rec.idx: The index records pipeline 'recommended', but this build's is 'paper' (from --pipeline); an index holds the vectors of one pipeline."
    [ ! -e both.idx ]
    # an index given as -a: its record is the first read
    run idxbuild --pipeline any -a -o rec.idx -l run run02.vec.gz
    expect_error 1 "idxbuild: rec.idx: The index records pipeline 'recommended', but this build's is 'any' (from --pipeline)"
}

@test "idxbuild: --pipeline takes 1 to 256 bytes of printable ASCII; not with --list or --info" {
    idxbuild -o db.idx walk01.vec
    run idxbuild --pipeline '' -o x.idx walk01.vec
    expect_status 2 "idxbuild: --pipeline: The pipeline name '' is 0 bytes long; it is 1 to 256."
    [[ "$output" == *"Try 'idxbuild --help' for more information."* ]]
    run idxbuild --pipeline "$(printf 'p%.0s' $(seq 257))" -o x.idx walk01.vec
    expect_status 2 "is 257 bytes long; it is 1 to 256."
    run idxbuild --pipeline "$(printf 'a\tb')" -o x.idx walk01.vec
    expect_status 2 "idxbuild: --pipeline: The pipeline name 'a\\tb' holds a byte that is not printable ASCII."
    run idxbuild --pipeline "$(printf 'caf\303\251')" -o x.idx walk01.vec
    expect_status 2 "holds a byte that is not printable ASCII."
    [ ! -e x.idx ]
    run idxbuild --info --pipeline any db.idx
    expect_status 2 "idxbuild: --info takes one INDEX and no other option."
    run idxbuild --help
    [[ "$output" == *"--pipeline=NAME"* ]]
}

@test "idxbuild: a pipeline record is checked on open: its size, its bytes, given once" {
    need_python
    idxbuild --pipeline recommended -o rec.idx -l walk walk01.vec
    # patch.py IN OUT AT VALUE: the byte (or, with AT "size", the record's
    # u64 size; with AT "twice", the record doubled) in the pipeline
    # record of IN, the extension area's CRC recomputed, to OUT.
    cat > patch.py <<'PY'
import sys, extpatch as x
src, dst, at, val = sys.argv[1:5]
b = x.load(src)
off = x.area(b)
if at == 'size':
    x.put(b, off + 16, '<Q', val)
elif at == 'twice':
    b += b[off + 8:]
    x.put(b, off + 4, '<I', 2)
    x.put(b, x.EXT_SIZE_AT, '<I', len(b) - off)
else:
    b[off + 24 + int(at)] = int(val)
x.seal(b)
x.save(dst, b)
PY
    py_ext patch.py rec.idx t.idx 3 9
    run idxbuild --info t.idx
    expect_error 1 "idxbuild: t.idx: The pipeline record is invalid: The pipeline name 'rec\\tmmended' holds a byte that is not printable ASCII."
    py_ext patch.py rec.idx t.idx size 0
    run idxbuild --info t.idx
    expect_error 1 "idxbuild: t.idx: The pipeline record is invalid: 0 bytes (1 to 256)."
    py_ext patch.py rec.idx t.idx size 12
    run idxbuild --info t.idx
    expect_error 1 "idxbuild: t.idx: The pipeline record is invalid: The pipeline name 'recommended\\x00' holds a byte that is not printable ASCII."
    py_ext patch.py rec.idx t.idx twice 0
    run idxbuild --info t.idx
    expect_error 1 "idxbuild: t.idx: Extension record 2 has tag 3, out of order or given twice."
    # after a layout record: entries of two blocks
    cat walk01.vec run01.npy > wr.vec
    cat walk02.vec walk01.vec > ww.vec
    idxbuild --pipeline studio -b 1,0.5 -o blocks.idx wr.vec ww.vec
    run idxbuild --info blocks.idx
    expect_status 0 $'pipeline\tstudio'
    [[ "$output" == *$'blocks\t1x3:1,1x3:0.5'* ]]
}

@test "idxbuild: -f FILE<TAB>LABEL<TAB>NAME names the entry" {
    printf 'walk01.vec\twalk\tlocomotion:walk:01\nrun01.npy\trun\tlocomotion:run:01\nwalk02.vec\twalk\n' > list.tsv
    idxbuild -o db.idx -f list.tsv
    [ "$(list db.idx)" = "$(printf 'locomotion:walk:01\twalk\t-\nlocomotion:run:01\trun\t-\nwalk02\twalk\t-')" ]
    # two files of one stem, named apart
    mkdir -p a b
    cp walk01.vec a/x.vec
    cp walk02.vec b/x.vec
    printf 'a/x.vec\tw\ta:x\nb/x.vec\tw\tb:x\n' | idxbuild -o two.idx -f -
    [ "$(list two.idx | cut -f1 | tr '\n' ' ')" = "a:x b:x " ]
    printf 'a/x.vec\tw\nb/x.vec\tw\n' > same.tsv
    run idxbuild -o same.idx -f same.tsv
    expect_error 1 "The name x from b/x.vec is already taken by the entry from a/x.vec"
    # a name is checked as any name is
    printf 'walk01.vec\twalk\t\n' > l1
    run idxbuild -o x.idx -f l1
    expect_error 1 "idxbuild: l1:1: The name '' is empty or holds a tab; expected FILE<TAB>LABEL or FILE<TAB>LABEL<TAB>NAME."
}
