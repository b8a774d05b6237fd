"""Issue 15's regression corpus (ctest label `fuzz`): every input that once crashed, hung, ran out of
memory, was read wrongly or lost a file, run through the tool that failed on it. Each must now end
within its time and memory bound with the documented exit code (1 bad data, 2 usage) and a message
in our words naming what is wrong (no library exception text), leaving no temporary behind.

The inputs are small files in tests/data/fuzz-regressions/ (each case says what it was; every file
there must be used by a case) or are made here from the bundled data."""
import glob
import json
import os
import resource
import shutil
import subprocess
import xml.etree.ElementTree as ET

from clitest import args, check, finish, write_json

a = args()
w = a.work
corpus = os.path.join(a.test_data, "fuzz-regressions")
used = set()

# 2 GB of address space, and a hang guard: the blow-ups needed 4-11 GB and the hangs never ended.
# The guard is no time limit on the work: the slowest case (bsinfo on a 100^3 solid, 32 s alone)
# took over 120 s on the 2-core machine while the workflow tests ran beside it.
MEMORY = 2 << 30
HANG = 400


# AddressSanitizer reserves terabytes of address space for its shadow: under it (ASAN_OPTIONS set,
# as build.sh's sanitizer run does) the bound is its own allocator's, not RLIMIT_AS.
SANITIZED = "ASAN_OPTIONS" in os.environ


def limited(fsize=None):
    def apply():
        if not SANITIZED:
            resource.setrlimit(resource.RLIMIT_AS, (MEMORY, MEMORY))
        if fsize is not None:
            resource.setrlimit(resource.RLIMIT_FSIZE, (fsize, fsize))
    return apply


def run_limited(tool, *argv, fsize=None, cwd=None):
    cmd = [os.path.join(a.bin, tool), *map(str, argv)]
    try:
        r = subprocess.run(cmd, capture_output=True, text=True, errors="replace", timeout=HANG,
                           preexec_fn=limited(fsize), cwd=cwd)
    except subprocess.TimeoutExpired:
        return None, "", f"no end after {HANG} s (a hang)"
    return r.returncode, r.stdout, r.stderr


def input_file(name):
    used.add(name)
    path = os.path.join(corpus, name)
    check(os.path.exists(path), f"corpus file {name} is missing")
    return path


def temporaries(folder):
    return [f for f in os.listdir(folder) if ".tmp" in f]


def expect(label, tool, argv, code, words, fsize=None):
    """Runs `tool argv` bounded; checks the exit code, that stderr says `words` (each of them) after
    the tool's prefix, shows no library internals, and that no temporary is left in the work folder."""
    rc, out, err = run_limited(tool, *argv, fsize=fsize)
    first = err.strip().splitlines()[0] if err.strip() else ""
    ok = check(rc == code, f"{label}: exit code {rc}, expected {code}\n{out}\n{err}")
    if ok:
        for word in words:
            check(word in err, f"{label}: stderr lacks {word!r}:\n{err}")
        check(first.startswith(tool + ": "), f"{label}: message without the '{tool}: ' prefix: {first!r}")
        check("json.exception" not in err and "what():" not in err,
              f"{label}: library internals in the message:\n{err}")
    check(not temporaries(w), f"{label}: temporaries left: {temporaries(w)}")
    print(f"{label}: exit {rc}: {first[:160]}")
    return rc, out, err


out_json = os.path.join(w, "out.json")

# ---- crashes ----
# Degree 16 overran the basis functions' fixed arrays (kMaxDegree = 15) in bsinfo's evaluation.
expect("solid degree 16", "bsinfo", [input_file("solid-degree16.json")], 1,
       ["/degree/0", "degree 16 is out of range (1 to 15)"])
# Counts whose product is 2^64 wrapped to 0 and matched an empty point list.
expect("grid counts overflow", "bsfit", [input_file("grid-counts-overflow.json"), "-o", out_json], 1,
       ["/counts", "exceed the limit of", "BSOLID_MAX_CONTROL_POINTS"])
