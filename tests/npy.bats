#!/usr/bin/env bats
# The .npy matrix format (lib/base/npy.c, mocapidx-npy(5)): what readers accept
# and reject, streams, limits, and round trips with numpy.  mat2txt is the
# program under test; tests/unit/test_npy checks the library directly.
load common

N="$DATA/npy"

# mat2txt FILE must fail with exit 1 and a one-line message holding $2.
rejects() {
    run mat2txt "$N/$1"
    expect_error 1 "mat2txt: $N/$1: $2"
}

@test "npy: a <f8 2 x 3 array written by numpy.save is read exactly" {
    run mat2txt "$N/f8-2x3.npy"
    expect_status 0
    [ "$output" = $'1 2 3\n4 5 6.5' ]
}

@test "npy: <f4 input is widened to double exactly" {
    run mat2txt "$N/f4-2x3.npy"
    expect_status 0
    [ "$output" = $'1.5 -2 3.25\n0.10000000149011612 0.0010000000474974513 65504' ]
}

@test "npy: a 1-D array is read as 1 x n" {
    run "$UNIT/test_npy" read "$N/1d.npy"
    expect_status 0
    [ "$output" = $'1 x 3: 1 2 3\nend' ]
}

@test "npy: three arrays back to back are read in order, then a clean end" {
    run "$UNIT/test_npy" read "$N/stream3.npy"
    expect_status 0
    [ "$output" = $'1 x 2: 1 2\n2 x 2: 3 4 5 6\n3 x 1: 7 8 9\nend' ]
    run "$UNIT/test_npy" mem "$N/stream3.npy"
    [ "$output" = $'1 x 2: 1 2\n2 x 2: 3 4 5 6\n3 x 1: 7 8 9\nend' ]
}

@test "npy: an empty stream is a clean end for the library, an error for mat2txt" {
    : > "$BATS_TEST_TMPDIR/empty"
    run "$UNIT/test_npy" read "$BATS_TEST_TMPDIR/empty"
    expect_status 0
    [ "$output" = end ]
    run mat2txt "$BATS_TEST_TMPDIR/empty"
    expect_error 1 "The input is empty; a .npy matrix was expected."
}

@test "npy: a 0 x 3 array is read, and prints nothing" {
    run "$UNIT/test_npy" read "$N/empty-0x3.npy"
    [ "$output" = $'0 x 3:\nend' ]
    run mat2txt "$N/empty-0x3.npy"
    expect_status 0
    [ -z "$output" ]
}

@test "npy: a 10^12 x 0 array is refused: each dimension is bounded on its own" {
    run mat2txt "$N/zero-cols.npy"
    expect_error 1 "A 1000000000000 x 0 matrix exceeds the limit of 1073741824 elements."
}

@test "npy: a short input that starts like the magic is a truncated header" {
    printf '\x93NUMPY\x01' > "$BATS_TEST_TMPDIR/short.npy"
    run mat2txt "$BATS_TEST_TMPDIR/short.npy"
    expect_error 1 "The .npy header is truncated."
}

