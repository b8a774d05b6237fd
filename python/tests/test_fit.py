"""Fitting from numpy equals bsfit on the same data: the same solid (the same doubles, since the
arrays reach the same reader and plug-in), the same notes and figures, the same messages."""
import json

import re

import numpy as np
import pytest

import bsolid
from conftest import DATA, shared, tool_error, tool_json


def bsfit(tmp_path, src, *args):
    """bsfit's solid file and its --json summary for `src`."""
    out = tmp_path / "bsfit.json"
    summary = tool_json("bsfit", src, "-o", out, *args)
    return bsolid.load_regions(out), summary


def same_solids(ours, theirs):
    assert len(ours) == len(theirs)
    for a, b in zip(ours, theirs):
        assert a.region == b.region
        assert a.degrees == b.degrees and a.closed == b.closed and a.shape == b.shape
        for d in range(3):
            np.testing.assert_array_equal(a.knots[d], b.knots[d])
        np.testing.assert_array_equal(a.control_points, b.control_points)  # bit for bit


# bsfit names the options by its flags, the Python API by its keywords (FitOptions::option_names):
# the same notes otherwise.
FLAGS = {"--tolerance": "tolerance", "--control": "control", "--degree": "degree",
         "--slice-axis": "slice_axis", "--slices": "slices", "--axis": "axis", "--label": "label",
         "--section-map": "section_map", "--bone": "bones", "--smoothing": "smoothing",
         "--end-tolerance": "end_tolerance", "--correspondence": "correspondence"}


def as_keywords(notes):
    out = []
    for note in notes:
        for flag in sorted(FLAGS, key=len, reverse=True):
            note = re.sub(re.escape(flag) + r"\b", FLAGS[flag], note)
        out.append(note)
    return out


def same_summary(fit, summary, keys=("volume", "detJ_certified_min", "detJ_certified_max", "folded",
                                     "data_distance_max", "data_distance_rms", "surface_hausdorff",
                                     "surface_rms", "source_volume", "volume_error", "contours")):
    ours = fit.summary()
    assert ours["notes"] == as_keywords(summary["notes"])
    assert ours["type"] == summary["type"] and ours["name"] == summary["name"]
    for k in keys:
        assert (k in ours) == (k in summary), k
        if k in summary:
            # volume_error divides two totals summed in another order by Python: 1e-12.
            assert ours[k] == pytest.approx(summary[k], rel=1e-12, abs=0), k
    for r, s in zip(ours["regions"], summary["regions"]):
        assert r["name"] == s["name"] and r["control_points"] == s["control_points"]
        assert r["volume"] == pytest.approx(s["volume"], rel=1e-12)


def test_contours_from_arrays_equal_bsfit(tmp_path, capfd):
    f = json.load(open(DATA / "soleus-contours.json"))
    contours = [np.array(c["points"]) for c in f["contours"]]
    theirs, summary = bsfit(tmp_path, DATA / "soleus-contours.json")
    fit = bsolid.fit_contours(contours, name=f["name"])
    same_solids(fit.solids, theirs)
    same_summary(fit, summary)
    assert len(fit.contours) == len(contours) and fit.contours[0].shape[1] == 3
    assert fit.warnings == []  # fold-free
    out, err = capfd.readouterr()
    assert out == "" and err == ""  # notes are returned, not printed


def test_contours_options_equal_bsfit(tmp_path):
    f = json.load(open(DATA / "soleus-contours.json"))
    contours = [np.array(c["points"]) for c in f["contours"]]
    theirs, summary = bsfit(tmp_path, DATA / "soleus-contours.json", "--control", "3,16,8",
                            "--smoothing", "0.5", "--sample-at-maxima")
    fit = bsolid.fit_contours(contours, name=f["name"], control=(3, 16, 8), smoothing=0.5,
                              sample_at_maxima=True)
    same_solids(fit.solids, theirs)
    assert list(fit.solid.distinct) == [3, 16, 8]
    assert summary["regions"][0]["control_points"] == [3, 16, 8]


def test_fibre_sets_from_arrays_equal_bsfit(tmp_path):
    f = json.load(open(DATA / "soleus-fibres.json"))
    # Its marginal region folds as fitted: bsfit --allow-folds and allow_folds=True keep it.
    theirs, summary = bsfit(tmp_path, DATA / "soleus-fibres.json", "--allow-folds")
    regions = {r["name"]: [[np.array(fibre) for fibre in layer] for layer in r["layers"]]
               for r in f["regions"]}
    blocks = {r["name"]: r["fit"] for r in f["regions"] if "fit" in r}
    fit = bsolid.fit_fibres(regions, name=f["name"], fit_blocks=blocks, degree=(2, 2, 2),
                            allow_folds=True)
    same_solids(fit.solids, theirs)
    same_summary(fit, summary)
    assert [s.region for s in fit.solids] == ["posterior", "marginal", "anterior"]