# NIfTI dim[3] = 0 crashed vtkNIFTIImageReader.
expect("nifti dim[3] = 0", "bsfit", [input_file("nii-dim3-zero.nii"), "-o", out_json], 1,
       ["dim[3] is 0"])
# A negative point id in a VTP crashed bsrender's mapper and was embedded by bsembed.
neg_vtp = input_file("vtp-negative-id.vtp")
expect("vtp negative id, bsrender", "bsrender", [neg_vtp, "-o", os.path.join(w, "neg.png")], 1,
       ["name point -1"])
box = os.path.join(w, "box.json")
write_json(box, {"format": "bsolid", "version": 1, "units": "mm", "degree": [1, 1, 1], "periodic": [False] * 3,
                 "knots": [[0, 0, 1, 1]] * 3,
                 "control_points": [[40 * i - 15, 40 * j - 15, 40 * k - 15] for k in (0, 1) for j in (0, 1) for i in (0, 1)]})
expect("vtp negative id, bsembed", "bsembed", [neg_vtp, "--in", box, "-o", os.path.join(w, "n.json")], 1,
       ["name point -1"])
# An OBJ face corner without its vertex index ("/1", found by fuzz_mesh) failed an assertion in
# Debian's OpenMesh and aborted bsfit; now the line is named.
expect("obj face corner /1", "bsfit", [input_file("obj-face-without-vertex.obj"), "-o", out_json], 1,
       ["line 6", "face corner \"/1\" is not a vertex index"])

# An OFF whose magic word runs on ("OFFolys=", found by fuzz_mesh): OpenMesh read its counts from
# another line than the header check did and allocated past 7 GB.
expect("off magic with junk", "bsfit", [input_file("off-magic-with-junk.off"), "-o", out_json], 1,
       ["not an OFF file", "OFFolys="])
# "OFF 1" over "0 000505050500:0 0" (found by fuzz_mesh): the check took 1 as the vertex count,
# OpenMesh the next line's 505 million faces, and allocated 3 GB.
expect("off counts after the magic word", "bsfit", [input_file("off-counts-after-magic.off"), "-o", out_json],
       1, ["first line holds more than its magic word", "the counts go on the next line"])

# A replayed click at pixel (1e9, -1e9) read the depth buffer outside the window.
bones = os.path.join(a.data, "profile-example")
if os.path.isdir(bones) and shutil.which("Xvfb") or os.environ.get("DISPLAY"):
    bone = sorted(glob.glob(os.path.join(bones, "*.obj")))[:1]
    rc, out, err = expect("bssketch click far outside", "bssketch",
                          [*bone, "--play", input_file("sketch-click-far.txt"), "--save", os.path.join(w, "p.json")],
                          0, [])
    check("outside the" in err, f"the far click is reported as outside the window:\n{err}")
else:
    used.add("sketch-click-far.txt")
    print("bssketch click: skipped (no display and no Xvfb)")

# ---- hangs ----
# The binary data where the header should end is refused as header text holding control bytes.
expect("ply binary without end_header", "bsfit", [input_file("ply-binary-no-end-header.ply"), "-o", out_json], 1,
       ["of the PLY header holds a control byte"])
# A text header that never ends is still refused within 64 KiB.
no_end = os.path.join(w, "no-end.ply")
with open(no_end, "w") as f:
    f.write("ply\nformat ascii 1.0\n" + "comment x\n" * 10000)
expect("ply text without end_header", "bsfit", [no_end, "-o", out_json], 1, ["no end_header"])

# ---- memory: header counts held to the file's length and to the limits ----
expect("ply count beyond the file", "bsfit", [input_file("ply-huge-count.ply"), "-o", out_json], 1,
       ["1000000 vertex", "needs at least"])
# Found by fuzz_mesh (libFuzzer, mutated from ply-huge-count.ply): a mangled "property" keyword
# crashed OpenMesh's PLY header parser (SEGV in _PLYReader_::can_u_read).
expect("ply mangled property", "bsfit", [input_file("ply-mangled-property.ply"), "-o", out_json], 1,
       ["of the PLY header"])
