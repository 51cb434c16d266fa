#!/usr/bin/env bats
# faults.bats - failures of the machine around the tools: a read error in
# the middle of a stream, a full disk, a closed pipe, and idxbuild killed
# at random moments (the previous index must survive every time).
load common

setup() {
    # LD_PRELOAD splits at spaces, so the shim goes by name, found in
    # LD_LIBRARY_PATH (split at colons only): a build path may hold a space.
    SHIMDIR="$MOCAPIDX_BUILDDIR/tests/faults"
    # A sanitizer runtime must come first; the shim is preloaded after it.
    export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}verify_asan_link_order=0"
    T=$BATS_TEST_TMPDIR
}

# A 4 x 3 matrix of unit rows and a BVH fixture, built with our own tools.
make_inputs() {
    printf '1 0 0\n0 1 0\n0 0 1\n0.6 0.8 0\n' | txt2mat -o "$T/m.npy"
    BVH="$DATA/bvh/small.bvh"
}

# Run a command with read() failing after $1 bytes.
with_read_error() {
    local after=$1; shift
    run env LD_PRELOAD=libfailread.so LD_LIBRARY_PATH="$SHIMDIR${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}" \
        FAILREAD_AFTER="$after" "$@"
}

@test "faults: a read error mid-stream is an error, not a short matrix (npy readers)" {
    make_inputs
    for p in mat2txt somtrain pcavec; do
        with_read_error 100 "$p" "$T/m.npy"
        expect_error 1 "$p: $T/m.npy: Read error: Input/output error." || return 1
    done
}

@test "faults: a read error mid-stream in gzip input is an error" {
    make_inputs
    gzip -c "$T/m.npy" > "$T/m.npy.gz"
    with_read_error 40 mat2txt "$T/m.npy.gz"
    expect_error 1 "Read error: Input/output error."
}

@test "faults: a read error in the middle of large gzip input is an error at its line" {
    local i
    {
        sed -n '1,/^MOTION/p' "$DATA/bvh/small.bvh"
        echo "Frames: 40000"
        echo "Frame Time: 0.008333"
        awk 'BEGIN { srand(2); for (i = 0; i < 40000; i++) { s = "";
                 for (j = 0; j < 15; j++) s = s sprintf(" %.4f", (rand() - 0.5) * 360); print substr(s, 2) } }'
    } | gzip -1 > "$T/big.bvh.gz"
    with_read_error 200000 bvh2ang -o "$T/big.npy" "$T/big.bvh.gz"
    expect_status 1
    [[ "$output" =~ ^"bvh2ang: $T/big.bvh.gz:"[0-9]+": Read error: Input/output error."$ ]]
    [ ! -e "$T/big.npy" ]
}

@test "faults: a read error in the middle of a BVH file names the line" {
    make_inputs
    local size
    size=$(wc -c < "$BVH")
    with_read_error $((size / 2)) bvh2ang "$BVH"
    expect_error 1 "bvh2ang: $BVH:"
    [[ "$output" == *"Read error: Input/output error."* ]]
}

@test "faults: a read error in a text matrix is an error" {
    printf '1 2 3\n4 5 6\n7 8 9\n' > "$T/m.txt"
    with_read_error 8 txt2mat "$T/m.txt"
    expect_error 1 "txt2mat: $T/m.txt:"
}

@test "faults: writing to a full disk is reported, exit 1, for every program" {
    [ -w /dev/full ] || skip "no /dev/full"
    make_inputs
    local bvh m   # quoted for bash -c: a path may hold a space
    printf -v bvh '%q' "$BVH"
    printf -v m '%q' "$T/m.npy"
    local cmds=(
        "bvh2ang $bvh"
        "mat2txt $m"
        "txt2mat $m.txt"
        "somtrain -x 2 -y 2 $m"
        "pcavec $m"
    )
    mat2txt "$T/m.npy" > "$T/m.npy.txt"
    for c in "${cmds[@]}"; do
        run bash -c "$c > /dev/full"
        expect_error 1 "No space left on device" || { echo "command: $c"; return 1; }
        run bash -c "$c -o /dev/full"
        expect_error 1 "No space left on device" || { echo "command: $c -o /dev/full"; return 1; }
    done
}

@test "faults: a closed pipe ends a filter quietly (SIGPIPE), as Unix filters do" {
    need_cmu
    run bash -c 'bvh2ang "$0" | head -c 100 > /dev/null; echo "status ${PIPESTATUS[0]}"' "$CMU/01_01.bvh.gz"
    [[ "$output" == "status 141" || "$output" == "status 0" ]] || { echo "$output"; return 1; }
    run bash -c 'bvh2ang "$0" 2>&1 >/dev/null | head -c 0; bvh2ang "$0" | head -c 10 >/dev/null' "$CMU/01_01.bvh.gz"
    [ -z "$output" ]
}

@test "faults: with SIGPIPE ignored, a closed pipe is a write error, exit 1" {
    need_cmu
    run bash -c 'trap "" PIPE; bvh2ang "$0" 2>"$1" | head -c 100 >/dev/null; echo "status ${PIPESTATUS[0]}"' \
        "$CMU/01_01.bvh.gz" "$T/err"
    [ "$output" = "status 1" ]
    grep -q "Broken pipe" "$T/err"
}

@test "faults: idxbuild killed at 200 random moments never damages the previous index" {
    # 300 vector files make a build long enough to be interrupted.
    local i n=300
    mkdir -p "$T/v"
    for ((i = 0; i < n; i++)); do
        printf '%d 1 %d 2\n' "$i" "$((i % 7))"
    done > "$T/rows.txt"
    txt2mat -o "$T/rows.npy" "$T/rows.txt"
    # One file per row: split with our own tools, no python needed.
    for ((i = 1; i <= n; i++)); do
        sed -n "${i}p" "$T/rows.txt" | txt2mat -o "$T/v/m$i.npy"
    done
    idxbuild -o "$T/old.idx" -l old "$T/v/m1.npy" "$T/v/m2.npy"
    cp "$T/old.idx" "$T/db.idx"
    idxbuild -o "$T/new.idx" -l new "$T"/v/*.npy
    local kills=0 old=0 new=0 bad=0
    for ((i = 0; i < 200; i++)); do
        cp "$T/old.idx" "$T/db.idx"
        idxbuild -o "$T/db.idx" -l new "$T"/v/*.npy &
        local pid=$!
        sleep "0.00$((RANDOM % 10))$((RANDOM % 10))"
        kill -9 "$pid" 2>/dev/null && kills=$((kills + 1))
        wait "$pid" 2>/dev/null || true
        if cmp -s "$T/db.idx" "$T/old.idx"; then old=$((old + 1))
        elif cmp -s "$T/db.idx" "$T/new.idx"; then new=$((new + 1))
        else bad=$((bad + 1)); fi
    done
    local left
    left=$(find "$T" -maxdepth 1 -name '.db.idx.*' | wc -l)
    echo "# 200 runs: $kills killed, $old left the old index, $new completed, $bad damaged, $left temporary files left" >&3
    [ "$bad" -eq 0 ]
    # A later run is not tripped by the temporary files SIGKILL left behind.
    idxbuild -o "$T/db.idx" -l new "$T"/v/*.npy
    cmp "$T/db.idx" "$T/new.idx"
}