def test_input_dict_equals_bsfit_on_the_file(tmp_path):
    for name in ("fibres-unipennate.json", "soleus-fibres.json"):  # the soleus folds (marginal)
        theirs, summary = bsfit(tmp_path, DATA / name, "--allow-folds")
        fit = bsolid.fit_input(json.load(open(DATA / name)), name=name, allow_folds=True)
        same_solids(fit.solids, theirs)
        same_summary(fit, summary)


def test_grid_from_array_equals_bsfit(tmp_path):
    # A bent tube lattice (3 x 8 x 5, v closed) written as a grid file for bsfit.
    i, j, k = np.meshgrid(np.arange(3), np.arange(8), np.arange(5), indexing="ij")
    t = 2 * np.pi * j / 8
    r = 1 + i
    pts = np.stack([r * np.cos(t) + 0.3 * k**2, 2 * r * np.sin(t), 10.0 * k], axis=-1)
    src = tmp_path / "tube.json"
    src.write_text(json.dumps({"type": "grid", "units": "mm", "degree": [1, 2, 2],
                               "periodic": [False, True, False], "counts": [3, 8, 5],
                               "points": pts.transpose(2, 1, 0, 3).reshape(-1, 3).tolist()}))
    theirs, _ = bsfit(tmp_path, src)
    fit = bsolid.fit_grid(pts, degree=(1, 2, 2), periodic=(False, True, False))
    same_solids(fit.solids, theirs)


def test_file_fit_equals_bsfit(tmp_path):
    theirs, summary = bsfit(tmp_path, DATA / "profile-example" / "profiles.json")
    fit = bsolid.fit(DATA / "profile-example" / "profiles.json")
    same_solids(fit.solids, theirs)
    same_summary(fit, summary)
    assert fit.notes  # the snapping notes


def test_profiles_from_arrays_equal_bsfit(tmp_path):
    src = DATA / "profile-example" / "profiles.json"
    f = json.load(open(src))
    theirs, summary = bsfit(tmp_path, src)
    fit = bsolid.fit_profiles(np.array(f["origin"]), np.array(f["insertion"]),
                              np.array(f["axial"]),
                              middle=np.array(f["middle"]) if "middle" in f else None,
                              bones=f.get("bones", ()), units=f.get("units", "mm"),
                              name=f.get("name", ""), fit_block=f.get("fit"),
                              folder=src.parent)
    same_solids(fit.solids, theirs)
    assert fit.notes == as_keywords(summary["notes"])


def test_bad_contours_raise_bsfits_message(tmp_path):
    f = json.load(open(DATA / "soleus-contours.json"))
    contours = [np.array(c["points"]) for c in f["contours"]]
    contours[3] = contours[3][:2]  # two points: not a loop
    body = {"type": "contours", "units": "mm", "name": f["name"],
            "contours": [{"points": c.tolist()} for c in contours]}
    (tmp_path / "contours.json").write_text(json.dumps(body))
    message = tool_error("bsfit", tmp_path / "contours.json", "-o", tmp_path / "x.json")
    with pytest.raises(bsolid.DataError) as e:
        bsolid.fit_contours(contours, name=f["name"])
    assert e.value.json_path.startswith("/contours/3")
    assert e.value.file == "contours"
    # The same words after the file name.
    assert str(e.value)[len("contours"):] == message[len(str(tmp_path / "contours.json")):]
    with pytest.raises(bsolid.DataError, match=r"contours\[1\]: expected an \(n, 3\) array"):
        bsolid.fit_contours([contours[0], np.zeros((4, 2))])
    with pytest.raises(bsolid.Error, match="smoothing: must be a number >= 0"):
        bsolid.fit_contours(contours, smoothing=-1)


def nifti_case():
    nib = pytest.importorskip("nibabel")
    path = shared("totalsegmentator-abdomen", "example_seg.nii.gz")
    img = nib.load(path)
    return path, np.asanyarray(img.dataobj), img.affine