# A label table of one form feed: the lines were trimmed of fewer kinds of space than split them
# into tokens, and the first token of none was read (SEGV under ASan; fuzz_labels found it).
expect("label table of a form feed", "bsfit",
       [input_file("nrrd-gzip-truncated.nrrd"), "--labels", "all", "--label-names",
        input_file("labels-form-feed.ctbl"), "-o", out_json], 1, ["no label in the table"])
expect("ply property before element", "bsfit", [input_file("ply-property-before-element.ply"), "-o", out_json],
       1, ["of the PLY header: expected one \"format ascii 1.0\""])
expect("off negative count", "bsfit", [input_file("off-negative-count.off"), "-o", out_json], 1,
       ["vertex count \"-1\" is not a whole number"])
expect("off count beyond the file", "bsfit", [input_file("off-huge-count.off"), "-o", out_json], 1,
       ["50000000 faces", "needs at least"])
expect("vtp NumberOfPoints", "bsfit", [input_file("vtp-huge-points.vtp"), "-o", out_json], 1,
       ["exceed the limit", "BSOLID_MAX_MESH_ELEMENTS"])
expect("nrrd sizes", "bsfit", [input_file("nrrd-huge-sizes.nrrd"), "-o", out_json], 1,
       ["1000000000000000 voxels exceed the limit", "BSOLID_MAX_VOXELS"])
expect("vti WholeExtent", "bsfit", [input_file("vti-huge-extent.vti"), "-o", out_json], 1,
       ["voxels exceed the limit"])
contours = json.load(open(os.path.join(a.data, "soleus-contours.json")))
contours["fit"] = {"control_points": [1000, 1000, 1000]}
big = write_json(os.path.join(w, "big-fit.json"), contours)
expect("fit.control_points 1000^3", "bsfit", [big, "-o", out_json], 1,
       ["/fit/control_points", "1000000000 control points exceed the limit of 16777216"])
contours = json.load(open(os.path.join(a.data, "soleus-contours.json")))
contours["fit"] = {"smothing": 1}
typo = write_json(os.path.join(w, "typo-fit.json"), contours)
expect("unknown fit key", "bsfit", [typo, "-o", out_json], 1,
       ["/fit/smothing", "unknown key \"smothing\""])
expect("--control 1000^3", "bsfit", [os.path.join(a.data, "soleus-contours.json"), "--control", "1000,1000,1000",
                                      "-o", out_json], 1, ["--control: 1000000000 control points"])
# One contour point moved to z = 100,000 (contour 12, point 5): the section's mesh, in the contour's
# best-fit plane, is a sliver 1e5 mm long, and the section map's lookup grid put each long triangle
# in every cell its box covers: out of memory past 3.4 GB. The grid's cells now grow until it holds
# at most 16 entries a triangle: the fit runs (0.2 GB) and is refused with its fold. Without
# untangling, which would spend its whole budget on that fold.
contours = json.load(open(os.path.join(a.data, "soleus-contours.json")))
contours["contours"][12]["points"][5][2] = 1e5
far = write_json(os.path.join(w, "far-point.json"), contours)
expect("contour point at z = 1e5", "bsfit", [far, "--no-untangle", "-o", out_json], 1,
       ["the solid folds (proven)", "untangling was off"])

# bsinfo on a valid 100^3-control-point solid (degree 2) needed 11 GB: its quadrature grid (490^3
# points with derivatives) was held at once. Now in slabs, within the 2 GB bound. Control points
# at the Greville abscissae of the box 10 x 20 x 30 make the solid that box exactly (linear
# precision): volume 6000 to 2e-8 relative (Gauss-Legendre is exact here; the volume is one running
# sum of 1.2e8 terms, whose rounding is bounded by N eps = 1.3e-8; measured 1.2e-9).
def clamped(n, p):
    s = n - p
    return [min(max(i - p, 0), s) / s for i in range(n + p + 1)]


