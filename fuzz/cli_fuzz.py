"""A black-box fuzzer of the command-line tools (issue 28): from a fixed seed it mutates the bundled
inputs (data/, tests/data/, fuzz/*-seeds/, and inputs made here in every mesh and volume format)
and, when ../shared/data exists beside the checkout, the shared ones, and the command lines (flags,
values, empty strings, huge numbers, NaN, unknown names). Every tool runs each case in a fresh
folder under a wall clock and an address-space limit, and each outcome is classified:

  crash      killed by a signal, or an exit code the README does not list (0, 1, 2; 3 for bsfit --labels)
  hang       still running at the clock, twice (the second clock 6 times as long, or more on a loaded
             machine), or more processor time than the clock on 2 cores (twice that when bsfit
             untangled a fold: the README's untangling bound)
  oom        answered "out of memory" (an input that should have been refused by a limit)
  partial    a temporary (*.tmp*) left behind, or a file written by a run that failed
  nan        NaN or infinity in stdout or in any output (text, JSON, or a VTK XML array)
  refused    exit 0, but one of our readers then refuses the output
  message    an error without the tool's prefix, or with a library's exception text

Case K depends only on (seed, K): the same seed and count run the same cases, whatever --jobs.
Exit 0 when no case found anything, 1 otherwise; each finding's inputs, command and output are kept
in WORK/findings/case-K/ and `--case K` replays one. Release tools only: AddressSanitizer's shadow
memory cannot live under RLIMIT_AS.

  cli_fuzz.py --bin build/tools --source . --work /tmp/f [--shared ../shared/data] [--cases N]
              [--seed S] [--clock 10] [--memory-gb 4] [--jobs 2] [--case K]
BSOLID_CLI_FUZZ_SCALE multiplies --cases (a longer local run of the same stream of cases)."""
import argparse
import base64
import concurrent.futures
import glob
import gzip
import json
import math
import os
import random
import re
import resource
import shutil
import signal
import struct
import subprocess
import sys
import threading
import time
import zlib

BOUND_CORES = 2  # "within 10 s on 2 cores" (issue 28): the processor time a case may take is 2 clocks
# The second run of a case the clock ended may take this many clocks of wall time (more on a
# loaded machine): it measures the processor time, which is what the verdict is on.
CONFIRM_STRETCH = 6
# bsfit's untangling of a folded fit has a bound of its own in the README's limits table (8 rounds,
# 2.5e6 det J evaluations: about 20 s of processor time): a run that untangled is held to twice
# the processor time of the others.
UNTANGLE_CLOCKS = 2
CLASSES = ("crash", "hang", "oom", "partial", "nan", "refused", "message")

# ---------------------------------------------------------------- seed inputs


def cylinder_mesh(radius=5.0, length=30.0, around=12, along=8):
    """A closed cylinder (capped), a muscle-like surface every mesh reader and bsfit take."""
    verts, faces = [], []
    for k in range(along + 1):
        for i in range(around):
            a = 2 * math.pi * i / around
            verts.append((radius * math.cos(a), radius * math.sin(a), length * k / along))
    for k in range(along):
        for i in range(around):
            a, b = k * around + i, k * around + (i + 1) % around
            faces += [(a, b, b + around), (a, b + around, a + around)]
    bottom, top = len(verts), len(verts) + 1
    verts += [(0, 0, 0), (0, 0, length)]
    for i in range(around):
        faces.append((bottom, (i + 1) % around, i))
        faces.append((top, along * around + i, along * around + (i + 1) % around))
    return verts, faces


def write_meshes(folder, verts, faces):
    paths = []
    p = os.path.join(folder, "cylinder.obj")
    with open(p, "w") as f:
        f.writelines("v %g %g %g\n" % v for v in verts)
        f.writelines("f %d %d %d\n" % tuple(i + 1 for i in t) for t in faces)
    paths.append(p)
    p = os.path.join(folder, "cylinder.stl")
    with open(p, "w") as f:
        f.write("solid cylinder\n")
        for t in faces:
            f.write("facet normal 0 0 0\nouter loop\n")
            f.writelines("vertex %g %g %g\n" % verts[i] for i in t)
            f.write("endloop\nendfacet\n")
        f.write("endsolid cylinder\n")
    paths.append(p)
    p = os.path.join(folder, "cylinder-binary.stl")
    with open(p, "wb") as f:
        f.write(b"binary cylinder".ljust(80, b" ") + struct.pack("<I", len(faces)))
        for t in faces:
            f.write(struct.pack("<12fH", 0, 0, 0, *(c for i in t for c in verts[i]), 0))
    paths.append(p)
    p = os.path.join(folder, "cylinder.ply")
    with open(p, "w") as f:
        f.write("ply\nformat ascii 1.0\nelement vertex %d\nproperty float x\nproperty float y\n"
                "property float z\nelement face %d\nproperty list uchar int vertex_indices\nend_header\n"
                % (len(verts), len(faces)))
        f.writelines("%g %g %g\n" % v for v in verts)
        f.writelines("3 %d %d %d\n" % t for t in faces)
    paths.append(p)
    p = os.path.join(folder, "cylinder.off")
    with open(p, "w") as f:
        f.write("OFF\n%d %d 0\n" % (len(verts), len(faces)))
        f.writelines("%g %g %g\n" % v for v in verts)
        f.writelines("3 %d %d %d\n" % t for t in faces)
    paths.append(p)
    p = os.path.join(folder, "cylinder.vtp")
    with open(p, "w") as f:
        f.write('<?xml version="1.0"?>\n<VTKFile type="PolyData" version="0.1" byte_order="LittleEndian">\n'
                '<PolyData><Piece NumberOfPoints="%d" NumberOfPolys="%d">\n<Points>'
                '<DataArray type="Float32" NumberOfComponents="3" format="ascii">\n' % (len(verts), len(faces)))
        f.write(" ".join("%g %g %g" % v for v in verts))
        f.write('\n</DataArray></Points>\n<Polys><DataArray type="Int64" Name="connectivity" format="ascii">\n')
        f.write(" ".join("%d %d %d" % t for t in faces))
        f.write('\n</DataArray><DataArray type="Int64" Name="offsets" format="ascii">\n')
        f.write(" ".join(str(3 * (i + 1)) for i in range(len(faces))))
        f.write("\n</DataArray></Polys>\n</Piece></PolyData></VTKFile>\n")
    paths.append(p)
    return paths


