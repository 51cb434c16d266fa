"""extpatch.py - read, patch and reseal mocapidx index files for the tests.

The layout is mocapidx-index(5)'s: a 144-byte header whose CRC-32 is at
byte 140, the extension area last in the file (its size, a u32, at byte
132), the area starting with its own CRC-32 (of the bytes after it) and
its record count, then records of a 16-byte head (tag u32, u32, size u64)
and a body padded to 8 bytes.  The tests patch a field, then reseal the
CRCs so that the reader's own check of the field is what answers.

    import extpatch as x
    b = x.load(path); at = x.record(b, 4); x.put(b, at + 16, '<I', 0)
    x.seal(b); x.save(out, b)
"""
import struct
import zlib

STRINGS_AT = 40 + 3 * 24           # the header's strings section (offset, size)
EXT_SIZE_AT = STRINGS_AT + 20      # the header's extension area size (u32)
HEADER_CRC_AT = 140


def load(path):
    with open(path, 'rb') as f:
        return bytearray(f.read())


def save(path, b):
    with open(path, 'wb') as f:
        f.write(bytes(b))


def area(b):
    """Offset of the extension area (its CRC word)."""
    return len(b) - struct.unpack_from('<I', b, EXT_SIZE_AT)[0]


def records(b):
    """(tag, offset of the head, offset of the end) of every record."""
    at = area(b) + 8
    out = []
    for _ in range(struct.unpack_from('<I', b, area(b) + 4)[0]):
        tag, _, size = struct.unpack_from('<IIQ', b, at)
        end = at + 16 + (size + 7) // 8 * 8
        out.append((tag, at, end))
        at = end
    return out


def record(b, tag):
    """Offset of the head of the record with that tag (its body at + 16)."""
    for t, at, _ in records(b):
        if t == tag:
            return at
    raise SystemExit('extpatch: no record with tag %d' % tag)


def put(b, at, fmt, value):
    """Write value (struct fmt; a float for a 'd' format) at offset at."""
    struct.pack_into(fmt, b, at, float(value) if 'd' in fmt else int(value))


def seal(b, area_crc=True):
    """The extension area's CRC (unless area_crc is false) and the header's."""
    if area_crc:
        off = area(b)
        struct.pack_into('<I', b, off, zlib.crc32(bytes(b[off + 4:])))
    struct.pack_into('<I', b, HEADER_CRC_AT, zlib.crc32(bytes(b[:HEADER_CRC_AT])))


def strip(b, tag):
    """The index without the record of that tag, resealed; without any
    record left, without the area, its flag and (for a float64 index) the
    minor version that introduced it."""
    off = area(b)
    keep = [bytes(b[at:end]) for t, at, end in records(b) if t != tag]
    if keep:
        body = struct.pack('<I', len(keep)) + b''.join(keep)
        new = b[:off] + struct.pack('<I', 0) + body
        struct.pack_into('<I', new, EXT_SIZE_AT, len(body) + 4)
        seal(new)
        return new
    soff, ssize = struct.unpack_from('<QQ', b, STRINGS_AT)
    new = b[:soff + ssize]      # the area's padding goes with it
    flags = struct.unpack_from('<I', new, 36)[0] & ~2
    struct.pack_into('<I', new, 36, flags)
    struct.pack_into('<I', new, EXT_SIZE_AT, 0)
    if not flags & 4:
        struct.pack_into('<H', new, 10, 0)
    seal(new, area_crc=False)
    return new