def greville(k, p):
    return [sum(k[i + 1:i + p + 1]) / p for i in range(len(k) - p - 1)]


kv = clamped(100, 2)
g = greville(kv, 2)
big_solid = os.path.join(w, "big-solid.json")
with open(big_solid, "w") as f:
    f.write('{"format": "bsolid", "version": 1, "units": "mm", "degree": [2, 2, 2], '
            '"periodic": [false, false, false], "knots": [%s, %s, %s], "control_points": [' % ((json.dumps(kv),) * 3))
    f.write(",".join(f"[{10 * u!r},{20 * v!r},{30 * t!r}]" for t in g for v in g for u in g))
    f.write("]}")
if SANITIZED:
    # A memory bound: under AddressSanitizer no address-space limit applies (see above), and the
    # instrumented certificate of 10^6 knot-span boxes takes minutes.
    print("bsinfo 100^3 within 2 GB: skipped under AddressSanitizer (no RLIMIT_AS there)")
else:
    rc, out, err = run_limited("bsinfo", big_solid, "--json")
    ok = check(rc == 0, f"bsinfo on a 100^3 solid within 2 GB: exit {rc}\n{err[-500:]}")
    if ok:
        vol = json.loads(out)["volume"]
        check(abs(vol - 6000) < 6000 * 2e-8, f"100^3 solid volume {vol!r}, expected 6000")
        print(f"bsinfo 100^3: exit 0, volume {vol!r}")
os.remove(big_solid)

# ---- silent wrong answers ----
expect("nrrd gzip truncated", "bsfit", [input_file("nrrd-gzip-truncated.nrrd"), "-o", out_json], 1,
       ["inflates to", "truncated?"])
expect("mha zlib truncated", "bsfit", [input_file("mha-zlib-truncated.mha"), "-o", out_json], 1,
       ["inflates to"])
expect("nii.gz truncated", "bsfit", [input_file("nii-gz-truncated.nii.gz"), "-o", out_json], 1,
       ["inflates to"])
# A stream whose checksum is wrong (adler-32 of zlib, CRC-32 of gzip) was read as if whole: the
# readers stopped inflating once the sizes were met and never reached the checksum. Made here from a
# valid 10 x 10 x 6 label (which must fit) by flipping the checksum's last byte.
import gzip
import struct
import zlib
labels = bytes(1 if 2 <= i <= 7 and 2 <= j <= 7 else 0 for k in range(6) for j in range(10) for i in range(10))
def mha(payload):
    return ("ObjectType = Image\nNDims = 3\nDimSize = 10 10 6\nElementSpacing = 1 1 1\n"
            "ElementType = MET_UCHAR\nCompressedData = True\nCompressedDataSize = %d\n"
            "ElementDataFile = LOCAL\n" % len(payload)).encode() + payload
good_z = zlib.compress(labels)
bad_z = good_z[:-1] + bytes([good_z[-1] ^ 0xFF])
nii_header = bytearray(352)
struct.pack_into("<i", nii_header, 0, 348)
struct.pack_into("<8h", nii_header, 40, 3, 10, 10, 6, 1, 1, 1, 1)
struct.pack_into("<hh", nii_header, 70, 2, 8)  # uint8
struct.pack_into("<8f", nii_header, 76, 1, 1, 1, 1, 1, 1, 1, 1)
struct.pack_into("<f", nii_header, 108, 352)
struct.pack_into("<h", nii_header, 254, 1)  # sform_code
struct.pack_into("<4f", nii_header, 280, 1, 0, 0, 0)
struct.pack_into("<4f", nii_header, 296, 0, 1, 0, 0)
struct.pack_into("<4f", nii_header, 312, 0, 0, 1, 0)
nii_header[344:348] = b"n+1\0"
good_gz = gzip.compress(bytes(nii_header) + labels)
bad_gz = good_gz[:-5] + bytes([good_gz[-5] ^ 0xFF]) + good_gz[-4:]  # the CRC-32's last byte
for name, data in (("good.mha", mha(good_z)), ("bad-adler.mha", mha(bad_z)),
                   ("good.nii.gz", good_gz), ("bad-crc.nii.gz", bad_gz)):
    with open(os.path.join(w, name), "wb") as f:
        f.write(data)