@test "npy: an unknown minor version, a duplicate key and text after the dict are refused" {
    local t=$BATS_TEST_TMPDIR
    # Build a v1.x header by hand: magic, version, HLEN, dict padded to 64.
    mk() {
        local ver=$1 dict=$2 out=$3 pad
        pad=$(( (64 - (10 + ${#dict} + 1) % 64) % 64 ))
        { printf '\x93NUMPY'; printf "$ver"; printf "\\x$(printf %02x $(( (${#dict} + pad + 1) % 256 )))\\x00";
            printf '%s%*s\n' "$dict" "$pad" ''; printf '\0\0\0\0\0\0\xf0\x3f'; } > "$out"
    }
    mk '\x01\x07' "{'descr': '<f8', 'fortran_order': False, 'shape': (1, 1), }" "$t/v17.npy"
    run mat2txt "$t/v17.npy"
    expect_error 1 "version 1.7 is not supported (expected 1.0, 2.0 or 3.0)"
    mk '\x01\x00' "{'descr': '<f8', 'descr': '<f8', 'fortran_order': False, 'shape': (1, 1), }" "$t/dup.npy"
    run mat2txt "$t/dup.npy"
    expect_error 1 "The .npy header names the key 'descr' twice."
    mk '\x01\x00' "{'descr': '<f8', 'fortran_order': False, 'shape': (1, 1), } junk" "$t/junk.npy"
    run mat2txt "$t/junk.npy"
    expect_error 1 "The .npy header has text after its dictionary: 'junk"
    # The same builder makes a valid file, so the three refusals are real.
    mk '\x01\x00' "{'descr': '<f8', 'fortran_order': False, 'shape': (1, 1), }" "$t/ok.npy"
    run mat2txt "$t/ok.npy"
    expect_status 0
    [ "$output" = 1 ]
}

@test "npy: gzip-compressed .npy is inflated transparently (file and stdin)" {
    run mat2txt "$N/f8-2x3.npy.gz"
    expect_status 0
    [ "$output" = $'1 2 3\n4 5 6.5' ]
    run sh -c "mat2txt < '$N/f8-2x3.npy.gz'"
    [ "$output" = $'1 2 3\n4 5 6.5' ]
}

@test "npy: a truncated gzip stream is an error" {
    rejects truncated.npy.gz "The gzip data is truncated"
}

@test "npy: gzip members back to back are one stream, as gzip -dc reads them" {
    local T=$BATS_TEST_TMPDIR
    head -c 100 "$N/stream3.npy" | gzip -c > "$T/two.gz"
    tail -c +101 "$N/stream3.npy" | gzip -c >> "$T/two.gz"
    run "$UNIT/test_npy" read "$T/two.gz"
    expect_status 0
    [ "$output" = $'1 x 2: 1 2\n2 x 2: 3 4 5 6\n3 x 1: 7 8 9\nend' ]
    # an empty member between two others changes nothing
    { head -c 100 "$N/stream3.npy" | gzip -c; printf '' | gzip -c; tail -c +101 "$N/stream3.npy" | gzip -c; } > "$T/three.gz"
    run sh -c "'$UNIT/test_npy' read - < '$T/three.gz'"
    [ "$output" = $'1 x 2: 1 2\n2 x 2: 3 4 5 6\n3 x 1: 7 8 9\nend' ]
}

@test "npy: bytes after the last gzip member are an error, not ignored" {
    local T=$BATS_TEST_TMPDIR
    { cat "$N/f8-2x3.npy.gz"; printf 'junk'; } > "$T/junk.gz"
    run mat2txt "$T/junk.gz"
    expect_status 1
    [[ "$output" == *"mat2txt: $T/junk.gz: Array 2 of the stream: The gzip data is followed by bytes that are not gzip data."* ]]
    # a lone 0x1f after a member is not the start of one either
    { cat "$N/f8-2x3.npy.gz"; printf '\037'; } > "$T/one.gz"
    run mat2txt "$T/one.gz"
    expect_status 1
    [[ "$output" == *"mat2txt: $T/one.gz: Array 2 of the stream: The gzip data is followed by bytes that are not gzip data."* ]]
}

@test "npy: a gzip stream whose CRC or length disagrees is corrupt, with zlib's reason" {
    local T=$BATS_TEST_TMPDIR size
    cp "$N/f8-2x3.npy.gz" "$T/crc.gz"
    size=$(wc -c < "$T/crc.gz")
    # flip the first byte of the CRC-32 in the 8-byte trailer
    printf '\377' | dd of="$T/crc.gz" bs=1 seek=$((size - 8)) conv=notrunc status=none
    cmp -s "$T/crc.gz" "$N/f8-2x3.npy.gz" && skip "the CRC byte was already 0xff"
    run mat2txt "$T/crc.gz"
    expect_error 1 "mat2txt: $T/crc.gz: The gzip data is corrupt: incorrect data check."
    # a header that is gzip's magic and then nonsense
    printf '\037\213\377\377\377\377\377\377\377\377' > "$T/hdr.gz"
    run mat2txt "$T/hdr.gz"
    expect_error 1 "mat2txt: $T/hdr.gz: The gzip data is corrupt: unknown compression method."
}

@test "npy: files of zero, one and two bytes are read as plain data, whatever they hold" {
    local T=$BATS_TEST_TMPDIR
    : > "$T/empty.npy"
    run mat2txt "$T/empty.npy"
    expect_error 1 "mat2txt: $T/empty.npy: The input is empty; a .npy matrix was expected."
    printf '\037' > "$T/one.npy"
    run mat2txt "$T/one.npy"
    expect_status 1
    [[ "$output" == "mat2txt: $T/one.npy: "* ]]
    [[ "$output" != *gzip* ]]
    printf '\037\213' > "$T/magic.npy"
    run mat2txt "$T/magic.npy"
    expect_error 1 "mat2txt: $T/magic.npy: The gzip data is truncated (unexpected end of file)."
}

@test "npy: key order, quotes, spacing and Python 2 'L' suffixes are accepted" {
    for f in keys-shape-first keys-nospace keys-dquote keys-py2-long keys-trailing-comma-shape; do
        run mat2txt "$N/$f.npy"
        expect_status 0
        [ "$output" = $'1 2 3\n4 5 6.5' ] || { echo "$f: $output"; return 1; }
    done
}

@test "npy: version 2.0 headers (numpy's for huge headers) are accepted" {
    run mat2txt "$N/v2.npy"
    expect_status 0
    [ "$output" = $'1 2 3\n4 5 6.5' ]
}

@test "npy: another dtype is rejected, naming it" {
    rejects i4.npy "The array's dtype '<i4' is not supported; expected '<f8' or '<f4'."
    rejects be-f8.npy "The array's dtype '>f8' is not supported"
}

@test "npy: fortran_order True is rejected" {
    rejects fortran.npy "The array is in Fortran order; only C order is supported"
}

@test "npy: 3-D and 0-D shapes are rejected" {
    rejects 3d.npy "The array has 3 dimensions; only 1-D and 2-D arrays are supported."
    rejects 0d.npy "The array is 0-dimensional (a scalar); a matrix is expected."
}

@test "npy: a truncated body says how many values arrived" {
    rejects truncated-body.npy "The array is truncated: its header promises 2 x 3 values but only 5 follow."
}

@test "npy: a truncated header or preamble is an error" {
    rejects truncated-header.npy "The .npy header is truncated."
    rejects truncated-preamble.npy "The .npy header is truncated."
}

@test "npy: NaN and infinity are rejected with their position" {
    rejects nan.npy "The array holds NaN at row 1, column 0 (counting from 0)."
    rejects inf.npy "The array holds an infinity at row 0, column 1 (counting from 0)."
    rejects nan-f4.npy "The array holds NaN at row 0, column 0"
}

@test "npy: bad magic and text input are rejected" {
    rejects bad-magic.npy 'This is not a .npy array (no \x93NUMPY magic at its start).'
    rejects text.npy 'This is not a .npy array'
}

@test "npy: an unknown format version is rejected" {
    rejects v4.npy "The .npy format version 4.0 is not supported"
}

@test "npy: a header without 'shape' or with an unknown key is rejected" {
    rejects keys-missing-shape.npy "The .npy header lacks 'shape'."
    rejects keys-unknown.npy "The .npy header has an unknown key 'x'."
}

@test "npy: a header claiming 10^9 x 10^9 is refused before allocation" {
    rejects huge.npy "A 1000000000 x 1000000000 matrix exceeds the limit of 1073741824 elements."
    rejects over-limit.npy "A 32768 x 32769 matrix exceeds the limit"
}

@test "npy: a claim at the limit with 3 values present reports the truncation" {
    rejects limit.npy "The array is truncated: its header promises 32768 x 32768 values but only 3 follow."
    run "$UNIT/test_npy" bigclaim
    expect_status 0 "ok: huge claims refused"
}

@test "npy: header parser accepts the variants and rejects the defects" {
    run "$UNIT/test_npy" header "{'descr': '<f4', 'fortran_order': False, 'shape': (7,), }"
    [ "$output" = "1 7 f4" ]
    run "$UNIT/test_npy" header "  {  'shape' : ( 4 , 5 ) , 'descr':'<f8' ,'fortran_order':False }  "
    [ "$output" = "4 5 f8" ]
    run "$UNIT/test_npy" header "{'descr': '<f8', 'fortran_order': False, 'shape': (), }"
    expect_status 1 "0-dimensional"
    run "$UNIT/test_npy" header "{'descr': '<f8', 'fortran_order': True, 'shape': (2, 2), }"
    expect_status 1 "Fortran order"
    run "$UNIT/test_npy" header "{'descr': '<f8', 'fortran_order': 0, 'shape': (2, 2), }"
    expect_status 1 "neither True nor False"
    run "$UNIT/test_npy" header "{'descr': '<f8', 'fortran_order': False, 'shape': (-2, 2), }"
    expect_status 1 "'shape' is malformed"
    run "$UNIT/test_npy" header "{'descr': [('a', '<f8')], 'fortran_order': False, 'shape': (2,), }"
    expect_status 1 "'descr' is not a string"
    run "$UNIT/test_npy" header "['descr', '<f8']"
    expect_status 1 "not a dictionary"
    run "$UNIT/test_npy" header "{'descr': '<f8' 'fortran_order': False, 'shape': (2,)}"
    expect_status 1 "malformed"
    run "$UNIT/test_npy" header "{'descr': '<f8', 'fortran_order': False, 'shape': (2, 3, 4, 5), }"
    expect_status 1 "The array has 4 dimensions"
}

@test "npy: the writer's header layout and bit-exact round trips of awkward values" {
    run "$UNIT/test_npy" roundtrip
    expect_status 0 "ok: 11 arrays round-tripped"
}

@test "npy: txt2mat output is byte-identical to numpy.save of the same values" {
    printf '1 2 3\n4 5 6.5\n' | txt2mat > "$BATS_TEST_TMPDIR/ours.npy"
    cmp "$BATS_TEST_TMPDIR/ours.npy" "$N/f8-2x3.npy"
}

@test "npy: with numpy, numpy.save output feeds our tools exactly" {
    need_numpy
    "$PYTHON" - "$BATS_TEST_TMPDIR" <<'PY'
import sys, numpy as np
rng = np.random.default_rng(5)
a = rng.standard_normal((37, 93)) * 10.0 ** rng.integers(-30, 30, (37, 93))
b = rng.standard_normal(11).astype('<f4')
with open(sys.argv[1] + '/s.npy', 'wb') as f:
    np.save(f, a)
    np.save(f, b)
np.savetxt(sys.argv[1] + '/want.txt', a, fmt='%.17g')
PY
    mat2txt "$BATS_TEST_TMPDIR/s.npy" > "$BATS_TEST_TMPDIR/got.txt"
    [ "$(sed -n 38p "$BATS_TEST_TMPDIR/got.txt")" = "" ]
    head -n 37 "$BATS_TEST_TMPDIR/got.txt" | cmp - "$BATS_TEST_TMPDIR/want.txt"
    [ "$(sed -n 39p "$BATS_TEST_TMPDIR/got.txt" | wc -w)" -eq 11 ]
}

@test "npy: with numpy, our output loads with numpy.load, equal bit for bit" {
    need_numpy
    printf '1 2 3\n4 5 6.5\n\n0.1 -0 1e-310\n' | txt2mat -s > "$BATS_TEST_TMPDIR/ours.npy"
    run "$PYTHON" -c '
import sys, numpy as np
with open(sys.argv[1], "rb") as f:
        a = np.load(f); b = np.load(f)
        assert f.read() == b""
assert a.dtype == np.dtype("<f8") and a.shape == (2, 3)
assert (a == [[1, 2, 3], [4, 5, 6.5]]).all()
assert b.shape == (1, 3) and b[0, 0] == 0.1 and np.signbit(b[0, 1]) and b[0, 2] == 1e-310
print("ok")' "$BATS_TEST_TMPDIR/ours.npy"
    expect_status 0
    [ "$output" = ok ]
}