def label_voxels(n=(16, 16, 10)):
    """Two labels: a cylinder (1) and a box beside it (2), i fastest."""
    nx, ny, nz = n
    out = bytearray()
    for k in range(nz):
        for j in range(ny):
            for i in range(nx):
                if (i - 5.5) ** 2 + (j - 7.5) ** 2 <= 9 and 1 <= k <= 8:
                    out.append(1)
                elif 10 <= i <= 13 and 4 <= j <= 11 and 2 <= k <= 7:
                    out.append(2)
                else:
                    out.append(0)
    return bytes(out)


def nifti_header(n, spacing):
    h = bytearray(352)
    struct.pack_into("<i", h, 0, 348)
    struct.pack_into("<8h", h, 40, 3, *n, 1, 1, 1, 1)
    struct.pack_into("<hh", h, 70, 2, 8)
    struct.pack_into("<8f", h, 76, 1, *spacing, 1, 1, 1, 1)
    struct.pack_into("<f", h, 108, 352)
    struct.pack_into("<h", h, 254, 1)
    struct.pack_into("<4f", h, 280, spacing[0], 0, 0, 0)
    struct.pack_into("<4f", h, 296, 0, spacing[1], 0, 0)
    struct.pack_into("<4f", h, 312, 0, 0, spacing[2], 0)
    h[344:348] = b"n+1\0"
    return bytes(h)


def write_volumes(folder):
    n, sp = (16, 16, 10), (1.0, 1.0, 2.0)
    vox = label_voxels(n)
    paths = []

    def put(name, data):
        p = os.path.join(folder, name)
        with open(p, "wb") as f:
            f.write(data)
        paths.append(p)

    nrrd = ("NRRD0004\ntype: uint8\ndimension: 3\nspace: left-posterior-superior\nsizes: %d %d %d\n"
            "space directions: (%g,0,0) (0,%g,0) (0,0,%g)\nkinds: domain domain domain\nendian: little\n"
            "encoding: %s\nspace origin: (0,0,0)\n\n")
    put("labels.nrrd", (nrrd % (*n, *sp, "raw")).encode() + vox)
    put("labels-gzip.nrrd", (nrrd % (*n, *sp, "gzip")).encode() + gzip.compress(vox, mtime=0))
    put("labels-ascii.nrrd", (nrrd % (*n, *sp, "ascii")).encode()
        + "\n".join(" ".join(str(v) for v in vox[r * n[0]:(r + 1) * n[0]]) for r in range(n[1] * n[2])).encode())
    put("labels.nii", nifti_header(n, sp) + vox)
    put("labels.nii.gz", gzip.compress(nifti_header(n, sp) + vox, mtime=0))
    mha = ("ObjectType = Image\nNDims = 3\nDimSize = %d %d %d\nElementSpacing = %g %g %g\n"
           "ElementType = MET_UCHAR\n" % (*n, *sp))
    put("labels.mha", (mha + "ElementDataFile = LOCAL\n").encode() + vox)
    z = zlib.compress(vox)
    put("labels-zlib.mha", (mha + "CompressedData = True\nCompressedDataSize = %d\nElementDataFile = LOCAL\n"
                            % len(z)).encode() + z)
    ext = "0 %d 0 %d 0 %d" % (n[0] - 1, n[1] - 1, n[2] - 1)
    put("labels.vti", ('<?xml version="1.0"?>\n<VTKFile type="ImageData" version="1.0" byte_order="LittleEndian">\n'
                       '<ImageData WholeExtent="%s" Origin="0 0 0" Spacing="%g %g %g">\n<Piece Extent="%s">'
                       '<PointData Scalars="labels"><DataArray type="UInt8" Name="labels" format="ascii">\n%s\n'
                       '</DataArray></PointData></Piece></ImageData></VTKFile>\n'
                       % (ext, *sp, ext, " ".join(map(str, vox)))).encode())
    return paths


def write_json_seeds(folder):
    """Small inputs of the JSON kinds the bundled data lacks: a grid, a 2 x 2 x 2 box solid, a nested file."""
    paths = []

    def put(name, obj):
        p = os.path.join(folder, name)
        with open(p, "w") as f:
            json.dump(obj, f)
        paths.append(p)

    put("grid.json", {"type": "grid", "units": "mm", "degree": [1, 1, 1], "counts": [3, 3, 3],
                      "points": [[10 * i, 10 * j, 10 * k + i * j]
                                 for k in range(3) for j in range(3) for i in range(3)]})
    put("box-solid.json", {"format": "bsolid", "version": 1, "units": "mm", "degree": [1, 1, 1],
                           "periodic": [False] * 3, "knots": [[0, 0, 1, 1]] * 3,
                           "control_points": [[40 * i - 15, 40 * j - 15, 40 * k - 15]
                                              for k in (0, 1) for j in (0, 1) for i in (0, 1)]})
    put("labels.json", {"1": "soleus", "2": {"name": "gastrocnemius", "color": [200, 60, 60]}})
    return paths


def kind_of(path):
    """The input kind a file is, for the tools' argument slots."""
    name = path.lower()
    for ext, kind in ((".nii.gz", "volume"), (".nrrd", "volume"), (".nii", "volume"), (".mha", "volume"),
                      (".mhd", "volume"), (".vti", "volume"), (".obj", "mesh"), (".stl", "mesh"),
                      (".ply", "mesh"), (".off", "mesh"), (".vtp", "mesh"), (".osim", "osim"),
                      (".ctbl", "labels"), (".txt", "labels"), (".csv", "labels")):
        if name.endswith(ext):
            if kind == "labels" and ("sketch" in name):
                return "play"
            if kind == "labels" and "maps" in name:
                return "map"
            return kind
    if name.endswith(".json"):
        try:
            with open(path, "rb") as f:
                head = f.read(4096).decode("utf-8", "replace")
        except OSError:
            return None
        if '"bsolid"' in head:
            return "solid"
        m = re.search(r'"type"\s*:\s*"(\w+)"', head)
        if m:
            return {"contours": "contours", "fibres": "fibres", "profiles": "profiles", "grid": "grid",
                    "simulation": "simulation", "nested": "nested"}.get(m.group(1))
        if re.match(r'\s*\{\s*"\d+"', head):
            return "labels"
    return None