for name in ("good.mha", "good.nii.gz"):
    rc, out, err = run_limited("bsfit", os.path.join(w, name), "-o", os.path.join(w, name + ".json"))
    check(rc == 0, f"bsfit on a valid {name}: exit {rc}\n{err}")
expect("mha adler-32 mismatch", "bsfit", [os.path.join(w, "bad-adler.mha"), "-o", out_json], 1,
       ["bad-adler.mha", "corrupt", "incorrect data check"])
expect("nii.gz crc-32 mismatch", "bsfit", [os.path.join(w, "bad-crc.nii.gz"), "-o", out_json], 1,
       ["bad-crc.nii.gz", "corrupt", "incorrect data check"])
# A NUL byte in a NRRD header line (found by fuzz_volume in CI's 25 s): vtkNrrdReader::ReadHeader
# looped forever. Header lines are now checked to be text before VTK reads them.
expect("nrrd NUL in header", "bsfit", [input_file("nrrd-nul-in-header.nrrd"), "-o", out_json], 1,
       ["line 3 of the header holds a control byte (0x00)"])
expect("nrrd nan spacing", "bsfit", [input_file("nrrd-nan-spacing.nrrd"), "-o", out_json], 1,
       ["\"spacings\": \"nan\" is not a finite number"])
expect("mha nan spacing", "bsfit", [input_file("mha-nan-spacing.mha"), "-o", out_json], 1,
       ["ElementSpacing\": \"nan\" is not a finite number"])
expect("json NUL byte", "bsfit", [input_file("json-nul-byte.json"), "-o", out_json], 1,
       ["byte 73", "NUL byte"])
expect("integer wraps", "bsfit", [input_file("grid-degree-wraps.json"), "-o", out_json], 1,
       ["/degree/0", "integer 4294967297 is out of range"])
# The parser stops on the "}" after "tru" (byte 52 of 52), which it names, in our words.
expect("json syntax", "bsfit", [input_file("json-syntax.json"), "-o", out_json], 1,
       ["not valid JSON (byte 52)", "line 1, column 52", "invalid literal"])
sim = os.path.join(w, "sim.json")
write_json(sim, {"type": "simulation", "duration": 0.002, "dt": 0.001, "material": {"bulk_modulus": 0}})
expect("bulk_modulus 0", "bssim", [box, "--sim", sim, "-o", os.path.join(w, "s.pvd")], 1,
       ["/material/bulk_modulus"])

# Identical fibres (every layer the same three copies of one fibre) were fitted to a solid of
# volume 2e-31 mm^3, reported as such; now refused, naming the layers.
fibre = [[0, 0, 0], [1, 2, 10], [2, 3, 20], [3, 3, 30]]
same = write_json(os.path.join(w, "same-fibres.json"),
                  {"type": "fibres", "units": "mm", "regions": [{"name": "r", "layers": [[fibre] * 3] * 3}]})
expect("identical fibres", "bsfit", [same, "-o", out_json], 1,
       ["/regions/0/layers", "the layers span no volume"])
# A flat solid (every control point in z = 0) gave NaN pennation in bsfibres' summary and .vtp,
# in bsinfo --architecture and OpenSim's XML line; bssim divided by its zero volume.
flat = os.path.join(w, "flat.json")
write_json(flat, {"format": "bsolid", "version": 1, "units": "mm", "degree": [1, 1, 1], "periodic": [False] * 3,
                  "knots": [[0, 0, 1, 1]] * 3,
                  "control_points": [[40 * i, 40 * j, 0] for k in (0, 1) for j in (0, 1) for i in (0, 1)]})
