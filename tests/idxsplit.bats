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
    # learned from the bundled labels, the entries by label, so that the
    # entries that name the labels (the first of each: dance 1, run 7,
    # walk 13) lie in shards 1, 2 and 3 of 4
    awk -F'\t' -v d="$t/z" '!/^#/ { sub(/\.bvh\.gz$/, "", $1); print d "/" $1 ".vec\t" $2 }' \
        "$EX/motions/labels.tsv" | LC_ALL=C sort -t "$(printf '\t')" -k2,2 -s > "$t/labels.tsv"
    idxbuild -s zcos --learn -o "$t/l.idx" -f "$t/labels.tsv"
    # queries unlike every label: motions with their columns scaled
    # unevenly; nearest walk, run and dance
    odd "$t/z/09_01.vec" 5 > "$t/q/w.vec"
    odd "$t/z/09_01.vec" 3 > "$t/q/r.vec"
    odd "$t/z/05_03.vec" 3 > "$t/q/d.vec"
    # windows of 1 s every 0.25 s of the bundled motions (2 to 20 a take)
    mkdir -p "$t/w" "$t/wq"
    for m in "$EX"/motions/*.bvh.gz; do
        "$SCRIPTS/windows" -B "$MOCAPIDX_BUILDDIR" -l 1s -p 0.25s "$m" > "$t/w/$(basename "$m" .bvh.gz).vec"
    done
    for m in "$EX"/queries/*.bvh.gz; do
        "$SCRIPTS/windows" -B "$MOCAPIDX_BUILDDIR" -l 1s -p 0.25s -q "$m" > "$t/wq/$(basename "$m" .bvh.gz).vec"
    done
    idxbuild $("$SCRIPTS/windows" -I) -o "$t/w.idx" "$t"/w/*.vec
}

# A vector file $1's values, column i scaled by 1 + (i $2 mod 7), less i mod $2.
odd() {
    mat2txt "$1" | awk -v k="$2" '{ for (i = 1; i <= NF; i++) $i = $i * (1 + (i * k) % 7) - (i % k); print }' | txt2mat
}

setup() {
    T=$BATS_TEST_TMPDIR
    F=$BATS_FILE_TMPDIR
    cd "$T"
}

@test "idxsplit --help and --version; usage errors exit 2" {
    run idxsplit --help
    expect_status 0 "Usage: idxsplit -n N -o PREFIX [-z] [--cut-takes] INDEX"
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
    [ ! -e t.1.idx ]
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
import sys, extpatch as x
b = x.load(sys.argv[1])
fmt, at = {"shard": ("<I", 0), "values": ("<I", 24), "stat": ("<d", 32)}[sys.argv[3]]
x.put(b, x.record(b, 4) + 16 + at, fmt, sys.argv[4])
x.seal(b)
x.save(sys.argv[2], b)
EOF
    py_ext patch.py s.1.idx bad.idx shard 0
    run idxquery bad.idx "$F/q/05_10.vec"
    expect_error 1 "idxquery: bad.idx: The shard record is invalid: shard 0 of 2, entries 1 to 9 of 18."
    py_ext patch.py s.1.idx bad.idx shard 3
    run idxbuild --info bad.idx
    expect_error 1 "The shard record is invalid: shard 3 of 2"
    py_ext patch.py s.1.idx bad.idx values 7
    run idxbuild --info bad.idx
    expect_error 1 "idxbuild: bad.idx: The shard record holds statistics of 7 values and 3 weights in "
    py_ext patch.py s.1.idx bad.idx stat nan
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

@test "shards: a refusing shard's message comes out even while an earlier shard is still running" {
    # --halt now once killed the slower shard 1 and, with --keep-order,
    # held back shard 2's message: the user saw no reason.  Shard 1 made
    # slow through a wrapper around idxquery (-B).
    idxsplit -n 2 -o t "$F/z.idx"
    mkdir slow
    printf '#!/bin/sh\ncase "$*" in *t.1.idx*) sleep 1 ;; esac\nexec "%s/idxquery" "$@"\n' "$MOCAPIDX_BUILDDIR" > slow/idxquery
    chmod +x slow/idxquery
    run --separate-stderr "$SHARDS" -B slow -k 3 t "$F/p/05_10.vec"
    [ "$status" -eq 1 ] && [ -z "$output" ]
    [[ "$stderr" == *"idxquery: $F/p/05_10.vec: Query array 1 is "* ]]
    [[ "$stderr" == *"mocapidx-shards: a shard's query failed (its message is above)."* ]]
}

@test "shards: a learned index in 4 shards answers as the whole, byte for byte, outlier warnings included" {
    idxsplit -n 4 -o l "$F/l.idx"
    # the whole index's model in every shard, with its own entries' projections
    for k in 1 2 3 4; do
        [ "$(idxbuild --info l.$k.idx | grep '^learned')" = "$(idxbuild --info "$F/l.idx" | grep '^learned')" ]
    done
    [ "$(idxbuild --info l.2.idx | grep '^shard')" = $'shard\t2 of 4: entries 5 to 9 of 18' ]
    local q=("$F"/q/w.vec "$F"/q/r.vec "$F"/q/05_10.vec "$F"/q/d.vec "$F"/q/08_03.vec "$F"/z/02_01.vec)
    idxquery -k 5 "$F/l.idx" "${q[@]}" > one.tsv 2> one.err
    "$SHARDS" -k 5 l "${q[@]}" > four.tsv 2> four.err
    cmp one.tsv four.tsv
    cmp one.err four.err
    [ "$(wc -l < one.tsv)" -eq 30 ]
    # three warnings, in query order, each naming the label its shard holds
    [ "$(sed 's/.*the nearest, \([a-z]*\), is .*/\1/' one.err | tr '\n' ' ')" = "walk run dance " ]
    [ "$(cut -d' ' -f4 one.err | tr '\n' ' ')" = "w r d " ]
    cmp <(idxquery -H -k 18 "$F/l.idx" "${q[@]}" 2>/dev/null) <("$SHARDS" -H -k 18 l "${q[@]}" 2>/dev/null)
    cmp <(idxquery "$F/l.idx" "${q[@]}" 2>&1) <("$SHARDS" l "${q[@]}" 2>&1)
    # the unlearned similarity of the same shards
    cmp <(idxquery --sim zcos -k 5 "$F/l.idx" "${q[@]}") <("$SHARDS" -s zcos -k 5 l "${q[@]}")
    # a shard alone flags the query too; the label it cannot name, it numbers
    run --separate-stderr idxquery -k 1 l.4.idx "$F/q/w.vec"
    [ "$stderr" = "idxquery: warning: Query w is unlike every label the index learned: 1 - cos to the nearest, the label of entry 13 of the whole index (in another shard), is ${stderr##*another shard), is }" ]
    [ "$(idxquery -k 1 l.3.idx "$F/q/w.vec" 2>&1 >/dev/null)" = "$(sed -n 1p one.err)" ]
    # merged back: the unlearned index, which learns the whole one again
    idxbuild -o back.idx l.1.idx l.2.idx l.3.idx l.4.idx
    ! idxbuild --info back.idx | grep -q '^learned'
    idxbuild --learn -o again.idx back.idx
    cmp again.idx "$F/l.idx"
}

