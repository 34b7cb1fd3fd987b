#!/usr/bin/env python3
"""Writes assets/environment/studio.hdr: a small equirectangular radiance map made here, so
that no downloaded asset is needed. A dim room (a floor darker than the walls, a ceiling),
two large softboxes either side of the camera's view (-z is the map's centre column) and a
small warm key light high on the right, in the layout docs/interface.md section 4.8 documents
(top row the zenith, centre column -z, u growing toward +x).

Usage: python3 scripts/studio_hdr.py [OUT] [WIDTH]   (defaults assets/environment/studio.hdr 256)
"""
import math
import struct
import sys


def radiance(d):
    x, y, z = d
    # The room: floor, walls, ceiling.
    if y < 0.0:
        c = [0.08, 0.07, 0.06]
    else:
        t = y
        c = [0.18 + 0.1 * t, 0.19 + 0.1 * t, 0.21 + 0.12 * t]
    # Softboxes: rectangles in azimuth/elevation, left and right of -z, slightly up.
    az = math.degrees(math.atan2(x, -z))
    el = math.degrees(math.asin(max(-1.0, min(1.0, y))))
    for centre, colour in ((-60.0, [6.0, 6.0, 6.2]), (60.0, [4.0, 4.1, 4.3])):
        if abs(az - centre) < 18.0 and 5.0 < el < 40.0:
            c = colour
    # A small warm key light, high on the right behind.
    if abs(az - 130.0) < 6.0 and 48.0 < el < 58.0:
        c = [30.0, 24.0, 16.0]
    return c


def direction(u, v):
    phi = (u - 0.5) * 2.0 * math.pi
    theta = v * math.pi
    return (math.sin(theta) * math.sin(phi), math.cos(theta), -math.sin(theta) * math.cos(phi))


def rgbe(c):
    m = max(c)
    if m < 1e-32:
        return bytes([0, 0, 0, 0])
    e = math.frexp(m)[1]
    scale = math.ldexp(1.0, -e) * 256.0
    return bytes([int(c[0] * scale), int(c[1] * scale), int(c[2] * scale), e + 128])


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "assets/environment/studio.hdr"
    width = int(sys.argv[2]) if len(sys.argv) > 2 else 256
    height = width // 2
    rows = []
    for y in range(height):
        row = bytearray()
        for x in range(width):
            # 2 x 2 samples a texel, so the boxes' edges are antialiased.
            acc = [0.0, 0.0, 0.0]
            for sy in (0.25, 0.75):
                for sx in (0.25, 0.75):
                    c = radiance(direction((x + sx) / width, (y + sy) / height))
                    acc = [a + b / 4.0 for a, b in zip(acc, c)]
            row += rgbe(acc)
        rows.append(bytes(row))
    with open(out, "wb") as f:
        f.write(b"#?RADIANCE\n# senka scripts/studio_hdr.py\nFORMAT=32-bit_rle_rgbe\n\n")
        f.write(b"-Y %d +X %d\n" % (height, width))
        for r in rows:
            f.write(r)


if __name__ == "__main__":
    main()
