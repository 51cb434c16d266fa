#!/usr/bin/env bats
# idxexport: rows whose inner product is the index's similarity, names,
# JSON lines, queries checked as idxquery checks them, every refusal, and
# FAISS's IndexFlatIP ranking as idxquery does for every pipeline.
load common

EX="$MOCAPIDX_SRCDIR/examples"

# The bundled motions through a pipeline (a script of scripts/ and its
# options) into $1/, once per file: NAME.vec for every motion and query,
# and $1/list.tsv ('FILE<TAB>LABEL' of the motions).
vectors() {
    local dir=$1 m
    shift
    mkdir -p "$dir"
    for m in "$EX"/motions/*.bvh.gz "$EX"/queries/*.bvh.gz; do
        "$@" "$m" > "$dir/$(basename "$m" .bvh.gz).vec"
    done
    awk -F'\t' -v d="$dir" '!/^#/ && NF >= 2 { sub(/\.bvh\.gz$/, ".vec", $1); print d "/" $1 "\t" $2 }' \
        "$EX/motions/labels.tsv" > "$dir/list.tsv"
}

setup_file() {
    local t=$BATS_FILE_TMPDIR B=$MOCAPIDX_BUILDDIR
    vectors "$t/plain" "$SCRIPTS/pipeline" -B "$B"
    vectors "$t/blocks" "$SCRIPTS/pipeline" -B "$B" -b
    vectors "$t/any" "$SCRIPTS/pipeline-any" -B "$B"
    idxbuild $("$SCRIPTS/pipeline" -I) -o "$t/z.idx" -f "$t/plain/list.tsv"
    idxbuild $("$SCRIPTS/pipeline" -b -I) -o "$t/b.idx" -f "$t/blocks/list.tsv"
    idxbuild $("$SCRIPTS/pipeline" -I) --learn -o "$t/l.idx" -f "$t/plain/list.tsv"
    idxbuild $("$SCRIPTS/pipeline-any" -I) -o "$t/a.idx" -f "$t/any/list.tsv"
}

setup() {
    T=$BATS_TEST_TMPDIR
    F=$BATS_FILE_TMPDIR
    cd "$T"
}

# FAISS's IndexFlatIP over idxexport's rows against idxquery -k 10: for
# every query (in the order idxquery answers them), the same entries in
# the same order.  Scores that tie within float32 rounding (2e-6) may
# swap places or, at the tenth place, be another of the tied entries: such
# a query counts as "the same up to ties", position by position the
# scores then agree within the tolerance.  Also checks that idxquery's
# printed similarity is the rows' inner product (within 1e-5).  Prints
# the counts.
faiss_agrees() {
    local idx=$1
    shift
    idxexport --names "$T/db.tsv" -o "$T/db.npy" "$idx"
    idxexport --query --names "$T/qn.tsv" -o "$T/q.npy" "$idx" "$@"
    idxquery -k 10 "$idx" "$@" > "$T/ranked.tsv"
    cat > "$T/faiss_check.py" <<'EOF'
import sys
import numpy as np
import faiss
db, names, q, qnames, ranked = sys.argv[1:6]
TIE = 2e-6
x = np.load(db)
qs = np.load(q)
assert x.dtype == np.float32 and qs.dtype == np.float32
name = [l.rstrip("\n").split("\t")[0] for l in open(names)]
qname = [l.rstrip("\n") for l in open(qnames)]
assert len(name) == x.shape[0] and len(qname) == qs.shape[0]
row = {n: i for i, n in enumerate(name)}
want = {}
for l in open(ranked):
    f = l.rstrip("\n").split("\t")
    want.setdefault(f[0], []).append((row[f[2]], float(f[4])))
ix = faiss.IndexFlatIP(x.shape[1])
ix.add(x)
k = min(10, x.shape[0])
sim, got = ix.search(qs, k)
same = ties = 0
for i, qn in enumerate(qname):
    w = want[qn][:k]
    exact = x.astype(np.float64) @ qs[i].astype(np.float64)
    assert len(w) == k, qn
    for e, c in w:
        if abs(exact[e] - c) > 1e-5:
            sys.exit("%s: entry %s: idxquery says %.6f, the rows' product is %.7f"
                     % (qn, name[e], c, exact[e]))
    ids = [e for e, _ in w]
    if ids == list(got[i]):
        same += 1
        continue
    ok = all(abs(exact[a] - exact[b]) <= TIE for a, b in zip(ids, got[i]))
    ok = ok and all(abs(exact[e] - exact[ids[-1]]) <= TIE for e in set(ids) ^ set(got[i]))
    if not ok:
        sys.exit("%s: idxquery's top %d %s, FAISS's %s"
                 % (qn, k, [name[e] for e in ids], [name[e] for e in got[i]]))
    ties += 1
print("%d queries: %d identical top %d, %d the same up to ties" % (len(qname), same, k, ties))
EOF
    "$PYTHON" "$T/faiss_check.py" "$T/db.npy" "$T/db.tsv" "$T/q.npy" "$T/qn.tsv" "$T/ranked.tsv"
}

need_faiss() {
    PYTHON=$(find_python numpy faiss) || skip "python3 with numpy and faiss not available"
}

@test "idxexport --help and --version" {
    run idxexport --help
    expect_status 0 "Usage: idxexport [OPTION]... INDEX"
    [[ "$output" == *"--query"* && "$output" == *"--names=FILE"* && "$output" == *"--jsonl"* ]]
    run idxexport --version
    expect_status 0 "idxexport (mocapidx)"
}

@test "idxexport: zcos rows are the standardised rows, each of length 1/sqrt(rows), as <f4" {
    need_numpy
    idxexport -o z.npy "$F/z.idx"
    run "$PYTHON" -c '
import numpy as np, sys
x = np.load(sys.argv[1])
assert x.dtype == np.dtype("<f4"), x.dtype
r = x.reshape(x.shape[0], 3, -1)
print(x.shape, np.abs((r.astype(np.float64) ** 2).sum(axis=2) - 1 / 3).max() < 1e-6)' z.npy
    expect_status 0 "(18, 540) True"
    # standard output is the same bytes
    idxexport "$F/z.idx" | cmp - z.npy
}

@test "idxexport: with blocks, row j of block b is W_b / R_b / sum W long (squared)" {
    need_numpy
    idxexport -o b.npy "$F/b.idx"
    idxbuild --info "$F/b.idx" > info.txt
    grep -q $'^blocks\t3x180:1,2x5:0.5,1x20:0.5,1x12:0.5$' info.txt
    # weights 1, 0.5, 0.5, 0.5 over the rows 3, 2, 1, 1: per row 1/3, 1/4, 1/2, 1/2; sum 2.5
    run "$PYTHON" -c '
import numpy as np, sys
x = np.load(sys.argv[1]).astype(np.float64)
sizes = [180] * 3 + [5] * 2 + [20, 12]
want = [1/3/2.5] * 3 + [0.5/2/2.5] * 2 + [0.5/2.5] * 2
at, err = 0, 0
for n, w in zip(sizes, want):
    err = max(err, np.abs((x[:, at:at + n] ** 2).sum(axis=1) - w).max())
    at += n
print(x.shape, at == x.shape[1], err < 1e-6)' b.npy
    expect_status 0 "(18, 582) True True"
}

@test "idxexport: the learned rows are unit projections; --sim zcos exports the unlearned space" {
    need_numpy
    idxexport -o l.npy "$F/l.idx"
    idxexport --sim zcos -o lz.npy "$F/l.idx"
    idxexport -o z.npy "$F/z.idx"
    cmp lz.npy z.npy
    out=$(idxbuild --info "$F/l.idx" | awk -F'\t' '$1 == "learned" { print $2 + 0 }')
    run "$PYTHON" -c '
import numpy as np, sys
x = np.load(sys.argv[1]).astype(np.float64)
print(x.shape[1], np.abs(np.linalg.norm(x, axis=1) - 1).max() < 1e-6)' l.npy
    expect_status 0 "$out True"
}

@test "idxexport --names: name and label of every entry in row order; --query: the query names" {
    idxexport --names n.tsv -o /dev/null "$F/z.idx"
    awk -F'\t' '{ n = $1; sub(/.*\//, "", n); sub(/\.vec$/, "", n); print n "\t" $2 }' \
        "$F/plain/list.tsv" | diff - n.tsv
    idxexport --query --names qn.tsv -o /dev/null "$F/z.idx" "$F/plain/05_10.vec" - < "$F/plain/08_03.vec"
    [ "$(cat qn.tsv)" = "$(printf '05_10\n1')" ]
    # several queries in one file: stem:N, as idxquery names them
    cat "$F/plain/05_10.vec" "$F/plain/08_03.vec" > two.vec
    idxexport --query --names qn.tsv -o /dev/null "$F/z.idx" two.vec
    [ "$(cat qn.tsv)" = "$(printf 'two:1\ntwo:2')" ]
    idxquery -k 1 "$F/z.idx" two.vec | cut -f1 | diff - qn.tsv
}

@test "idxexport --query rows: the same as the entries' rows for the same vectors" {
    need_numpy
    idxexport -o z.npy "$F/z.idx"
    idxexport --query -o q.npy "$F/z.idx" "$F/plain/02_01.vec" "$F/plain/09_05.vec"
    run "$PYTHON" -c '
import numpy as np, sys
x, q = np.load(sys.argv[1]), np.load(sys.argv[2])
print(q.shape, q.dtype, np.array_equal(q[0], x[0]), np.array_equal(q[1], x[17]))' z.npy q.npy
    expect_status 0 "(2, 540) float32 True True"
}

@test "idxexport --jsonl: one object a line, the .npy's floats exactly, strings escaped" {
    need_numpy
    idxexport -o z.npy "$F/z.idx"
    idxexport --jsonl -o z.jsonl "$F/z.idx"
    run "$PYTHON" -c '
import json, sys, numpy as np
x = np.load(sys.argv[1])
rows = [json.loads(l) for l in open(sys.argv[2])]
v = np.array([r["vector"] for r in rows], dtype=np.float32)
print(len(rows), sorted(rows[0]), rows[0]["name"], rows[0]["label"], np.array_equal(v, x))' z.npy z.jsonl
    expect_status 0 "18 ['label', 'name', 'vector'] 02_01 walk True"
    # quote and backslash escaped; UTF-8 as it is
    cp "$F/plain/02_01.vec" 'a"b\c.vec'
    cp "$F/plain/02_03.vec" 'café.vec'
    idxbuild -s zcos -o j.idx -l 'x"y' 'a"b\c.vec' 'café.vec'
    run "$PYTHON" -c '
import json, sys
for l in open(sys.argv[1]):
    r = json.loads(l)
    print(r["name"], r["label"])' <(idxexport --jsonl j.idx)
    expect_status 0
    [ "$output" = "$(printf 'a"b\\c x"y\ncafé x"y')" ]
    idxexport --jsonl j.idx | head -1 | grep -q '^{"name":"a\\"b\\\\c","label":"x\\"y","vector":\['
    # queries carry a name and no label
    idxexport --query --jsonl "$F/z.idx" "$F/plain/05_10.vec" | grep -q '^{"name":"05_10","vector":\[[^]]*\]}$'
}

@test "idxexport --jsonl: a name that is not UTF-8 is refused before anything is written" {
    cp "$F/plain/02_01.vec" $'x\xffy.vec'
    idxbuild -s zcos -o j.idx $'x\xffy.vec' "$F/plain/02_03.vec"
    run idxexport --jsonl -o out.jsonl j.idx
    expect_error 1 "idxexport: j.idx: The name 'x\\xffy' is not valid UTF-8 (byte 2), which JSON text must be."
    [ ! -e out.jsonl ]
    run --separate-stderr idxexport --jsonl j.idx
    [ "$status" -eq 1 ] && [ -z "$output" ]
    # the .npy and the names do not need UTF-8
    idxexport --names n.tsv -o j.npy j.idx
    [ "$(wc -l < n.tsv)" -eq 2 ]
    cp "$F/plain/05_10.vec" $'q\xfe.vec'
    run idxexport --query --jsonl "$F/z.idx" $'q\xfe.vec'
    expect_error 1 "idxexport: The query name 'q\\xfe' is not valid UTF-8 (byte 2), which JSON text must be."
}

@test "idxexport refuses first, kwas and eros, saying why" {
    run idxexport --sim first "$F/z.idx"
    expect_error 1 "idxexport: $F/z.idx: The similarity first is not an inner product of fixed vectors: it is |cos| of the first axes, and an axis's sign is arbitrary, so an engine would have to rank by the absolute value of the inner product, so no export ranks as idxquery does; only zcos and the learned similarity export."
    run idxexport --sim kwas -o out.npy "$F/z.idx"
    expect_error 1 "idxexport: $F/z.idx: The similarity kwas is not an inner product of fixed vectors: it sums |cos| of the axes weighted by both motions' variance shares, so no export"
    [ ! -e out.npy ]
    run idxexport --sim eros "$F/z.idx"
    expect_error 1 "idxexport: $F/z.idx: The similarity eros is not an inner product of fixed vectors: it sums |cos| of the axes (absolute values, not one inner product), so no export"
    run idxexport --query --sim eros "$F/z.idx" "$F/plain/05_10.vec"
    expect_error 1 "The similarity eros is not an inner product"
    run idxexport --sim nosuch "$F/z.idx"
    expect_status 2 "Unknown similarity 'nosuch' for --sim"
}

@test "idxexport: the paper's pipeline (bvh2ang | somtrain | pcavec, idxbuild's default first) is refused" {
    local m
    for m in 02_01 09_01 05_03; do
        bvh2ang "$EX/motions/$m.bvh.gz" | somtrain | pcavec > "$m.vec"
    done
    idxbuild -o p.idx 02_01.vec 09_01.vec 05_03.vec
    idxbuild --info p.idx | grep -q $'^sim\tfirst$'
    run idxexport -o p.npy p.idx
    expect_error 1 "idxexport: p.idx: The similarity first is not an inner product of fixed vectors: it is |cos| of the first axes"
    [ ! -e p.npy ]
    # its queries too, and an index recording kwas
    run idxexport --query p.idx 02_01.vec
    expect_error 1 "The similarity first is not an inner product"
    idxbuild -s kwas -o k.idx 02_01.vec 09_01.vec
    run idxexport k.idx
    expect_error 1 "idxexport: k.idx: The similarity kwas is not an inner product"
}

@test "idxexport --query checks queries as idxquery does: the same messages" {
    local q
    "$UNIT/test_query" npy wide.npy 3 4 1 0 0 0 0 1 0 0 0 0 1 0
    bvh2ang "$EX/motions/02_01.bvh.gz" | somtrain | pcavec > axes.vec
    printf 'junk' > junk.npy
    : > empty.npy
    for q in wide.npy axes.vec junk.npy empty.npy no-such.npy; do
        run idxquery "$F/z.idx" "$q"
        [ "$status" -eq 1 ]
        want=${output#idxquery: }
        run idxexport --query -o out.npy "$F/z.idx" "$q"
        expect_error 1 "idxexport: $want" || { echo "query: $q"; return 1; }
        [ ! -e out.npy ]
    done
    # blocks: a query that ends inside a query (its first block alone)
    run idxquery "$F/b.idx" "$F/plain/05_10.vec"
    want=${output#idxquery: }
    run idxexport --query "$F/b.idx" "$F/plain/05_10.vec"
    expect_error 1 "idxexport: $want"
    [[ "$want" == *"ends after array 1, inside a query"* ]]
}

@test "idxexport: usage errors exit 2" {
    run idxexport
    expect_status 2 "No INDEX given"
    run idxexport "$F/z.idx" "$F/plain/05_10.vec"
    expect_status 2 "Operands after INDEX ('$F/plain/05_10.vec') are query files; give --query to export queries."
    run idxexport --names - "$F/z.idx"
    expect_status 2 "--names needs a file, not standard output."
    run idxexport --query - < "$F/z.idx"
    expect_status 2 "INDEX and QUERY cannot both be standard input."
    run idxexport --query "$F/z.idx" - -
    expect_status 2 "Standard input can be only one of the QUERY files."
    run idxexport --bad "$F/z.idx"
    expect_status 2 "Try 'idxexport --help' for more information."
}

@test "idxexport: INDEX from standard input; a bad index or a full disk leaves no file" {
    idxexport -o a.npy "$F/z.idx"
    idxexport -o b.npy - < "$F/z.idx"
    cmp a.npy b.npy
    printf 'MOCAPIDX' > bad.idx
    run idxexport -o out.npy bad.idx
    expect_error 1 "idxexport: bad.idx: "
    [ ! -e out.npy ]
    [ -w /dev/full ] || skip "no /dev/full"
    run idxexport -o /dev/full "$F/z.idx"
    expect_error 1 "idxexport: /dev/full: "
    run idxexport --names /dev/full -o out.npy "$F/z.idx"
    expect_error 1 "idxexport: /dev/full: "
}

@test "idxexport + FAISS: IndexFlatIP's top 10 is idxquery's, bundled motions, every pipeline" {
    need_faiss
    local p
    # scripts/pipeline (zcos), its blocks (-b), --learn, scripts/pipeline-any
    for p in z:plain b:blocks l:plain a:any; do
        run faiss_agrees "$F/${p%%:*}.idx" "$F/${p#*:}"/*.vec
        echo "bundled ${p%%:*}.idx: $output" >&3
        expect_status 0 "21 queries: " || return 1
    done
}

# The CMU set: every motion as a query, every pipeline.
@test "idxexport + FAISS: CMU, every motion a query, every pipeline" {
    need_faiss
    need_cmu
    not_under_valgrind
    local p m n
    n=$(grep -c $'^[^#].*\t' "$CMU/labels.tsv")
    for p in plain blocks any; do
        mkdir "$p"
        case $p in
        plain) set -- "$SCRIPTS/pipeline" ;;
        blocks) set -- "$SCRIPTS/pipeline" -b ;;
        any) set -- "$SCRIPTS/pipeline-any" ;;
        esac
        awk -F'\t' '!/^#/ && NF >= 2 { print $1 }' "$CMU/labels.tsv" | while read -r m; do
            "$1" -B "$MOCAPIDX_BUILDDIR" "${@:2}" "$CMU/$m" > "$p/${m%.bvh.gz}.vec"
        done
        awk -F'\t' -v d="$p" '!/^#/ && NF >= 2 { sub(/\.bvh\.gz$/, ".vec", $1); print d "/" $1 "\t" $2 }' \
            "$CMU/labels.tsv" > "$p.tsv"
    done
    idxbuild $("$SCRIPTS/pipeline" -I) -o z.idx -f plain.tsv
    idxbuild $("$SCRIPTS/pipeline" -b -I) -o b.idx -f blocks.tsv
    idxbuild $("$SCRIPTS/pipeline" -I) --learn -o l.idx -f plain.tsv
    idxbuild $("$SCRIPTS/pipeline-any" -I) -o a.idx -f any.tsv
    for p in z:plain b:blocks l:plain a:any; do
        run faiss_agrees "${p%%:*}.idx" "${p#*:}"/*.vec
        echo "CMU ${p%%:*}.idx: $output" >&3
        expect_status 0 "$n queries: " || return 1
    done
}
