#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Writes the hostile-file corpus of tests/data/hostile/: small files built to break a reader (a cut
JPEG, a PNG whose header claims 30000 x 30000 pixels, YAML with a NUL byte or a billion aliases, numbers
of 1e308, names that climb out of a folder, an LCM log whose event claims 2 GiB, ...). Every reader of
the project is run over every file of the corpus (tests/integration/cli/test_cli_hostile_corpus.cpp) and
must refuse it with a line naming the file, or read it with a warning; never crash, hang or write
outside its output. tests/data/hostile/README.md says what each file attacks.

Usage: gen_hostile.py [OUTPUT_DIR]   (default tests/data/hostile in the repository)
Deterministic: the same bytes on every run. Standard library only; the cut JPEG is taken from the
repository's own photograph (tests/data/real/singlemarkersoriginal.jpg).
"""

import os
import random
import struct
import sys
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))


def png_chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


def png(width, height, bit_depth, colour_type, rows, extra=b""):
    """A PNG of the given header; `rows` is the raw scanline data (filter bytes included)."""
    ihdr = struct.pack(">IIBBBBB", width, height, bit_depth, colour_type, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + png_chunk(b"IHDR", ihdr) + extra + png_chunk(b"IDAT", zlib.compress(rows, 9)) +
            png_chunk(b"IEND", b""))


def files():
    out = {}
    # Images.
    out["huge_header.png"] = png(30000, 30000, 8, 0, b"\x00" * 30001)[:-12]  # claims 900 Mpx, holds one row
    out["zero_size.png"] = png(0, 0, 8, 0, b"")
    good = png(64, 64, 8, 0, b"".join(b"\x00" + bytes([(x * 4) & 0xFF for x in range(64)]) for _ in range(64)))
    bad = bytearray(good)
    bad[29] ^= 0xFF  # a byte of IHDR's CRC
    out["bad_crc.png"] = bytes(bad)
    out["no_iend.png"] = good[:-12]
    twelve_bit = b"".join(b"\x00" + b"".join(struct.pack(">H", ((x * 64) % 4096)) for x in range(64))
                          for _ in range(64))
    out["sixteen_bit_12_significant.png"] = png(64, 64, 16, 0, twelve_bit)
    with open(os.path.join(ROOT, "tests", "data", "real", "singlemarkersoriginal.jpg"), "rb") as f:
        jpeg = f.read()
    out["cut_45_percent.jpg"] = jpeg[: len(jpeg) * 45 // 100]
    out["text_named.png"] = b"this is text, not an image\n"
    out["empty.jpg"] = b""
    # YAML: the calibration, map, scene and node config readers.
    out["empty.yaml"] = b""
    out["bom.yaml"] = b"\xef\xbb\xbfname: bom\n"
    out["nul_byte.yaml"] = b"name: a\x00b\nversion: 1\n"
    out["not_utf8.yaml"] = b"name: \xff\xfe\xfd\n"
    out["deep.yaml"] = b"a: " + b"[" * 200 + b"]" * 200 + b"\n"
    laughs = [b"a0: &a0 [x, x, x, x, x, x, x, x, x, x]"]
    for k in range(1, 10):
        refs = b", ".join([b"*a%d" % (k - 1)] * 10)
        laughs.append(b"a%d: &a%d [%s]" % (k, k, refs))
    out["billion_aliases.yaml"] = b"\n".join(laughs) + b"\n"
    out["duplicate_keys.yaml"] = b"version: 1\nversion: 2\n"
    out["second_document.yaml"] = b"version: 1\n---\nversion: 2\n"
    out["tabs.yaml"] = b"a:\n\t- b\n"
    out["huge_numbers.yaml"] = (b"fidpose_map: 1\nname: big\nversion: 1\nmarkers:\n"
                                b"  - {id: 7, dictionary: DICT_6X6_250, side_m: 1e300, t_m: [1e308, 0, 0],"
                                b" q_wxyz: [1, 0, 0, 0]}\n")
    out["nan_inf.yaml"] = (b"%YAML:1.0\n---\nimage_width: 1024\nimage_height: 768\n"
                           b"camera_matrix: !!opencv-matrix\n  rows: 3\n  cols: 3\n  dt: d\n"
                           b"  data: [.nan, 0, 512, 0, .inf, 384, 0, 0, 1]\n"
                           b"distortion_coefficients: !!opencv-matrix\n  rows: 1\n  cols: 5\n  dt: d\n"
                           b"  data: [0, 0, 0, 0, 0]\n")
    out["folding_distortion.yaml"] = (b"%YAML:1.0\n---\nimage_width: 1024\nimage_height: 768\n"
                                      b"camera_matrix: !!opencv-matrix\n  rows: 3\n  cols: 3\n  dt: d\n"
                                      b"  data: [900, 0, 512, 0, 900, 384, 0, 0, 1]\n"
                                      b"distortion_coefficients: !!opencv-matrix\n  rows: 1\n  cols: 5\n"
                                      b"  dt: d\n  data: [-50, 0, 0, 0, 0]\n")

    def scene(target_name, resolution, supersample, frames):
        return (b"fidpose_scene: 1\nname: hostile\ncamera:\n  resolution: [%d, %d]\n  fx: 900\n"
                b"  supersample: %d\ntargets:\n  - name: %s\n    kind: markers\n    list:\n"
                b"      - {id: 7, dictionary: DICT_6X6_250, side_m: 0.1, t_m: [0, 0, 0]}\n"
                b"    trajectory: {kind: static, pose: {t_m: [0, 0, 0.9], rpy_deg: [180, 0, 0]}, frames: %d}\n"
                % (resolution, resolution, supersample, target_name, frames))

    out["climbing_names.yaml"] = scene(b'"../../../x"', 64, 1, 1)
    out["absolute_name.yaml"] = scene(b'"/tmp/x"', 64, 1, 1)
    out["huge_render.yaml"] = scene(b"plate", 8192, 8, 1)
    out["long_scalar.yaml"] = b"name: " + b"x" * 70000 + b"\n"
    rng = random.Random(20261225)
    out["random_bytes.yaml"] = bytes(rng.randrange(256) for _ in range(1024))
    # JSON lines: the truth and pose readers.
    out["deep.jsonl"] = b"[" * 10000 + b"]" * 10000 + b"\n"
    out["bad_numbers.jsonl"] = b'{"image": "x.png", "width": 1e400, "height": -1, "markers": []}\n'
    out["not_utf8.jsonl"] = b'{"image": "\xff\xfe.png", "width": 640, "height": 480, "markers": []}\n'
    out["cut.jsonl"] = b'{"scene": "scene.yaml", "frames": 3, "targets": [{"name": "t'
    # LCM logs: the log reader.
    sync = struct.pack(">I", 0xEDA1DA01)
    out["huge_event.lcmlog"] = sync + struct.pack(">qqII", 0, 0, 5, 0x7FFFFFFF) + b"CHAN_" + b"\x00" * 16
    out["bad_sync.lcmlog"] = b"\x00\x11\x22\x33" * 16
    out["cut_event.lcmlog"] = sync + struct.pack(">qqII", 0, 0, 4, 100) + b"POSE" + b"\x01" * 10
    # Keys: the key file reader.
    out["short.key"] = b"00112233\n"
    out["not_hex.key"] = b"zz" * 40 + b"\n"
    return out


def main():
    out_dir = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "tests", "data", "hostile")
    os.makedirs(out_dir, exist_ok=True)
    for name, data in sorted(files().items()):
        with open(os.path.join(out_dir, name), "wb") as f:
            f.write(data)
    print("wrote %d files to %s" % (len(files()), out_dir))


if __name__ == "__main__":
    main()
