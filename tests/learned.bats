#!/usr/bin/env bats
# idxbuild --learn: a similarity learned from the index's labels, used by
# idxquery and idxeval (honest leave-one-out), recorded in the index.
load common

setup() {
    cd "$BATS_TEST_TMPDIR"
    # Three labels of 2 x 3 summary rows: a, b and c differ along the first
    # row's columns, with noise of the same size in the second row.
    i=0
    for lab in a a a a b b b b c c c c; do
        i=$((i + 1))
        case $lab in a) m='3 1 1' ;; b) m='1 3 1' ;; c) m='1 1 3' ;; esac
        awk -v m="$m" -v i="$i" 'BEGIN { split(m, v, " "); srand(i)
            printf "%g %g %g\n", v[1] + rand(), v[2] + rand(), v[3] + rand()
            printf "%g %g %g\n", 1 + 3 * rand(), 1 + 3 * rand(), 1 + 3 * rand() }' | txt2mat > "$lab$i.vec"
        printf '%s\t%s\n' "$lab$i.vec" "$lab" >> list.tsv
    done
}

@test "learned: --learn records the similarity; idxquery ranks by it, --sim zcos by the unlearned one" {
    idxbuild -s zcos --learn -o l.idx -f list.tsv
    run idxbuild --info l.idx
    [[ "$output" == *$'learned\t2 axes from 3 labels (outlier limit '* ]]
    [ "$(od -An -tu2 -j8 -N4 l.idx | tr -s ' ')" = " 2 1" ]
    # byte-identical on every run
    idxbuild -s zcos --learn -o l2.idx -f list.tsv
    cmp l.idx l2.idx
    # the labels shape the space: each entry's best other match has its label
    for f in a1 b5 c9; do
        [ "$(idxquery -k 2 l.idx $f.vec | sed -n 2p | cut -f4)" = "${f%[0-9]}" ]
    done
    [ "$(idxquery -k 12 l.idx a1.vec | cut -f5)" != "$(idxquery --sim zcos -k 12 l.idx a1.vec | cut -f5)" ]
    idxbuild -s zcos -o u.idx -f list.tsv
    [ "$(idxquery --sim zcos -k 12 l.idx a1.vec)" = "$(idxquery -k 12 u.idx a1.vec)" ]
    # idxeval: learned by default (honest leave-one-out), --sim zcos unlearned
    [ "$(idxeval --sim zcos l.idx)" = "$(idxeval u.idx)" ]
    run idxeval l.idx
    expect_status 0
    [ "$(awk -F'\t' '$1 == "all" { print ($9 > 0.9) }' <<<"$output")" = 1 ]
    # held out: the queries' entries projected by the index's model
    idxbuild -s zcos -o q.idx a1.vec b5.vec c9.vec -l a a2.vec
    run idxeval --queries q.idx l.idx
    expect_status 0
}

@test "learned: a query unlike every label is ranked all the same, with a warning" {
    idxbuild -s zcos --learn -o l.idx -f list.tsv
    printf '3 3 1\n9 9 9\n' | txt2mat > odd.vec
    run idxquery -k 1 l.idx odd.vec
    expect_status 0
    [ "${#lines[@]}" -eq 2 ]
    [[ "${lines[0]}" == "idxquery: warning: Query odd is unlike every label the index learned: 1 - cos to the nearest, "* ]]
    [[ "${lines[0]}" == *"; its ranking may mean little." ]]
    [[ "${lines[1]}" == odd$'\t'1$'\t'* ]]
    # an entry of the index is not flagged
    run idxquery -k 1 l.idx a1.vec
    [ "${#lines[@]}" -eq 1 ]
}