@pytest.mark.parametrize("label", [88, 86])
def test_label_volume_from_nibabel_equals_bsfit(tmp_path, label):
    path, labels, affine = nifti_case()
    theirs, summary = bsfit(tmp_path, path, "--label", label)
    fit = bsolid.fit_labels(labels, affine, label=label, name=path.name)
    # nibabel's affine holds the header's float32 sform exactly, as VTK's reader does, and the
    # NRRD text carries it by repr: the same doubles reach the same slicing, so the same solid.
    same_solids(fit.solids, theirs)
    same_summary(fit, summary)


def test_label_volume_with_spacing_equals_bsfit_on_the_nrrd(tmp_path):
    # The real tibialis anterior mask read by bsfit, against the same voxels and spacing from
    # numpy: an axis-aligned 1 x 1 x 7 mm grid (the file's own header says so).
    path = shared("tibialis-anterior", "mask.nrrd")
    theirs, summary = bsfit(tmp_path, path)
    # Read the voxels back from the fitted contours' source: bsfit --save-contours is not the
    # voxels, so decode the NRRD here (gzip raw, header then data).
    import gzip
    raw = path.read_bytes()
    head, _, body = raw.partition(b"\n\n")
    h = dict(l.split(": ", 1) for l in head.decode().splitlines()[1:] if ": " in l)
    sizes = [int(x) for x in h["sizes"].split()]
    data = gzip.decompress(body) if h["encoding"] == "gzip" else body
    vox = np.frombuffer(data, dtype=np.uint8).reshape(sizes[::-1]).transpose(2, 1, 0)
    directions = [[float(x) for x in d.strip("()").split(",")]
                  for d in h["space directions"].split()]
    origin = [float(x) for x in h["space origin"].strip("()").split(",")] if "space origin" in h \
        else [0.0, 0.0, 0.0]
    A = np.eye(4)
    A[:3, :3] = np.array(directions).T
    A[:3, 3] = origin
    fit = bsolid.fit_labels(vox, A, name=path.name)
    same_solids(fit.solids, theirs)  # NRRD to NRRD: bit for bit
    same_summary(fit, summary)


def test_synthetic_label_volume_errors_and_fidelity():
    # A voxelised ellipsoid, semi-axes 8, 6, 20 mm on 0.5 mm voxels: the fit's volume within 1%
    # of the analytic 4/3 pi a b c (the README's 0.58% at this resolution).
    h = 0.5
    x, y, z = np.meshgrid(*(np.arange(-24, 24.01, h),) * 3, indexing="ij")
    lab = ((x / 8) ** 2 + (y / 6) ** 2 + (z / 20) ** 2 <= 1).astype(np.uint8)
    fit = bsolid.fit_labels(lab, spacing=(h, h, h), origin=(-24, -24, -24))
    V = 4 / 3 * np.pi * 8 * 6 * 20
    assert abs(fit.solid.volume()) == pytest.approx(V, rel=0.01)
    assert fit.warnings == []
    with pytest.raises(bsolid.DataError) as e:
        bsolid.fit_labels(lab, spacing=(h, h, h), label=5, name="ellipsoid")
    assert str(e.value).startswith("ellipsoid: ") and "5" in str(e.value)
    with pytest.raises(bsolid.DataError, match="a label volume is a 3-D array"):
        bsolid.fit_labels(lab[0])
    # A zero axis (its spacing 0) is refused by the header check, naming the field.
    with pytest.raises(bsolid.DataError, match="the vector of axis j is zero"):
        bsolid.fit_labels(lab, affine=np.diag([1.0, 0.0, 1.0, 1.0]))
    # Two axes along one direction, neither zero: refused as dependent.
    parallel = np.diag([1.0, 1.0, 1.0, 1.0])
    parallel[0, 1] = 1.0
    parallel[1, 1] = 0.0
    with pytest.raises(bsolid.DataError, match="the image's axes are not independent"):
        bsolid.fit_labels(lab, affine=parallel)


