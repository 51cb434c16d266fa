#!/usr/bin/env bats
# float32.bats - indexes whose entries are stored as floats (idxbuild
# --float32, format 2.2): the same rankings as doubles on the bundled
# motions, older indexes still read, the flag refused where it does not
# belong, and every tool that reads or writes indexes (merge, split,
# export, eval) keeping or reading the storage; and zcos's statistics
# stored at build time giving the answers computed at query time.
load common

setup_file() {
    local t=$BATS_FILE_TMPDIR
    pipeline_examples "$t"
    idxbuild -s zcos -o "$t/z64.idx" -l walk "$t"/z/0[2678]_*.vec -l other "$t"/z/0[59]_*.vec
    idxbuild -s zcos --float32 -o "$t/z32.idx" -l walk "$t"/z/0[2678]_*.vec \
        -l other "$t"/z/0[59]_*.vec
}

setup() {
    T=$BATS_TEST_TMPDIR
    F=$BATS_FILE_TMPDIR
    cd "$T"
}

# The entries of each query's top 10: query, rank, entry (no similarity).
top10() {
    idxquery -k 10 "$@" | cut -f1-3
}

@test "float32: --info says the storage; the file is about half the size" {
    run idxbuild --info "$F/z32.idx"
    expect_status 0 $'storage\tfloat32'
    run idxbuild --info "$F/z64.idx"
    expect_status 0 $'storage\tfloat64'
    local s32 s64
    s32=$(stat -c %s "$F/z32.idx")
    s64=$(stat -c %s "$F/z64.idx")
    [ "$s32" -lt $((s64 * 6 / 10)) ]
    # the header: version 2.2, flag bit 2
    [ "$(od -A n -t u2 -j 8 -N 4 "$F/z32.idx" | tr -s ' ')" = " 2 2" ]
    [ $(( $(od -A n -t u4 -j 36 -N 4 "$F/z32.idx") & 4 )) -eq 4 ]
    [ $(( $(od -A n -t u4 -j 36 -N 4 "$F/z64.idx") & 4 )) -eq 0 ]
    run idxbuild --help
    [[ "$output" == *"--float32"* ]]
    run idxbuild --info --float32 "$F/z32.idx"
    expect_status 2 "idxbuild: --info takes one INDEX and no other option."
}

