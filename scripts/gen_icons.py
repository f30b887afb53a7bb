#!/usr/bin/env python3
"""Writes the web app's icons (www/icons/*.png) from the favicon's drawing (www/favicon.svg):
a two-link arm on a dark tile. Standard library only; run it again after changing the drawing.

  icon-192.png, icon-512.png   the tile with rounded corners ("any")
  icon-maskable-512.png        a full-bleed tile, the arm inside the maskable safe zone
"""
import math
import os
import struct
import zlib

BG = (0x1B, 0x1F, 0x27)
ARM = (0x5F, 0xB0, 0xB7)
JOINT = (0xF2, 0xCC, 0x8F)
# The favicon's 32 × 32 drawing: stroked segments (width 3, round caps) and filled joints.
SEGMENTS = [((7, 26), (19, 26)), ((10, 26), (13, 17)), ((13, 17), (22, 12)), ((22, 12), (25, 16))]
STROKE = 1.5
JOINTS = [((13, 17), 2.2), ((22, 12), 2.2)]
CORNER = 6.0


def segment_distance(p, a, b):
    ax, ay = a
    bx, by = b
    px, py = p
    dx, dy = bx - ax, by - ay
    t = max(0.0, min(1.0, ((px - ax) * dx + (py - ay) * dy) / (dx * dx + dy * dy)))
    return math.hypot(px - ax - t * dx, py - ay - t * dy)


def rounded_rect_distance(p, size, radius):
    # Signed distance to a square [0, size]² with rounded corners (negative inside).
    qx = abs(p[0] - size / 2) - (size / 2 - radius)
    qy = abs(p[1] - size / 2) - (size / 2 - radius)
    outside = math.hypot(max(qx, 0.0), max(qy, 0.0))
    return outside + min(max(qx, qy), 0.0) - radius


def render(pixels, maskable):
    unit = 32.0 / pixels  # drawing units per pixel
    # The maskable tile keeps the arm within the central 80 % (the safe zone).
    scale = 0.8 if maskable else 1.0
    rows = []
    for j in range(pixels):
        row = bytearray()
        for i in range(pixels):
            u, v = (i + 0.5) * unit, (j + 0.5) * unit
            tile = 1.0 if maskable else min(1.0, max(0.0, 0.5 - rounded_rect_distance((u, v), 32, CORNER) / unit))
            # The drawing's coordinates for this pixel (scaled about the centre).
            d = (16 + (u - 16) / scale, 16 + (v - 16) / scale)
            half = unit / scale
            colour = BG
            arm = max(min(1.0, max(0.0, 0.5 - (segment_distance(d, a, b) - STROKE) / half)) for a, b in SEGMENTS)
            colour = tuple(c0 + (c1 - c0) * arm for c0, c1 in zip(colour, ARM))
            for centre, r in JOINTS:
                cover = min(1.0, max(0.0, 0.5 - (math.hypot(d[0] - centre[0], d[1] - centre[1]) - r) / half))
                colour = tuple(c0 + (c1 - c0) * cover for c0, c1 in zip(colour, JOINT))
            row += bytes(round(c) for c in colour) + bytes([round(255 * tile)])
        rows.append(bytes([0]) + bytes(row))
    return b"".join(rows)


def png(pixels, data):
    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF)

    header = struct.pack(">IIBBBBB", pixels, pixels, 8, 6, 0, 0, 0)  # 8-bit RGBA
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(data, 9)) + chunk(b"IEND", b"")


def main():
    out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "www", "icons")
    os.makedirs(out, exist_ok=True)
    for name, pixels, maskable in (("icon-192.png", 192, False), ("icon-512.png", 512, False), ("icon-maskable-512.png", 512, True)):
        with open(os.path.join(out, name), "wb") as f:
            f.write(png(pixels, render(pixels, maskable)))
        print(f"gen_icons.py: www/icons/{name}")


if __name__ == "__main__":
    main()
