#!/usr/bin/env python3
"""png_check.py PNG [--min-coloured FRACTION] [--min-red PIXELS]: fails (exit 1) unless the 8-bit
RGB(A) PNG is a picture: at least FRACTION of its pixels coloured (saturated, not white, grey or
black: the discs) and, with --min-red, at least PIXELS pure-red ones (the slip iso-line).
Python's standard library only (no numpy on the test machine)."""
import argparse
import struct
import sys
import zlib


def pixels(path):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        sys.exit(path + ": not a PNG")
    pos, idat = 8, b""
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        chunk = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour = struct.unpack(">IIBB", chunk[:10])
        elif kind == b"IDAT":
            idat += chunk
        pos += 12 + length
    if depth != 8 or colour not in (2, 6):
        sys.exit(path + ": not 8-bit RGB or RGBA")
    bpp = 3 if colour == 2 else 4
    raw, stride = zlib.decompress(idat), width * bpp
    previous, rows = bytearray(stride), []
    for y in range(height):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):  # undo the PNG filters
            a = line[i - bpp] if i >= bpp else 0
            b, c = previous[i], previous[i - bpp] if i >= bpp else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(line)
        previous = line
    return width, height, [tuple(r[i:i + 3]) for r in rows for i in range(0, stride, bpp)]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("png")
    ap.add_argument("--min-coloured", type=float, default=0.005)
    ap.add_argument("--min-red", type=int, default=0)
    o = ap.parse_args()
    width, height, px = pixels(o.png)
    coloured = sum(1 for r, g, b in px if max(r, g, b) - min(r, g, b) > 40)
    red = sum(1 for r, g, b in px if r > 150 and g < 70 and b < 70)
    print(f"{o.png}: {width}x{height}, {coloured / len(px):.1%} coloured, {red} red pixels")
    if coloured < o.min_coloured * len(px) or red < o.min_red:
        print(f"FAILED: wanted at least {o.min_coloured:.1%} coloured and {o.min_red} red pixels")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
