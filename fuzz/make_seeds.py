#!/usr/bin/env python3
"""Writes the hand-made seed inputs of fuzz/corpus/ (small files; run from fuzz/).

The other seeds are copies of data/ (the bundled grids and tree) and convert_octree outputs.
"""
import struct


def esri(path, ncols, nrows, rows, header_extra="", corner="corner", nodata=None):
    h = f"ncols {ncols}\nnrows {nrows}\nxll{corner} 280000\nyll{corner} 5340000\ncellsize 1000\n"
    if nodata is not None:
        h += f"NODATA_value {nodata}\n"
    body = "\n".join(" ".join(str(v) for v in r) for r in rows)
    open(path, "w").write(h + header_extra + body + "\n")


def geotiff(path, w, h, values, nodata="-9999"):
    """A minimal little-endian GeoTIFF: one float32 strip, pixel scale + tie point, EPSG:32610."""
    pixels = struct.pack("<%df" % (w * h), *values)
    entries = []  # (tag, type, count, payload bytes)
    SHORT, LONG, DOUBLE, ASCII = 3, 4, 12, 2

    def add(tag, typ, vals):
        if typ == ASCII:
            payload = vals.encode() + b"\0"
            count = len(payload)
        else:
            fmt = {SHORT: "H", LONG: "I", DOUBLE: "d"}[typ]
            payload = struct.pack("<%d%s" % (len(vals), fmt), *vals)
            count = len(vals)
        entries.append((tag, typ, count, payload))

    add(256, SHORT, [w]); add(257, SHORT, [h]); add(258, SHORT, [32]); add(259, SHORT, [1])
    add(262, SHORT, [1]); add(273, LONG, [0]); add(277, SHORT, [1]); add(278, SHORT, [h])
    add(279, LONG, [len(pixels)]); add(339, SHORT, [3])
    add(33550, DOUBLE, [1000.0, 1000.0, 0.0])
    add(33922, DOUBLE, [0, 0, 0, 280000.0, 5343000.0, 0])
    add(34735, SHORT, [1, 1, 0, 3, 1024, 0, 1, 1, 1025, 0, 1, 1, 3072, 0, 1, 32610])
    add(42113, ASCII, nodata)
    entries.sort()
    ifd_off = 8
    ifd_size = 2 + 12 * len(entries) + 4
    data_off = ifd_off + ifd_size
    blobs = b""
    ifd = struct.pack("<H", len(entries))
    strip_entry_fix = None
    for tag, typ, count, payload in entries:
        if len(payload) <= 4:
            ifd += struct.pack("<HHI", tag, typ, count) + payload.ljust(4, b"\0")
        else:
            ifd += struct.pack("<HHII", tag, typ, count, data_off + len(blobs))
            blobs += payload + (b"\0" if len(payload) % 2 else b"")
    ifd += struct.pack("<I", 0)
    pix_off = data_off + len(blobs)
    out = bytearray(b"II*\0" + struct.pack("<I", ifd_off) + ifd + blobs + pixels)
    # patch StripOffsets (tag 273, LONG, inline) with the pixel offset
    for n, (tag, *_rest) in enumerate(entries):
        if tag == 273:
            pos = ifd_off + 2 + 12 * n + 8
            out[pos:pos + 4] = struct.pack("<I", pix_off)
    open(path, "wb").write(bytes(out))


esri("corpus/esri_ascii/tiny_3x3.asc", 3, 3, [[-10, -20, -30], [-15, -9999, -35], [-12, 5, -40]],
     nodata=-9999)
esri("corpus/esri_ascii/center_2x2.asc", 2, 2, [[-100.5, -1e2], [-3.25e1, 0]], corner="center")
geotiff("corpus/gdal/tiny_3x3.tif", 3, 3, [-10, -20, -30, -15, -9999, -35, -12, 5, -40])
esri("corpus/gdal/tiny_3x3.asc", 3, 3, [[-10, -20, -30], [-15, -9999, -35], [-12, 5, -40]],
     nodata=-9999)
open("corpus/gdal/tiny.xyz", "w").write(
    "".join(f"{280500 + 1000 * i} {5342500 - 1000 * j} {-10.0 * (i + j + 1)}\n"
            for j in range(3) for i in range(3)))
# plan: the harness decodes any bytes; a few fixed byte strings reach different branches early.
for n, b in enumerate([bytes(range(64)), bytes([7] * 96), bytes([200, 3] * 60),
                       bytes((i * 37) % 256 for i in range(128))]):
    open(f"corpus/plan/seed{n}", "wb").write(b)
# request: the same kind of fixed byte strings, longer (the options and ends take more bytes).
for n, b in enumerate([bytes(range(160)), bytes([7] * 200), bytes([200, 3] * 120),
                       bytes((i * 37) % 256 for i in range(256)),
                       bytes((i * 101 + 13) % 256 for i in range(220))]):
    open(f"corpus/request/seed{n}", "wb").write(b)