expect("flat solid, bsfibres", "bsfibres", [flat, "-o", os.path.join(w, "flat.vtp")], 1,
       ["encloses no volume", "tracing fibres needs one"])
expect("flat solid, bsinfo --architecture", "bsinfo", [flat, "--architecture"], 1,
       ["encloses no volume", "the architecture needs one"])
expect("flat solid, bssim", "bssim", [flat, "--sim", os.path.join(a.data, "simulation-free.json"),
                                      "-o", os.path.join(w, "flat.pvd")], 1, ["encloses no volume"])
check(not os.path.exists(os.path.join(w, "flat.vtp")), "a refused bsfibres run wrote its output")
rc, out, err = run_limited("bsinfo", flat)
check(rc == 0 and "volume      0 mm^3" in out, f"bsinfo without --architecture still reports a flat solid:\n{out}{err}")

# ---- valid input misread: an ASCII NRRD was taken for raw bytes (labels 48 '0', 49 '1', 32 ' ').
# The same voxels raw and as text must give the same solid, bit for bit (same voxels, same code).
cyl = [1 if (i - 11.5) ** 2 + (j - 11.5) ** 2 <= 36 else 0 for k in range(10) for j in range(24) for i in range(24)]
head = "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 24 24 10\nspacings: 1 1 2\nencoding: {}\n\n"
raw_nrrd, ascii_nrrd = os.path.join(w, "cyl-raw.nrrd"), os.path.join(w, "cyl-ascii.nrrd")
with open(raw_nrrd, "wb") as f:
    f.write(head.format("raw").encode() + bytes(cyl))
with open(ascii_nrrd, "w") as f:
    f.write(head.format("ascii") + "\n".join(" ".join(map(str, cyl[r * 24:(r + 1) * 24])) for r in range(240)) + "\n")
solids = []
for src in (raw_nrrd, ascii_nrrd):
    dst = src.replace(".nrrd", ".json")
    rc, out, err = run_limited("bsfit", src, "-o", dst)
    check(rc == 0, f"bsfit {os.path.basename(src)}: exit {rc}\n{err}")
    solids.append(json.load(open(dst)) if rc == 0 else {})
check(solids[0].get("control_points") and solids[0].get("control_points") == solids[1].get("control_points")
      and solids[0].get("knots") == solids[1].get("knots"), "the ASCII NRRD fits the same solid as the raw one")

# ---- usage errors: exit code 2, the tool's prefix, on stderr ----
soleus = os.path.join(a.data, "soleus-contours.json")
expect("unknown option", "bsfit", [soleus, "--no-such-option", "-o", out_json], 2,
       ["usage error", "--no-such-option"])
expect("missing argument", "bsinfo", [], 2, ["usage error", "solid is required"])
expect("--seed -1", "bsfibres", [box, "--seed", "-1", "-o", os.path.join(w, "f.vtp")], 2,
       ["usage error", "expected a whole number >= 0"])
expect("--density 1e308", "bsinfo", [box, "--density", "1e308"], 2, ["usage error", "expected a number > 0 and at most 100"])
expect("--control 0", "bsfit", [soleus, "--control", "0,4,4", "-o", out_json], 2, ["usage error"])
rc, out, err = run_limited("bsinfo", "--help")
check(rc == 0 and "--density" in out and not err, f"--help: exit {rc}, on stdout:\n{out}\n{err}")

# ---- lost or left files ----
# A 4 KiB file size limit (ulimit -f 4): SIGXFSZ killed bsfit inside VTK's writer, leaving a
# temporary. Now the write fails with EFBIG: exit 1, no temporary, the existing output unchanged.
vtu = os.path.join(w, "full.vtu")
with open(vtu, "w") as f:
    f.write("previous contents\n")
expect("disk full", "bsfit", [soleus, "-o", vtu], 1, ["full.vtu", "cannot write"], fsize=4096)
check(open(vtu).read() == "previous contents\n", "a failed write changed the existing output")
# bssketch --log: a run that fails on its input leaves an existing log as it was.
log = os.path.join(w, "sketch.log")
with open(log, "w") as f:
    f.write("yesterday's log\n")