@test "idxeval on a learned shard: leave-one-out refused (it refits from every label), --queries and --sim as the shard" {
    idxsplit -n 4 -o l "$F/l.idx"
    run idxeval l.2.idx
    expect_error 1 "idxeval: l.2.idx: The index is shard 2 of 4 of a learned index; idxeval leaves each entry out by refitting the learned similarity from the labels of all the others, which only the whole index holds: evaluate the whole index (or give --queries, or --sim)."
    idxbuild -s zcos -o held.idx -l run "$F"/z/09_0[12].vec -l dance "$F"/z/05_03.vec
    run idxeval --queries held.idx l.2.idx
    expect_status 0 "kind"
    [[ "$output" == *$'\nclass\trun\t2\t'* ]]
    run idxeval --sim zcos l.2.idx
    expect_status 0 "kind"
}

@test "idxsplit: a windows index splits between takes; shards --suppress answers as the whole index, byte for byte" {
    idxsplit -n 4 -o w "$F/w.idx"
    # 157 windows of 18 takes: the even cuts (after 39, 78, 117) fall inside
    # takes 05_08, 05_15 and 06_01 and move to their nearer ends
    [ "$(idxbuild --info "$F/w.idx" | grep -c '^takes.18$')" -eq 1 ]
    [ "$(for k in 1 2 3 4; do idxbuild --info w.$k.idx | grep '^shard' | cut -d' ' -f5,7; done | tr '\n' ' ')" = \
      "1 42 43 76 77 118 119 157 " ]
    for k in 1 2 3 4; do idxbuild --list w.$k.idx | cut -f1 | sed 's/@.*//' | sort -u; done | sort | uniq -d > both
    [ ! -s both ]
    local q=("$F"/wq/05_10.vec "$F"/wq/08_03.vec "$F"/wq/09_06.vec)
    for k in 1 3 10 40 200; do
        idxquery --suppress -k $k "$F/w.idx" "${q[@]}" > one.tsv
        "$SHARDS" --suppress -k $k w "${q[@]}" | cmp - one.tsv
    done
    [ "$(wc -l < one.tsv)" -gt 30 ]
    # suppression drops windows: fewer lines than without it
    [ "$(idxquery -k 200 "$F/w.idx" "${q[@]}" | wc -l)" -gt "$(wc -l < one.tsv)" ]
    cmp <(idxquery --suppress -H -e 0.3 "$F/w.idx" "${q[@]}") <("$SHARDS" -H --suppress -e 0.3 w "${q[@]}")
    cmp <(idxquery --suppress "$F/w.idx" "${q[@]}") <("$SHARDS" --suppress w "${q[@]}")
    cmp <(idxquery -k 10 "$F/w.idx" "${q[@]}") <("$SHARDS" -k 10 w "${q[@]}")
    # nothing matches: the header alone, and success
    [ "$("$SHARDS" -H --suppress -a 0.01 w "${q[@]}")" = $'query\trank\tname\tlabel\tcos\tangle_deg' ]
    run "$SHARDS" --help
    expect_status 0 "--suppress"
}