def gather_seeds(source, shared, folder, bin_dir):
    os.makedirs(folder, exist_ok=True)
    files = []
    for pattern in ("data/**/*", "tests/data/**/*", "fuzz/label-seeds/*", "fuzz/osim-seeds/*"):
        files += sorted(os.path.abspath(p) for p in glob.glob(os.path.join(source, pattern), recursive=True)
                        if os.path.isfile(p))
    verts, faces = cylinder_mesh()
    files += write_meshes(folder, verts, faces) + write_volumes(folder) + write_json_seeds(folder)
    nested = make_nested(folder, bin_dir)
    if shared and os.path.isdir(shared):
        files += sorted(os.path.abspath(p) for p in glob.glob(os.path.join(shared, "**", "*"), recursive=True)
                        if os.path.isfile(p) and os.path.getsize(p) < 8 << 20)
    # bsdeform needs a nested file and the envelope it was embedded in (another lattice is refused).
    seeds = {"nested": [nested], "envelope": [os.path.join(folder, "around-cylinder.json")]} if nested else {}
    for p in files:
        k = kind_of(p)
        if k:
            seeds.setdefault(k, []).append(p)
    return seeds


def make_nested(folder, bin_dir):
    """bsdeform's input: the cylinder's OBJ embedded in a solid around it, by bsembed itself."""
    solid = os.path.join(folder, "around-cylinder.json")
    with open(solid, "w") as f:
        json.dump({"format": "bsolid", "version": 1, "units": "mm", "degree": [1, 1, 1], "periodic": [False] * 3,
                   "knots": [[0, 0, 1, 1]] * 3,
                   "control_points": [[20 * i - 10, 20 * j - 10, 40 * k - 5] for k in (0, 1) for j in (0, 1)
                                      for i in (0, 1)]}, f)
    nested = os.path.join(folder, "cylinder-nested.json")
    r = subprocess.run([os.path.join(bin_dir, "bsembed"), os.path.join(folder, "cylinder.obj"), "--in", solid,
                        "-o", nested, "-q"], capture_output=True, text=True)
    if r.returncode != 0:
        print("note: no nested seed (bsembed failed):", r.stderr.strip()[:200])
        return None
    return nested

# ---------------------------------------------------------------- mutations


INTERESTING_NUMBERS = [b"nan", b"-nan", b"NaN", b"inf", b"-inf", b"Infinity", b"1e308", b"-1e308", b"1e-320",
                       b"0", b"-0", b"-1", b"1", b"2", b"3", b"16", b"255", b"256", b"65536", b"4294967297",
                       b"18446744073709551617", b"99999999999999999999", b"2147483648", b"1.5", b"0.5", b"x", b""]
GARBAGE_LINES = [b"garbage", b"v 1 2", b"f 1 2 3 4 5 6 7 8 9 99999", b"vertex 1 2 zz", b"\x00\x01\x02",
                 b"end_header", b"}", b"{", b"[[[[[[[[", b"\xff\xfe", b"3 0 0 0", b"NaN NaN NaN", b"-1 -1 -1"]
NUMBER = re.compile(rb"-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?")


def mutate_bytes(rng, data, others):
    """One textual or binary change to a file's bytes."""
    op = rng.randrange(10)
    if not data:
        return rng.choice(GARBAGE_LINES)
    if op <= 2:  # a number replaced by an interesting one, or scaled
        found = [m.span() for m in NUMBER.finditer(data[:1 << 20])]
        if found:
            a, b = rng.choice(found)
            new = rng.choice(INTERESTING_NUMBERS) if rng.random() < 0.8 else \
                str(int(float(data[a:b]) * rng.choice((10, 100, 1000)))).encode()
            return data[:a] + new + data[b:]
    lines = data.split(b"\n")
    if op == 3 and len(lines) > 1:  # a line deleted
        del lines[rng.randrange(len(lines))]
        return b"\n".join(lines)
    if op == 4:  # a line repeated, up to many times (dense inputs, big counts)
        i = rng.randrange(len(lines))
        lines[i:i + 1] = [lines[i]] * rng.choice((2, 3, 10, 100, 1000))
        return b"\n".join(lines)
    if op == 5:  # a garbage line inserted
        lines.insert(rng.randrange(len(lines) + 1), rng.choice(GARBAGE_LINES))
        return b"\n".join(lines)
    if op == 6:  # truncated
        return data[:rng.randrange(len(data))]
    if op == 7:  # bytes flipped
        b = bytearray(data)
        for _ in range(rng.choice((1, 1, 2, 8))):
            b[rng.randrange(len(b))] = rng.randrange(256)
        return bytes(b)
    if op == 8 and others:  # a chunk of another input spliced in
        other = rng.choice(others)
        a = rng.randrange(len(other) + 1)
        chunk = other[a:a + rng.choice((16, 256, 4096))]
        i = rng.randrange(len(data) + 1)
        return data[:i] + chunk + data[i:]
    a = rng.randrange(len(data))  # a range deleted
    return data[:a] + data[a + rng.choice((1, 8, 64, 512)):]


INTERESTING_VALUES = [float("nan"), float("inf"), -float("inf"), 0, -1, 1e308, -1e308, 1e-320, 4294967297,
                      2 ** 64 + 1, 100000, 1.5, "", "nosuch", None, True, [], {}, [[]], [0, 0, 0], "NaN"]


def json_nodes(doc, path=()):
    yield path, doc
    if isinstance(doc, dict):
        for k, v in doc.items():
            yield from json_nodes(v, path + (k,))
    elif isinstance(doc, list):
        for i, v in enumerate(doc[:64]):
            yield from json_nodes(v, path + (i,))


def set_at(doc, path, value):
    if not path:
        return value
    node = doc
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    return doc


def densify(points, factor):
    """A polyline with `factor` points on each edge (a dense contour or fibre)."""
    out = []
    for a, b in zip(points, points[1:] + points[:1]):
        for t in range(factor):
            out.append([x + (y - x) * t / factor for x, y in zip(a, b)])
    return out


