#!/usr/bin/env python3
"""Independent check of weingarten.h's PNG and zlib output, with Python's
standard library only (zlib.decompress, zlib.crc32); the PNG filters are
undone here (PNG spec 9.2-9.4).

  png_decode.py decode IN.png OUT.rgba   the pixels as RGBA (colour types
                                         0, 2, 4, 6 at 8 bits)
  png_decode.py check LIST               one line per item of LIST:
      png NAME FILE.png EXPECTED.rgba    decode, compare
      zlib NAME FILE.z EXPECTED.raw      zlib.decompress, compare
    prints "ok NAME ..." or "FAIL NAME: reason" per item; for png items
    also "w=W h=H type=T filters=N0,N1,N2,N3,N4 idat=K zlib6=Z" (Z: the
    size Python's zlib at level 6 gives for the same filtered data).
"""
import struct
import sys
import zlib

SIGNATURE = b"\x89PNG\r\n\x1a\n"


class Bad(Exception):
    pass


def chunks(data):
    if data[:8] != SIGNATURE:
        raise Bad("bad signature")
    pos, out = 8, []
    while pos < len(data):
        if pos + 12 > len(data):
            raise Bad("truncated chunk at %d" % pos)
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        ctype = data[pos + 4:pos + 8]
        body = data[pos + 8:pos + 8 + length]
        if len(body) != length or pos + 12 + length > len(data):
            raise Bad("truncated %r" % ctype)
        (crc,) = struct.unpack(">I", data[pos + 8 + length:pos + 12 + length])
        if zlib.crc32(ctype + body) & 0xFFFFFFFF != crc:
            raise Bad("CRC mismatch in %r" % ctype)
        out.append((ctype, body))
        pos += 12 + length
    return out


def paeth(a, b, c):
    p = a + b - c
    pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
    if pa <= pb and pa <= pc:
        return a
    return b if pb <= pc else c


def unfilter(raw, width, height, bpp):
    stride = width * bpp
    if len(raw) != height * (stride + 1):
        raise Bad("filtered data is %d bytes, expected %d"
                  % (len(raw), height * (stride + 1)))
    prev = bytearray(stride)
    out = bytearray()
    counts = [0] * 5
    for y in range(height):
        t = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        if t > 4:
            raise Bad("filter type %d in row %d" % (t, y))
        counts[t] += 1
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if t == 0:
                pred = 0
            elif t == 1:
                pred = a
            elif t == 2:
                pred = b
            elif t == 3:
                pred = (a + b) >> 1
            else:
                pred = paeth(a, b, c)
            line[i] = (line[i] + pred) & 0xFF
        out += line
        prev = line
    return bytes(out), counts


def decode(data):
    cs = chunks(data)
    if not cs or cs[0][0] != b"IHDR" or len(cs[0][1]) != 13:
        raise Bad("first chunk is not a 13-byte IHDR")
    if cs[-1][0] != b"IEND" or cs[-1][1]:
        raise Bad("last chunk is not an empty IEND")
    w, h, depth, ctype, comp, filt, inter = struct.unpack(">IIBBBBB", cs[0][1])
    if w < 1 or h < 1 or depth != 8 or ctype not in (0, 2, 4, 6) or comp or filt \
            or inter:
        raise Bad("IHDR %r" % ((w, h, depth, ctype, comp, filt, inter),))
    kinds = [c[0] for c in cs[1:-1]]
    if not kinds or any(k != b"IDAT" for k in kinds):
        raise Bad("chunks between IHDR and IEND: %r" % kinds)
    z = b"".join(c[1] for c in cs[1:-1])
    d = zlib.decompressobj()
    raw = d.decompress(z)
    if not d.eof or d.unused_data:
        raise Bad("zlib stream incomplete or with trailing bytes")
    bpp = {0: 1, 4: 2, 2: 3, 6: 4}[ctype]
    pix, counts = unfilter(raw, w, h, bpp)
    if bpp != 4:
        rgba = bytearray(b"\xff" * (w * h * 4))
        for c in range(3):
            rgba[c::4] = pix[c::3] if bpp == 3 else pix[0::bpp]
        if bpp == 2:
            rgba[3::4] = pix[1::2]
        pix = bytes(rgba)
    info = "w=%d h=%d type=%d filters=%s idat=%d zlib6=%d" % (
        w, h, ctype, ",".join(map(str, counts)), len(kinds),
        len(zlib.compress(raw, 6)))
    return pix, info


def check_item(kind, path, expected_path):
    with open(path, "rb") as f:
        data = f.read()
    with open(expected_path, "rb") as f:
        expected = f.read()
    if kind == "png":
        pix, info = decode(data)
    elif kind == "zlib":
        d = zlib.decompressobj()
        pix = d.decompress(data)
        if not d.eof or d.unused_data:
            raise Bad("zlib stream incomplete or with trailing bytes")
        info = "in=%d out=%d zlib6=%d" % (len(expected), len(data),
                                           len(zlib.compress(expected, 6)))
    else:
        raise Bad("unknown kind %r" % kind)
    if pix != expected:
        n = min(len(pix), len(expected))
        first = next((i for i in range(n) if pix[i] != expected[i]), n)
        raise Bad("%d bytes decoded, %d expected, first difference at %d"
                  % (len(pix), len(expected), first))
    return info


def main(argv):
    if len(argv) == 4 and argv[1] == "decode":
        with open(argv[2], "rb") as f:
            pix, info = decode(f.read())
        with open(argv[3], "wb") as f:
            f.write(pix)
        print("ok " + info)
        return 0
    if len(argv) == 3 and argv[1] == "check":
        bad = 0
        with open(argv[2]) as f:
            items = [line.split() for line in f if line.strip()]
        for kind, name, path, expected in items:
            try:
                print("ok %s %s" % (name, check_item(kind, path, expected)))
            except (Bad, zlib.error, OSError) as e:
                bad += 1
                print("FAIL %s: %s" % (name, e))
        return 1 if bad else 0
    sys.stderr.write(__doc__)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
