#!/usr/bin/env python3
"""gltfgen.py - small glTF 2.0 files for tests/anim2bvh.bats (standard library only).

    gltfgen.py KIND OUT.gltf

KIND is one of
  nonuniform  a chain root -> mid -> tip (translations 0 1 0 each); mid
              turns about Z with keys at 0, 0.1, 0.35 and 1.0 s (0, 30, 60
              and 90 degrees), root moves along X with keys at 0 and 1.0 s
              (0 and 3): key times on no uniform grid
  names       a chain of nodes named "left arm {x}", "dup", "dup" and
              "hand<TAB>\u00e9t\u00e9"; the first and the last turn about Z
  static      two nodes and no animation
  twoanims    the nonuniform chain with two animations, "walk" and "1"
  morph       a triangle with one morph target whose weight is animated:
              an animation that moves no node

Everything is in one .gltf with its buffer embedded as a data: URI.
"""
import base64
import json
import math
import struct
import sys


class Builder:
    """Accumulate a glTF buffer, its views and accessors."""

    def __init__(self):
        self.data = bytearray()
        self.views, self.accessors = [], []

    def floats(self, values, kind):
        """An accessor of FLOAT values (kind SCALAR, VEC3 or VEC4)."""
        width = {'SCALAR': 1, 'VEC3': 3, 'VEC4': 4}[kind]
        flat = [x for v in values for x in (v if width > 1 else [v])]
        offset = len(self.data)
        self.data += struct.pack('<%df' % len(flat), *flat)
        self.views.append({'buffer': 0, 'byteOffset': offset, 'byteLength': 4 * len(flat)})
        acc = {'bufferView': len(self.views) - 1, 'componentType': 5126,
               'count': len(values), 'type': kind}
        if kind == 'SCALAR':
            acc['min'], acc['max'] = [min(values)], [max(values)]
        elif kind == 'VEC3':
            acc['min'] = [min(v[i] for v in values) for i in range(3)]
            acc['max'] = [max(v[i] for v in values) for i in range(3)]
        self.accessors.append(acc)
        return len(self.accessors) - 1

    def gltf(self, nodes, roots, animations):
        doc = {'asset': {'version': '2.0', 'generator': 'mocapidx tests/gltfgen.py'},
               'scene': 0, 'scenes': [{'nodes': roots}], 'nodes': nodes}
        if animations:
            doc['animations'] = animations
        if self.data:
            doc['buffers'] = [{'byteLength': len(self.data), 'uri':
                               'data:application/octet-stream;base64,' +
                               base64.b64encode(bytes(self.data)).decode()}]
            doc['bufferViews'], doc['accessors'] = self.views, self.accessors
        return doc


def zquat(deg):
    """x y z w of a rotation by deg about Z."""
    h = math.radians(deg) / 2
    return [0.0, 0.0, math.sin(h), math.cos(h)]


def animation(b, name, channels):
    """channels: (node, path, times, values, kind)."""
    samplers, chans = [], []
    for node, path, times, values, kind in channels:
        samplers.append({'input': b.floats(times, 'SCALAR'), 'output': b.floats(values, kind),
                         'interpolation': 'LINEAR'})
        chans.append({'sampler': len(samplers) - 1, 'target': {'node': node, 'path': path}})
    return {'name': name, 'samplers': samplers, 'channels': chans}


def chain(b, names):
    nodes = [{'name': 'root', 'children': [1]},
             {'name': 'mid', 'translation': [0, 1, 0], 'children': [2]},
             {'name': 'tip', 'translation': [0, 1, 0]}]
    anims = []
    for name in names:
        anims.append(animation(b, name, [
            (1, 'rotation', [0, 0.1, 0.35, 1.0], [zquat(a) for a in (0, 30, 60, 90)], 'VEC4'),
            (0, 'translation', [0, 1.0], [[0, 0, 0], [3, 0, 0]], 'VEC3')]))
    return b.gltf(nodes, [0], anims)


def main(kind, out):
    b = Builder()
    if kind == 'nonuniform':
        doc = chain(b, ['nonuniform'])
    elif kind == 'twoanims':
        doc = chain(b, ['walk', '1'])
    elif kind == 'names':
        nodes = [{'name': 'left arm {x}', 'children': [1]},
                 {'name': 'dup', 'translation': [1, 0, 0], 'children': [2]},
                 {'name': 'dup', 'translation': [0, 2, 0], 'children': [3]},
                 {'name': 'hand\t\u00e9t\u00e9', 'translation': [0, 1, 0]}]
        doc = b.gltf(nodes, [0], [animation(b, 'names', [
            (k, 'rotation', [0, 1], [zquat(10 * k), zquat(10 * k + 5)], 'VEC4') for k in (0, 3)])])
    elif kind == 'morph':
        pos = b.floats([[0, 0, 0], [1, 0, 0], [0, 1, 0]], 'VEC3')
        target = b.floats([[0, 0, 1], [0, 0, 1], [0, 0, 1]], 'VEC3')
        doc = b.gltf([{'name': 'tri', 'mesh': 0}], [0], [animation(b, 'morph', [
            (0, 'weights', [0, 1], [0.0, 1.0], 'SCALAR')])])
        doc['meshes'] = [{'primitives': [{'attributes': {'POSITION': pos},
                                          'targets': [{'POSITION': target}]}],
                          'weights': [0]}]
    elif kind == 'static':
        doc = b.gltf([{'name': 'a', 'children': [1]}, {'name': 'b', 'translation': [0, 1, 0]}],
                     [0], [])
    else:
        sys.exit('gltfgen.py: unknown kind ' + kind)
    with open(out, 'w') as f:
        json.dump(doc, f, indent=1)
        f.write('\n')


if __name__ == '__main__':
    main(sys.argv[1], sys.argv[2])