bad_profiles = write_json(os.path.join(w, "bad-profiles.json"), {"type": "profiles", "units": 5})
expect("bssketch --log kept", "bssketch", ["--profiles", bad_profiles, "--log", log, "--save", os.path.join(w, "p2.json")],
       1, ["/units", "expected a string"])
check(open(log).read() == "yesterday's log\n", "a failed bssketch run changed the existing log")

# ---- outputs other tools read: the .pvd is XML-escaped ----
pvd = os.path.join(w, "r&d.pvd")
rc, out, err = run_limited("bssim", box, "--sim", write_json(os.path.join(w, "ok.json"),
                           {"type": "simulation", "duration": 0.002, "dt": 0.001}), "-o", pvd)
check(rc == 0, f"bssim -o r&d.pvd: exit {rc}\n{err}")
if rc == 0:
    try:
        files = [d.get("file") for d in ET.parse(pvd).getroot().iter("DataSet")]
        check(files and all(f.startswith("r&d_") and os.path.exists(os.path.join(w, f)) for f in files),
              f"r&d.pvd lists its frames: {files}")
    except ET.ParseError as e:
        check(False, f"r&d.pvd is not well-formed XML: {e}")

# ---- bsembed takes bsfit's own .obj (single precision) of the envelope it was fitted as ----
sol_json, sol_obj = os.path.join(w, "soleus.json"), os.path.join(w, "soleus.obj")
rc, out, err = run_limited("bsfit", soleus, "-o", sol_json, "-o", sol_obj)
check(rc == 0, f"bsfit soleus: exit {rc}\n{err}")
nested = os.path.join(w, "soleus-nested.json")
rc, out, err = run_limited("bsembed", sol_obj, "--in", sol_json, "-o", nested)
check(rc == 0 and os.path.exists(nested), f"bsembed of bsfit's own .obj: exit {rc}\n{out}\n{err}")
if rc == 0:
    doc = json.load(open(nested))
    # Tolerance: two float ulps at the largest coordinate, the rounding the .obj carries.
    largest = max(abs(c) for p in doc["points"] for c in p)
    check(doc["outside"] == [] and doc["tolerance"] <= 2 * largest * 2 ** -23 * 1.0000001,
          f"no point outside, tolerance {doc['tolerance']} for coordinates up to {largest}")
    # Material coordinates are envelope parameters: a hand-edited 1.5 is refused by bsdeform.
    doc["material_coordinates"][0][0] = 1.5
    bad_nested = write_json(os.path.join(w, "bad-nested.json"), doc)
    expect("material coordinate 1.5", "bsdeform", [bad_nested, "--outer", sol_json, "-o", os.path.join(w, "d.obj")], 1,
           ["/material_coordinates/0/0", "must lie in [0, 1]"])

# ---- issue 28: inputs that were answered wrongly, or with "out of memory", in silence ----
# /dev/zero was read until memory ran out; a FIFO would block. Refused by kind, before reading.
for tool, argv in (("bsfit", ["/dev/zero", "-o", out_json]), ("bsinfo", ["/dev/zero"]),
                   ("bsrender", ["/dev/zero", "-o", os.path.join(w, "z.png")])):
    expect(f"/dev/zero, {tool}", tool, argv, 1, ["/dev/zero: not a regular file (a character device)"])
expect("a folder as input", "bsinfo", [w], 1, ["not a regular file (a directory)"])
# A .vti with Spacing="nan 1 1" was fitted (VTK read it as 1 1 1).
nan_vti = os.path.join(w, "nan-spacing.vti")
with open(nan_vti, "w") as f:
    f.write('<?xml version="1.0"?>\n<VTKFile type="ImageData" version="1.0" byte_order="LittleEndian">\n'
            '<ImageData WholeExtent="0 3 0 3 0 3" Origin="0 0 0" Spacing="nan 1 1">\n'
            '<Piece Extent="0 3 0 3 0 3"><PointData Scalars="l"><DataArray type="UInt8" Name="l" format="ascii">'
            + " ".join("1" for _ in range(64)) + '</DataArray></PointData></Piece></ImageData></VTKFile>\n')
