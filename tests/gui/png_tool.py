#!/usr/bin/env python3
"""Tiny PNG reader (zlib only, 8-bit RGB/RGBA, non-interlaced) and image checks for the viewer's
GUI test. Each check prints what it measured and exits 1 when it fails.

  png_tool.py size FILE W H            the image is W x H
  png_tool.py varied FILE              not uniform: luminance spread over a wide range
  png_tool.py differ A B MIN_FRAC      at least MIN_FRAC of the pixels differ by > 8 in a channel
  png_tool.py same A B MAX_DIFF        no channel differs by more than MAX_DIFF
  png_tool.py overlay OFF ON           ON = OFF plus lines: some pixels changed, all of them well
                                       inside the image (the boxes sit on the model, not the border)
  png_tool.py dims FILE                prints "W H"
  png_tool.py uncovered WINDOW IMAGE MAX_DIFF
                                       IMAGE (the viewer's image-only screenshot) sits uncovered in
                                       WINDOW's bottom-right corner (no channel off by > MAX_DIFF);
                                       prints "left L top T" (the panel's and the status's size)
  png_tool.py model_inside IMAGE MIN_FRAC
                                       a viridis AOV image: the model (pixels unlike viridis(0), the
                                       colour of no leaf) covers MIN_FRAC of it and stays 2 pixels
                                       clear of every border (the whole model is in view)
  png_tool.py legend WINDOW TOP        rows above TOP hold the legend: a horizontal run of at least
                                       40 pixels through the viridis colours from the low end to
                                       the high end, left to right
  png_tool.py colormap VIEW PFM [HI]   VIEW (the viewer's AOV screenshot) is viridis(value / HI)
                                       of the CLI's PFM output of the same AOV (HI: the largest
                                       value when not given): every pixel within 2 levels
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


# viridis at t = 0, 1/8, ..., 1 (sRGB), the published table's colours the viewer interpolates.
VIRIDIS = [(68, 1, 84), (71, 45, 123), (59, 82, 139), (44, 114, 142), (33, 145, 140),
           (40, 174, 128), (94, 201, 98), (173, 220, 48), (253, 231, 37)]


def viridis(t):
    t = min(1.0, max(0.0, t))
    x = t * 8.0
    i = min(7, int(x))
    f = x - i
    a, b = VIRIDIS[i], VIRIDIS[i + 1]
    return tuple(a[c] + (b[c] - a[c]) * f for c in range(3))


VIRIDIS_FINE = [(k / 256.0, viridis(k / 256.0)) for k in range(257)]


def viridis_t(rgb, tol):
    """The t whose colour is within tol (every channel) of rgb, or None."""
    best, best_d = None, tol + 1
    for t, c in VIRIDIS_FINE:
        d = max(abs(c[k] - rgb[k]) for k in range(3))
        if d < best_d:
            best, best_d = t, d
    return best


def read_pfm(path):
    data = open(path, 'rb').read()
    parts, pos = [], 0
    while len(parts) < 4:  # magic, width, height, scale, separated by whitespace
        while data[pos:pos + 1].isspace():
            pos += 1
        start = pos
        while not data[pos:pos + 1].isspace():
            pos += 1
        parts.append(data[start:pos].decode())
    pos += 1
    magic, w, h, scale = parts[0], int(parts[1]), int(parts[2]), float(parts[3])
    ch = 3 if magic == 'PF' else 1
    fmt = ('<' if scale < 0 else '>') + 'f' * (w * h * ch)
    vals = struct.unpack(fmt, data[pos:pos + 4 * w * h * ch])
    # PFM rows go bottom to top; return rows top to bottom of the first channel
    return w, h, [[vals[((h - 1 - y) * w + x) * ch] for x in range(w)] for y in range(h)]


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
    elif cmd == 'bright':
        # bright IMAGE X0 Y0 X1 Y1 MIN: the box (fractions of width and height) has a mean
        # luminance of at least MIN (0-255): the sky, say, not the window's dark clear colour.
        w, h, px = read_png(args[0])
        x0, y0, x1, y1 = (float(a) for a in args[1:5])
        lum = [0.2126 * r + 0.7152 * g + 0.0722 * b
               for row in px[int(y0 * h):int(y1 * h)] for (r, g, b) in row[int(x0 * w):int(x1 * w)]]
        mean = sum(lum) / max(1, len(lum))
        print(f'{args[0]}: mean luminance {mean:.1f} in x {x0}..{x1} y {y0}..{y1}')
        if mean < float(args[5]):
            fail(f'darker than {args[5]} there')
    elif cmd == 'dims':
        w, h, _ = read_png(args[0])
        print(w, h)
    elif cmd == 'uncovered':
        ww, wh, win = read_png(args[0])
        iw, ih, img = read_png(args[1])
        left, top = ww - iw, wh - ih
        if left < 0 or top < 0:
            fail(f'the image {iw}x{ih} is larger than the window {ww}x{wh}')
        worst = 0
        for y in range(ih):
            for x in range(iw):
                a, b = win[top + y][left + x], img[y][x]
                worst = max(worst, max(abs(a[c] - b[c]) for c in range(3)))
        print(f'left {left} top {top}: the image {iw}x{ih} in the window {ww}x{wh}, max diff {worst}')
        if worst > int(args[2]):
            fail('something covers the image (the window differs from the image-only screenshot)')
    elif cmd == 'model_inside':
        w, h, px = read_png(args[0])
        bg = tuple(round(v) for v in viridis(0.0))
        n, box = 0, [w, h, -1, -1]
        for y in range(h):
            for x in range(w):
                if max(abs(px[y][x][c] - bg[c]) for c in range(3)) > 6:
                    n += 1
                    box = [min(box[0], x), min(box[1], y), max(box[2], x), max(box[3], y)]
        frac = n / (w * h)
        print(f'{args[0]}: model {100 * frac:.1f}% of {w}x{h}, box x {box[0]}..{box[2]} y {box[1]}..{box[3]}')
        if frac < float(args[1]):
            fail('the model is (almost) not in the image')
        if box[0] < 2 or box[1] < 2 or box[2] > w - 3 or box[3] > h - 3:
            fail('the model touches the image border (not all of it is in view)')
    elif cmd == 'legend':
        w, h, px = read_png(args[0])
        top = int(args[1])
        found = None
        for y in range(min(top, h)):
            x = 0
            while x < w and not found:
                t0 = viridis_t(px[y][x], 10)
                if t0 is None:
                    x += 1
                    continue
                start, first, last = x, t0, t0
                x += 1
                while x < w:
                    t = viridis_t(px[y][x], 10)
                    if t is None or t < last - 0.02:
                        break
                    last = t
                    x += 1
                if x - start >= 40 and first < 0.1 and last > 0.9:
                    found = (y, start, x - 1, first, last)
            if found:
                break
        if not found:
            fail(f'no viridis legend in the rows above {top}')
        print(f'legend at row {found[0]}, x {found[1]}..{found[2]}, t {found[3]:.2f}..{found[4]:.2f}')
    elif cmd == 'colormap':
        w, h, px = read_png(args[0])
        pw, ph, vals = read_pfm(args[1])
        if (w, h) != (pw, ph):
            fail(f'sizes differ: {w}x{h} vs {pw}x{ph}')
        if len(args) > 2:
            hi = float(args[2])  # a fixed range (transmittance: 0 .. 1)
        else:
            hi = max(v for row in vals for v in row if v == v and abs(v) != float('inf'))
            hi = hi if hi > 0 else 1.0
        worst, bad = 0.0, 0
        for y in range(h):
            for x in range(w):
                want = viridis(vals[y][x] / hi)
                d = max(abs(want[c] - px[y][x][c]) for c in range(3))
                worst = max(worst, d)
                bad += d > 2
        print(f'{args[0]} vs viridis({args[1]} / {hi:.4g}): max diff {worst:.1f}, {bad} pixels off by > 2')
        if bad > 0:
            fail('the colours do not follow the values')
    else:
        sys.exit(f'unknown command {cmd}')


if __name__ == '__main__':
    main()
