#!/usr/bin/env bats
# Long takes: examples/windows and the scoring of make eval-windows.
load common

T="$BATS_TEST_TMPDIR"

# A window file $1: the text blocks of $2 (blank-line separated) as a
# stream of vectors, then the spans of $3 ("START END" lines).
winfile() {
  { printf -- "$2" | txt2mat -s; printf -- "$3" | txt2mat; } > "$1"
}

# Take a: four windows of 1 x 2 vectors; take b: two.
setup() {
  winfile "$T/a.vec" '1 0\n\n0.9 0.1\n\n0 1\n\n1 0.05\n' '0 4\n2 6\n4 8\n6 10\n'
  winfile "$T/b.vec" '0.99 0.02\n\n0.98 0.03\n' '100 220\n200 320\n'
  printf '0.6 0.6\n' | txt2mat -o "$T/p.vec"
  printf '1 0\n' | txt2mat -o "$T/q.npy"
}

@test "examples/windows: -I, -h and usage errors" {
  run "$MOCAPIDX_SRCDIR/examples/windows" -I
  expect_status 0
  [ "$output" = "-s zcos --windows" ]
  run "$MOCAPIDX_SRCDIR/examples/windows" -h
  expect_status 0 "Usage: examples/windows [-B BINDIR]"
  run "$MOCAPIDX_SRCDIR/examples/windows"
  expect_status 2 "Usage:"
  run "$MOCAPIDX_SRCDIR/examples/windows" -x a.bvh
  expect_status 2 "Usage:"
  printf 'HIERARCHY\n' > "$T/bad.bvh"
  run "$MOCAPIDX_SRCDIR/examples/windows" "$T/bad.bvh"
  expect_status 1 "no 'Frame Time:' line with a number."
}

@test "score-windows: right hits overlap by half the shorter, repeats are skipped, AP and hit@1" {
  need_python
  printf '# take\tstart\tend\tlabel\tclip\nt\t0\t100\twalk\ta\nt\t100\t200\trun\tb\nt\t200\t300\twalk\tc\n' > "$T/seg.tsv"
  printf 'qw.bvh\twalk\nqr.bvh\trun\n' > "$T/q.tsv"
  # walk: t@0-50 finds a (P 1/1), t@10-60 is a repeat (skipped), t@90-150
  # overlaps a by 10 < 30 (wrong), t@250-300 finds c (P 2/3): AP 0.833.
  # run: t@250-300 is wrong, t@120-180 finds b (P 1/2): AP 0.5, hit@1 0.
  printf '%s\n' $'qw.bvh\t1\t1\tt@0-50\t-\t0.9\t1' $'qw.bvh\t1\t2\tt@10-60\t-\t0.8\t1' \
    $'qw.bvh\t1\t3\tt@90-150\t-\t0.7\t1' $'qw.bvh\t1\t4\tt@250-300\t-\t0.6\t1' \
    $'qw.bvh\t1\t5\tt@255-300\t-\t0.5\t1' \
    $'qr.bvh\t1\t1\tt@250-300\t-\t0.9\t1' $'qr.bvh\t1\t2\tt@120-180\t-\t0.8\t1' > "$T/r.tsv"
  run "$PY" "$MOCAPIDX_SRCDIR/examples/score-windows" "$T/seg.tsv" "$T/q.tsv" "$T/r.tsv"
  expect_status 0
  [ "${lines[1]}" = $'class\trun\t1\t0.500\t0.000' ]
  [ "${lines[2]}" = $'class\twalk\t1\t0.833\t1.000' ]
  [ "${lines[3]}" = $'all\tall\t2\t0.667\t0.500' ]
  # A wrong hit t@100-160 overlapping the wrong t@90-150 costs a rank (AP
  # (1 + 2/4) / 2) unless -n drops it, as idxquery --suppress would.
  printf 'qw.bvh\t1\t3\tt@100-160\t-\t0.65\t1\n' > "$T/extra.tsv"
  sed '3r '"$T/extra.tsv" "$T/r.tsv" > "$T/r2.tsv"
  run "$PY" "$MOCAPIDX_SRCDIR/examples/score-windows" "$T/seg.tsv" "$T/q.tsv" "$T/r2.tsv"
  [ "${lines[2]}" = $'class\twalk\t1\t0.750\t1.000' ]
  run "$PY" "$MOCAPIDX_SRCDIR/examples/score-windows" -n "$T/seg.tsv" "$T/q.tsv" "$T/r2.tsv"
  [ "${lines[2]}" = $'class\twalk\t1\t0.833\t1.000' ]
  printf 'qw.bvh\t1\t1\tplain\t-\t0.9\t1\n' > "$T/bad.tsv"
  run "$PY" "$MOCAPIDX_SRCDIR/examples/score-windows" "$T/seg.tsv" "$T/q.tsv" "$T/bad.tsv"
  expect_error 1 "score-windows: $T/bad.tsv: entry 'plain' is not TAKE@START-END."
}
