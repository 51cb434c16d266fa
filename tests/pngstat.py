#!/usr/bin/env python3
"""pngstat.py PNG - what a screenshot holds, for tests that must not pass on
a blank page: prints "WIDTH HEIGHT COLOURS NONWHITE RED BLUE", the number of
distinct colours, of pixels that are not near white, and of pixels near
the stick figures' left (red, #c8102e) and right (blue, #1f5fbf) colours.
Reads 8-bit RGB or RGBA, non-interlaced PNG (what Chromium writes) with
the standard library only (zlib, struct)."""
import struct
import sys
import zlib


def read_png(path):
    """Decode the PNG at path: (width, height, channels, rows of bytes)."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        sys.exit("pngstat: %s: not a PNG file" % path)
    pos, idat, width = 8, b"", None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, ctype, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or ctype not in (2, 6) or interlace:
                sys.exit("pngstat: %s: only 8-bit RGB/RGBA non-interlaced PNG" % path)
            channels = 3 if ctype == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, prev = [], bytearray(stride)
    for y in range(height):
        ftype = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b = prev[i]
            c = prev[i - channels] if i >= channels else 0
            if ftype == 1:
                line[i] = (line[i] + a) & 255
            elif ftype == 2:
                line[i] = (line[i] + b) & 255
            elif ftype == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif ftype == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pred = a if pa <= pb and pa <= pc else b if pb <= pc else c
                line[i] = (line[i] + pred) & 255
        rows.append(line)
        prev = line
    return width, height, channels, rows


def near(px, rgb, tol=40):
    """True when colour px is within tol of rgb in every channel."""
    return all(abs(px[i] - rgb[i]) <= tol for i in range(3))


def main():
    width, height, channels, rows = read_png(sys.argv[1])
    colours, nonwhite, red, blue = set(), 0, 0, 0
    for line in rows:
        for x in range(0, width * channels, channels):
            px = tuple(line[x:x + 3])
            colours.add(px)
            if min(px) < 230:
                nonwhite += 1
            if near(px, (0xc8, 0x10, 0x2e)):
                red += 1
            elif near(px, (0x1f, 0x5f, 0xbf)):
                blue += 1
    print(width, height, len(colours), nonwhite, red, blue)


main()
