#!/usr/bin/env bats
# learn.bats - lib/index/learn.c, the similarity learned from an index's labels
# through its driver tests/unit/test_learn.

load common

@test "learn: the first learned axis is the direction the class means differ along" {
    run "$UNIT/test_learn" axis
    expect_status 0 "ok: axis"
}

@test "learn: unlabelled rows and a label with one entry do not shape the fit" {
    run "$UNIT/test_learn" ignored
    expect_status 0 "ok: ignored"
}

@test "learn: every error of learn_fit and learn_loo_similarity, with its message" {
    run "$UNIT/test_learn" errors
    expect_status 0 "ok: errors"
}

@test "learn: too few labels: the message names the counts" {
    run "$UNIT/test_learn" message
    expect_status 0
    [ "$output" = "Learning needs at least 2 labels with 2 or more entries each; the index has 1 (label 5: 5 entries), 3 labels with one entry and 2 unlabelled entries." ]
}

@test "learn: the leave-one-out equals a refit without each entry's label (1e-9)" {
    for seed in 1 2 3; do
        run "$UNIT/test_learn" loo "$seed"
        expect_status 0 "ok: loo seed $seed"
    done
}

@test "learn: two runs give the same bytes" {
    run "$UNIT/test_learn" same 4
    expect_status 0 "ok: same"
    "$UNIT/test_learn" dump 5 > "$BATS_TEST_TMPDIR/a"
    "$UNIT/test_learn" dump 5 > "$BATS_TEST_TMPDIR/b"
    cmp "$BATS_TEST_TMPDIR/a" "$BATS_TEST_TMPDIR/b"
    # A 3-class case: 2 axes of 12 values; 31 rows of leave-one-out.
    grep -c '^proj ' "$BATS_TEST_TMPDIR/a" | grep -qx 2
    grep -c '^loo ' "$BATS_TEST_TMPDIR/a" | grep -qx 31
}

@test "learn: a point far from every class is an outlier, the classes' own are not" {
    run "$UNIT/test_learn" outlier
    expect_status 0 "ok: outlier"
}

# The numpy reference: the steps of learn.h written out directly (an SVD
# for the principal axes, a refit from scratch per left-out entry).
# learn_numpy P SHRINK AXES SEED DIM: a random case of 26 rows of DIM
# values (4 labels of 9, 6, 5 and 3 entries, 2 unlabelled rows, a label
# with one entry) through test_learn fit P SHRINK AXES, and numpy's own.
learn_numpy() {
    cat > "$BATS_TEST_TMPDIR/ref.py" <<'EOF'
import sys
import numpy as np

def canon(v):
    return -v if v[np.argmax(np.abs(v))] < 0 else v

def fit(x, cls, P, S, A):
    n, dim = x.shape
    mu = x.mean(0)
    u, s, vt = np.linalg.svd(x - mu, full_matrices=False)
    lam = s * s
    rank = int((lam > lam[0] * max(n, dim) * np.finfo(float).eps).sum())
    p = min(P, rank)
    ax = np.array([canon(v) for v in vt[:p]])
    z = (x - mu) @ ax.T
    ids, cnt = np.unique(cls[cls >= 0], return_counts=True)
    ids = ids[cnt >= 2]
    keep = np.isin(cls, ids)
    nl = keep.sum()
    means = np.array([z[cls == c].mean(0) for c in ids])
    counts = np.array([(cls == c).sum() for c in ids])
    d = z[keep] - means[np.searchsorted(ids, cls[keep])]
    sw = d.T @ d / nl
    sw2 = (1 - S) * sw + S * np.trace(sw) / p * np.eye(p)
    ml = z[keep].mean(0)
    sb = sum(k * np.outer(m - ml, m - ml) for k, m in zip(counts, means)) / nl
    L = np.linalg.cholesky(sw2)
    Li = np.linalg.inv(L)
    ev, U = np.linalg.eigh(Li @ sb @ Li.T)
    order = np.argsort(-ev)
    ev, U = ev[order], U[:, order]
    a = min(A or len(ids) - 1, len(ids) - 1, p)
    a = int(sum(ev[:a] > 1e-12 * ev[0]))
    V = Li.T @ U[:, :a]
    o = means.mean(0)
    proj = np.array([canon(r) for r in V.T @ ax])
    center = mu + o @ ax
    return dict(proj=proj, center=center, ids=ids, counts=counts, p=p)

def project(m, x):
    return (x - m['center']) @ m['proj'].T

def cos(a, b):
    na, nb = np.linalg.norm(a), np.linalg.norm(b)
    return 0.0 if na == 0 or nb == 0 else float(np.clip(a @ b / (na * nb), -1, 1))

def model(x, cls, P, S, A):
    m = fit(x, cls, P, S, A)
    y = project(m, x)
    m['centres'] = np.array([y[cls == c].mean(0) for c in m['ids']])
    dist = []
    big = [c for c, k in zip(m['ids'], m['counts']) if k >= 3]
    for i in range(len(cls)):
        if cls[i] not in big:
            continue
        c2 = cls.copy()
        c2[i] = -1
        yi = project(fit(x, c2, P, S, A), x)
        others = (cls == cls[i]) & (np.arange(len(cls)) != i)
        dist.append(1 - cos(yi[i], yi[others].mean(0)))
    m['limit'] = np.percentile(dist, 99)
    return m

def loo(x, cls, P, S, A):
    n = len(cls)
    sim = np.zeros((n, n))
    for i in range(n):
        c2 = cls.copy()
        c2[i] = -1
        y = project(fit(x, c2, P, S, A), x)
        sim[i] = [cos(y[i], y[j]) for j in range(n)]
    return sim

mode = sys.argv[1]
P, S, A = int(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4])
rng = np.random.default_rng(int(sys.argv[5]))
if mode == 'make':
    dim, sizes = int(sys.argv[6]), [9, 6, 5, 3]
    means = 1.5 * rng.standard_normal((len(sizes), dim))
    sd = 0.4 + rng.random(dim)
    rows, cls = [], []
    for c, k in enumerate(sizes):
        for _ in range(k):
            rows.append(means[c] + sd * rng.standard_normal(dim))
            cls.append(2 * c + 1)
    for c in (-1, -1, 40):
        rows.append(rng.standard_normal(dim))
        cls.append(c)
    print(len(rows), dim)
    for c, r in zip(cls, rows):
        print(c, ' '.join(repr(float(v)) for v in r))
    sys.exit(0)
