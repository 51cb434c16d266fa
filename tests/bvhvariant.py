#!/usr/bin/env python3
"""bvhvariant.py - write a transformed copy of a BVH take, deterministically.

Usage: bvhvariant.py [OPTION]... INPUT [OUTPUT]

Reads INPUT (a BVH file, plain or gzip; '-' for standard input) and writes
OUTPUT (default: standard output) as plain BVH, the same motion with these
changes, applied in this order whatever the order of the options:

  --mirror            mirror the take left-right: the x axis (horizontal
                      whether y or z is up) is negated in every OFFSET (End
                      Sites included) and Xposition value, every Yrotation
                      and Zrotation angle is negated (M R M with M the
                      reflection), and the joints' sides are swapped in
                      their names (Left/Right, left/right, a leading L/R or
                      l/r before a capital, a final _L/_R, " L "/" R "), so
                      the actor's left limbs become the right ones.
  --rename CONV       rename the joints of a CMU BVH skeleton (Hips,
                      LHipJoint, LeftUpLeg ... as in ../shared/data/cmu) to
                      convention CONV: cmu (unchanged), asf (CMU's ASF names:
                      root, lfemur, ltibia, lfoot, lhumerus, lradius, lwrist,
                      lhand ...), daz (DAZ/Poser: hip, lThigh, lShin, lFoot,
                      lCollar, lShldr, lForeArm, lHand ...), mb
                      (MotionBuilder/Bandai: Hips, UpperLeg_L, LowerLeg_L,
                      Foot_L, Shoulder_L, UpperArm_L, LowerArm_L, Hand_L ...),
                      mixamo (mixamorig:Hips, mixamorig:LeftUpLeg ...), bip
                      (3ds Max biped: "Bip01 Pelvis", "Bip01 L Thigh" ...).
                      A joint the convention does not name is an error.
  --turn DEG          turn the whole take by DEG degrees about the vertical
                      axis (see --up): the ROOT's rotation R becomes T R and
                      its position p becomes T p, with T the turn, the new
                      rotation written back as Euler angles in the ROOT's
                      own channel order (it needs three rotation channels
                      about three different axes).
  --scale K           multiply every OFFSET (End Sites included) and every
                      position channel value by K (2.54: inches to cm).
  --fps N             resample to N frames per second by keeping every k-th
                      frame, k = (file rate) / N, which must be a whole
                      number within 1e-3 (120 -> 30: every 4th frame); the
                      Frame Time becomes k times the file's.
  --static-root       add a ROOT 'joint_Root' above the old ROOT, with six
                      channels holding the same values in every frame (a
                      translation of 10 0 -20 and a turn of 30 degrees about
                      the vertical axis), as Bandai-Namco's files have.
  --six-channels      give every joint that lacks them position channels,
                      holding its OFFSET in every frame (Xposition
                      Yposition Zposition before its rotation channels), as
                      exporters that give every joint six channels write.
  --z-up              add a ROOT 'z_up' above everything (after
                      --static-root), one Xrotation channel of 90 degrees in
                      every frame: a y-up take becomes z-up, the same motion.
  --up y|z            the file's vertical axis for --turn and --static-root
                      (default y).

Values that are not changed are copied as the input wrote them; changed
values are written with Python's shortest round-trip repr.  Only the
standard library is used (no numpy).  Exit status 0, 1 on bad input, 2 on a
usage error; errors are one line on standard error.

Used by tests/bvh2pos.bats for the skeleton-independence tests, and meant
for cross-source evaluation: e.g.
    bvhvariant.py --rename daz --scale 2.54 --fps 30 01_01.bvh.gz 01_01-daz.bvh
"""
import argparse
import gzip
import io
import math
import sys

PROG = "bvhvariant.py"