def test_two_headed_label_branches():
    # Two elliptic heads 14 mm apart that close in below into one trunk (as the C++ test's): a
    # trunk and two heads, one solid each, the union within 1% of the voxels' volume; with
    # branches=False the largest piece of each slice loses a head (-31% there, so under 80%).
    sp = np.array([0.9, 1.0, 2.0])
    i, j, k = np.meshgrid(np.arange(44), np.arange(40), np.arange(44), indexing="ij")
    x, y, z = i * sp[0], j * sp[1], k * sp[2]
    d = 7 * np.minimum(1.0, (z - 6) / 34)
    heads = (((x - 22 + d) / 6) ** 2 + ((y - 20) / 5) ** 2 <= 1) | \
            (((x - 22 - d) / 6) ** 2 + ((y - 20) / 5) ** 2 <= 1)
    lab = (heads & (z >= 6) & (z <= 80)).astype(np.uint8)
    fit = bsolid.fit_labels(lab, spacing=sp, origin=(-300, 120, 800), name="heads")
    assert [s.region for s in fit.solids] == ["branch 1", "branch 2", "branch 3"]
    total = sum(abs(s.volume()) for s in fit.solids)
    assert total == pytest.approx(lab.sum() * sp.prod(), rel=0.01)
    assert fit.warnings == []
    one = bsolid.fit_labels(lab, spacing=sp, origin=(-300, 120, 800), branches=False)
    assert len(one.solids) == 1 and abs(one.solid.volume()) < 0.8 * total


def ellipsoid_mesh(a=8.0, b=6.0, c=20.0, rings=24, around=32):
    """A closed triangulated ellipsoid, outward-oriented: poles and rings of `around` points."""
    th = np.pi * np.arange(1, rings) / rings
    ph = 2 * np.pi * np.arange(around) / around
    T, P = np.meshgrid(th, ph, indexing="ij")
    ring = np.stack([a * np.sin(T) * np.cos(P), b * np.sin(T) * np.sin(P), c * np.cos(T)], -1)
    v = np.concatenate([[[0, 0, c]], ring.reshape(-1, 3), [[0, 0, -c]]])
    at = lambda i, j: 1 + i * around + j % around  # noqa: E731
    bottom = len(v) - 1
    f = [[0, at(0, j), at(0, j + 1)] for j in range(around)]
    for i in range(rings - 2):
        for j in range(around):
            f += [[at(i, j), at(i + 1, j), at(i + 1, j + 1)], [at(i, j), at(i + 1, j + 1), at(i, j + 1)]]
    f += [[bottom, at(rings - 2, j + 1), at(rings - 2, j)] for j in range(around)]
    return v, np.array(f)


def test_mesh_from_arrays_equals_bsfit(tmp_path):
    v, f = ellipsoid_mesh()
    # OpenMesh's .obj reader keeps coordinates as float32 (measured on this mesh in doubles: the
    # solids differ by 1e-6 mm and a twist note's median by 1.7%). Coordinates that are float32
    # values read the same both ways, so the two fits must agree to the bit.
    v = v.astype(np.float32).astype(np.float64)
    src = tmp_path / "ellipsoid.obj"
    with open(src, "w") as out:  # repr: the shortest digits that read back as the same double
        out.writelines(f"v {x!r} {y!r} {z!r}\n" for x, y, z in v.tolist())
        out.writelines(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in f.tolist())
    theirs, summary = bsfit(tmp_path, src)
    fit = bsolid.fit_mesh(v, f, name=src.name)
    same_solids(fit.solids, theirs)
    same_summary(fit, summary)
    # The same mesh as polygons (a list of lists) fits the same solid.
    same_solids(bsolid.fit_mesh(v, f.tolist()).solids, theirs)


def test_mesh_errors():
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
    f = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2]])  # one face missing: open
    with pytest.raises(bsolid.DataError, match="^tet: the mesh is not closed"):
        bsolid.fit_mesh(v, f, name="tet")
    with pytest.raises(bsolid.DataError, match="outside 0 .. 3"):
        bsolid.fit_mesh(v, np.array([[0, 1, 4]]))


def test_outputs_equal_bsfits(tmp_path):
    src = DATA / "soleus-fibres.json"  # three regions: every mesh holds them all
    names = ["m.json", "m.obj", "m.vtp", "m.vtu", "m.bezier.vtu"]
    (tmp_path / "tool").mkdir(), (tmp_path / "py").mkdir()
    args = ["--allow-folds"]  # the marginal region folds as fitted
    for n in names:
        args += ["-o", tmp_path / "tool" / n]
    tool_json("bsfit", src, *args)
    fit = bsolid.fit(src, allow_folds=True)
    fit.write(*[tmp_path / "py" / n for n in names])
    for n in names:
        assert (tmp_path / "py" / n).read_bytes() == (tmp_path / "tool" / n).read_bytes(), n
    # A .vts holds one structured grid: refused for three regions before anything is written.
    with pytest.raises(bsolid.Error, match="vts"):
        fit.write(tmp_path / "py" / "x.json", tmp_path / "py" / "x.vts")
    assert not (tmp_path / "py" / "x.json").exists()