def mutate_json(rng, doc):
    """One structural change: a value replaced, a key deleted or added, an array emptied, repeated or
    a point list made dense."""
    nodes = list(json_nodes(doc))
    path, node = rng.choice(nodes)
    op = rng.randrange(6)
    if op == 0 or not path:
        return set_at(doc, path, rng.choice(INTERESTING_VALUES)) if path else doc
    parent = doc
    for key in path[:-1]:
        parent = parent[key]
    if op == 1:
        del parent[path[-1]]
        return doc
    if op == 2 and isinstance(node, dict):
        node[rng.choice(("nosuch", "fit", "name", "units", "regions", "type"))] = rng.choice(INTERESTING_VALUES)
        return doc
    if op == 3 and isinstance(node, list):
        if node and all(isinstance(p, list) and len(p) == 3 and all(isinstance(c, (int, float)) for c in p)
                        for p in node[:3]):
            return set_at(doc, path, densify(node, rng.choice((2, 10, 100, 400)))[:200000])
        return set_at(doc, path, (node * rng.choice((0, 2, 50)))[:100000])
    if op == 4 and isinstance(node, (int, float)) and not isinstance(node, bool):
        return set_at(doc, path, node * rng.choice((-1, 0, 1e6, 1e-9, 1 + 1e-12)))
    return set_at(doc, path, rng.choice(INTERESTING_VALUES))


def mutate_file(rng, src, dst, others):
    """Writes a mutated copy of src to dst: JSON structurally or textually, gzip inside the stream
    (so the change passes the checksum) or outside it, anything else as bytes."""
    with open(src, "rb") as f:
        data = f.read()
    rounds = rng.choice((1, 1, 1, 2, 3))
    if src.endswith(".json") and rng.random() < 0.6:
        try:
            doc = json.loads(data)
            for _ in range(rounds):
                doc = mutate_json(rng, doc)
            data = json.dumps(doc).encode()  # NaN and Infinity are written as such: invalid JSON
            rounds = 0
        except (ValueError, RecursionError):
            pass
    elif src.endswith(".gz") and rng.random() < 0.7:
        try:
            inner = gzip.decompress(data)
            for _ in range(rounds):
                inner = mutate_bytes(rng, inner, others)
            data, rounds = gzip.compress(inner, mtime=0), 0
        except (OSError, EOFError, zlib.error):
            pass  # a seed that is itself a broken stream (a kept regression) is mutated as bytes
    for _ in range(rounds):
        data = mutate_bytes(rng, data, others)
    with open(dst, "wb") as f:
        f.write(data)

# ---------------------------------------------------------------- command lines


HOSTILE_VALUES = ["", "nan", "-nan", "inf", "-inf", "-1", "0", "1e308", "99999999999999999999", "abc", "1,,2",
                  "1,2", "nan,1,1", "0,0,0", "--", "-o", " ", "1e-320", "18446744073709551616"]
COORDS = ["q", "s", "knee_angle_r", "ankle_angle_r", "hip_flexion_r", "nosuch"]
MUSCLES = ["flexor", "odd", "soleus_r", "tib_ant_r", "nosuch"]
BODIES = ["arm,hand", "tibia_r,calcn_r", "femur_r,tibia_r", "tibia_r,talus_r", "ground,nosuch", "tibia_r"]


class Case:
    """A command line being built: arguments, the inputs to copy in, the outputs it should write."""

    def __init__(self, rng, tool, seeds, others):
        self.rng, self.tool, self.seeds, self.others = rng, tool, seeds, others
        self.argv, self.inputs, self.outputs, self.readback = [], [], [], []
        self.mutated = 0

    def input(self, kind, mutate_p=0.5):
        """A seed of this kind, copied in (mutated with probability mutate_p); its name in the folder."""
        src = self.rng.choice(self.seeds[kind])
        name = "in%d-%s" % (len(self.inputs), os.path.basename(src))
        mutate = self.rng.random() < mutate_p
        self.inputs.append((src, name, mutate))
        self.mutated += mutate
        return name

    def output(self, ext):
        name = "out%d%s" % (len(self.outputs), ext)
        self.outputs.append(name)
        return name

    def maybe(self, p, *args):
        if self.rng.random() < p:
            self.argv += [str(a) for a in args]


def bsfit_case(c):
    r = c.rng
    kind = r.choice(["contours", "contours", "fibres", "profiles", "grid", "volume", "volume", "mesh", "mesh"])
    c.argv.append(c.input(kind, 0.7))
    exts = [".json", ".vtu", ".vtp", ".obj", ".vts", ".bezier.vtu"]
    first = c.output(r.choice(exts))
    c.argv += ["-o", first]
    if first.endswith(".json"):
        c.readback.append(("bsinfo", [first]))
    c.maybe(0.2, "-o", c.output(r.choice(exts)))
    c.maybe(0.15, "--control", r.choice(["4,4,6", "3,3,3", "6,6,12", "2,2,2"]))
    c.maybe(0.15, "--degree", r.choice(["2,2,2", "3,3,3", "1,1,1", "2,2,3"]))
    c.maybe(0.1, "--smoothing", r.choice(["0", "0.5", "10"]))
    c.maybe(0.15, "--tolerance", r.choice(["0.1", "0.5", "2", "0.01"]))
    c.maybe(0.1, "--section-map", r.choice(["radial", "mean-value", "auto"]))
    c.maybe(0.1, "--correspondence", r.choice(["matched", "shift"]))
    c.maybe(0.1, "--json")
    c.maybe(0.1, "--sample-at-maxima")
    c.maybe(0.05, "--no-untangle")
    c.maybe(0.05, "--allow-folds")
    if kind == "profiles":
        if r.random() < 0.5 and "mesh" in c.seeds:
            c.argv += ["--bone", c.input("mesh", 0.3)]
    if kind == "volume":
        if r.random() < 0.4:
            # Every label of a real segmentation is a cohort's work (the README's "Many subjects"),
            # not one case's: there, a few labels.
            real = SHARED_ROOT and c.inputs[-1][0].startswith(SHARED_ROOT)
            lists = ["1,2", "2", "7", "1-3"] if real else ["all", "1,2", "1-2", "2", "1-100000", "7"]
            c.argv += ["--labels", r.choice(lists)]
            c.maybe(0.5, "--label-names", c.input("labels", 0.5))
            c.maybe(0.2, "--skip-labels", r.choice(["*sol*", "?", "*"]))
        else:
            c.maybe(0.4, "--label", r.choice(["1", "2", "7", "0"]))
        c.maybe(0.15, "--slice-axis", r.choice(["i", "j", "k"]))
        c.maybe(0.1, "--no-branches")
    if kind == "mesh":
        c.maybe(0.2, "--slices", r.choice(["3", "10", "40", "200"]))
        c.maybe(0.1, "--axis", r.choice(["0,0,1", "1,0,0", "0,0,0"]))
    if kind in ("volume", "mesh", "contours") and r.random() < 0.15:
        saved = c.output("-contours.json")
        c.argv += ["--save-contours", saved]
        c.readback.append(("bsfit", [saved, "-o", "readback.json", "-q"]))


