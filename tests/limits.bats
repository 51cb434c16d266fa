#!/usr/bin/env bats
# limits.bats - inputs that claim or hold absurd sizes: each must be a
# clear one-line error (or, where the format allows it, a result) within
# bounded time and memory, never an allocation sized by the claim, a crash
# or a hang.  The limits are in the man pages.
load common

setup() {
    T=$BATS_TEST_TMPDIR
    # A sanitizer runtime reserves terabytes of address space, so the
    # memory bound applies to plain builds only; the time bound always.
    MEM_KB=unlimited
    if ! ldd "$(command -v bvh2ang)" 2>/dev/null | grep -q 'libasan\|libtsan'; then
        MEM_KB=$((512 * 1024))
    fi
}

# Run a command with at most 512 MiB of address space and 60 seconds;
# its standard output is discarded (a filter may have streamed part of
# its output before the error), its messages are kept.
bounded() {
    run bash -c 'ulimit -v "$0" && exec timeout 60 "$@" > /dev/null' "$MEM_KB" "$@"
}

# Write the .npy preamble and header dict $2 to file $1 (no body).
npy_header() {
    local dict=$2 pad
    pad=$(( (64 - (10 + ${#dict} + 1) % 64) % 64 ))
    { printf '\x93NUMPY\x01\x00'; printf "\\x$(printf %02x $(( (${#dict} + pad + 1) % 256 )))\\x$(printf %02x $(( (${#dict} + pad + 1) / 256 )))";
      printf '%s%*s\n' "$dict" "$pad" ''; } > "$1"
}

@test "limits: a .npy header claiming 10^9 x 10^9 is refused by every reader" {
    npy_header "$T/huge.npy" "{'descr': '<f8', 'fortran_order': False, 'shape': (1000000000, 1000000000), }"
    for p in mat2txt somtrain pcavec; do
        bounded "$p" "$T/huge.npy"
        expect_error 1 "exceeds the limit of 1073741824 elements" || { echo "program: $p"; return 1; }
    done
    printf '1 0 0\n' | txt2mat -o "$T/v.npy"
    idxbuild -o "$T/db.idx" "$T/v.npy"
    bounded idxquery "$T/db.idx" "$T/huge.npy"
    expect_error 1 "exceeds the limit"
}

@test "limits: a .npy header claiming 10^8 x 10 with 10 values costs only what is there" {
    npy_header "$T/lie.npy" "{'descr': '<f8', 'fortran_order': False, 'shape': (100000000, 10), }"
    head -c 80 /dev/zero >> "$T/lie.npy"
    bounded mat2txt "$T/lie.npy"
    expect_error 1 "truncated"
}

@test "limits: BVH 'Frames: 99999999999' with three frame lines is a clear error" {
    sed 's/^Frames: 3$/Frames: 99999999999/' "$DATA/bvh/small.bvh" > "$T/f.bvh"
    bounded bvh2ang "$T/f.bvh"
    expect_error 1 "bvh2ang: $T/f.bvh:"
    [[ "$output" == *99999999999* ]]
}

@test "limits: a CHANNELS count of 10^6 is refused before allocation" {
    sed 's/CHANNELS 3 Xrotation Yrotation Zrotation/CHANNELS 1000000 Xrotation Yrotation Zrotation/' \
        "$DATA/bvh/small.bvh" > "$T/c.bvh"
    bounded bvh2ang "$T/c.bvh"
    expect_error 1 "bvh2ang: $T/c.bvh:9: "
    [[ "$output" == *1000000* ]]
}

@test "limits: a hierarchy nested 100,000 deep converts without a stack overflow" {
    not_under_valgrind
    awk 'BEGIN { n = 100000; print "HIERARCHY"; print "ROOT j0"; print "{";
                 print "OFFSET 0 0 0"; print "CHANNELS 3 Zrotation Yrotation Xrotation";
                 for (i = 1; i < n; i++) { print "JOINT j" i; print "{"; print "OFFSET 0 1 0";
                                           print "CHANNELS 3 Zrotation Yrotation Xrotation" }
                 print "End Site"; print "{"; print "OFFSET 0 1 0"; print "}";
                 for (i = 0; i < n; i++) print "}";
                 print "MOTION"; print "Frames: 1"; print "Frame Time: 0.01";
                 for (i = 0; i < 3 * n; i++) printf " 1"; print "" }' > "$T/deep.bvh"
    # The 300,000 channel names go to a file: bats' run would split them
    # into an array, which takes seconds.
    run bash -c 'ulimit -v "$0" && exec timeout 60 bvh2ang --channels "$1" > "$2"' "$MEM_KB" "$T/deep.bvh" "$T/deep.txt"
    expect_status 0
    [ "$(wc -l < "$T/deep.txt")" -eq 300000 ]
    [ "$(tail -n 1 "$T/deep.txt")" = "j99999.Xrotation" ]
}

@test "limits: unbalanced nesting 100,000 deep is an error with its line, not a crash" {
    # yes | head, not a shell loop: under bats' traps 100,000 echos take a minute.
    { echo HIERARCHY; echo "ROOT a"; yes '{' | head -n 100000; } > "$T/open.bvh"
    bounded bvh2ang "$T/open.bvh"
    expect_error 1 "bvh2ang: $T/open.bvh:"
}

@test "limits: a 100 MB line is refused after reading a bounded part of it" {
    not_under_valgrind
    { cat "$DATA/bvh/small.bvh" | sed -n '1,/^Frame Time/p'; head -c 100000000 /dev/zero | tr '\0' '7'; echo; } > "$T/long.bvh"
    bounded bvh2ang "$T/long.bvh"
    expect_error 1 "bvh2ang: $T/long.bvh:28: "
    [[ "$output" == *"longer than"* ]]
    { head -c 100000000 /dev/zero | tr '\0' '1'; echo; } > "$T/long.txt"
    bounded txt2mat "$T/long.txt"
    expect_error 1 "txt2mat: $T/long.txt:1: "
}

@test "limits: NUL bytes in text input are errors with their line" {
    { sed -n '1,4p' "$DATA/bvh/small.bvh"; printf 'CHANNELS\0 6\n'; } > "$T/nul.bvh"
    bounded bvh2ang "$T/nul.bvh"
    expect_error 1 "bvh2ang: $T/nul.bvh:5: "
    printf '1 2\n3\0 4\n' > "$T/nul.txt"
    bounded txt2mat "$T/nul.txt"
    expect_error 1 "txt2mat: $T/nul.txt:2: "
}

@test "limits: a joint name of 1 MB is refused" {
    { echo HIERARCHY; printf 'ROOT '; head -c 1048576 /dev/zero | tr '\0' 'n'; echo; sed -n '3,$p' "$DATA/bvh/small.bvh"; } > "$T/name.bvh"
    bounded bvh2ang "$T/name.bvh"
    expect_error 1 "bvh2ang: $T/name.bvh:2: "
}

@test "limits: a label of 1 MB is refused by idxbuild" {
    printf '1 0 0\n' | txt2mat -o "$T/v.npy"
    local label
    label=$(head -c 1048576 /dev/zero | tr '\0' 'l')
    printf '%s\t%s\n' "$T/v.npy" "$label" > "$T/list.tsv"
    bounded idxbuild -o "$T/db.idx" -f "$T/list.tsv"
    expect_error 1 "idxbuild: "
    [ ! -e "$T/db.idx" ]
}

@test "limits: an index claiming 2^40 entries is refused before allocation (plain and gzip)" {
    printf '1 0 0\n' | txt2mat -o "$T/v.npy"
    idxbuild -o "$T/db.idx" -l x "$T/v.npy"
    # Patch the entry count (offset 24, u64) and re-sign the header CRC
    # (offset 140, over bytes 0-139), so the count is what gets checked.
    need_python
    "$PY" - "$T/db.idx" "$T/huge.idx" <<'PY'
import struct, sys, zlib
b = bytearray(open(sys.argv[1], 'rb').read())
b[24:32] = struct.pack('<Q', 1 << 40)
b[140:144] = struct.pack('<I', zlib.crc32(bytes(b[:140])) & 0xffffffff)
open(sys.argv[2], 'wb').write(b)
PY
    bounded idxquery "$T/huge.idx" "$T/v.npy"
    expect_error 1 "idxquery: $T/huge.idx: "
    [[ "$output" == *1099511627776* ]]
    gzip -c "$T/huge.idx" > "$T/huge.idx.gz"
    bounded idxeval "$T/huge.idx.gz"
    expect_error 1 "idxeval: $T/huge.idx.gz: "
}