expect("vti nan spacing", "bsfit", [nan_vti, "-o", out_json], 1, ['"Spacing": "nan" is not a finite number'])
# An ASCII STL with a garbage token, and a PLY declaring one vertex more than its data, were drawn.
tet = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
faces = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]
stl = os.path.join(w, "garbage-token.stl")
with open(stl, "w") as f:
    f.write("solid t\n")
    for k, t in enumerate(faces):
        f.write("facet normal 0 0 1\nouter loop\n")
        for i in t:
            f.write("vertex %g %g %s\n" % (tet[i][0], tet[i][1], "zz" if k == 2 and i == 3 else tet[i][2]))
        f.write("endloop\nendfacet\n")
    f.write("endsolid t\n")
expect("stl garbage token", "bsrender", [stl, "-o", os.path.join(w, "t.png")], 1,
       ["garbage-token.stl: line 19:", "is not a valid ASCII STL line here (expected vertex x y z)"])
ply = os.path.join(w, "count-plus-one.ply")
with open(ply, "w") as f:
    f.write("ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\nproperty float z\n"
            "element face 4\nproperty list uchar int vertex_indices\nend_header\n")
    f.writelines("%g %g %g\n" % p for p in tet)
    f.writelines("3 %d %d %d\n" % t for t in faces)
expect("ply vertex count + 1", "bsrender", [ply, "-o", os.path.join(w, "p.png")], 1,
       ["line 14: vertex 4 of the 5 the header declares: 4 values, its properties need 3"])

# ---- issue 28's CLI fuzzer (fuzz/cli_fuzz.py) ----
# A VTP whose offsets array is shorter than its polygons: bsembed's reader let VTK print its own
# error line before the tool's message (expect() checks the first line is the tool's).
expect("vtp short offsets, bsembed", "bsembed",
       [input_file("vtp-short-offsets.vtp"), "--in", box, "-o", os.path.join(w, "short.json")], 1,
       ["vtp-short-offsets.vtp", "cannot read it as VTK XML PolyData"])
check(not os.path.exists(os.path.join(w, "short.json")), "a refused bsembed run wrote its output")

# A MetaImage header line that is not "key = value" (here "3 0 0 0"): MetaIO stopped there with
# its own messages on the console, and the empty image was refused as "one slice along i".
expect("mha garbage header line", "bsfit", [input_file("mha-garbage-line.mha"), "-o", out_json], 1,
       ["mha-garbage-line.mha", "line 3 of the header is not \"key = value\""])

# A control point at -1e308: bsinfo printed "volume nan mm^3" and a NaN centroid (the products of
# three coordinates overflowed), exit 0. Solid files now hold coordinates to 1e100.
huge = json.load(open(box))
huge["control_points"][3][1] = -1e308
huge_solid = write_json(os.path.join(w, "huge-coordinate.json"), huge)
rc, out, err = expect("control point at -1e308, bsinfo", "bsinfo", [huge_solid], 1,
                      ["/control_points/3", "coordinate -1e+308 is beyond 1e100"])
check("nan" not in out.lower(), f"bsinfo printed NaN:\n{out}")

# A NIfTI header whose datatype (10) and bitpix (10) are no scalar type (a mutated
# nii-dim3-zero.nii): vtkNIFTIImageReader read out of bounds, SIGSEGV.
expect("nifti datatype 10", "bsfit", [input_file("nii-datatype-10.nii"), "-o", out_json, "--labels", "1,2"], 1,
       ["nii-datatype-10.nii", "datatype 10 with bitpix 10 is not a NIfTI scalar type"])

# Every kept input is run by a case above.
unused = sorted(set(os.listdir(corpus)) - used - {"README.md"})
check(not unused, f"corpus files no case runs: {unused}")
finish("cli_fuzz_regressions")