def bsinfo_case(c):
    r = c.rng
    c.argv.append(c.input("solid", 0.6))
    c.maybe(0.3, "--json")
    c.maybe(0.1, "--density", r.choice(["1", "1.056", "100"]))
    if r.random() < 0.3:
        c.argv.append("--architecture")
        c.maybe(0.3, "--fibres", r.choice(["1", "20", "200"]))
        c.maybe(0.2, "--seeds", r.choice(["sobol", "random", "grid"]))
        c.maybe(0.2, "--seed", r.choice(["0", "7"]))
        c.maybe(0.1, "--line-of-action", r.choice(["0,0,1", "1,0,0"]))
        c.maybe(0.1, "--specific-tension", "30")
        c.maybe(0.1, "--sarcomere-length", "3")
    if r.random() < 0.1 and "osim" in c.seeds:
        c.argv += ["--osim", c.input("osim", 0.3), "--bodies", r.choice(BODIES),
                   "--moment-arm", r.choice(COORDS)]
        c.maybe(0.3, "--sweep", r.choice(["2", "5"]))


def bsfibres_case(c):
    r = c.rng
    c.argv.append(c.input("solid", 0.6))
    out = c.output(r.choice([".vtp", ".obj", ".bezier.vtu"]))
    c.argv += ["-o", out]
    if out.endswith((".vtp", ".obj")) and "solid" in c.seeds:
        c.readback.append(("bsembed", [out, "--in", c.argv[0], "--allow-outside", "-o", "readback.json", "-q"]))
    c.maybe(0.4, "-n", r.choice(["1", "10", "50", "200"]))
    c.maybe(0.2, "--seeds", r.choice(["sobol", "random", "grid"]))
    c.maybe(0.2, "--seed", r.choice(["0", "3"]))
    c.maybe(0.2, "--samples", r.choice(["2", "16", "64"]))
    c.maybe(0.1, "--line-of-action", r.choice(["0,0,1", "1,1,0"]))
    if "-n" not in c.argv:
        c.argv += ["-n", "50"]  # the default 500 fibres would make most cases slow to no purpose


def bsembed_case(c):
    r = c.rng
    c.argv.append(c.input(r.choice(["mesh", "fibres"]) if "fibres" in c.seeds else "mesh", 0.6))
    solid = c.input("solid", 0.4)
    out = c.output(".json")
    c.argv += ["--in", solid, "-o", out]
    c.readback.append(("bsdeform", [out, "--outer", solid, "-o", "readback.obj", "-q"]))
    c.maybe(0.2, "--tolerance", r.choice(["0.001", "1", "100"]))
    c.maybe(0.5, "--allow-outside")


def bsdeform_case(c):
    r = c.rng
    if "nested" not in c.seeds:
        c.argv.append(c.input("solid"))
        c.argv += ["--outer", c.input("solid"), "-o", c.output(".obj")]
        return
    c.argv.append(c.input("nested", 0.6))
    outer = c.input("envelope", 0.5) if r.random() < 0.8 else c.input("solid", 0.5)
    c.argv += ["--outer", outer, "-o", c.output(r.choice([".obj", ".vtp"]))]


def bssim_case(c):
    r = c.rng
    c.argv.append(c.input("solid", 0.4))
    c.argv += ["--sim", c.input("simulation", 0.7), "-o", c.output(".pvd")]
    c.maybe(0.3, "--csv", c.output(".csv"))


def bsosim_case(c):
    r = c.rng
    c.argv.append(c.input("osim", 0.5))
    c.maybe(0.3, "--coordinate", "%s=%s" % (r.choice(COORDS), r.choice(["0", "10", "-30", "0.01"])))
    if r.random() < 0.5:
        c.argv += ["--muscle", r.choice(MUSCLES)]
        c.maybe(0.5, "--moment-arm", r.choice(COORDS))
        c.maybe(0.2, "--sweep", r.choice(["2", "5"]))
    c.maybe(0.3, "--json")
    if r.random() < 0.2:
        c.argv += ["--solid", c.input("solid", 0.3), "--bodies", r.choice(BODIES)]
        c.maybe(0.3, "--sections", r.choice(["2", "11"]))
        c.maybe(0.3, "--into", c.output(".osim"))
    elif r.random() < 0.1 and "map" in c.seeds:
        # A personalise report from bsfit --labels --json; a seed solid stands in (mostly refused).
        c.argv += ["--personalise", c.input("solid", 0.5), "--map", c.input("map", 0.3)]


def bsrender_case(c):
    r = c.rng
    for _ in range(r.choice((1, 1, 2))):
        c.argv.append(c.input(r.choice(["solid", "mesh", "mesh", "volume"]), 0.6))
    c.argv += ["-o", c.output(".png")]
    c.maybe(0.2, "--view", r.choice(["anterior", "lateral", "superior", "nosuch"]))
    c.maybe(0.2, "--size", r.choice(["64,48", "200,100", "1,1"]))
    if "--size" not in c.argv:
        c.argv += ["--size", "160,120"]
    c.maybe(0.1, "--color", r.choice(["JacobianDeterminant", "nosuch"]))
    c.maybe(0.1, "--mesh-scale", r.choice(["1000", "0.001"]))
    c.maybe(0.1, "--striations")