_SIDES = {
    # CMU BVH name: (asf, daz, mb, mixamo, bip); None = keep the CMU name.
    "Hips": ("root", "hip", "Hips", "Hips", "Bip01 Pelvis"),
    "LHipJoint": ("lhipjoint", "lButtock", "HipJoint_L", "LeftHipJoint", "Bip01 L Hip"),
    "LeftUpLeg": ("lfemur", "lThigh", "UpperLeg_L", "LeftUpLeg", "Bip01 L Thigh"),
    "LeftLeg": ("ltibia", "lShin", "LowerLeg_L", "LeftLeg", "Bip01 L Calf"),
    "LeftFoot": ("lfoot", "lFoot", "Foot_L", "LeftFoot", "Bip01 L Foot"),
    "LeftToeBase": ("ltoes", "lToe", "Toes_L", "LeftToeBase", "Bip01 L Toe0"),
    "RHipJoint": ("rhipjoint", "rButtock", "HipJoint_R", "RightHipJoint", "Bip01 R Hip"),
    "RightUpLeg": ("rfemur", "rThigh", "UpperLeg_R", "RightUpLeg", "Bip01 R Thigh"),
    "RightLeg": ("rtibia", "rShin", "LowerLeg_R", "RightLeg", "Bip01 R Calf"),
    "RightFoot": ("rfoot", "rFoot", "Foot_R", "RightFoot", "Bip01 R Foot"),
    "RightToeBase": ("rtoes", "rToe", "Toes_R", "RightToeBase", "Bip01 R Toe0"),
    "LowerBack": ("lowerback", "abdomen", "Waist", "Spine", "Bip01 Spine"),
    "Spine": ("upperback", "abdomen2", "Spine", "Spine1", "Bip01 Spine1"),
    "Spine1": ("thorax", "chest", "Chest", "Spine2", "Bip01 Spine2"),
    "Neck": ("lowerneck", "neckLower", "Neck", "Neck", "Bip01 Neck"),
    "Neck1": ("upperneck", "neckUpper", "Neck1", "Neck1", "Bip01 Neck1"),
    "Head": ("head", "head", "Head", "Head", "Bip01 Head"),
    "LeftShoulder": ("lclavicle", "lCollar", "Shoulder_L", "LeftShoulder", "Bip01 L Clavicle"),
    "LeftArm": ("lhumerus", "lShldr", "UpperArm_L", "LeftArm", "Bip01 L UpperArm"),
    "LeftForeArm": ("lradius", "lForeArm", "LowerArm_L", "LeftForeArm", "Bip01 L Forearm"),
    "LeftHand": ("lwrist", "lHand", "Hand_L", "LeftHand", "Bip01 L Hand"),
    "LeftFingerBase": ("lhand", "lCarpal1", "FingerBase_L", "LeftHandIndex0", "Bip01 L Finger0"),
    "LeftHandIndex1": ("lfingers", "lIndex1", "Index1_L", "LeftHandIndex1", "Bip01 L Finger01"),
    "LThumb": ("lthumb", "lThumb1", "Thumb_L", "LeftHandThumb1", "Bip01 L Finger1"),
    "RightShoulder": ("rclavicle", "rCollar", "Shoulder_R", "RightShoulder", "Bip01 R Clavicle"),
    "RightArm": ("rhumerus", "rShldr", "UpperArm_R", "RightArm", "Bip01 R UpperArm"),
    "RightForeArm": ("rradius", "rForeArm", "LowerArm_R", "RightForeArm", "Bip01 R Forearm"),
    "RightHand": ("rwrist", "rHand", "Hand_R", "RightHand", "Bip01 R Hand"),
    "RightFingerBase": ("rhand", "rCarpal1", "FingerBase_R", "RightHandIndex0", "Bip01 R Finger0"),
    "RightHandIndex1": ("rfingers", "rIndex1", "Index1_R", "RightHandIndex1", "Bip01 R Finger01"),
    "RThumb": ("rthumb", "rThumb1", "Thumb_R", "RightHandThumb1", "Bip01 R Finger1"),
}
CONVENTIONS = ("cmu", "asf", "daz", "mb", "mixamo", "bip")


def fail(msg, status=1):
    """Print one error line and exit."""
    sys.stderr.write("%s: %s\n" % (PROG, msg))
    sys.exit(status)


def swap_side(name):
    """name with its side (left/right) swapped, by the first rule that
    applies (see --mirror); a name without a side is kept."""
    for a, b in (("Left", "Right"), ("left", "right")):
        if a in name or b in name:
            return name.replace(a, "\0").replace(b, a).replace("\0", b)
    if len(name) > 1 and name[0] in "LRlr" and name[1].isupper():
        return {"L": "R", "R": "L", "l": "r", "r": "l"}[name[0]] + name[1:]
    if name[-2:] in ("_L", "_R"):
        return name[:-1] + {"L": "R", "R": "L"}[name[-1]]
    for a, b in ((" L ", " R "),):
        if a in name or b in name:
            return name.replace(a, "\0").replace(b, a).replace("\0", b)
    return name


def mirror(joints, roots, frames):
    """Reflect the take in x and swap the joints' sides."""
    def walk(j):
        j.offset = [num(-float(j.offset[0]))] + j.offset[1:]
        for c in j.children:
            walk(c)
    for r in roots:
        walk(r)
    for j in joints:
        j.name = swap_side(j.name)
        for n, ch in enumerate(j.channels):
            if ch in ("Xposition", "Yrotation", "Zrotation"):
                for f in frames:
                    f[j.first + n] = num(-float(f[j.first + n]))


def rename(name, conv):
    """The name of CMU joint `name` in convention conv."""
    if conv == "cmu":
        return name
    if name not in _SIDES:
        fail("the joint '%s' is not a CMU BVH joint, so --rename %s cannot rename it." % (name, conv))
    new = _SIDES[name][CONVENTIONS.index(conv) - 1]
    return "mixamorig:" + new if conv == "mixamo" else new