@test "idxsplit --cut-takes cuts evenly through takes; shards answers as the whole but refuses --suppress" {
    idxsplit --cut-takes -n 4 -o c "$F/w.idx"
    [ "$(for k in 1 2 3 4; do idxbuild --info c.$k.idx | grep '^shard' | cut -d' ' -f5,7; done | tr '\n' ' ')" = \
      "1 39 40 78 79 117 118 157 " ]
    local q=("$F"/wq/05_10.vec "$F"/wq/08_03.vec)
    cmp <(idxquery -k 40 "$F/w.idx" "${q[@]}") <("$SHARDS" -k 40 c "${q[@]}")
    run --separate-stderr "$SHARDS" --suppress -k 40 c "${q[@]}"
    [ "$status" -eq 1 ] && [ -z "$output" ]
    [ "$stderr" = "mocapidx-shards: c.2.idx: Take 05_08 has windows in shards 1 and 2; --suppress needs every take in one shard (idxsplit without --cut-takes)." ]
    # one take of all the windows: only --cut-takes splits it
    mkdir one
    idxbuild $("$SCRIPTS/windows" -I) -o one.idx "$F/w/05_08.vec"
    run idxsplit -n 2 -o one/s one.idx
    expect_error 1 "idxsplit: one.idx: Keeping each take's windows in one shard leaves shard 2 empty: the index's 20 entries are 1 take; split it in fewer shards (or give --cut-takes)."
    idxsplit --cut-takes -n 2 -o one/s one.idx
    [ "$(idxbuild --info one/s.2.idx | grep '^shard')" = $'shard\t2 of 2: entries 11 to 20 of 20' ]
    [[ "$(idxsplit --help)" == *"--cut-takes"* ]]
}

