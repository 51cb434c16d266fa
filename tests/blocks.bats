#!/usr/bin/env bats
# Entries of several blocks (idxbuild --blocks, format 2.1): building,
# zcos over rows of their own widths, the query stream, the file format.
load common

setup() {
    cd "$BATS_TEST_TMPDIR"
    # Entry NAME: a 2 x 3 block and a 1 x 2 block (txt2mat -s: one array
    # per blank-line-separated block of rows).
    mk walk1 '1 2 3\n3 1 0' '1 0.5'
    mk walk2 '1 2 2.5\n2 1 0' '1 0.7'
    mk run1 '0 1 3\n1 3 2' '2 0.1'
    mk run2 '0 2 3\n1 2 2' '2 0.2'
    mk dance1 '3 0 1\n0 0 1' '0.5 1'
    printf '%s\twalk\n' walk1.vec walk2.vec > list.tsv
    printf '%s\trun\n' run1.vec run2.vec >> list.tsv
    printf 'dance1.vec\tdance\n' >> list.tsv
}

# mk NAME ROWS1 ROWS2: NAME.vec holding the two blocks.
mk() {
    printf "$2\n\n$3\n" | txt2mat -s > "$1.vec"
}

@test "blocks: idxbuild --blocks records the layout, zcos and the summary kind" {
    idxbuild -b 2,1 -o b.idx -f list.tsv
    run idxbuild --info b.idx
    [ "$status" -eq 0 ]
    [[ "$output" == *$'sim\tzcos'* ]]
    [[ "$output" == *$'kind\tsummary'* ]]
    [[ "$output" == *$'dim\t8'* ]]
    [[ "$output" == *$'blocks\t2x3:2,1x2:1'* ]]
    [ "$(idxbuild --list b.idx | cut -f1,2 | tr '\t\n' ' ')" = "walk1 walk walk2 walk run1 run run2 run dance1 dance " ]
    # format 2.1: minor version 1, the extensions flag
    [ "$(od -An -tu2 -j8 -N4 b.idx | tr -s ' ')" = " 2 1" ]
    [ "$(od -An -tu4 -j36 -N4 b.idx | tr -d ' ')" = "2" ]
    # the same build twice, and gzip-compressed, reads back the same
    idxbuild -b 2,1 -o c.idx -f list.tsv
    cmp b.idx c.idx
    idxbuild -z -b 2,1 -o z.idx -f list.tsv
    [ "$(idxbuild --list z.idx)" = "$(idxbuild --list b.idx)" ]
    [ "$(idxeval z.idx)" = "$(idxeval b.idx)" ]
}

@test "blocks: a later -b replaces an earlier one, as examples/Makefile's IDXBUILD_FLAGS follow a pipeline's" {
    idxbuild -b 2,1 -o b.idx -f list.tsv
    idxbuild -b 1,1 -b 2,1 -o c.idx -f list.tsv
    cmp b.idx c.idx
    idxbuild -b 1,1,1 --blocks=2,1 -o d.idx -f list.tsv
    cmp b.idx d.idx
    # and the earlier one does count alone
    idxbuild -b 1,1 -o e.idx -f list.tsv
    run cmp -s b.idx e.idx
    [ "$status" -eq 1 ]
    [[ "$(idxbuild --info e.idx)" == *$'blocks\t2x3:1,1x2:1'* ]]
}

@test "blocks: one block is the index without blocks, byte for byte (no layout record)" {
    for f in walk1 walk2 run1; do printf '1 2 3\n3 1 %s\n' "${#f}" | txt2mat > "$f.one"; done
    idxbuild -b 3 -o a.idx walk1.one walk2.one run1.one
    idxbuild -s zcos -o b.idx walk1.one walk2.one run1.one
    cmp a.idx b.idx
    # format 2.1 for zcos's stats record alone (tag 5, the one record)
    [ "$(od -An -tu2 -j8 -N4 a.idx | tr -s ' ')" = " 2 1" ]
    [ "$(tail -c +$(( $(stat -c %s a.idx) - $(od -An -tu4 -j132 -N4 a.idx) + 5 )) a.idx | od -An -tu4 -N8 | tr -s ' ')" = " 1 5" ]
}