def bssketch_case(c):
    r = c.rng
    c.argv += ["--profiles", c.input("profiles", 0.5)]
    if "play" in c.seeds:
        c.argv += ["--play", c.input("play", 0.5)]
    c.argv += ["--save", c.output(".json"), "--size", "200,160"]
    c.maybe(0.3, "--log", c.output(".log"))
    c.maybe(0.2, "--solid", c.output(r.choice([".json", ".vtp"])))


# bsfit has the most inputs and options; the drawing tools start an X server per run, and so cost
# more per case.
TOOLS = {"bsfit": (bsfit_case, 8), "bsinfo": (bsinfo_case, 3), "bsfibres": (bsfibres_case, 2),
         "bsembed": (bsembed_case, 2), "bsdeform": (bsdeform_case, 2), "bssim": (bssim_case, 2),
         "bsosim": (bsosim_case, 2), "bsrender": (bsrender_case, 1), "bssketch": (bssketch_case, 0.3)}

SHARED_ROOT = None  # the shared data's folder, when it is used (main)
DRAWING = ("bsrender", "bssketch")  # they need an X server: Xvfb, started by the tool
NEEDS = {"bsfit": ["contours"], "bsinfo": ["solid"], "bsfibres": ["solid"], "bsembed": ["mesh", "solid"],
         "bsdeform": ["solid"], "bssim": ["solid", "simulation"], "bsosim": ["osim"],
         "bsrender": ["solid", "mesh"], "bssketch": ["profiles"]}


def mutate_command_line(c):
    """One hostile change to the arguments: a value, an empty or over-long path, an unknown option,
    an argument dropped or repeated."""
    r = c.rng
    op = r.randrange(7)
    values = [i for i, a in enumerate(c.argv) if i > 0 and c.argv[i - 1].startswith("-") and not a.startswith("-")]
    if op <= 1 and values:
        i = r.choice(values)
        if c.argv[i] in c.outputs:
            c.outputs.remove(c.argv[i])
            c.readback = [rb for rb in c.readback if c.argv[i] not in rb[1]]
        c.argv[i] = r.choice(HOSTILE_VALUES)
    elif op == 2:
        c.argv.insert(r.randrange(len(c.argv) + 1), r.choice(["--bogus", "--nosuch=1", "-Z", "--json=x", "-q"]))
    elif op == 3 and c.argv:
        del c.argv[r.randrange(len(c.argv))]
    elif op == 4 and c.outputs:
        # An output name longer than a file system holds, or in a folder that does not exist.
        old = r.choice(c.outputs)
        new = r.choice(["x" * 300 + ".json", "nosuch/out" + old[-5:], "", old + ".unknown", "out.VTU"])
        c.argv = [new if a == old else a for a in c.argv]
        c.outputs.remove(old)
        c.readback = []
    elif op == 5 and c.argv:
        i = r.randrange(len(c.argv))
        c.argv.insert(i, c.argv[i])
    else:
        c.argv.insert(r.randrange(len(c.argv) + 1), r.choice(["--help", "--version", "-o", "--"]))
        c.readback = []


def build_case(seed, index, seeds, others):
    rng = random.Random("%d:%d" % (seed, index))
    tools = [t for t in TOOLS if all(k in seeds for k in NEEDS[t]) and (t not in DRAWING or shutil.which("Xvfb"))]
    tool = rng.choices(tools, weights=[TOOLS[t][1] for t in tools])[0]
    c = Case(rng, tool, seeds, others)
    TOOLS[tool][0](c)
    if rng.random() < 0.3:
        mutate_command_line(c)
    return c

# ---------------------------------------------------------------- running and classifying


def limits(memory):
    def apply():
        resource.setrlimit(resource.RLIMIT_AS, (memory, memory))
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
        resource.setrlimit(resource.RLIMIT_FSIZE, (1 << 30, 1 << 30))
    return apply


def run_tool(bin_dir, tool, argv, folder, clock, memory):
    """(exit code, or None when the wall clock ended it; stdout, stderr, wall seconds, processor
    seconds): the tool in its own process group, so that the clock ends it and whatever it started
    (Xvfb). Its output goes to files beside the case's folder, not in it."""
    env = dict(os.environ)
    env.pop("DISPLAY", None)  # the drawing tools start an Xvfb of their own
    logs = folder + ".log"
    os.makedirs(logs, exist_ok=True)
    start = time.monotonic()
    with open(os.path.join(logs, "stdout"), "wb+") as out, open(os.path.join(logs, "stderr"), "wb+") as err:
        p = subprocess.Popen([os.path.join(bin_dir, tool), *argv], cwd=folder, stdin=subprocess.DEVNULL,
                             stdout=out, stderr=err, preexec_fn=limits(memory), start_new_session=True, env=env)
        code, cpu = None, 0.0
        while True:
            pid, status, usage = os.wait4(p.pid, os.WNOHANG)
            if pid:
                code = os.waitstatus_to_exitcode(status)
                cpu = usage.ru_utime + usage.ru_stime
                break
            if time.monotonic() - start > clock:
                os.killpg(p.pid, signal.SIGKILL)
                _, _, usage = os.wait4(p.pid, 0)
                cpu = usage.ru_utime + usage.ru_stime
                break
            time.sleep(0.01)
        p.returncode = -1  # reaped above; keeps Popen from waiting again
        try:
            os.killpg(p.pid, signal.SIGKILL)  # an Xvfb the tool left behind
        except ProcessLookupError:
            pass
        wall = time.monotonic() - start
        out.seek(0)
        err.seek(0)
        text = [f.read().decode("utf-8", "replace") for f in (out, err)]
    shutil.rmtree(logs)
    return code, text[0], text[1], wall, cpu


NON_FINITE_TEXT = re.compile(r"(?<![A-Za-z_])[-+]?(nan|inf|infinity)(?![A-Za-z_(])", re.IGNORECASE)


