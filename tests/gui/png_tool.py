#!/usr/bin/env python3
"""Tiny PNG reader (zlib only, 8-bit RGB/RGBA, non-interlaced) and image checks for the viewer's
GUI test. Each check prints what it measured and exits 1 when it fails.

  png_tool.py size FILE W H            the image is W x H
  png_tool.py varied FILE              not uniform: luminance spread over a wide range
  png_tool.py differ A B MIN_FRAC      at least MIN_FRAC of the pixels differ by > 8 in a channel
  png_tool.py same A B MAX_DIFF        no channel differs by more than MAX_DIFF
  png_tool.py overlay OFF ON           ON = OFF plus lines: some pixels changed, all of them well
                                       inside the image (the boxes sit on the model, not the border)
"""
import struct
import sys
import zlib


def read_png(path):
    data = open(path, 'rb').read()
    if data[:8] != b'\x89PNG\r\n\x1a\n':
        sys.exit(f'{path}: not a PNG')
    pos, idat, width = 8, b'', None
    while pos < len(data):
        (n,) = struct.unpack('>I', data[pos:pos + 4])
        kind, chunk = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + n]
        pos += 12 + n
        if kind == b'IHDR':
            width, height, depth, color, _, _, interlace = struct.unpack('>IIBBBBB', chunk)
            if depth != 8 or color not in (2, 6) or interlace:
                sys.exit(f'{path}: only 8-bit RGB/RGBA non-interlaced PNGs are supported')
        elif kind == b'IDAT':
            idat += chunk
        elif kind == b'IEND':
            break
    bpp = 3 if color == 2 else 4
    stride = width * bpp
    raw = zlib.decompress(idat)
    rows, prev, at = [], bytearray(stride), 0
    for _ in range(height):
        filt, line = raw[at], bytearray(raw[at + 1:at + 1 + stride])
        at += 1 + stride
        for x in range(stride):
            a = line[x - bpp] if x >= bpp else 0
            b = prev[x]
            c = prev[x - bpp] if x >= bpp else 0
            if filt == 1:
                line[x] = (line[x] + a) & 255
            elif filt == 2:
                line[x] = (line[x] + b) & 255
            elif filt == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif filt == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line))
        prev = line
    # RGB triples, rows top to bottom
    pixels = [[tuple(r[x * bpp:x * bpp + 3]) for x in range(width)] for r in rows]
    return width, height, pixels


def fail(msg):
    print('FAIL:', msg)
    sys.exit(1)


def main():
    cmd, args = sys.argv[1], sys.argv[2:]
    if cmd == 'size':
        w, h, _ = read_png(args[0])
        print(f'{args[0]}: {w}x{h}')
        if (w, h) != (int(args[1]), int(args[2])):
            fail(f'expected {args[1]}x{args[2]}')
    elif cmd == 'varied':
        _, _, px = read_png(args[0])
        lum = sorted(0.2126 * r + 0.7152 * g + 0.0722 * b for row in px for (r, g, b) in row)
        lo, hi = lum[len(lum) // 100], lum[-len(lum) // 100 - 1]
        distinct = len({p for row in px for p in row})
        print(f'{args[0]}: luminance 1%..99% = {lo:.1f}..{hi:.1f}, {distinct} distinct colours')
        if hi - lo < 40 or distinct < 200:
            fail('image is (nearly) uniform')
    elif cmd in ('differ', 'same', 'overlay'):
        wa, ha, a = read_png(args[0])
        wb, hb, b = read_png(args[1])
        if (wa, ha) != (wb, hb):
            if cmd == 'same':
                fail(f'sizes differ: {wa}x{ha} vs {wb}x{hb}')
            print(f'sizes differ: {wa}x{ha} vs {wb}x{hb} (counts as different)')
            return
        changed, max_diff, box = 0, 0, [wa, ha, -1, -1]
        for y in range(ha):
            for x in range(wa):
                d = max(abs(a[y][x][c] - b[y][x][c]) for c in range(3))
                max_diff = max(max_diff, d)
                if d > 8:
                    changed += 1
                    box = [min(box[0], x), min(box[1], y), max(box[2], x), max(box[3], y)]
        frac = changed / (wa * ha)
        print(f'{args[0]} vs {args[1]}: max channel diff {max_diff}, {100 * frac:.2f}% pixels changed, '
              f'changed box x {box[0]}..{box[2]} y {box[1]}..{box[3]}')
        if cmd == 'differ' and frac < float(args[2]):
            fail(f'fewer than {100 * float(args[2]):.2f}% of the pixels changed')
        if cmd == 'same' and max_diff > int(args[2]):
            fail(f'images differ by more than {args[2]}')
        if cmd == 'overlay':
            if frac < 0.005:
                fail('the overlay changed (almost) nothing')
            mx, my = wa // 20, ha // 20
            if box[0] < mx or box[1] < my or box[2] >= wa - mx or box[3] >= ha - my:
                fail('the overlay changed pixels at the image border, away from the model')
    elif cmd == 'redtext':
        # redtext IMAGE X0 Y0 X1 Y1 MIN: at least MIN pixels of the viewer's error red (255, 115,
        # 102 and its anti-aliased shades) in the box given as fractions of width and height.
        w, h, px = read_png(args[0])
        x0, y0, x1, y1 = (float(a) for a in args[1:5])
        n = 0
        for y in range(int(y0 * h), int(y1 * h)):
            for x in range(int(x0 * w), int(x1 * w)):
                r, g, b = px[y][x]
                if r > 150 and r > g + 60 and r > b + 60:
                    n += 1
        print(f'{args[0]}: {n} error-red pixels in x {x0}..{x1} y {y0}..{y1}')
        if n < int(args[5]):
            fail(f'fewer than {args[5]} error-red pixels there')
        if len(args) > 6 and n > int(args[6]):
            fail(f'more than {args[6]} error-red pixels there')
    else:
        sys.exit(f'unknown command {cmd}')


if __name__ == '__main__':
    main()
