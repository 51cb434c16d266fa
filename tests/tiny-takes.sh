# tiny-takes.sh - sourced (POSIX sh) by tests/makefile-scale.bats and
# tests/bench/makefile-scale.sh: three tiny BVH takes for libraries of
# many links, where what costs is the route, not the motions.

# A tiny BVH take on stdout: a root and one joint of three rotations, two
# frames (the fewest that scripts/pipeline's drms row accepts), the second
# frame's numbers from $1.
tiny_bvh() {
    printf 'HIERARCHY\nROOT hips\n{\n\tOFFSET 0 0 0\n\tCHANNELS 3 Zrotation Xrotation Yrotation\n'
    printf '\tJOINT chest\n\t{\n\t\tOFFSET 0 1 0\n\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n'
    printf '\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 1 0\n\t\t}\n\t}\n}\n'
    printf 'MOTION\nFrames: 2\nFrame Time: 0.033333\n0 0 0 0 0 0\n%s\n' "$1"
}

# tiny_takes DIR: the takes DIR/a.bvh, DIR/b.bvh and DIR/c.bvh.
tiny_takes() {
    tiny_bvh '0 0 0 10 20 30' > "$1/a.bvh"
    tiny_bvh '0 0 0 -40 5 0' > "$1/b.bvh"
    tiny_bvh '0 0 0 0 0 90' > "$1/c.bvh"
}