def vtk_arrays_finite(text):
    """False when a binary (base64, zlib or raw) Float32/Float64 DataArray of a VTK XML file holds a
    NaN or infinity; ascii arrays are left to the text scan."""
    m = re.search(r'header_type="UInt(32|64)"', text)
    hsize = 8 if m and m.group(1) == "64" else 4
    zipped = "vtkZLibDataCompressor" in text
    for a in re.finditer(r'<DataArray[^>]*type="Float(32|64)"[^>]*format="binary"[^>]*>\s*([A-Za-z0-9+/=\s]*?)\s*<',
                         text):
        size = 4 if a.group(1) == "32" else 8
        b64 = re.sub(r"\s", "", a.group(2))
        try:
            if zipped:
                head_len = 3 * hsize
                first = base64.b64decode(b64[:4 * math.ceil(head_len / 3)])
                blocks = struct.unpack("<Q" if hsize == 8 else "<I", first[:hsize])[0]
                head_chars = 4 * math.ceil((3 + blocks) * hsize / 3)
                head = base64.b64decode(b64[:head_chars])
                fmt = "<%d%s" % (3 + blocks, "Q" if hsize == 8 else "I")
                sizes = struct.unpack(fmt, head[:(3 + blocks) * hsize])[3:]
                body, raw, at = base64.b64decode(b64[head_chars:]), b"", 0
                for s in sizes:
                    raw += zlib.decompress(body[at:at + s])
                    at += s
            else:
                raw = base64.b64decode(b64)[hsize:]
        except (ValueError, zlib.error, struct.error):
            continue  # a layout this scan does not know; not a finding of the tool
        n = len(raw) // size
        values = struct.unpack("<%d%s" % (n, "f" if size == 4 else "d"), raw[:n * size])
        if not all(math.isfinite(v) for v in values):
            return False
    return True


def non_finite_in(path):
    """The reason a file holds NaN or infinity, or None."""
    with open(path, "rb") as f:
        data = f.read(64 << 20)
    if path.endswith(".png"):
        return None
    text = data.decode("utf-8", "replace")
    if path.endswith(".json"):
        try:
            json.loads(text, parse_constant=lambda c: (_ for _ in ()).throw(ValueError(c)))
            return None
        except ValueError as e:
            return "JSON: %s" % str(e)[:80] if "NaN" in str(e) or "Infinity" in str(e) else None
    if "<VTKFile" in text[:512] and not vtk_arrays_finite(text):
        return "a binary VTK array"
    body = re.sub(r'<AppendedData.*', "", text, flags=re.S) if "<VTKFile" in text[:512] else text
    body = re.sub(r'format="binary"[^>]*>[^<]*', "", body)
    m = NON_FINITE_TEXT.search(body)
    return "text %r" % body[max(0, m.start() - 30):m.end() + 10] if m else None


def classify(c, code, out, err, folder, before, clock):
    """The findings of one run: [(class, detail)]."""
    found = []
    tool = c.tool
    if code is None:
        return [("hang", "no end within %g s, twice (the second clock stretched by the load)" % clock)]
    allowed = {0, 1, 2} | ({3} if tool == "bsfit" and "--labels" in c.argv else set())
    if code < 0 or code not in allowed:
        name = signal.Signals(-code).name if code < 0 else "exit %d" % code
        found.append(("crash", name + ": " + err.strip()[-300:]))
    if "out of memory" in err:
        found.append(("oom", err.strip()[:300]))
    now = set(os.listdir(folder))
    temps = sorted(f for f in now if ".tmp" in f)
    if temps:
        found.append(("partial", "temporaries left: %s" % temps[:5]))
    new = sorted(now - before - set(temps))
    if code not in (0, 3, None) and new:
        found.append(("partial", "exit %d wrote %s" % (code, new[:5])))
    # A line naming an input echoes the names in it ("block muscle NaN x 10"), not a number.
    names = [n for _, n, _ in c.inputs]
    for line in out.splitlines():
        m = NON_FINITE_TEXT.search(line)
        if m and not any(n in line for n in names):
            found.append(("nan", "stdout: %r" % line[max(0, m.start() - 40):m.end() + 10]))
            break
    if code in (0, 3):
        for f in new:
            path = os.path.join(folder, f)
            if os.path.isfile(path):
                why = non_finite_in(path)
                if why:
                    found.append(("nan", "%s: %s" % (f, why)))
    if code in (1, 2):
        first = err.strip().splitlines()[0] if err.strip() else ""
        if not first.startswith(tool + ": "):
            found.append(("message", "first line %r" % first[:200]))
        elif "what():" in err or "json.exception" in err or "vtkXML" in err or "ERROR: In " in err:
            found.append(("message", "library text: %r" % err.strip()[:300]))
    return found


def prepare(c, folder, rng_seed):
    """Copies (and mutates) the case's inputs into its folder."""
    rng = random.Random("inputs:" + rng_seed)
    for src, name, mutate in c.inputs:
        dst = os.path.join(folder, name)
        if mutate:
            mutate_file(rng, src, dst, c.others)
        else:
            shutil.copyfile(src, dst)
    # A profiles file names its bones, and a model its Geometry/ folder, beside them.
    for src, name, _ in c.inputs:
        kind = kind_of(src)
        here = os.path.dirname(os.path.abspath(src))
        if kind == "profiles":
            for other in glob.glob(os.path.join(here, "*")):
                link = os.path.join(folder, os.path.basename(other))
                if kind_of(other) == "mesh" and not os.path.lexists(link):
                    os.symlink(other, link)
        if kind == "osim" and os.path.isdir(os.path.join(here, "Geometry")):
            link = os.path.join(folder, "Geometry")
            if not os.path.lexists(link):
                os.symlink(os.path.join(here, "Geometry"), link)


