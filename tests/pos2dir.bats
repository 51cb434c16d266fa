#!/usr/bin/env bats
# pos2dir: canonical joint positions -> canonical bone directions.
load common

setup() { T=$(mktemp -d); }
teardown() { rm -rf "$T"; }

# One frame of 16 canonical joints: a T-pose 2 units tall around the origin
# (hips at 0 1 0), written as 48 numbers; $1 scales it, $2 shifts x.
tpose() {
  awk -v k="${1:-1}" -v s="${2:-0}" 'BEGIN {
    split("0 1 0  0 1.5 0  0 1.6 0  0 1.8 0  0.2 1.5 0  0.5 1.5 0  0.8 1.5 0  -0.2 1.5 0  -0.5 1.5 0  -0.8 1.5 0  0.1 1 0  0.1 0.5 0.1  0.1 0 0  -0.1 1 0  -0.1 0.5 0  -0.1 0 0", p, " ")
    n = 0; for (i = 1; i in p; i++) if (p[i] != "") q[n++] = p[i]
    for (i = 0; i < 48; i++) printf "%s%.17g", (i ? " " : ""), q[i] * k + (i % 3 == 0 ? s : 0)
    print "" }'
}

@test "pos2dir: --help prints the usage on stdout and exits 0" {
  run pos2dir --help
  expect_status 0 "Usage: pos2dir [OPTION]... [FILE]"
  for o in --channels --output=FILE --help --version; do
    [[ "$output" == *"$o"* ]] || { echo "help lacks $o"; return 1; }
  done
  run pos2dir -h
  expect_status 0 "Usage: pos2dir"
}

@test "pos2dir: --version names the program and the package" {
  run pos2dir --version
  expect_status 0 "pos2dir (mocapidx) "
}

@test "pos2dir: usage errors exit 2 with the hint" {
  run pos2dir --nope
  expect_status 2 "Try 'pos2dir --help' for more information."
  run pos2dir a.npy b.npy
  expect_status 2 "Too many operands"
  run pos2dir --channels a.npy
  expect_status 2 "pos2dir: --channels prints the fixed column names; it reads no FILE."
}

@test "pos2dir: --channels lists the 45 bone columns in the canonical bone order" {
  run pos2dir --channels
  expect_status 0
  [ "${#lines[@]}" -eq 45 ]
  [ "${lines[0]}" = hips-chest.x ]
  [ "${lines[14]}" = lshoulder-lelbow.z ]
  [ "${lines[44]}" = rknee-rankle.z ]
}

@test "pos2dir: a T-pose gives the bone directions computed by hand" {
  tpose | txt2mat -o "$T/p.npy"
  run sh -c "pos2dir '$T/p.npy' | mat2txt -p 6"
  expect_status 0
  # hips-chest up, chest-neck up, neck-head up, chest-lshoulder +x, the
  # left arm +x, chest-rshoulder and the right arm -x, hips-lhip +x, the
  # left thigh (0, -0.5, 0.1)/|.|, the left shin (0, -0.5, -0.1)/|.|, ...
  c=$(awk 'BEGIN { n = sqrt(0.26); printf "%.6g %.6g %.6g", -0.5 / n, 0.1 / n, -0.1 / n }')
  set -- $c
  [ "$output" = "0 1 0 0 1 0 0 1 0 1 0 0 1 0 0 1 0 0 -1 0 0 -1 0 0 -1 0 0 1 0 0 0 $1 $2 0 $1 $3 -1 0 0 0 -1 0 0 -1 0" ]
}

@test "pos2dir: every row is 15 unit vectors, whatever the scale and place of the body" {
  { tpose 1; tpose 2.54 3; tpose 0.01 -7; } | txt2mat -o "$T/p.npy"
  run sh -c "pos2dir '$T/p.npy' | mat2txt -p 12"
  expect_status 0
  [ "${#lines[@]}" -eq 3 ]
  [ "${lines[0]}" = "${lines[1]}" ] && [ "${lines[0]}" = "${lines[2]}" ]
  echo "${lines[0]}" | awk '{ if (NF != 45) exit 1
    for (b = 0; b < 15; b++) { s = $(3*b+1)^2 + $(3*b+2)^2 + $(3*b+3)^2; if (s < 1 - 1e-9 || s > 1 + 1e-9) exit 1 } }'
}

@test "pos2dir: a matrix that is not 48 columns wide is refused, nothing written" {
  printf '1 2 3\n' | txt2mat -o "$T/p.npy"
  run pos2dir -o "$T/out.npy" "$T/p.npy"
  expect_error 1 "pos2dir: $T/p.npy: The input has 3 columns, expected 48 (the 16 canonical joints x 3 that bvh2pos writes by default)."
  [ ! -e "$T/out.npy" ]
}

@test "pos2dir: a bone of zero length is an error naming the frame and the bone" {
  { tpose; tpose | awk '{ $31 = $34; $32 = $35; $33 = $36; print }'; } | txt2mat -o "$T/p.npy"
  run pos2dir -o "$T/out.npy" "$T/p.npy"
  expect_error 1 "pos2dir: $T/p.npy: Frame 2: the bone lhip-lknee has length 0, so no direction (its two joints are at one place)."
  [ ! -e "$T/out.npy" ]
}

@test "pos2dir: empty input and a missing file are one-line errors" {
  run pos2dir < /dev/null
  expect_error 1 "pos2dir: (standard input): The input is empty"
  run pos2dir "$T/none.npy"
  expect_error 1 "pos2dir: $T/none.npy:"
}

@test "pos2dir: -o writes the same matrix as standard output, gzip input is read" {
  tpose | txt2mat -o "$T/p.npy"
  gzip -c "$T/p.npy" > "$T/p.npy.gz"
  pos2dir -o "$T/a.npy" "$T/p.npy"
  pos2dir - < "$T/p.npy.gz" > "$T/b.npy"
  cmp "$T/a.npy" "$T/b.npy"
}

@test "pos2dir: a CMU take renamed to DAZ names, in inches, 30 fps: the same directions" {
  need_cmu
  need_python
  "$PY" "$MOCAPIDX_SRCDIR/tests/bvhvariant.py" --fps 30 "$CMU/02_01.bvh.gz" "$T/a.bvh"
  "$PY" "$MOCAPIDX_SRCDIR/tests/bvhvariant.py" --rename daz --scale 2.54 --static-root --fps 30 "$CMU/02_01.bvh.gz" "$T/b.bvh"
  bvh2pos "$T/a.bvh" | pos2dir | mat2txt > "$T/a.txt"
  bvh2pos "$T/b.bvh" | pos2dir | mat2txt > "$T/b.txt"
  [ "$(wc -l < "$T/a.txt")" -gt 10 ]
  paste -d' ' "$T/a.txt" "$T/b.txt" | awk '{ n = NF / 2; for (i = 1; i <= n; i++) { d = $i - $(i + n); if (d < 0) d = -d; if (d > m) m = d } }
    END { print "max difference", m; exit !(m < 1e-6) }'
}