@test "learned: shuffled labels, the honest leave-one-out stays near chance, a leaky one does not" {
    need_cmu
    not_under_valgrind
    EX="$MOCAPIDX_SRCDIR/examples"
    awk -F'\t' '!/^#/ && NF >= 2 { print $1 "\t" $2 }' "$CMU/labels.tsv" > files
    while IFS=$'\t' read -r f lab; do
        "$SCRIPTS/pipeline" -B "$MOCAPIDX_BUILDDIR" "$CMU/$f" > "${f%.bvh.gz}.vec"
    done < files
    # the true labels shuffled (Fisher-Yates with awk's generator, seeds 1 to 3)
    for seed in 1 2 3; do
        cut -f2 files | awk -v s=$seed 'BEGIN { srand(s) } { l[NR] = $0 }
            END { for (i = NR; i > 1; i--) { j = int(rand() * i) + 1; t = l[i]; l[i] = l[j]; l[j] = t }
                  for (i = 1; i <= NR; i++) print l[i] }' > shuffled
        paste <(cut -f1 files | sed 's/\.bvh\.gz$/.vec/') shuffled > shuf.tsv
        idxbuild -s zcos --learn -o l.idx -f shuf.tsv
        idxbuild -s zcos -o u.idx -f shuf.tsv
        honest=$(idxeval l.idx | awk -F'\t' '$1 == "all" { print $9 }')
        plain=$(idxeval u.idx | awk -F'\t' '$1 == "all" { print $9 }')
        # leaky: every entry ranked by the model its own label shaped
        # (idxquery, the entry itself left out of its ranking)
        leaky=$(while IFS=$'\t' read -r v lab; do
                    idxquery -k 98 l.idx "$v" | awk -F'\t' -v me="${v%.vec}" -v lab="$lab" '
                        $3 == me { next } { r++ } $4 == lab { h++; ap += h / r }
                        END { print (h ? ap / h : 0) }'
                done < shuf.tsv | awk '{ s += $1 } END { printf "%.6f", s / NR }')
        echo "seed $seed: honest $honest unlearned $plain leaky $leaky" >&3
        printf '%s %s %s\n' "$honest" "$plain" "$leaky" >> figures
    done
    # over the three: the honest mean within 0.05 of the unlearned one,
    # the leaky one far above both
    awk '{ h += $1; p += $2; l += $3 } END { h /= NR; p /= NR; l /= NR; d = h - p; if (d < 0) d = -d
        exit !(d <= 0.05 && l > h + 0.3) }' figures
}

@test "learned: what --learn refuses" {
    run idxbuild -s first --kind summary --learn -o x.idx -f list.tsv
    expect_status 2 "idxbuild: --learn learns from zcos's embedding of summary rows: not -s first."
    run idxbuild --kind axes --learn -o x.idx -f list.tsv
    expect_status 2 "idxbuild: --learn learns from zcos's embedding of summary rows: not --kind axes."
    # without -s, --learn implies zcos, as --blocks does
    idxbuild --learn -o l0.idx -f list.tsv
    idxbuild -s zcos --learn -o l1.idx -f list.tsv
    cmp l0.idx l1.idx
    run idxbuild -s zcos --learn -o x.idx a1.vec a2.vec b5.vec
    expect_error 1 "idxbuild: x.idx: --learn learns from the entries' labels, but all 3 entries are unlabelled ('-'), as the windows of long takes are; label them (-l, -f) or leave --learn out."
    run idxbuild -s zcos --learn -o x.idx -l a a1.vec a2.vec -l b b5.vec
    expect_error 1 "idxbuild: x.idx: Learning needs at least 2 labels with 2 or more entries each; the index has 1 (a: 2 entries), 1 label with one entry and 0 unlabelled entries."
    run idxbuild -s zcos --learn -o x.idx -l a a1.vec -l b b5.vec -l - c9.vec c10.vec
    expect_error 1 "idxbuild: x.idx: Learning needs at least 2 labels with 2 or more entries each; the index has none, 2 labels with one entry and 2 unlabelled entries."
    run idxbuild -s zcos --learn-dims 10 -o x.idx -f list.tsv
    expect_status 2 "idxbuild: --learn-dims and --learn-shrink set how --learn learns; give --learn."
    run idxbuild -s zcos --learn --learn-shrink 0 -o x.idx -f list.tsv
    expect_status 2 "idxbuild: --learn-shrink must be above 0, not '0'."
    run idxbuild -s zcos --learn --learn-shrink 2 -o x.idx -f list.tsv
    expect_status 2
    run idxbuild -s zcos --learn --learn-dims 0 -o x.idx -f list.tsv
    expect_status 2
    [ ! -e x.idx ]
    # a merge does not carry the model (it would be stale): --learn again
    idxbuild -s zcos --learn -o l.idx -f list.tsv
    idxbuild -o m.idx l.idx
    ! idxbuild --info m.idx | grep -q learned
    idxbuild --learn -o m2.idx l.idx
    cmp l.idx m2.idx
}

@test "learned: the learned record is checked on open" {
    need_python
    idxbuild -s zcos --learn -o l.idx -f list.tsv
    # a NaN in the last projected value, the CRC mended: the record's check
    "$PY" - <<'PYEOF'
import struct, zlib
b = bytearray(open('l.idx', 'rb').read())
ext = struct.unpack_from('<I', b, 40 + 3 * 24 + 20)[0]
off = len(b) - ext
struct.pack_into('<d', b, len(b) - 8, float('nan'))
struct.pack_into('<I', b, off, zlib.crc32(bytes(b[off + 4:])))
open('bad.idx', 'wb').write(bytes(b))
PYEOF
    run idxquery bad.idx a1.vec
    expect_error 1 "idxquery: bad.idx: The learned record holds nan."
}