def run_case(opts, seeds, others, index):
    c = build_case(opts.seed, index, seeds, others)
    folder = os.path.join(opts.work, "cases", "case-%d" % index)
    shutil.rmtree(folder, ignore_errors=True)
    os.makedirs(folder)
    prepare(c, folder, "%d:%d" % (opts.seed, index))
    before = set(os.listdir(folder))
    code, out, err, secs, cpu = run_tool(opts.bin, c.tool, c.argv, folder, opts.clock, opts.memory)
    executions = 1
    if code is None:
        # The wall clock of a loaded machine is not the work's: the case runs again with the clock
        # stretched by the load, and is a hang when it still does not end or when its processor
        # time could not fit in the clock on the 2 cores the README's bounds are stated for.
        for f in set(os.listdir(folder)) - before:
            p = os.path.join(folder, f)
            shutil.rmtree(p) if os.path.isdir(p) and not os.path.islink(p) else os.remove(p)
        stretch = max(CONFIRM_STRETCH, os.getloadavg()[0] / (os.cpu_count() or 1))
        code, out, err, secs, cpu = run_tool(opts.bin, c.tool, c.argv, folder, opts.clock * stretch, opts.memory)
        executions += 1
    found = classify(c, code, out, err, folder, before, opts.clock)
    budget = BOUND_CORES * opts.clock * (UNTANGLE_CLOCKS if "untangl" in out + err else 1)
    if code is not None and cpu > budget:
        found.insert(0, ("hang", "%.1f s of processor time (%.1f s wall), over the %.0f s it may take"
                         % (cpu, secs, budget)))
    if code == 0 and not found:
        for tool, argv in c.readback:
            if not all(os.path.exists(os.path.join(folder, a)) for a in argv if a.startswith("out")):
                continue
            rc, rout, rerr, _, _ = run_tool(opts.bin, tool, argv, folder, opts.clock, opts.memory)
            executions += 1
            if rc != 0:
                found.append(("refused", "%s %s: exit %s: %s" % (tool, " ".join(argv), rc, rerr.strip()[:300])))
    record = {"case": index, "tool": c.tool, "argv": c.argv, "inputs": [[s, n, m] for s, n, m in c.inputs],
              "exit": code, "seconds": round(secs, 2), "cpu": round(cpu, 2), "findings": found,
              "executions": executions,
              "stderr": err[-2000:], "stdout": out[-2000:]}
    if found:
        keep = os.path.join(opts.work, "findings", "case-%d" % index)
        shutil.rmtree(keep, ignore_errors=True)
        shutil.copytree(folder, keep, symlinks=True)
        with open(os.path.join(keep, "case.json"), "w") as f:
            json.dump(record, f, indent=1)
    shutil.rmtree(folder, ignore_errors=True)
    return record


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--bin", required=True, help="the tools' folder (Release build: build/tools)")
    p.add_argument("--source", required=True, help="the checkout (data/, tests/data/, fuzz/)")
    p.add_argument("--shared", help="the shared data (../shared/data); skipped when absent")
    p.add_argument("--work", required=True, help="a scratch folder (emptied first)")
    p.add_argument("--cases", type=int, default=300)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--clock", type=float, default=10, help="seconds per run")
    p.add_argument("--memory-gb", type=float, default=4, help="address-space limit per run")
    p.add_argument("--jobs", type=int, default=1)
    p.add_argument("--case", type=int, help="run only case K (a replay)")
    p.add_argument("--minutes", type=float, help="a local run: start no case after this long (the cases "
                   "run are still the first ones of the count)")
    opts = p.parse_args()
    opts.memory = int(opts.memory_gb * (1 << 30))
    opts.bin, opts.work = os.path.abspath(opts.bin), os.path.abspath(opts.work)  # cases run in their folders
    global SHARED_ROOT
    if opts.shared and os.path.isdir(opts.shared):
        SHARED_ROOT = os.path.abspath(opts.shared)
    if os.environ.get("BSOLID_SANITIZED") or "ASAN_OPTIONS" in os.environ:
        print("skipped: the tools are built with AddressSanitizer, whose shadow memory RLIMIT_AS cannot hold")
        return 77
    cases = opts.cases * int(os.environ.get("BSOLID_CLI_FUZZ_SCALE", "1"))
    shutil.rmtree(opts.work, ignore_errors=True)
    os.makedirs(opts.work)
    seeds = gather_seeds(opts.source, opts.shared, os.path.join(opts.work, "seeds"), opts.bin)
    others = []
    for kind in sorted(seeds):
        for path in seeds[kind][:8]:
            with open(path, "rb") as f:
                others.append(f.read(1 << 16))
    print("seeds: " + ", ".join("%s %d" % (k, len(v)) for k, v in sorted(seeds.items())))
    indices = [opts.case] if opts.case is not None else range(cases)
    start = time.monotonic()
    counts = {k: 0 for k in CLASSES}
    executions, findings, lock, by_tool, ran = 0, [], threading.Lock(), {}, 0
    with concurrent.futures.ThreadPoolExecutor(opts.jobs) as pool:
        deadline = start + 60 * opts.minutes if opts.minutes else math.inf
        run = lambda i: run_case(opts, seeds, others, i) if time.monotonic() < deadline else None  # noqa: E731
        for record in pool.map(run, indices):
            if record is None:
                continue
            with lock:
                ran += 1
                executions += record["executions"]
                exits = by_tool.setdefault(record["tool"], {})
                exits[record["exit"]] = exits.get(record["exit"], 0) + 1
                if record["findings"] or opts.case is not None:
                    print("case %d: %s %s: exit %s, %.1f s" % (record["case"], record["tool"],
                                                              " ".join(record["argv"])[:300], record["exit"],
                                                              record["seconds"]))
                if record["findings"]:
                    findings.append(record)
                for cls, detail in record["findings"]:
                    counts[cls] += 1
                    print("  %s: %s" % (cls, detail[:400]))
                if opts.case is not None:
                    print(record["stderr"][-1000:])
    secs = time.monotonic() - start
    print("%d cases, %d executions in %.0f s (seed %d, clock %g s, %g GB); findings: %s"
          % (ran, executions, secs, opts.seed, opts.clock, opts.memory_gb,
             ", ".join("%s %d" % kv for kv in counts.items())))
    for tool, exits in sorted(by_tool.items()):  # how deep the mutations reach: 0 is past every check
        print("  %-9s %s" % (tool, ", ".join("exit %s: %d" % (k, n) for k, n in sorted(exits.items(), key=str))))
    # The same fault found by many cases: one line per class, tool and message shape.
    kinds = {}
    for record in findings:
        for cls, detail in record["findings"]:
            shape = re.sub(r"0x[0-9a-f]+|\d+(\.\d+)?|in\d+-[\w.-]+|'.*?'", "#", detail)[:90]
            kinds.setdefault((cls, record["tool"], shape), []).append(record["case"])
    for (cls, tool, shape), where in sorted(kinds.items()):
        print("  distinct: %s %s x%d (case %d): %s" % (cls, tool, len(where), where[0], shape))
    if findings:
        print("kept in %s; replay one with --case K" % os.path.join(opts.work, "findings"))
    return 1 if findings else 0


if __name__ == "__main__":
    sys.exit(main())
