#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Converts OpenCV's predefined dictionary dump into the C++ tables of src/dict/.

Usage: gen_dictionaries.py [INPUT] [OUTPUT]
  INPUT   the dump (default tests/data/dictionaries/opencv_predefined.txt in the repository)
  OUTPUT  the generated source (default src/dict/predefined_codes.cpp in the repository); then run
          bash tools/format.sh src/dict/predefined_codes.cpp, as the format check expects

The dump has one header line per dictionary
  dictionary <NAME> enum=<E> markerSize=<n> nMarkers=<N> maxCorrectionBits=<t>
followed by N lines '<id> <hex>'. Dictionaries whose codes are a prefix of another dictionary of the
same marker size share that dictionary's array. The minimum Hamming distance of each dictionary
(over all ids and the four rotations, a code against its own rotations included) is computed here and
stored so that the matcher does not recompute it at init; a unit test checks it against the tables.
Standard library only.
"""

import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.normpath(os.path.join(HERE, "..", ".."))
DEFAULT_INPUT = os.path.normpath(
    os.path.join(REPO, "tests", "data", "dictionaries", "opencv_predefined.txt"))
DEFAULT_OUTPUT = os.path.join(REPO, "src", "dict", "predefined_codes.cpp")
EXPECTED_COUNT = 22


def fail(path, line_no, what):
    sys.exit(f"{path}:{line_no}: {what}")


def parse(path):
    dicts = []
    cur = None
    with open(path, encoding="ascii") as f:
        for line_no, raw in enumerate(f, 1):
            line = raw.strip()
            if not line or line.startswith("#"):
                continue
            fields = line.split()
            if fields[0] == "dictionary":
                if len(fields) != 6:
                    fail(path, line_no, "dictionary header needs a name and four key=value fields")
                try:
                    kv = {k: int(v) for k, v in (x.split("=", 1) for x in fields[2:])}
                except ValueError:
                    fail(path, line_no, "malformed key=value field")
                for key in ("enum", "markerSize", "nMarkers", "maxCorrectionBits"):
                    if key not in kv:
                        fail(path, line_no, f"missing {key}")
                if not 1 <= kv["markerSize"] <= 8:
                    fail(path, line_no, "markerSize must be 1..8")
                cur = {"name": fields[1], "enum": kv["enum"], "n": kv["markerSize"],
                       "count": kv["nMarkers"], "t": kv["maxCorrectionBits"], "codes": [],
                       "line": line_no}
                dicts.append(cur)
                continue
            if cur is None or len(fields) != 2:
                fail(path, line_no, "expected '<id> <hex>' after a dictionary header")
            try:
                marker_id, code = int(fields[0]), int(fields[1], 16)
            except ValueError:
                fail(path, line_no, "malformed id or hex code")
            if marker_id != len(cur["codes"]):
                fail(path, line_no, f"id {marker_id} out of order (expected {len(cur['codes'])})")
            if code >> (cur["n"] * cur["n"]):
                fail(path, line_no, "code has bits beyond markerSize^2")
            cur["codes"].append(code)
    for d in dicts:
        if len(d["codes"]) != d["count"]:
            fail(path, d["line"], f"{d['name']}: {len(d['codes'])} codes, header says {d['count']}")
    if sorted(d["enum"] for d in dicts) != list(range(EXPECTED_COUNT)):
        sys.exit(f"{path}: expected enums 0..{EXPECTED_COUNT - 1} once each")
    return sorted(dicts, key=lambda d: d["enum"])


def rotate90(code, n):
    """Counter-clockwise quarter turn as numpy's rot90(bits, 1); first cell = MSB, row-major."""
    bits = n * n
    out = 0
    for r in range(n):
        for c in range(n):
            # rot90: out[r][c] = in[c][n-1-r]
            if (code >> (bits - 1 - (c * n + n - 1 - r))) & 1:
                out |= 1 << (bits - 1 - (r * n + c))
    return out


