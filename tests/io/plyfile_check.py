#!/usr/bin/env python3
"""photon-shoot's PLY files read by a PLY reader that is not ours: Python's plyfile.

  plyfile_check.py PHOTON_SHOOT SCENES_DIR WORK_DIR

Runs photon-shoot on airball (3,000 caustic + 2,000 global keyed photons, --format both), then
reads caustic.ply, global.ply and photons.ply with plyfile and checks
  - the header as plyfile parsed it: binary little-endian, one element `vertex` with the record
    count of the kind, the properties by name, in order, with their types (double x y z, float
    power_r power_g power_b, float dx dy dz, uint surface), the comments (scene, seed, kind);
  - every value: x y z equal, bit for bit, to the doubles of the text file of the same run (the
    shortest round-trip text, which Python's float() reads back exactly); power positive and
    finite, direction of unit length (float rounding), surface a small index; photons.ply is
    caustic.ply's records then global.ply's.
Companion checks (the reader and the comparison can fail): a file cut short by one byte, and one
whose header claims a record more than it holds, are refused by plyfile; a file with one x
changed in its body is read, and the comparison reports exactly that photon.
Exit 0 when every check holds, 1 otherwise (with what failed), also when plyfile is missing: in CI
it must be there (scripts/install-deps puts it in build/venv), so a missing reader is a failure,
not a skip.
"""
import math
import os
import shutil
import subprocess
import sys

try:
    import numpy as np
    import plyfile
except ImportError as e:  # fail loudly: CI must run this reader
    sys.exit(f"plyfile_check: cannot import {e.name} ({e}); this test needs Python's plyfile and numpy: "
             "run scripts/install-deps (it makes build/venv and pip-installs plyfile there)")

PROPERTIES = [("x", "f8"), ("y", "f8"), ("z", "f8"),
              ("power_r", "f4"), ("power_g", "f4"), ("power_b", "f4"),
              ("dx", "f4"), ("dy", "f4"), ("dz", "f4"), ("surface", "u4")]
COUNTS = {"caustic": 3000, "global": 2000, "photons": 5000}
failures = []


def check(condition, what):
    if not condition:
        failures.append(what)
    return condition


def text_positions(path):
    with open(path) as f:
        return [tuple(float(v) for v in line.split()) for line in f]


def mismatches(vertex, positions):
    """Indices whose x y z differ from the text file's (bit for bit: == on doubles)."""
    if len(vertex.data) != len(positions):
        return [-1]
    xyz = np.stack([vertex.data["x"], vertex.data["y"], vertex.data["z"]], axis=1)
    text = np.array(positions, dtype=np.float64)
    return [int(i) for i in np.nonzero(np.any(xyz != text, axis=1))[0]]


def check_file(path, kind, positions):
    data = plyfile.PlyData.read(path)
    check(not data.text and data.byte_order == "<", f"{path}: not binary little-endian")
    check([e.name for e in data.elements] == ["vertex"], f"{path}: elements {[e.name for e in data.elements]}")
    vertex = data["vertex"]
    check(vertex.count == COUNTS[kind], f"{path}: {vertex.count} vertices, expected {COUNTS[kind]}")
    got = [(p.name, p.val_dtype) for p in vertex.properties]
    check(got == PROPERTIES, f"{path}: properties {got}, expected {PROPERTIES}")
    check(any("airball.txt, seed 7" in c for c in data.comments), f"{path}: no comment with the scene and seed")
    check(any(kind in c for c in data.comments), f"{path}: no comment naming the kind {kind}")
    bad = mismatches(vertex, positions)
    check(not bad, f"{path}: {len(bad)} photons' x y z differ from the text file's, first {bad[:5]}")
    d = vertex.data
    power = np.stack([d["power_r"], d["power_g"], d["power_b"]], axis=1)
    check(bool(np.all(np.isfinite(power)) and np.all(power > 0)), f"{path}: a power not positive and finite")
    length = np.sqrt(d["dx"].astype(np.float64) ** 2 + d["dy"] ** 2 + d["dz"] ** 2)
    check(bool(np.all(np.abs(length - 1.0) < 1e-6)), f"{path}: a direction not of unit length "
                                                     f"(worst |d| - 1 = {np.max(np.abs(length - 1.0)):.3g})")
    check(bool(np.all(d["surface"] < 64)), f"{path}: a surface index of {int(np.max(d['surface']))}")
    return vertex


def refused(path):
    try:
        plyfile.PlyData.read(path)["vertex"].data.copy()
        return False
    except Exception:  # plyfile raises PlyParseError, ValueError, ... for a bad file
        return True


def main():
    shoot, scenes, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    out = os.path.join(work, "out")
    run = subprocess.run([shoot, os.path.join(scenes, "airball.txt"), "--seed", "7", "--caustic", "3000",
                          "--global", "2000", "--threads", "2", "--streams", "keyed", "--format", "both",
                          "--no-progress", "--out", out], capture_output=True, text=True)
    if run.returncode != 0:
        sys.exit(f"plyfile_check: photon-shoot failed ({run.returncode}): {run.stderr}")
    vertices = {}
    for kind in COUNTS:
        positions = text_positions(os.path.join(out, kind + ".txt"))
        vertices[kind] = check_file(os.path.join(out, kind + ".ply"), kind, positions)
    both = np.concatenate([vertices["caustic"].data, vertices["global"].data])
    check(bool(np.array_equal(both, vertices["photons"].data)), "photons.ply is not caustic.ply then global.ply")

    # Companions. One byte short: plyfile must refuse it.
    original = open(os.path.join(out, "caustic.ply"), "rb").read()
    body = original.index(b"end_header\n") + len(b"end_header\n")
    short = os.path.join(work, "short.ply")
    open(short, "wb").write(original[:-1])
    check(refused(short), "plyfile read a file cut short by one byte")
    # The header claims one record more than the file holds.
    more = os.path.join(work, "more.ply")
    open(more, "wb").write(original.replace(b"element vertex 3000\n", b"element vertex 3001\n"))
    check(refused(more), "plyfile read a file whose header claims a record more than it holds")
    # Photon 1234's x changed: read fine, and the comparison reports exactly that photon.
    changed = bytearray(original)
    at = body + 1234 * 52  # x is the record's first 8 bytes
    x = np.frombuffer(bytes(changed[at:at + 8]), dtype="<f8")[0]
    changed[at:at + 8] = np.array([math.nextafter(x, math.inf)], dtype="<f8").tobytes()
    edited = os.path.join(work, "edited.ply")
    open(edited, "wb").write(bytes(changed))
    bad = mismatches(plyfile.PlyData.read(edited)["vertex"], text_positions(os.path.join(out, "caustic.txt")))
    check(bad == [1234], f"one x changed by one ulp at photon 1234: the comparison reported {bad[:5]}")

    if failures:
        print("plyfile_check: FAILED", *failures, sep="\n  ")
        return 1
    print(f"plyfile_check: plyfile {getattr(plyfile, '__version__', '')} read caustic, global and photons.ply "
          f"({', '.join(f'{k} {v}' for k, v in COUNTS.items())} photons): header, types and every value as "
          "written; the cut, over-counted and edited files caught")
    shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