@test "blocks: zcos is the weighted mean of the rows' cosines, each block's weight split over its rows" {
    need_numpy
    for w in 2,1 1,3; do
    idxbuild -b $w -o b.idx -f list.tsv
    idxquery -k 5 b.idx walk1.vec | cut -f3,5 > got.tsv
    "$PYTHON" - ${w%,*} ${w#*,} > want.tsv <<'EOF'
import sys
import numpy as np
names = ['walk1', 'walk2', 'run1', 'run2', 'dance1']
def load(n):
    with open(n + '.vec', 'rb') as f:
        a = np.lib.format.read_array(f); b = np.lib.format.read_array(f)
    rows = [r / np.linalg.norm(r) for r in list(a) + list(b)]
    return rows
E = [load(n) for n in names]
w1, w2 = float(sys.argv[1]), float(sys.argv[2])
w = np.array([w1 / 2, w1 / 2, w2])      # block 1's weight over its 2 rows, block 2's 1 row
sims = np.zeros(len(names))
for j in range(3):
    X = np.array([e[j] for e in E])
    m = X.mean(0); s = X.std(0)
    nz = s[s >= 1e-12]; M = np.median(nz) if len(nz) else 0.0
    sp = np.sqrt(s**2 + (M / 2)**2)
    inv = np.where(sp < 1e-12, 0.0, 1 / np.where(sp < 1e-12, 1, sp))
    Z = (X - m) * inv
    nrm = np.linalg.norm(Z, axis=1)
    c = (Z @ Z[0]) / np.where(nrm * nrm[0] > 0, nrm * nrm[0], 1)
    c[nrm == 0] = 0
    sims += w[j] * c
sims /= w.sum()
for i in np.argsort(-sims, kind='stable'):
    print('%s\t%.6f' % (names[i], sims[i]))
EOF
    diff want.tsv got.tsv
    done
    # and the weights change the similarities
    idxbuild -b 1,100 -o b1.idx -f list.tsv
    idxbuild -b 100,1 -o b2.idx -f list.tsv
    [ "$(idxquery -k 5 b1.idx walk1.vec | cut -f5)" != "$(idxquery -k 5 b2.idx walk1.vec | cut -f5)" ]
}


@test "blocks: idxquery reads every query as one array per block, in a stream" {
    idxbuild -b 2,1 -o b.idx -f list.tsv
    cat walk1.vec run1.vec | idxquery -k 1 b.idx > out.tsv
    [ "$(cut -f1,3 out.tsv | tr '\t\n' ' ')" = "1 walk1 2 run1 " ]
    # an array of another size names the array and the block
    printf '1 2 3\n' | txt2mat > bad.npy
    cat walk1.vec bad.npy | idxquery b.idx > out.tsv || true
    run sh -c 'cat walk1.vec bad.npy | idxquery b.idx'
    expect_error 1 "idxquery: (standard input): Query array 3 is 1 x 3, but block 1 of the index's entries is 2 x 3 (the index's blocks: 2x3,1x2); make the query with the same pipeline as the index."
    # a stream that ends inside a query
    printf '1 2 3\n3 1 0\n' | txt2mat > half.npy
    run idxquery b.idx half.npy
    expect_error 1 "idxquery: half.npy: The query input ends after array 1, inside a query: the index's entries are 2 blocks (2x3,1x2), so every query is 2 arrays."
    # a zero row
    mk zero '1 2 3\n3 1 0' '0 0'
    run idxquery b.idx zero.vec
    expect_error 1 "idxquery: zero.vec: Query array 2, row 1, is a zero vector; a summary row needs a direction."
    run idxquery b.idx < /dev/null
    expect_error 1 "idxquery: (standard input): The query input is empty; 2 .npy arrays per query (the blocks 2x3,1x2) were expected."
    # only zcos compares blocks
    run idxquery --sim first b.idx walk1.vec
    expect_error 1 "idxquery: b.idx: The index's entries are blocks of summary rows, which only zcos compares, not first."
}

@test "blocks: idxbuild refuses files that do not hold the blocks" {
    printf '1 2 3\n3 1 0\n' | txt2mat > one.vec
    run idxbuild -b 2,1 -o x.idx one.vec
    expect_error 1 "idxbuild: one.vec: The file holds fewer arrays; with --blocks every vector file holds 2, one per block."
    cat walk1.vec one.vec > three.vec
    run idxbuild -b 2,1 -o x.idx three.vec
    expect_error 1 "idxbuild: three.vec: The file holds more than these arrays; with --blocks every vector file holds 2, one per block."
    mk wide '1 2 3\n3 1 0' '1 0.5 2'
    run idxbuild -b 2,1 -o x.idx walk1.vec wide.vec
    expect_error 1 "idxbuild: wide.vec: Block 2 is 1 x 3, but the entries' blocks are 2x3,1x2; an index holds one layout: its vectors must come from the same pipeline."
    printf '1 0 0\n0 1 0\n' | txt2mat > ortho.npy
    printf '1 0\n' | txt2mat > b2.npy
    cat ortho.npy b2.npy > axes.vec
    run idxbuild -b 2,1 -o x.idx axes.vec
    expect_error 1 "idxbuild: axes.vec: Block 1: The 2 rows are orthogonal: they are principal axes (pcavec), not summary rows; build with --kind axes and -s first, kwas or eros."
    mk zero '1 2 3\n3 1 0' '0 0'
    run idxbuild -b 2,1 -o x.idx zero.vec
    expect_error 1 "idxbuild: zero.vec: Entry zero's row 3 is a zero vector; it has no direction."
    [ ! -e x.idx ]
}

@test "blocks: merging keeps one layout" {
    idxbuild -b 2,1 -o a.idx walk1.vec walk2.vec
    idxbuild -b 2,1 -o b.idx run1.vec
    idxbuild -o ab.idx a.idx b.idx
    idxbuild -b 2,1 -o ab2.idx a.idx run1.vec
    cmp ab.idx ab2.idx
    idxbuild -b 1,1 -o c.idx run2.vec
    run idxbuild -o x.idx a.idx c.idx
    expect_error 1 "idxbuild: c.idx: The index's entries are laid out as 2x3:1,1x2:1, but this build's as 2x3:2,1x2:1; an index holds one layout: its vectors must come from the same pipeline."
    printf '1 2 3\n3 1 0\n' | txt2mat > one.vec
    run idxbuild -o x.idx a.idx one.vec
    expect_error 1 "idxbuild: one.vec: Entry one has 2 x 3 axes (k x n), but entry walk1 from a.idx has 1 x 8; an index holds one size: its vectors must come from the same pipeline and skeleton."
    run idxeval --queries c.idx a.idx
    expect_error 1 "idxeval: a.idx: The query index's entries are laid out as 2x3:1,1x2:1, the index's as 2x3:2,1x2:1; the queries and the index must come from the same pipeline."
}

@test "blocks: usage errors of --blocks" {
    for w in 0 -1 a 1,,2 '1,' nan inf; do
        run idxbuild -b "$w" -o x.idx walk1.vec
        expect_status 2 "idxbuild: The block weights '$w' are not a comma-separated list of positive numbers."
    done
    run idxbuild -b 1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1 -o x.idx walk1.vec
    expect_status 2 "idxbuild: The block weights '1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1' name more than 16 blocks."
    run idxbuild -b 2,1 -s first -o x.idx walk1.vec
    expect_status 2 "idxbuild: --blocks takes summary rows compared by zcos: not another similarity."
    run idxbuild -b 2,1 -W --kind axes -o x.idx walk1.vec
    expect_status 2 "idxbuild: --blocks takes summary rows compared by zcos: not --kind axes."
    run idxbuild -b 2,1 --info x.idx
    expect_status 2 "idxbuild: --info takes one INDEX and no other option."
    [ ! -e x.idx ]
}

@test "blocks: a 2.1 index is checked on open: extension CRC, records, layout against the header" {
    need_python
    idxbuild -b 2,1 -o b.idx -f list.tsv
    # patch FILE OFFSET FMT VALUE [fixcrc]: write VALUE (struct FMT) at OFFSET
    # of the extension area, recomputing its CRC when asked.
    cat > patch.py <<'EOF'
import sys, extpatch as x
path, what, fmt, val, fix = sys.argv[1:6]
b = x.load(path)
if what == 'header':
    x.put(b, int(val.split(':')[0]), fmt, val.split(':')[1])
    x.seal(b, area_crc=False)
else:
    x.put(b, x.area(b) + int(what), fmt, val)
    x.seal(b, area_crc=fix == '1')
x.save(path, b)
EOF
    # patched ARGS MESSAGE: t.idx, b.idx patched so, is an error of that one
    # line; patched_prefix: an error whose message starts so.
    patched() { cp b.idx t.idx; py_ext patch.py t.idx "${@:1:4}"; run idxbuild --info t.idx; expect_error 1 "idxbuild: t.idx: $5"; }
    patched_prefix() { cp b.idx t.idx; py_ext patch.py t.idx "${@:1:4}"; run idxbuild --info t.idx; expect_status 1 "idxbuild: t.idx: $5"; }
    patched_prefix 12 '<I' 7 0 "The extension records are corrupt: their CRC-32 is "
    patched 8 '<I' 9 1 "Extension record 1 has tag 9, unknown to this version (a later mocapidx may have written the index)."
    patched 24 '<I' 3 1 "The layout record is invalid: 3 blocks in 40 bytes (2 to 16 blocks of 16 bytes after 8)."
    patched 52 '<I' 3 1 "The layout record (2x3,1x3, 9 values) does not fit the header (k = 1, n = 8, kind 2); a layout's entries are 1 x n summary rows without shares."
    patched 56 '<d' -1 1 "The layout record is invalid: Block 2 has weight -1; a weight is a positive number."
    # a 2.0 header that claims the extensions
    patched header '<H' 10:0 0 "The header of a version 2.0 index has the extensions flag, which version 2.1 introduced."
    # the extension area cut short
    head -c -8 b.idx > t.idx
    run idxbuild --info t.idx
    expect_error 1 "idxbuild: t.idx: The index is truncated: its extension records end at byte "
    # an unknown flag: what a 2.0 reader says of a 2.1 index, and this one of a later one
    patched header '<I' 36:10 0 "The header has unknown flags 0x8; a later mocapidx may have written it (this program reads format 2.2)."
}

@test "blocks: scripts/pipeline -b adds the root's, the arms' and the limb ends' blocks, indexed with -b -I's options" {
    EX="$MOCAPIDX_SRCDIR/examples"
    [ "$("$SCRIPTS/pipeline" -b -I)" = "-b 1,0.5,0.5,0.5" ]
    [ "$("$SCRIPTS/pipeline" -I)" = "-s zcos" ]
    for m in 02_01 05_03 07_01 09_01; do
        "$SCRIPTS/pipeline" -B "$MOCAPIDX_BUILDDIR" -b "$EX/motions/$m.bvh.gz" > "$m.vec"
    done
    # four arrays: the 3 x 180 rotation rows, the 2 x 5 anchored root rows, the 1 x 20 limb row, the 1 x 12 limb ends
    [ "$(mat2txt 02_01.vec | awk 'NF { n++; w = NF; next } n { printf "%dx%d ", n, w; n = 0 } END { printf "%dx%d", n, w }')" = "3x180 2x5 1x20 1x12" ]
    # the first block is the pipeline without -b, byte for byte
    "$SCRIPTS/pipeline" -B "$MOCAPIDX_BUILDDIR" "$EX/motions/02_01.bvh.gz" > plain.vec
    cmp -n "$(stat -c %s plain.vec)" plain.vec 02_01.vec
    # shellcheck disable=SC2046
    idxbuild $("$SCRIPTS/pipeline" -b -I) -o b.idx 02_01.vec 05_03.vec 07_01.vec 09_01.vec
    [ "$(idxquery -k 1 b.idx 05_03.vec | cut -f3)" = "05_03" ]
    # a query without the blocks is refused with the reason
    run idxquery b.idx plain.vec
    expect_error 1 "idxquery: plain.vec: The query input ends after array 1, inside a query: the index's entries are 4 blocks (3x180,2x5,1x20,1x12), so every query is 4 arrays."
    # a failing stage fails the script and writes nothing
    printf 'not a bvh\n' > bad.bvh
    run sh -c "'$SCRIPTS/pipeline' -B '$MOCAPIDX_BUILDDIR' -b bad.bvh > out.vec"
    [ "$status" -ne 0 ]
    [ ! -s out.vec ]
}

@test "blocks: scripts/pipeline-any -b adds the same blocks after the histogram" {
    EX="$MOCAPIDX_SRCDIR/examples"
    [ "$("$SCRIPTS/pipeline-any" -b -I)" = "-b 1,0.5,0.5,0.5" ]
    "$SCRIPTS/pipeline-any" -B "$MOCAPIDX_BUILDDIR" -b "$EX/motions/02_01.bvh.gz" > a.vec
    [ "$(mat2txt a.vec | awk 'NF { n++; w = NF; next } n { printf "%dx%d ", n, w; n = 0 } END { printf "%dx%d", n, w }')" = "1x1536 2x5 1x20 1x12" ]
    # its blocks after the first are scripts/pipeline -b's
    "$SCRIPTS/pipeline" -B "$MOCAPIDX_BUILDDIR" -b "$EX/motions/02_01.bvh.gz" > b.vec
    "$SCRIPTS/pipeline-any" -B "$MOCAPIDX_BUILDDIR" "$EX/motions/02_01.bvh.gz" > plain.vec
    "$SCRIPTS/pipeline" -B "$MOCAPIDX_BUILDDIR" "$EX/motions/02_01.bvh.gz" > rows.vec
    cmp <(tail -c +"$(($(stat -c %s plain.vec) + 1))" a.vec) <(tail -c +"$(($(stat -c %s rows.vec) + 1))" b.vec)
    run sh -c "'$SCRIPTS/pipeline-any' -b -x 2>&1"
    [ "$status" -eq 2 ]
}

@test "blocks: -R leaves the root's block out of -b, in scripts/pipeline, pipeline-any and windows" {
    EX="$MOCAPIDX_SRCDIR/examples" f="$MOCAPIDX_SRCDIR/examples/motions/05_08.bvh.gz"   # 722 frames: 4 windows
    # blocks FILE: the shapes of FILE's arrays
    blocks() { mat2txt "$1" | awk 'NF { n++; w = NF; next } n { printf "%dx%d ", n, w; n = 0 } END { printf "%dx%d", n, w }'; }
    # array FILE I: the I-th array of FILE as text
    array() { mat2txt "$1" | awk -v i="$2" 'NF == 0 { n++; next } n == i - 1 { print }'; }
    for s in pipeline pipeline-any windows; do
        x=; [ $s = windows ] && x=" --windows"
        [ "$("$SCRIPTS/$s" -b -R -I)" = "-b 1,0.5,0.5$x" ]
        [ "$("$SCRIPTS/$s" -R -b -I)" = "-b 1,0.5,0.5$x" ]
        run "$SCRIPTS/$s" -R -I
        expect_status 2 "$s: -R leaves out the root's block of -b; give -b too."
        run "$SCRIPTS/$s" -R "$f"
        expect_status 2 "$s: -R leaves out the root's block of -b; give -b too."
        "$SCRIPTS/$s" -B "$MOCAPIDX_BUILDDIR" -b "$f" > b.vec
        "$SCRIPTS/$s" -B "$MOCAPIDX_BUILDDIR" -b -R "$f" > r.vec
        # the -b arrays but the root's (the second, or with windows the
        # second block of windows), the same values
        nb=$(blocks b.vec | wc -w) nr=$(blocks r.vec | wc -w)
        [ $s = windows ] && [ $(( (nb - 1) / 4 * 3 + 1 )) -eq "$nr" ]
        [ $s = windows ] || [ "$nb" -eq 4 -a "$nr" -eq 3 ]
        w=$(( (nb - 1) / 4 )); [ $s = windows ] || w=1
        j=1
        for i in $(seq 1 "$nb"); do
            [ "$i" -gt "$w" ] && [ "$i" -le $((2 * w)) ] && continue
            [ "$(array b.vec "$i")" = "$(array r.vec "$j")" ] || { echo "$s: array $i"; return 1; }
            j=$((j + 1))
        done
        [ "$j" -eq $((nr + 1)) ]
        # shellcheck disable=SC2046
        idxbuild $("$SCRIPTS/$s" -b -R -I) -o r.idx r.vec
        [ "$(idxbuild --info r.idx | sed -n 's/^blocks\t//p' | sed 's/^[^,]*,//')" = "1x20:0.5,1x12:0.5" ]
    done
}