@test "float32: the same top 10 as float64 for every bundled query and every entry" {
    [ "$(top10 "$F/z32.idx" "$F"/q/*.vec)" = "$(top10 "$F/z64.idx" "$F"/q/*.vec)" ]
    [ "$(top10 "$F/z32.idx" "$F"/z/*.vec)" = "$(top10 "$F/z64.idx" "$F"/z/*.vec)" ]
    [ "$(top10 --sim first "$F/z32.idx" "$F"/q/*.vec)" = \
      "$(top10 --sim first "$F/z64.idx" "$F"/q/*.vec)" ]
    # the similarities differ by float rounding alone
    idxquery -k 10 "$F/z32.idx" "$F"/q/*.vec | cut -f5 > s32
    idxquery -k 10 "$F/z64.idx" "$F"/q/*.vec | cut -f5 > s64
    paste s32 s64 | awk '{ d = $1 - $2; if (d < 0) d = -d; if (d > 1e-5) exit 1 }'
    # gzip-compressed and on standard input, the same answers
    idxbuild -s zcos --float32 -z -o z32.idx.gz "$F"/z/*.vec
    idxbuild -s zcos --float32 -o plain.idx "$F"/z/*.vec
    [ "$(idxquery -k 10 z32.idx.gz "$F"/q/*.vec)" = "$(idxquery -k 10 plain.idx "$F"/q/*.vec)" ]
    [ "$(idxquery -k 10 - "$F"/q/05_10.vec < plain.idx)" = \
      "$(idxquery -k 10 plain.idx "$F"/q/05_10.vec)" ]
}

@test "float32: an index written before float32 and the stats record still opens and ranks" {
    local old="$MOCAPIDX_SRCDIR/tests/data/index/three.idx"
    run idxbuild --info "$old"
    expect_status 0 $'storage\tfloat64'
    [ "$(od -A n -t u2 -j 8 -N 4 "$old" | tr -s ' ')" = " 1 0" ]     # format 1.0
    idxbuild --list "$old" > list
    [ "$(wc -l < list)" -eq 3 ]
    # merged into a float32 index: its entries rounded, the storage float32
    idxbuild --float32 -o f.idx "$old"
    run idxbuild --info f.idx
    expect_status 0 $'storage\tfloat32'
    idxbuild --list f.idx | diff - list
}

@test "float32: zcos's stored statistics give the answers computed at query time, byte for byte" {
    need_python
    # the stats record (tag 5) removed: queries compute the statistics again
    cat > strip.py <<'PY'
import sys, extpatch as x
x.save(sys.argv[2], x.strip(x.load(sys.argv[1]), 5))
PY
    for s in 64 32; do
        py_ext strip.py "$F/z$s.idx" bare$s.idx
        [ "$(stat -c %s bare$s.idx)" -lt "$(stat -c %s "$F/z$s.idx")" ]
        idxquery -k 18 "$F/z$s.idx" "$F"/q/*.vec > with
        idxquery -k 18 bare$s.idx "$F"/q/*.vec > without
        cmp with without
    done
    # another similarity recorded: no stats record, zcos still computed
    # (the floats alone on the query side: the statistics widened for it)
    idxbuild --float32 -s first --kind summary -o first.idx -l walk "$F"/z/0[2678]_*.vec \
        -l other "$F"/z/0[59]_*.vec
    idxquery -k 18 --sim zcos first.idx "$F"/q/*.vec | cut -f1-6 > first
    idxquery -k 18 "$F/z32.idx" "$F"/q/*.vec | cut -f1-6 | cmp - first
}

@test "float32: a reader refuses flags it does not know, and the flag in a 2.1 header" {
    cp "$F/z32.idx" t.idx
    # a flag bit a later version may define: named, and the index refused
    "$UNIT/test_index" set t.idx flags 12
    run idxquery t.idx "$F/q/05_10.vec"
    expect_error 1 "idxquery: t.idx: The header has unknown flags 0x8; a later mocapidx may have written it (this program reads format 2.2)."
    # the float32 flag is 2.2's: a 2.1 header with it is corrupt
    cp "$F/z32.idx" t.idx
    "$UNIT/test_index" set t.idx minor 1
    run idxbuild --info t.idx
    expect_error 1 "idxbuild: t.idx: The header of a version 2.1 index has the float32 flag, which version 2.2 introduced."
}

@test "float32: a vectors section of the wrong size for floats or doubles is refused" {
    cp "$F/z32.idx" t.idx
    # the flag cleared: the floats are too few for doubles
    "$UNIT/test_index" set t.idx flags 2
    run idxbuild --info t.idx
    expect_error 1 "idxbuild: t.idx: The header says the index holds 18 entries (k = 3, n = 180), so the vectors section should be 77760 bytes, but it is 38880."
    # the flag set on a float64 index: twice what floats take
    cp "$F/z64.idx" t.idx
    "$UNIT/test_index" set t.idx minor 2
    "$UNIT/test_index" set t.idx flags 6
    run idxbuild --info t.idx
    expect_error 1 "idxbuild: t.idx: The header says the index holds 18 entries (k = 3, n = 180), so the vectors section should be 38880 bytes (floats), but it is 77760."
    # a float flipped: the CRC catches it; resealed, the unit length does
    cp "$F/z32.idx" t.idx
    "$UNIT/test_index" flip t.idx vectors
    run idxbuild --info t.idx
    expect_error 1 "idxbuild: t.idx: The vectors section is corrupt"
    cp "$F/z32.idx" t.idx
    "$UNIT/test_index" poke t.idx vectors 3 0x7f
    run idxbuild --info t.idx
    [ "$status" -eq 1 ]
    [[ "$output" == *"The vectors section is invalid: entry 02_01's axis 1 has length"* ]]
}

@test "float32: merging float32 with float64 gives float32; float64 alone stays float64" {
    idxbuild -o a64.idx -s zcos "$F"/z/0[25]_*.vec
    idxbuild --float32 -o b32.idx -s zcos "$F"/z/0[6-9]_*.vec
    idxbuild -o m.idx a64.idx b32.idx
    run idxbuild --info m.idx
    expect_status 0 $'storage\tfloat32'
    idxbuild -o m2.idx b32.idx a64.idx
    [ "$(idxbuild --info m2.idx | grep storage)" = $'storage\tfloat32' ]
    # the merge equals building everything as float32 in one go
    idxbuild --float32 -o all32.idx -s zcos "$F"/z/0[25]_*.vec "$F"/z/0[6-9]_*.vec
    cmp m.idx all32.idx
    # a float32 index plus vector files (append): float32, the new entries rounded
    idxbuild -o app.idx b32.idx "$F"/z/0[25]_*.vec
    [ "$(idxbuild --info app.idx | grep storage)" = $'storage\tfloat32' ]
    idxbuild -o x64.idx a64.idx "$F"/z/0[6-9]_*.vec
    [ "$(idxbuild --info x64.idx | grep storage)" = $'storage\tfloat64' ]
    # a float32 index merged again is the same bytes
    idxbuild -o again.idx all32.idx
    cmp again.idx all32.idx
}

@test "float32: idxsplit's shards keep float32 and answer as the whole index" {
    command -v parallel >/dev/null || skip "GNU parallel not installed"
    idxsplit -n 3 -o s "$F/z32.idx"
    for k in 1 2 3; do
        [ "$(idxbuild --info s.$k.idx | grep storage)" = $'storage\tfloat32' ]
    done
    bash "$SCRIPTS/shards" -k 10 s "$F"/q/*.vec > sharded
    idxquery -k 10 "$F/z32.idx" "$F"/q/*.vec | cmp - sharded
    idxbuild -o back.idx s.1.idx s.2.idx s.3.idx
    cmp back.idx "$F/z32.idx"
}

@test "float32: idxexport and idxeval read float32 indexes" {
    idxexport -o e32.npy "$F/z32.idx"
    idxexport -o e64.npy "$F/z64.idx"
    [ "$(stat -c %s e32.npy)" = "$(stat -c %s e64.npy)" ]
    run idxeval "$F/z32.idx"
    [ "$status" -eq 0 ]
    idxeval "$F/z64.idx" | cut -f1 > m64
    echo "$output" | cut -f1 | diff - m64
}

@test "float32: a stats record that does not fit the index is refused on open" {
    need_python
    # patch OFFSET FMT VALUE: write VALUE (struct FMT) at OFFSET of the
    # extension area of t.idx (a copy of z64.idx, whose one record is the
    # stats record: its size at 16, values at 24, rows at 28, doubles from
    # 32), the area's CRC recomputed.
    cat > patch.py <<'PY'
import sys, extpatch as x
b = x.load('t.idx')
x.put(b, x.area(b) + int(sys.argv[1]), sys.argv[2], sys.argv[3])
x.seal(b)
x.save('t.idx', b)
PY
    patched() { cp "$F/z64.idx" t.idx; py_ext patch.py "$@"; run idxquery t.idx "$F/q/05_10.vec"; }
    # the one record is the stats record (tag 5); its entries' values
    read -r tag values < <(py_ext -c "import struct, sys, extpatch as x
b = x.load(sys.argv[1]); off = x.area(b)
print(*struct.unpack_from('<I', b, off + 8), *struct.unpack_from('<I', b, off + 24))" "$F/z64.idx")
    [ "$tag" = 5 ] && [ "$values" -gt 0 ]
    patched 16 '<Q' 4
    expect_error 1 "idxquery: t.idx: The stats record is invalid: 4 bytes."
    patched 24 '<I' 7
    expect_error 1 "idxquery: t.idx: The stats record holds statistics of 7 values and 3 rows in "
    patched 28 '<I' 2
    expect_error 1 "idxquery: t.idx: The stats record holds statistics of $values values and 2 rows in "
    patched 32 '<d' nan
    expect_error 1 "idxquery: t.idx: The stats record holds nan."
    patched $((32 + 8 * values)) '<d' -1
    expect_error 1 "idxquery: t.idx: The stats record holds -1."
    patched 32 '<d' 0.25      # a valid record, other numbers: opens
    expect_status 0
}