class Joint:
    """One ROOT/JOINT (or End Site, name None) of the hierarchy."""

    def __init__(self, name, parent):
        self.name, self.parent = name, parent
        self.offset = ["0", "0", "0"]
        self.channels = []          # channel names, file order
        self.children = []
        self.first = 0              # first column in a frame line


def parse(text):
    """Parse BVH text into (roots, joints in file order, frame time token,
    frames as lists of tokens)."""
    toks = text.split()
    pos, roots, joints, stack = 0, [], [], []

    def need(n):
        if pos + n > len(toks):
            fail("the file ends inside its HIERARCHY.")

    if not toks or toks[0] != "HIERARCHY":
        fail("the input does not start with HIERARCHY.")
    pos = 1
    ncol = 0
    while pos < len(toks) and toks[pos] != "MOTION":
        t = toks[pos]
        if t in ("ROOT", "JOINT"):
            need(2)
            # A joint name may hold spaces: it runs up to the '{'.
            end = pos + 1
            while end < len(toks) and toks[end] != "{":
                end += 1
            j = Joint(" ".join(toks[pos + 1:end]), stack[-1] if stack else None)
            (stack[-1].children if stack else roots).append(j)
            joints.append(j)
            stack.append(j)
            pos = end + 1
        elif t == "End":
            j = Joint(None, stack[-1])
            stack[-1].children.append(j)
            stack.append(j)
            pos += 3                # End Site {
        elif t == "OFFSET":
            need(4)
            stack[-1].offset = toks[pos + 1:pos + 4]
            pos += 4
        elif t == "CHANNELS":
            n = int(toks[pos + 1])
            stack[-1].channels = toks[pos + 2:pos + 2 + n]
            stack[-1].first = ncol
            ncol += n
            pos += 2 + n
        elif t == "}":
            stack.pop()
            pos += 1
        else:
            fail("unexpected '%s' in the HIERARCHY." % t)
    if pos + 6 > len(toks) or toks[pos + 1] != "Frames:" or toks[pos + 3:pos + 5] != ["Frame", "Time:"]:
        fail("expected MOTION, Frames: N, Frame Time: T.")
    nframes, ftime = int(toks[pos + 2]), toks[pos + 5]
    data = toks[pos + 6:]
    if len(data) < nframes * ncol:
        fail("the file has %d numbers of frames, expected %d." % (len(data), nframes * ncol))
    frames = [data[i * ncol:(i + 1) * ncol] for i in range(nframes)]
    return roots, joints, ftime, frames


def num(x):
    """A changed value as text."""
    return repr(float(x)) if x != 0 else "0"


def axis_matrix(axis, deg):
    """The rotation matrix about axis 0/1/2 by deg degrees (right-handed)."""
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    m = [[1.0 if i == j else 0.0 for j in range(3)] for i in range(3)]
    y, z = (axis + 1) % 3, (axis + 2) % 3
    m[y][y], m[y][z], m[z][y], m[z][z] = c, -s, s, c
    return m


def mul(a, b):
    """3 x 3 matrix product."""
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def euler(axes, r):
    """Angles (degrees) a, b, c with r = R_axes[0](a) R_axes[1](b) R_axes[2](c),
    for three different axes."""
    i, j, k = axes
    s = 1.0 if (j - i) % 3 == 1 else -1.0
    b = math.asin(max(-1.0, min(1.0, s * r[i][k])))
    a = math.atan2(-s * r[j][k], r[k][k])
    c = math.atan2(-s * r[i][j], r[i][i])
    return [math.degrees(a), math.degrees(b), math.degrees(c)]


def turn(root, frames, deg, up):
    """Turn the take by deg about the vertical axis up (1 or 2)."""
    rot = [(n, "XYZ".index(ch[0])) for n, ch in enumerate(root.channels) if ch.endswith("rotation")]
    if len(rot) != 3 or len(set(a for _, a in rot)) != 3:
        fail("--turn needs the ROOT to have three rotation channels about three axes.")
    t = axis_matrix(up, deg)
    axes = [a for _, a in rot]
    for f in frames:
        r = [[1.0 if i == j else 0.0 for j in range(3)] for i in range(3)]
        for n, a in rot:
            r = mul(r, axis_matrix(a, float(f[root.first + n])))
        for (n, _), v in zip(rot, euler(axes, mul(t, r))):
            f[root.first + n] = num(v)
        pos = {}
        for n, ch in enumerate(root.channels):
            if ch.endswith("position"):
                pos["XYZ".index(ch[0])] = n
        p = [float(f[root.first + pos[a]]) if a in pos else float(root.offset[a]) for a in range(3)]
        q = [sum(t[i][k] * p[k] for k in range(3)) for i in range(3)]
        for a, n in pos.items():
            f[root.first + n] = num(q[a])


