#!/usr/bin/env python3
"""bvhfk.py - compare the joint positions of BVH files (tests/anim2bvh.bats).

    bvhfk.py [--tol REL] A.bvh B.bvh [A2.bvh B2.bvh ...]

Forward kinematics from the BVH text alone (numpy, nothing of mocapidx): a
joint's rotation is the product of its rotation channels in the order its
CHANNELS line lists them (R = R1 R2 R3, angles in degrees); its
translation is its OFFSET, or its position channels where it has them (they
replace the OFFSET, as assimp's BVH reader has it); world position =
parent position + parent rotation x translation.

Every joint of A must be in B under the same name, the frame counts must
agree, and the largest distance between a joint's positions in A and B
over all frames must be at most REL (default 1e-4) times A's body size
(the diagonal of the box around all of A's joint positions).  Prints one
line per pair: frames, joints, body size, the largest difference and its
joint, absolute and relative to the size.  Exit 0 when every pair is
within, 1 otherwise.
"""
import gzip
import os
import sys

import numpy as np


def read_bvh(path):
    """Joints (name, parent, offset, channels) and frames of a BVH file."""
    opener = gzip.open if open(path, 'rb').read(2) == b'\x1f\x8b' else open
    with opener(path, 'rt') as f:
        tokens = f.read().split('\n')
    joints, stack, frames, i = [], [], [], 0
    in_end = False
    while i < len(tokens):
        line = tokens[i].strip()
        i += 1
        w = line.split()
        if not w:
            continue
        if w[0] in ('ROOT', 'JOINT'):
            joints.append({'name': ' '.join(w[1:]), 'parent': stack[-1] if stack else -1,
                           'offset': [0.0, 0.0, 0.0], 'channels': []})
            stack.append(len(joints) - 1)
        elif w[0] == 'End':
            in_end = True
        elif w[0] == 'OFFSET' and not in_end:
            joints[stack[-1]]['offset'] = [float(x) for x in w[1:4]]
        elif w[0] == 'CHANNELS':
            joints[stack[-1]]['channels'] = w[2:]
        elif w[0] == '}':
            if in_end:
                in_end = False
            else:
                stack.pop()
        elif w[0] == 'MOTION':
            break
    nframes = None
    while i < len(tokens):
        line = tokens[i].strip()
        i += 1
        if line.startswith('Frames:'):
            nframes = int(line.split()[1])
        elif line.startswith('Frame Time:'):
            break
    for line in tokens[i:]:
        if line.strip():
            frames.append([float(x) for x in line.split()])
    if nframes is not None and len(frames) > nframes:
        frames = frames[:nframes]
    return joints, frames, nframes


def axis_matrices(axis, deg):
    """Rotation matrices (F x 3 x 3) about axis by the angles deg (F)."""
    a = np.radians(deg)
    c, s = np.cos(a), np.sin(a)
    m = np.zeros((len(a), 3, 3))
    i, j = {'X': (1, 2), 'Y': (2, 0), 'Z': (0, 1)}[axis]
    k = 3 - i - j
    m[:, k, k] = 1
    m[:, i, i], m[:, i, j], m[:, j, i], m[:, j, j] = c, -s, s, c
    return m


def positions(joints, frames):
    """World positions of every joint in every frame: F x J x 3."""
    f = np.array(frames, dtype=float).reshape(len(frames), -1)
    nf = f.shape[0]
    rot, pos, col = [], [], 0
    for j in joints:
        r = np.broadcast_to(np.eye(3), (nf, 3, 3)).copy()
        t = np.tile(np.array(j['offset'], dtype=float), (nf, 1))
        for ch in j['channels']:
            v = f[:, col]
            col += 1
            if ch.endswith('position'):
                t[:, 'XYZ'.index(ch[0])] = v
            else:
                r = r @ axis_matrices(ch[0], v)
        if j['parent'] < 0:
            rot.append(r)
            pos.append(t)
        else:
            pr, pp = rot[j['parent']], pos[j['parent']]
            rot.append(pr @ r)
            pos.append(pp + np.einsum('fij,fj->fi', pr, t))
    return np.stack(pos, axis=1) if pos else np.zeros((nf, 0, 3))


def compare(a_path, b_path, tol):
    """Print the comparison of one pair; True when within tol."""
    ja, fa, na = read_bvh(a_path)
    jb, fb, nb = read_bvh(b_path)
    names_b = {j['name']: k for k, j in enumerate(jb)}
    missing = [j['name'] for j in ja if j['name'] not in names_b]
    if missing:
        print('%s: joints missing in %s: %s' % (a_path, b_path, ' '.join(missing)))
        return False
    if len(fa) != len(fb) or na != nb:
        print('%s: frames differ: %s (%d lines) here, %s (%d lines) in %s'
              % (a_path, na, len(fa), nb, len(fb), b_path))
        return False
    pa = positions(ja, fa)
    pb = positions(jb, fb)[:, [names_b[j['name']] for j in ja], :]
    flat = pa.reshape(-1, 3)
    size = float(np.linalg.norm(flat.max(axis=0) - flat.min(axis=0))) if flat.size else 0.0
    dist = np.linalg.norm(pa - pb, axis=2)
    worst = float(dist.max()) if dist.size else 0.0
    worst_joint = ja[int(dist.max(axis=0).argmax())]['name'] if dist.size else '-'
    rel = worst / size if size > 0 else worst
    print('%s: frames %d, joints %d, body size %.6g, max difference %.3g at %s (%.3g of the size)'
          % (os.path.basename(a_path), len(fa), len(ja), size, worst, worst_joint, rel))
    return rel <= tol


def main(argv):
    tol = 1e-4
    if argv[:1] == ['--tol']:
        tol, argv = float(argv[1]), argv[2:]
    if not argv or len(argv) % 2:
        sys.exit('usage: bvhfk.py [--tol REL] A.bvh B.bvh [A2.bvh B2.bvh ...]')
    ok = True
    for a, b in zip(argv[0::2], argv[1::2]):
        ok = compare(a, b, tol) and ok
    return 0 if ok else 1


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
