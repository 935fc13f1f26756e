#!/usr/bin/env python3
"""Writes the seed inputs of fuzz_map (tests/fuzz/corpus/map/): a wall scene with
marches and a sweep, the paper/DDA variant, a hostile-float frame, and a grid that
fills up. The layout is the one map_fuzz.cpp reads (byte 0: parameters; then
opcode + operands). Rerun after changing that layout:
  tests/fuzz/map/make_corpus.py tests/fuzz/corpus/map"""
import math
import os
import struct
import sys

def i16(v_m, scale=0.01):
    return struct.pack('<h', max(-32768, min(32767, int(round(v_m / scale)))))

def insert(points, no_return=(), pose=(0, 0, 0, 0.0, 0.0, 0.0), raw=None):
    b = bytes([0 if raw is None else 3, len(points), len(no_return)])
    if raw is None:
        for p in list(points) + list(no_return):
            b += b''.join(i16(c) for c in p)
        yaw, pitch, roll, x, y, z = pose
        b += bytes([yaw, pitch, roll]) + i16(x, 0.05) + i16(y, 0.05) + i16(z, 0.05)
    else:
        for p in list(points) + list(no_return):
            b += struct.pack('<3f', *p)
        b += struct.pack('<4f', *raw[0]) + struct.pack('<3f', *raw[1])
    return bytes([0]) + b

def march(origin, az_byte, el_byte, mode=0):
    return bytes([3, mode]) + b''.join(i16(c) for c in origin) + bytes([az_byte, el_byte])

def sweep(antenna, az_byte, el_byte, mode=0):
    return bytes([4, mode]) + b''.join(i16(c) for c in antenna) + bytes([az_byte, el_byte])

wall = [(10.0, -1.0 + 0.25 * i, 1.0 + 0.5 * j) for i in range(9) for j in range(10)]  # fits the 96-point slot
sky = [(0.0, 0.0, 1.0), (1.0, 0.0, 0.3), (0.0, 1.0, 0.2)]
seeds = {
    'wall_scene': bytes([0]) + insert(wall, sky) + march((0, 0, 0.5), 64, 150) + sweep((0, 0, 0), 192, 60, 4 << 2)
                  + insert(wall, sky, (2, 0, 0, 1.0, 0.0, 0.0)) + march((0, 0, 0.5), 64, 200, 2 | (16 << 2)) + bytes([2]),
    # (d): sweeps that may extend the wall above its seen top (cfg bit 64), at 45 and 60 deg.
    'extended_wall': bytes([64]) + insert(wall, sky) + insert(wall, sky, (2, 0, 0, -1.0, 0.0, 0.0))
                     + sweep((0, 0, 0), 192, 128, 4 << 2) + march((0, 0, 0.5), 64, 128) + sweep((0, 0, 0), 192, 170),
    'paper_dda': bytes([3]) + insert(wall, sky) + march((0, 0, 0.5), 64, 150) + sweep((0, 0, 0), 192, 60),
    'hostile_floats': bytes([0]) + insert([(float('nan'), 1.0, 2.0), (float('inf'), 0.0, 0.0), (1e30, 5.0, 5.0),
                                           (5.0, 5.0, 5.0)], [(0.0, 0.0, 0.0)],
                                          raw=((1.0, 0.0, 0.0, 0.0), (0.0, 0.0, 0.0)))
                      + insert([(5.0, 5.0, 5.0)], raw=((float('nan'), 0.0, 0.0, 0.0), (0.0, 0.0, 0.0)))
                      + bytes([3, 1]) + struct.pack('<6f', 0.0, 0.0, 0.0, float('nan'), 0.0, 1.0),
    'grid_full': bytes([8]) + b''.join(insert([(2.0 + 0.3 * i, -20.0 + 0.26 * j + k, 1.0 + 0.4 * (i % 7))
                                                for i in range(12) for j in range(16)][:199], (), (0, 0, 0, 0.5 * k, 0, 0))
                                         for k in range(6))
                 + bytes([5]) + insert(wall, (), (0, 0, 0, 2000.0, 0.0, 0.0)),
}
out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), '..', 'corpus', 'map')
os.makedirs(out, exist_ok=True)
for name, b in seeds.items():
    with open(os.path.join(out, name + '.bin'), 'wb') as f:
        f.write(b)
    print(name, len(b), 'bytes')