lines = open(sys.argv[6]).read().split('\n')
n, dim = map(int, lines[0].split())
data = np.array([[float(v) for v in l.split()] for l in lines[1:1 + n]])
cls, x = data[:, 0].astype(int), data[:, 1:]
out = [l.split() for l in sys.stdin.read().split('\n') if l]
got = {}
for f in out:
    got.setdefault(f[0], []).append([float(v) for v in f[1:]])
m = model(x, cls, P or 60, S or 0.2, A)
worst = 0.0
def cmp(what, a, b):
    global worst
    a, b = np.asarray(a, float), np.asarray(b, float)
    if a.shape != b.shape:
        sys.exit('%s: shape %s, numpy %s' % (what, a.shape, b.shape))
    e = float(np.max(np.abs(a - b))) if a.size else 0.0
    worst = max(worst, e)
    if e > 1e-9:
        sys.exit('%s differs from numpy by %g' % (what, e))
dims = got['dims'][0]
if dims != [dim, m['proj'].shape[0], m['p'], len(m['ids'])]:
    sys.exit('dims %s, numpy %s' % (dims, [dim, m['proj'].shape[0], m['p'], len(m['ids'])]))
cmp('proj', got['proj'], m['proj'])
cmp('center', got['center'][0], m['center'])
cmp('class ids', [r[:2] for r in got['class']], np.c_[m['ids'], m['counts']])
cmp('class centres', [r[2:] for r in got['class']], m['centres'])
cmp('limit', got['limit'][0], [m['limit']])
cmp('leave-one-out', got['loo'], loo(x, cls, P or 60, S or 0.2, A))
print('ok: numpy agrees to %.1e (%d x %d, %d axes)' % (worst, n, dim, m['proj'].shape[0]))
EOF
    "$PYTHON" "$BATS_TEST_TMPDIR/ref.py" make "$1" "$2" "$3" "$4" "$5" > "$BATS_TEST_TMPDIR/case.txt"
    "$UNIT/test_learn" fit "$1" "$2" "$3" < "$BATS_TEST_TMPDIR/case.txt" > "$BATS_TEST_TMPDIR/out.txt"
    "$PYTHON" "$BATS_TEST_TMPDIR/ref.py" check "$1" "$2" "$3" "$4" "$BATS_TEST_TMPDIR/case.txt" \
        < "$BATS_TEST_TMPDIR/out.txt"
}

@test "learn: model and leave-one-out agree with numpy to 1e-9 (defaults)" {
    need_numpy
    run learn_numpy 0 0 0 11 7
    expect_status 0 "ok: numpy agrees"
    [[ "$output" == *"(26 x 7, 3 axes)"* ]]
}

@test "learn: model and leave-one-out agree with numpy to 1e-9 (4 principal axes, shrink 0.5, 2 axes)" {
    need_numpy
    run learn_numpy 4 0.5 2 12 7
    expect_status 0 "ok: numpy agrees"
    [[ "$output" == *"(26 x 7, 2 axes)"* ]]
}

@test "learn: numpy agrees with more columns than rows (the Gram matrix route)" {
    need_numpy
    # 26 rows of 7 took the 7 x 7 scatter above; 26 rows of 40 take the
    # 26 x 26 Gram matrix, whose 25 axes of variance are all kept.
    run learn_numpy 0 0.1 0 13 40
    expect_status 0 "ok: numpy agrees"
    [[ "$output" == *"(26 x 40, 3 axes)"* ]]
}
