#!/usr/bin/env bats
# idxsplit.bats - sharded search: idxsplit's shards (contiguous, each recording the whole
# index's statistics), idxquery --merge-key, and scripts/shards merging
# the shards' answers, through GNU parallel, into the whole index's own,
# byte for byte, ties included.
load common

EX="$MOCAPIDX_SRCDIR/examples"
SHARDS="$SCRIPTS/shards"

setup_file() {
    local t=$BATS_FILE_TMPDIR m
    mkdir -p "$t/p"
    pipeline_examples "$t"
    idxbuild -s zcos -o "$t/z.idx" -l walk "$t"/z/0[2678]_*.vec -l other "$t"/z/0[59]_*.vec
    # principal axes with their shares: eros's weights come from them
    for m in 02_01 02_03 05_03 05_08 07_01 08_01 09_01 09_02 09_03 05_10; do
        bvh2ang "$EX"/*/"$m.bvh.gz" | pcavec -k 3 -s > "$t/p/$m.vec"
    done
    idxbuild -s eros -o "$t/e.idx" "$t"/p/0[25-9]_0[1-8].vec
}

setup() {
    T=$BATS_TEST_TMPDIR
    F=$BATS_FILE_TMPDIR
    cd "$T"
}

@test "idxsplit --help and --version; usage errors exit 2" {
    run idxsplit --help
    expect_status 0 "Usage: idxsplit -n N -o PREFIX [-z] INDEX"
    run idxsplit --version
    expect_status 0 "idxsplit (mocapidx)"
    run idxsplit -o s "$F/z.idx"
    expect_status 2 "No shard count given; say how many shards with -n N."
    run idxsplit -n 2 "$F/z.idx"
    expect_status 2 "No output prefix given; the shards are files PREFIX.K.idx (-o PREFIX)."
    run idxsplit -n 2 -o - "$F/z.idx"
    expect_status 2 "No output prefix given"
    run idxsplit -n 2 -o s
    expect_status 2 "No INDEX given; name the index to split (or '-')."
    run idxsplit -n 2 -o s "$F/z.idx" "$F/e.idx"
    expect_status 2 "One INDEX only, not also '$F/e.idx'."
    run idxsplit -n 1 -o s "$F/z.idx"
    expect_status 2 "-n"
    run idxsplit -n 4097 -o s "$F/z.idx"
    expect_status 2 "-n"
    [ -z "$(ls)" ]
}

@test "idxsplit: contiguous shards, as even as they divide, that merge back into the index byte for byte" {
    idxsplit -n 4 -o s "$F/z.idx"
    [ "$(ls)" = "$(printf 's.1.idx\ns.2.idx\ns.3.idx\ns.4.idx')" ]
    run idxbuild --info s.1.idx
    [[ "$output" == *$'\nshard\t1 of 4: entries 1 to 4 of 18'* ]]
    [ "$(idxbuild --info s.2.idx | grep '^shard')" = $'shard\t2 of 4: entries 5 to 9 of 18' ]
    [ "$(idxbuild --info s.4.idx | grep '^shard')" = $'shard\t4 of 4: entries 14 to 18 of 18' ]
    idxbuild --list "$F/z.idx" > whole.tsv
    cat <(idxbuild --list s.1.idx) <(idxbuild --list s.2.idx) <(idxbuild --list s.3.idx) \
        <(idxbuild --list s.4.idx) | diff - whole.tsv
    idxbuild -o back.idx s.1.idx s.2.idx s.3.idx s.4.idx
    cmp back.idx "$F/z.idx"
    # gzip; and from standard input
    idxsplit -z -n 2 -o g - < "$F/z.idx"
    [ "$(gzip -dc g.1.idx | head -c 8)" = MOCAPIDX ]
    idxbuild --info g.2.idx | grep -q $'^compressed\tyes$'
}

@test "idxsplit: a shard ranks its entries as the whole index does; without the record it would not" {
    idxsplit -n 3 -o s "$F/z.idx"
    q="$F/q/05_10.vec"
    idxquery -k 18 "$F/z.idx" "$q" > whole.tsv
    names=$(idxbuild --list s.2.idx | cut -f1)
    idxquery -k 18 s.2.idx "$q" | cut -f3- > shard.tsv
    grep -F -f <(printf '%s\n' $names | sed 's/^/\t/; s/$/\t/') whole.tsv | cut -f3- | diff - shard.tsv
    # the same entries as an index of their own: their own statistics
    idxbuild -o alone.idx s.2.idx
    ! idxbuild --info alone.idx | grep -q '^shard'
    run cmp <(idxquery -k 18 alone.idx "$q" | cut -f3-) shard.tsv
    [ "$status" -ne 0 ]
    # eros: the whole index's weights
    idxsplit -n 3 -o e "$F/e.idx"
    idxquery -k 18 "$F/e.idx" "$F/p/05_10.vec" > whole.tsv
    idxquery -k 18 e.3.idx "$F/p/05_10.vec" | cut -f3- > shard.tsv
    names=$(idxbuild --list e.3.idx | cut -f1)
    grep -F -f <(printf '%s\n' $names | sed 's/^/\t/; s/$/\t/') whole.tsv | cut -f3- | diff - shard.tsv
    idxbuild -o alone.idx e.3.idx
    run cmp <(idxquery -k 18 alone.idx "$F/p/05_10.vec" | cut -f3-) shard.tsv
    [ "$status" -ne 0 ]
}

@test "idxsplit refuses what it cannot split" {
    run idxsplit -n 19 -o s "$F/z.idx"
    expect_error 1 "idxsplit: $F/z.idx: The index has 18 entries, so it splits into 2 to 18 shards, not 19."
    idxsplit -n 2 -o s "$F/z.idx"
    run idxsplit -n 2 -o t s.1.idx
    expect_error 1 "idxsplit: s.1.idx: The index is shard 1 of 2 already; split the whole index."
    idxbuild -s zcos --learn -o l.idx -l walk "$F"/z/0[2678]_*.vec -l run "$F"/z/09_*.vec -l dance "$F"/z/05_*.vec
    run idxsplit -n 2 -o l l.idx
    expect_error 1 "idxsplit: l.idx: The index records a learned similarity, which a shard cannot hold yet; split an index built without --learn."
    [ ! -e l.1.idx ] && [ ! -e t.1.idx ]
    run idxsplit -n 2 -o x no-such.idx
    expect_error 1 "idxsplit: no-such.idx: "
    # a write that fails removes the shards already written
    mkdir ro
    idxsplit -n 2 -o ro/s "$F/z.idx"
    rm ro/s.1.idx ro/s.2.idx
    mkdir ro/s.2.idx
    run idxsplit -n 2 -o ro/s "$F/z.idx"
    expect_error 1 "idxsplit: ro/s.2.idx: "
    [ ! -e ro/s.1.idx ]
}

@test "idxsplit: a corrupt shard record is refused on open, naming what is wrong" {
    need_python
    idxsplit -n 2 -o s "$F/z.idx"
    # Patch one field of the shard record and make the area's CRC right
    # again, so that the reader's own check of the field answers.
    cat > patch.py <<'EOF'
import struct, sys, zlib
data = bytearray(open(sys.argv[1], "rb").read())
off, size = struct.unpack_from("<QQ", data, 40 + 3 * 24)
ext = (off + size + 7) // 8 * 8
at = ext + 8
while struct.unpack_from("<I", data, at)[0] != 4:
    at += 16 + (struct.unpack_from("<Q", data, at + 8)[0] + 7) // 8 * 8
field, fmt, value = sys.argv[3], {"shard": ("<I", 0), "values": ("<I", 24), "stat": ("<d", 32)}[sys.argv[3]], sys.argv[4]
struct.pack_into(fmt[0], data, at + 16 + fmt[1], float(value) if fmt[0] == "<d" else int(value))
struct.pack_into("<I", data, ext, zlib.crc32(bytes(data[ext + 4:])) & 0xffffffff)
open(sys.argv[2], "wb").write(data)
EOF
    "$PY" patch.py s.1.idx bad.idx shard 0
    run idxquery bad.idx "$F/q/05_10.vec"
    expect_error 1 "idxquery: bad.idx: The shard record is invalid: shard 0 of 2, entries 1 to 9 of 18."
    "$PY" patch.py s.1.idx bad.idx shard 3
    run idxbuild --info bad.idx
    expect_error 1 "The shard record is invalid: shard 3 of 2"
    "$PY" patch.py s.1.idx bad.idx values 7
    run idxbuild --info bad.idx
    expect_error 1 "idxbuild: bad.idx: The shard record holds statistics of 7 values and 3 weights in "
    "$PY" patch.py s.1.idx bad.idx stat nan
    run idxbuild --info bad.idx
    expect_error 1 "idxbuild: bad.idx: The shard record holds nan."
}

@test "idxsplit: the shards' idxexport rows, in shard order, are the whole index's" {
    need_numpy
    idxsplit -n 3 -o s "$F/z.idx"
    for k in 1 2 3; do idxexport -o "r$k.npy" "s.$k.idx"; done
    idxexport -o whole.npy "$F/z.idx"
    run "$PYTHON" -c '
import numpy as np
parts = np.concatenate([np.load("r%d.npy" % k) for k in (1, 2, 3)])
print(parts.shape, np.array_equal(parts, np.load("whole.npy")))'
    expect_status 0 "(18, 540) True"
}

@test "idxquery --merge-key: query number, exact similarity and the entry's number in the whole index" {
    idxsplit -n 2 -o s "$F/z.idx"
    idxquery -k 2 --merge-key s.2.idx "$F/q/05_10.vec" "$F/q/09_06.vec" > keyed.tsv
    idxquery -k 2 s.2.idx "$F/q/05_10.vec" "$F/q/09_06.vec" > plain.tsv
    sed 1d keyed.tsv | cut -f4- | diff - plain.tsv
    [ "$(head -1 keyed.tsv)" = $'#shard\t2\t2\t18' ]
    sed -i 1d keyed.tsv
    [ "$(cut -f1 keyed.tsv | tr '\n' ' ')" = "1 1 2 2 " ]
    [ "$(idxquery -k 1 --merge-key "$F/z.idx" "$F/q/05_10.vec" | head -1)" = $'#shard\t0\t0\t18' ]
    # entry numbers from 0 in the whole index: shard 2 starts at entry 9
    while IFS=$'\t' read -r qn sim entry q rank name rest; do
        [ "$(idxbuild --list "$F/z.idx" | sed -n "$((entry + 1))p" | cut -f1)" = "$name" ]
        [ "$entry" -ge 9 ]
        awk -v s="$sim" -v c="${rest#*$'\t'}" 'BEGIN { c += 0; exit !(s - c < 5e-7 && c - s < 5e-7) }'
    done < keyed.tsv
    [[ "$(idxquery --help)" == *"--merge-key"* ]]
}

@test "shards: 4 shards answer as the whole index, byte for byte (zcos: -k, -e, -a, -H; eros --sim)" {
    idxsplit -n 4 -o s "$F/z.idx"
    local q=("$F"/q/05_10.vec "$F"/q/08_03.vec "$F"/q/09_06.vec "$F"/z/02_01.vec)
    idxquery -k 5 "$F/z.idx" "${q[@]}" > one.tsv
    "$SHARDS" -k 5 s "${q[@]}" > four.tsv
    cmp one.tsv four.tsv
    [ "$(wc -l < one.tsv)" -eq 20 ]
    cmp <(idxquery -H -e 0.5 "$F/z.idx" "${q[@]}") <("$SHARDS" -H -e 0.5 s "${q[@]}")
    cmp <(idxquery -a 60 -k 7 "$F/z.idx" "${q[@]}") <("$SHARDS" -a 60 -k 7 s "${q[@]}")
    # idxquery's default threshold, and every entry (-k beyond the count)
    cmp <(idxquery "$F/z.idx" "${q[@]}") <("$SHARDS" s "${q[@]}")
    cmp <(idxquery -k 100 "$F/z.idx" "${q[@]}") <("$SHARDS" -k 100 s "${q[@]}")
    idxsplit -n 4 -o e "$F/e.idx"
    cmp <(idxquery -k 4 "$F/e.idx" "$F/p/05_10.vec") <("$SHARDS" -k 4 e "$F/p/05_10.vec")
    cmp <(idxquery -k 4 --sim kwas "$F/e.idx" "$F/p/05_10.vec") \
        <("$SHARDS" -k 4 -s kwas e "$F/p/05_10.vec")
    cmp <(idxquery -k 4 --sim first "$F/e.idx" "$F/p/05_10.vec") \
        <("$SHARDS" -k 4 -s first e "$F/p/05_10.vec")
}

@test "shards: ties across shards come in the whole index's entry order" {
    local i
    # eight copies of two motions, alternating: every similarity ties with
    # three others, one in each shard of two entries
    for i in 1 2 3 4; do
        cp "$F/z/02_01.vec" "a$i.vec"
        cp "$F/z/09_01.vec" "b$i.vec"
    done
    idxbuild -s zcos -o t.idx a1.vec b1.vec a2.vec b2.vec a3.vec b3.vec a4.vec b4.vec
    idxsplit -n 4 -o t t.idx
    idxquery -k 6 t.idx "$F/z/02_03.vec" > one.tsv
    [ "$(cut -f3 one.tsv | tr '\n' ' ')" = "a1 a2 a3 a4 b1 b2 " ] ||
        [ "$(cut -f3 one.tsv | tr '\n' ' ')" = "b1 b2 b3 b4 a1 a2 " ]
    "$SHARDS" -k 6 t "$F/z/02_03.vec" | cmp - one.tsv
    "$SHARDS" -k 3 t "$F/z/02_03.vec" | cmp - <(idxquery -k 3 t.idx "$F/z/02_03.vec")
}

@test "shards: -S ':' runs the jobs through ssh login ':' (this machine); -o writes a file; -B" {
    idxsplit -n 4 -o s "$F/z.idx"
    idxquery -k 3 "$F/z.idx" "$F/q/05_10.vec" > one.tsv
    "$SHARDS" -S : -k 3 s "$F/q/05_10.vec" | cmp - one.tsv
    "$SHARDS" -k 3 -o out.tsv s "$F/q/05_10.vec"
    cmp out.tsv one.tsv
    "$SHARDS" -B "$MOCAPIDX_BUILDDIR" -k 3 s "$F/q/05_10.vec" | cmp - one.tsv
    run "$SHARDS" -h
    expect_status 0 "shards - query the shards of an index"
}

@test "shards: what it refuses, with nothing printed" {
    idxsplit -n 4 -o s "$F/z.idx"
    idxsplit -n 2 -o t "$F/z.idx"
    run "$SHARDS" -k 3 nosuch "$F/q/05_10.vec"
    expect_error 1 "mocapidx-shards: nosuch.1.idx: No such shard (idxsplit -o nosuch writes nosuch.1.idx ...)."
    rm s.3.idx
    run "$SHARDS" -k 3 s "$F/q/05_10.vec"
    expect_error 1 "mocapidx-shards: s.3.idx: No such shard; s.1.idx is shard 1 of 4."
    cp t.2.idx s.3.idx
    run "$SHARDS" -k 3 s "$F/q/05_10.vec"
    expect_error 1 "mocapidx-shards: s.3.idx: The index is shard 2 of 2 of 18 entries, not shard 3 of 4 of 18 entries, as s.1.idx says."
    cp "$F/z.idx" s.3.idx
    run "$SHARDS" -k 3 s "$F/q/05_10.vec"
    expect_error 1 "mocapidx-shards: s.3.idx: The index is not a shard (idxsplit writes shards)."
    # a shard left over from a split in more shards
    idxsplit -n 4 -o s "$F/z.idx"
    idxsplit -n 5 -o u "$F/z.idx"
    mv u.5.idx s.5.idx
    run "$SHARDS" -k 3 s "$F/q/05_10.vec"
    expect_error 1 "mocapidx-shards: s.5.idx: The index is shard 5 of 5 of 18 entries, not shard 5 of 4 of 18 entries, as s.1.idx says."
    rm s.5.idx
    cp "$F/z.idx" w.1.idx
    run "$SHARDS" -k 3 w "$F/q/05_10.vec"
    expect_error 1 "mocapidx-shards: w.1.idx: The index is not a shard (idxsplit writes shards)."
    # a query a shard refuses: its message, then the script's, and no answers
    run --separate-stderr "$SHARDS" -k 3 t "$F/p/05_10.vec"
    [ "$status" -eq 1 ] && [ -z "$output" ]
    [[ "$stderr" == *"idxquery: $F/p/05_10.vec: Query array 1 is "* ]]
    [[ "$stderr" == *"mocapidx-shards: a shard's query failed (its message is above)."* ]]
    run "$SHARDS" -k 3 t
    expect_status 2 "give PREFIX and at least one QUERY file."
    run "$SHARDS" -k 3 t - < "$F/q/05_10.vec"
    expect_status 2 "the queries must be files: standard input cannot reach other hosts."
    run "$SHARDS" -k x t "$F/q/05_10.vec"
    expect_status 2 "-k takes a whole number, not 'x'."
    run "$SHARDS" -x t "$F/q/05_10.vec"
    expect_status 2 "Try 'mocapidx-shards --help' for more information."
}
