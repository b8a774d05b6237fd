"""Seeds for the libFuzzer targets from the repository's data: each seed is the selector byte the
target reads first (which reader) followed by a file that reader takes. Usage:
make_seeds.py SOURCE_DIR OUT_DIR (writes OUT_DIR/json, OUT_DIR/volume, OUT_DIR/mesh, OUT_DIR/osim,
OUT_DIR/labels; the osim target reads no selector byte)."""
import glob
import os
import sys

src, out = sys.argv[1], sys.argv[2]


def put(target, selector, path):
    os.makedirs(os.path.join(out, target), exist_ok=True)
    with open(path, "rb") as f:
        body = f.read()
    if len(body) > 1 << 20:  # libFuzzer's inputs stay small; the big soleus files add nothing
        return
    name = f"{selector}-{os.path.basename(path)}"
    with open(os.path.join(out, target, name), "wb") as f:
        f.write(bytes([selector]) + body)


regressions = os.path.join(src, "tests", "data", "fuzz-regressions")
jsons = glob.glob(os.path.join(src, "data", "**", "*.json"), recursive=True) + \
    glob.glob(os.path.join(regressions, "*.json"))
for p in jsons:
    put("json", 0, p)  # as a solid file
    put("json", 1, p)  # as a fit input
# The fuzz targets' own kept crashers and inputs (fuzz/corpus/TARGET/) are already prefixed.
ext_volume = {".nrrd": 0, ".nii": 1, ".mha": 2, ".vti": 3}
ext_mesh = {".obj": 0, ".stl": 1, ".ply": 2, ".off": 3, ".vtp": 4}
for p in glob.glob(os.path.join(regressions, "*")) + glob.glob(os.path.join(src, "data", "**", "*"), recursive=True):
    e = os.path.splitext(p)[1].lower()
    if e in ext_volume:
        put("volume", ext_volume[e], p)
    if e in ext_mesh:
        put("mesh", ext_mesh[e], p)
# OpenSim models: the small hand-written ones in fuzz/osim-seeds/ (gait2392 is shared data, not here).
os.makedirs(os.path.join(out, "osim"), exist_ok=True)
for p in glob.glob(os.path.join(src, "fuzz", "osim-seeds", "*.osim")):
    with open(p, "rb") as f, open(os.path.join(out, "osim", os.path.basename(p)), "wb") as g:
        g.write(f.read())
# Label tables: the hand-written ones in fuzz/label-seeds/, each under its own form's selector.
ext_labels = {".ctbl": 0, ".txt": 1, ".csv": 2, ".json": 3}
for p in glob.glob(os.path.join(src, "fuzz", "label-seeds", "*")):
    put("labels", ext_labels[os.path.splitext(p)[1].lower()], p)