@test "idxsplit: a split that would leave a shard empty, or a take in two shards, is refused" {
    printf '1 0\n\n0.9 0.1\n\n0 1\n\n1 0.05\n' | txt2mat -s > a.vec
    printf '0 4\n2 6\n4 8\n6 10\n' | txt2mat >> a.vec
    printf '0.99 0.02\n\n0.98 0.03\n' | txt2mat -s > b.vec
    printf '100 220\n200 320\n' | txt2mat >> b.vec
    idxbuild -W -o t.idx a.vec b.vec
    # 4 windows of a, 2 of b: the cut after 3 moves to a's end
    idxsplit -n 2 -o s t.idx
    [ "$(idxbuild --list s.1.idx | cut -f1 | tr '\n' ' ')" = "a@0-4 a@2-6 a@4-8 a@6-10 " ]
    run idxsplit -n 3 -o u t.idx
    expect_error 1 "idxsplit: t.idx: Keeping each take's windows in one shard leaves shard 2 empty: the index's 6 entries are 2 takes; split it in fewer shards (or give --cut-takes)."
    # with a third take of 2: the cut after 2 ties between a's ends, whose
    # start would leave shard 1 empty, so it goes to a's end; the cut after
    # 5 likewise to b's end
    cp b.vec c.vec
    idxbuild -W -o abc.idx a.vec b.vec c.vec
    idxsplit -n 3 -o abc abc.idx
    [ "$(for k in 1 2 3; do idxbuild --list abc.$k.idx | cut -f1 | sed 's/@.*//' | uniq; done | tr '\n' ' ')" = "a b c " ]
    # a take whose windows are not together: a second run of a after b
    mkdir again
    printf '0.5 0.5\n\n0.4 0.6\n' | txt2mat -s > again/a.vec
    printf '20 24\n22 26\n' | txt2mat >> again/a.vec
    idxbuild -W -o apart.idx a.vec b.vec again/a.vec
    run idxsplit -n 2 -o v apart.idx
    expect_error 1 "idxsplit: apart.idx: Take a has windows in two shards (entries 4 and 7): its windows are not together in the index; build it with each take's windows in a row."
    [ ! -e u.1.idx ] && [ ! -e v.1.idx ]
}

@test "idxsplit: a learned shard's class entries are checked against the whole index on open" {
    need_python
    idxsplit -n 4 -o l "$F/l.idx"
    # Set class 1's entry and make the area's CRC right again.
    cat > patch.py <<'PYEOF'
import struct, sys, extpatch as x
b = x.load(sys.argv[1])
at = x.record(b, 2) + 16
ind, outd, c = struct.unpack_from("<III", b, at)
x.put(b, at + 40 + 8 * (ind * (3 + outd) + c * outd), "<Q", sys.argv[3])
x.seal(b)
x.save(sys.argv[2], b)
PYEOF
    # entry 17 (from 0) is in shard 4, not in shard 1's 4 entries: valid
    py_ext patch.py l.1.idx far.idx 17
    run idxquery -k 1 far.idx "$F/q/05_10.vec"
    expect_status 0 "05_10"
    py_ext patch.py l.1.idx bad.idx 18
    run idxquery -k 1 bad.idx "$F/q/05_10.vec"
    expect_error 1 "idxquery: bad.idx: The learned record names entry 19 for a class; the index has 18."
    # in the whole index, the limit is its own count
    py_ext patch.py "$F/l.idx" whole.idx 18
    run idxbuild --info whole.idx
    expect_error 1 "idxbuild: whole.idx: The learned record names entry 19 for a class; the index has 18."
}