def min_distance(codes, n):
    rots = []
    for code in codes:
        r = [code]
        for _ in range(3):
            r.append(rotate90(r[-1], n))
        rots.append(r)
    best = n * n + 1
    for r in rots:
        for k in (1, 2, 3):
            best = min(best, (r[0] ^ r[k]).bit_count())
    for i, ri in enumerate(rots):
        a = ri[0]
        for rj in rots[i + 1:]:
            for b in rj:
                d = (a ^ b).bit_count()
                if d < best:
                    best = d
                    if best == 0:
                        return 0
    return best


def storage_plan(dicts):
    """For each dictionary, the dictionary whose array holds its codes (itself or a longer prefix owner)."""
    owner = {}
    for d in dicts:
        best = d
        for o in dicts:
            if (o["n"] == d["n"] and o["count"] > best["count"]
                    and o["codes"][:d["count"]] == d["codes"]):
                best = o
        owner[d["name"]] = best
    return owner


def array_name(d, owner):
    """kCodes4x4 for a family that shares one array, kCodesApriltag36h11 for a dictionary of its own."""
    parts = d["name"].removeprefix("DICT_").split("_")
    if any(owner[x] is d and x != d["name"] for x in owner):
        parts = parts[:-1]
    return "kCodes" + "".join(p.capitalize() for p in parts)


def main():
    src = sys.argv[1] if len(sys.argv) > 1 else DEFAULT_INPUT
    dst = sys.argv[2] if len(sys.argv) > 2 else DEFAULT_OUTPUT
    dicts = parse(src)
    owner = storage_plan(dicts)
    digits = {d["name"]: (d["n"] * d["n"] + 3) // 4 for d in dicts}

    out = []
    out.append("// SPDX-License-Identifier: Apache-2.0")
    out.append("// Generated by tools/gen/gen_dictionaries.py from OpenCV 5.1.0's predefined dictionaries")
    out.append("// (opencv_predefined.txt). Do not edit; rerun the generator instead.")
    out.append("// A code: markerSize^2 bits, row-major from the printed top-left cell, first cell = MSB,")
    out.append("// 1 = white. Dictionaries that are prefixes of a larger one share its array.")
    out.append("")
    out.append('#include "dict/predefined_codes.hpp"')
    out.append("")
    out.append("#include <cstdint>")
    out.append("")
    out.append("namespace fidpose::detail {")
    out.append("namespace {")
    for d in dicts:
        if owner[d["name"]] is not d:
            continue
        sharers = [x["name"] for x in dicts if owner[x["name"]] is d and x is not d]
        out.append("")
        note = f" (also {', '.join(sharers)})" if sharers else ""
        out.append(f"// {d['name']}{note}")
        out.append(f"constexpr std::uint64_t {array_name(d, owner)}[{d['count']}] = {{")
        w = digits[d["name"]]
        per_line = max(1, 100 // (w + 5))
        codes = [f"0x{c:0{w}x}" for c in d["codes"]]
        for i in range(0, len(codes), per_line):
            out.append("    " + ", ".join(codes[i:i + per_line]) + ",")
        out.append("};")
    out.append("")
    out.append("}  // namespace")
    out.append("")
    out.append("const Dictionary kPredefinedDictionaries[kDictionaryCount] = {")
    for d in dicts:
        out.append(f"    {{DictionaryId::{d['name']}, \"{d['name']}\", {d['n']}, {d['count']}, {d['t']}, "
                   f"{array_name(owner[d['name']], owner)}}},")
    out.append("};")
    out.append("")
    out.append("// Minimum Hamming distance over all ids and rotations (a code vs its own rotations included).")
    out.append("const int kPredefinedMinimumDistance[kDictionaryCount] = {")
    for d in dicts:
        out.append(f"    {min_distance(d['codes'], d['n'])},  // {d['name']}")
    out.append("};")
    out.append("")
    out.append("}  // namespace fidpose::detail")
    out.append("")
    with open(dst, "w", encoding="ascii") as f:
        f.write("\n".join(out))
    print(f"wrote {dst}: {len(dicts)} dictionaries, "
          f"{sum(1 for d in dicts if owner[d['name']] is d)} arrays")


if __name__ == "__main__":
    main()
