#!/usr/bin/env python3
"""Xvfb's frame buffer file (XWD, 32 bits a pixel) as a PNG, cropped to WxH from the top left.
Usage: xwd2png.py Xvfb_screen0 out.png [W H]"""
import struct
import sys
import zlib

data = open(sys.argv[1], 'rb').read()
h = struct.unpack('>25I', data[:100])
header_size, width, height, byte_order, bytes_per_line, ncolors = h[0], h[4], h[5], h[7], h[12], h[19]
w, hgt = (int(sys.argv[3]), int(sys.argv[4])) if len(sys.argv) > 4 else (width, height)
start = header_size + ncolors * 12
rows = []
for y in range(hgt):
    line = data[start + y * bytes_per_line:start + y * bytes_per_line + 4 * w]
    px = bytearray(b'\x00')  # PNG filter type 0
    for x in range(w):
        b, g, r = line[4 * x:4 * x + 3] if byte_order == 0 else line[4 * x + 3:4 * x:-1]
        px += bytes((r, g, b))
    rows.append(bytes(px))


def chunk(kind, body):
    return struct.pack('>I', len(body)) + kind + body + struct.pack('>I', zlib.crc32(kind + body) & 0xffffffff)


png = (b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', w, hgt, 8, 2, 0, 0, 0)) +
       chunk(b'IDAT', zlib.compress(b''.join(rows), 9)) + chunk(b'IEND', b''))
with open(sys.argv[2] + '.part', 'wb') as f:
    f.write(png)
import os
os.replace(sys.argv[2] + '.part', sys.argv[2])