def scale(joints, roots, frames, k):
    """Multiply offsets and position values by k."""
    def walk(j):
        j.offset = [num(float(v) * k) for v in j.offset]
        for c in j.children:
            walk(c)
    for r in roots:
        walk(r)
    for j in joints:
        for n, ch in enumerate(j.channels):
            if ch.endswith("position"):
                for f in frames:
                    f[j.first + n] = num(float(f[j.first + n]) * k)


def write(out, roots, ftime, frames, cols):
    """Write the hierarchy and the frames (columns taken in order cols)."""
    def block(j, depth):
        ind = "\t" * depth
        if j.name is None:
            out.write("%sEnd Site\n%s{\n" % (ind, ind))
        else:
            out.write("%s%s %s\n%s{\n" % (ind, "ROOT" if depth == 0 else "JOINT", j.name, ind))
        out.write("%s\tOFFSET %s\n" % (ind, " ".join(j.offset)))
        if j.name is not None:
            out.write("%s\tCHANNELS %d %s\n" % (ind, len(j.channels), " ".join(j.channels)))
        for c in j.children:
            block(c, depth + 1)
        out.write("%s}\n" % ind)
    out.write("HIERARCHY\n")
    for r in roots:
        block(r, 0)
    out.write("MOTION\nFrames: %d\nFrame Time: %s\n" % (len(frames), ftime))
    for f in frames:
        out.write(" ".join(f[c] if isinstance(c, int) else c(f) for c in cols) + "\n")


def main():
    ap = argparse.ArgumentParser(prog=PROG, description="Write a transformed copy of a BVH take.")
    ap.add_argument("--rename", choices=CONVENTIONS)
    ap.add_argument("--mirror", action="store_true")
    ap.add_argument("--turn", type=float)
    ap.add_argument("--scale", type=float)
    ap.add_argument("--fps", type=float)
    ap.add_argument("--static-root", action="store_true")
    ap.add_argument("--six-channels", action="store_true")
    ap.add_argument("--z-up", action="store_true")
    ap.add_argument("--up", choices=("y", "z"), default="y")
    ap.add_argument("input")
    ap.add_argument("output", nargs="?")
    a = ap.parse_args()
    try:
        if a.input == "-":
            raw = sys.stdin.buffer.read()
        else:
            with open(a.input, "rb") as fh:
                raw = fh.read()
        if raw[:2] == b"\x1f\x8b":
            raw = gzip.decompress(raw)
        text = raw.decode("utf-8")
    except (OSError, UnicodeDecodeError, EOFError) as e:
        fail("cannot read %s: %s." % (a.input, e))
    roots, joints, ftime, frames = parse(text)
    up = 1 if a.up == "y" else 2
    if a.mirror:
        mirror(joints, roots, frames)
    if a.rename:
        for j in joints:
            j.name = rename(j.name, a.rename)
    if a.turn is not None:
        turn(roots[0], frames, a.turn, up)
    if a.scale is not None:
        scale(joints, roots, frames, a.scale)
    if a.fps is not None:
        rate = 1.0 / float(ftime)
        k = round(rate / a.fps)
        if k < 1 or abs(rate / a.fps - k) > 1e-3 * k:
            fail("cannot resample %g frames per second to %g by keeping every k-th frame." % (rate, a.fps))
        frames = frames[::k]
        ftime = num(float(ftime) * k)
    # Output columns: by default each frame's own, in order; added channels
    # are constants.
    cols = []
    for j in joints:
        add = a.six_channels and j.parent is not None and not any(c.endswith("position") for c in j.channels)
        if add:
            cols += list(j.offset)
        cols += list(range(j.first, j.first + len(j.channels)))
        if add:
            j.channels = ["Xposition", "Yposition", "Zposition"] + j.channels
    if a.static_root:
        old = roots[0]
        top = Joint("joint_Root", None)
        top.channels = ["Xposition", "Yposition", "Zposition", "Zrotation", "Xrotation", "Yrotation"]
        top.children = [old]
        old.parent = top
        roots[0] = top
        const = ["10", "0", "-20", "0", "0", "0"] if up == 1 else ["10", "20", "0", "0", "0", "0"]
        const[3 + [2, 0, 1].index(up)] = "30"
        cols = const + cols
    if a.z_up:
        top = Joint("z_up", None)
        top.channels = ["Xrotation"]
        top.children = [roots[0]]
        roots[0].parent = top
        roots[0] = top
        cols = ["90"] + cols
    out = open(a.output, "w") if a.output else sys.stdout
    with io.StringIO() as buf:
        write(buf, roots, ftime, frames, [c if isinstance(c, int) else (lambda f, v=c: v) for c in cols])
        out.write(buf.getvalue())
    if a.output:
        out.close()


if __name__ == "__main__":
    main()
