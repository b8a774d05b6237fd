"""bsolid: B-spline solids for anatomical muscle models (Ng-Thow-Hing & Fiume 2002), numpy in and out.

Positions are float64 arrays in the solid's ``units`` (mm unless a file says otherwise); material
coordinates (u, v, w) run u from the axis (0) to the surface (1), v around, w from origin (0) to
insertion (1). Errors about data are ``bsolid.DataError`` (a ``ValueError``) with the messages the
command-line tools print.

Quick start::

    import bsolid, numpy as np
    solid = bsolid.Solid.load("soleus.json")
    x = solid.evaluate(np.random.rand(1000, 3))          # (1000, 3) mm
    fit = bsolid.fit_contours([c0, c1, c2, c3])          # list of (n_i, 3) arrays
    fit.solid.write("soleus.vtu", "soleus.json")
"""

from __future__ import annotations

import json
import math
import os
import tempfile
from dataclasses import dataclass, field
from typing import Any, Iterable, Mapping, Sequence

import numpy as np

from . import _bsolid
from ._bsolid import (
    DataError,
    Error,
    Fibres,
    InvalidKnots,
    SingularSystem,
    Solid,
    input_types,
    mesh_extensions,
    output_extensions,
    volume_extensions,
)

__version__ = _bsolid.__version__

for _cls in (Error, DataError, InvalidKnots, SingularSystem):
    _cls.__module__ = "bsolid"  # tracebacks say bsolid.DataError

__all__ = [
    "Solid", "Fibres", "FitResult", "Error", "DataError", "InvalidKnots", "SingularSystem",
    "load_regions", "save_regions", "write", "fit", "fit_input", "fit_contours", "fit_fibres",
    "fit_grid", "fit_profiles", "fit_labels", "fit_mesh", "trace_fibres", "write_contours",
    "input_types", "output_extensions", "volume_extensions", "mesh_extensions",
]

_METRES_PER_UNIT = {"mm": 1e-3, "cm": 1e-2, "m": 1.0}


def _data_error(file: str, json_path: str, reason: str) -> DataError:
    """A DataError raised from Python, worded and carrying .file/.json_path/.reason as the C++
    ones do ("file: at /json/path: reason")."""
    msg = (f"{file}: " if file else "") + (f"at {json_path}: " if json_path else "") + reason
    e = DataError(msg)
    e.file, e.json_path, e.reason = file, json_path, reason
    return e


# ---- Solid: construction and the methods that are simpler in Python ----

def _solid_init(self, knots, degrees, closed, control_points, units: str = "mm") -> None:
    """A solid from three knot vectors, degrees (pu, pv, pw), closed flags and control points
    of shape (nu, nv, nw, 3) indexed [i, j, k] (a closed direction holds its p wrapped points;
    the points are copied)."""
    q = np.asarray(control_points, dtype=np.float64)
    if q.ndim != 4:
        raise Error(f"control_points: expected shape (nu, nv, nw, 3), got {q.shape}")
    k = [np.asarray(t, dtype=np.float64).ravel().tolist() for t in knots]
    if len(k) != 3:
        raise Error(f"knots: expected three knot vectors, got {len(k)}")
    self.__init_from__(k, tuple(int(d) for d in degrees), tuple(bool(c) for c in closed), q, units)


def _solid_write(self, *paths: str | os.PathLike, resolution: Sequence[int] | None = None) -> None:
    """Writes the solid to every path by extension (``output_extensions()``: .vtu .bezier.vtu .vtp
    .obj .vts .json), all of them or none (docs/formats/outputs.md). ``resolution``: samples per
    direction of the meshes."""
    write(paths, [self], resolution=resolution, units=self.units, name=self.name,
          source=self.source)


def _solid_mass(self, density: float = 1.0) -> float:
    """Mass: density (mass per units^3) times the unsigned volume."""
    return self.mass_properties(density)["mass"]


def _solid_centroid(self) -> np.ndarray:
    """Centroid (3,) in units."""
    return np.array(self.mass_properties(1.0)["centroid"])


def _solid_inertia(self, density: float = 1.0) -> np.ndarray:
    """Inertia tensor (3, 3) about the centroid, in mass * units^2 for density mass / units^3."""
    return self.mass_properties(density)["inertia"]


def _solid_fibres(self, count: int = 500, seeds: str = "sobol", seed: int = 0,
                  samples: int = 64, line_of_action=None) -> Fibres:
    """Fibres (Sobol streamlines by default) through ``count`` seeds; see trace_fibres."""
    return trace_fibres([self], count, seeds=seeds, seed=seed, samples=samples,
                        line_of_action=line_of_action)


def _solid_architecture(self, **kwargs) -> dict:
    """The architecture of this solid as ``bsinfo --architecture --json`` reports it; see
    architecture()."""
    return architecture([self], **kwargs)


def _solid_to_pyvista(self, resolution: Sequence[int] | None = None):
    """The solid sampled on a grid as a pyvista.StructuredGrid with point data
    MaterialCoordinates (u, v, w) and JacobianDeterminant (units^3). ``resolution``: samples per
    direction (default 4 per knot span, +1 in open directions, as the .vtu). Needs pyvista."""
    pv = _pyvista()
    if resolution is None:
        resolution = [4 * (self.shape[d] - self.degrees[d]) + (0 if self.closed[d] else 1)
                      for d in range(3)]
    params = []
    for d in range(3):
        lo, hi = self.domain[d]
        n = int(resolution[d])
        # A closed direction repeats its first sample at the end, so the picture is closed.
        params.append(np.linspace(lo, hi, n + 1 if self.closed[d] else n))
    g = self.evaluate_grid(*params, derivatives=True)
    x = g["x"]
    J = np.einsum("...i,...i->...", g["xu"], np.cross(g["xv"], g["xw"]))
    grid = pv.StructuredGrid(x[..., 0], x[..., 1], x[..., 2])
    uu, vv, ww = np.meshgrid(*params, indexing="ij")
    grid.point_data["MaterialCoordinates"] = np.stack(
        [uu.ravel(order="F"), vv.ravel(order="F"), ww.ravel(order="F")], axis=1)
    grid.point_data["JacobianDeterminant"] = J.ravel(order="F")
    return grid


Solid.__init_from__ = Solid.__init__
Solid.__init__ = _solid_init
Solid.write = _solid_write
Solid.mass = _solid_mass
Solid.centroid = _solid_centroid
Solid.inertia = _solid_inertia
Solid.fibres = _solid_fibres
Solid.architecture = _solid_architecture
Solid.to_pyvista = _solid_to_pyvista


def _fibres_to_pyvista(self):
    """The fibres as a pyvista.PolyData of polylines, with cell data Length (units),
    PennationAngle (mean of both ends, degrees) and Region. Needs pyvista."""
    pv = _pyvista()
    pts = self.points
    F, S = pts.shape[0], pts.shape[1]
    lines = np.empty((F, S + 1), dtype=np.int64)
    lines[:, 0] = S
    lines[:, 1:] = np.arange(F * S).reshape(F, S)
    poly = pv.PolyData(pts.reshape(-1, 3), lines=lines.ravel())
    poly.cell_data["Length"] = self.length
    poly.cell_data["PennationAngle"] = np.degrees(self.pennation.mean(axis=1))
    poly.cell_data["Region"] = self.region.astype(np.int32)
    return poly


def _fibres_architecture(self, specific_tension: float = 60.0,
                         sarcomere_length: float | None = None) -> dict:
    """See architecture()."""
    return _architecture_of(self, specific_tension, sarcomere_length)


Fibres.to_pyvista = _fibres_to_pyvista
Fibres.architecture = _fibres_architecture


def _pyvista():
    try:
        import pyvista
    except ImportError as e:  # optional dependency
        raise ImportError("to_pyvista needs pyvista (pip install pyvista)") from e
    return pyvista


# ---- files of several regions, outputs ----

def load_regions(path: str | os.PathLike) -> list[Solid]:
    """Every region of a solid file of either form, in file order. Each solid's ``region`` is its
    region's name (empty for a single-solid file) and ``name`` the muscle's."""
    solids, _name, _units, _source = _bsolid._load_regions(os.fspath(path))
    return solids


def save_regions(path: str | os.PathLike, solids: Sequence[Solid], name: str | None = None) -> None:
    """Writes the regions (their ``region`` names, unique) as one solid file, atomically: the
    multi-region form unless it is one unnamed solid."""
    solids = list(solids)
    if not solids:
        raise Error("save_regions: no solid given")
    _bsolid._save_regions(os.fspath(path), solids, solids[0].name if name is None else name,
                          solids[0].units, solids[0].source)


def write(paths: Iterable[str | os.PathLike], solids: Sequence[Solid],
          resolution: Sequence[int] | None = None, units: str | None = None,
          name: str | None = None, source: str = "") -> None:
    """Writes a muscle of one or several solids (regions) to every path, by extension, all of them
    or none (bsfit's -o). Raises Error for an unknown extension or a missing folder before
    writing anything."""
    paths = [os.fspath(p) for p in paths]
    solids = list(solids)
    if not solids:
        raise Error("write: no solid given")
    res = None if resolution is None else tuple(int(r) for r in resolution)
    _bsolid._write_outputs(paths, solids, res, units or solids[0].units,
                           solids[0].name if name is None else name, source)


# ---- fitting ----

@dataclass
class FitResult:
    """What a fit made and said.

    ``solids``: every region's solid in input order (one for most inputs); ``solid`` the first.
    ``report``: input, type, name, units, notes and the fidelity measures bsfit prints.
    ``notes``: plain sentences about what was done to the data (never repaired silently).
    ``warnings``: what bsfit flags (a folded region, only with allow_folds=True: without, a fold
    raises DataError). Each solid's ``certify()`` is the fit's own certificate, not computed again. ``contours``: the contours fitted, bottom to
    top, (n_i, 3) each (contours, label volumes and meshes).
    """

    solids: list
    report: dict
    contours: list = field(default_factory=list)
    warnings: list = field(default_factory=list)

    @property
    def solid(self) -> Solid:
        return self.solids[0]

    @property
    def notes(self) -> list:
        return self.report["notes"]

    def summary(self) -> dict:
        """The figures of ``bsfit --json`` (without outputs and time): per region control points,
        degree, volume (units^3, unsigned) and the fold certificate; totals; fidelity."""
        r = self.report
        out = {k: r[k] for k in ("input", "type", "name", "units", "notes")}
        regions, total = [], 0.0
        lo, hi, folded = math.inf, -math.inf, False
        for s in self.solids:
            V = abs(s.volume())
            c = s.certify()
            regions.append({"name": s.region, "control_points": list(s.distinct),
                            "degree": list(s.degrees), "volume": V,
                            "detJ_certified_min": c["lower"], "detJ_certified_max": c["upper"],
                            "detJ_min": c["min_value"], "detJ_max": c["max_value"],
                            "folded": not c["fold_free"], "fold_free": c["fold_free"]})
            total += V
            lo, hi = min(lo, c["lower"]), max(hi, c["upper"])
            folded = folded or not c["fold_free"]
        out.update(regions=regions, volume=total, detJ_certified_min=lo, detJ_certified_max=hi,
                   folded=folded, fold_free=not folded)
        if len(regions) == 1:
            out.update(detJ_min=regions[0]["detJ_min"], detJ_max=regions[0]["detJ_max"])
        for k in ("data_distance_what", "data_distance_max", "data_distance_rms", "surface_what",
                  "surface_hausdorff", "surface_rms", "source_volume", "source_volume_what",
                  "cut_by_field_of_view", "cut_faces"):
            if k in r:
                out[k] = r[k]
        if "source_volume" in r:
            out["volume_error"] = (total - r["source_volume"]) / r["source_volume"]
        if self.contours:
            out["contours"] = len(self.contours)
        return out

    def write(self, *paths: str | os.PathLike, resolution: Sequence[int] | None = None) -> None:
        """Writes every region to every path, as ``bsfit -o`` does."""
        write(paths, self.solids, resolution=resolution, units=self.report["units"],
              name=self.report["name"], source=os.path.basename(self.report["input"]))

    def save_contours(self, path: str | os.PathLike) -> None:
        """Writes the fitted contours as a contours input file (bsfit --save-contours)."""
        if not self.contours:
            raise Error(f'save_contours: a "{self.report["type"]}" input has no contours '
                        "(contours, label volumes and meshes do)")
        write_contours(path, self.contours, units=self.report["units"], name=self.report["name"],
                       source="bsolid " + os.path.basename(self.report["input"]))


def _options(control=None, degree=None, smoothing=None, end_tolerance=None, bones=None,
             label=None, slice_axis=None, axis=None, slices=None,
             sample_at_maxima=False, untangle=True, branches=True, allow_folds=False) -> dict:
    """bsfit's options, checked as bsfit checks them (untangle=False: bsfit --no-untangle;
    branches=False: bsfit --no-branches; allow_folds=True: bsfit --allow-folds, else a fit the
    fold certificate does not prove fold-free raises DataError naming the fold)."""
    o: dict[str, Any] = {"sample_at_maxima": bool(sample_at_maxima), "untangle": bool(untangle),
                         "branches": bool(branches), "allow_folds": bool(allow_folds)}
    for key, value in (("control", control), ("degree", degree)):
        if value is not None:
            v = tuple(int(x) for x in value)
            if len(v) != 3:
                raise Error(f"{key}: expected three numbers (u, v, w), got {len(v)}")
            o[key] = v
    for key, value in (("smoothing", smoothing), ("end_tolerance", end_tolerance)):
        if value is not None:
            if not (float(value) >= 0):
                raise Error(f"{key}: must be a number >= 0, got {value}")
            o[key] = float(value)
    if bones:
        o["bones"] = [os.fspath(b) for b in bones]
    if label is not None:
        o["label"] = int(label)
    if slice_axis is not None:
        o["slice_axis"] = {"i": 0, "j": 1, "k": 2}.get(slice_axis, slice_axis)
        if o["slice_axis"] not in (0, 1, 2):
            raise Error(f"slice_axis: expected 'i', 'j', 'k' or 0, 1, 2, got {slice_axis!r}")
    if axis is not None:
        a = tuple(float(x) for x in axis)
        if len(a) != 3 or not all(math.isfinite(x) for x in a) or not any(a):
            raise Error(f"axis: expected a non-zero finite direction (x, y, z), got {axis!r}")
        o["axis"] = a
    if slices is not None:
        o["slices"] = int(slices)
    return o


def _result(raw: dict) -> FitResult:
    r = FitResult(solids=raw["solids"], report=raw["report"], contours=raw["contours"])
    for s in r.solids:
        c = s.certify()
        if not c["fold_free"]:
            where = f"region {s.region}: " if s.region else ""
            r.warnings.append(where + c["description"])
    return r


def fit(path: str | os.PathLike, **options) -> FitResult:
    """Fits an input file as ``bsfit`` does: JSON inputs by their "type", label volumes
    (.nrrd .nii .nii.gz .mha .mhd .vti) and surface meshes (.stl .obj .ply .off .vtp). Options
    are bsfit's: control=(nu, nv, nw), degree=(pu, pv, pw), smoothing, end_tolerance, bones,
    label, slice_axis ('i', 'j', 'k'), axis=(x, y, z), slices, sample_at_maxima, untangle,
    branches (False: keep the largest piece of each slice instead of one solid per branch),
    allow_folds (False: a fit not proven fold-free after untangling raises DataError with the
    worst det J, its (u, v, w) and the folded volume fraction; True: it is returned, with its
    fold in ``warnings``)."""
    return _result(_bsolid._fit_file(os.fspath(path), _options(**options)))


def _jsonable(x):
    if isinstance(x, np.ndarray):
        return x.tolist()
    if isinstance(x, Mapping):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, np.generic):
        return x.item()
    if isinstance(x, os.PathLike):
        return os.fspath(x)
    return x


def fit_input(data: Mapping, name: str = "input.json", folder: str | os.PathLike | None = None,
              **options) -> FitResult:
    """Fits an input held in memory in the JSON form of docs/formats/ (a dict whose "type" is
    grid, contours, fibres or profiles; numpy arrays allowed anywhere a list is), exactly as
    bsfit fits the same file. Messages name ``name``; relative bone files resolve in ``folder``.
    Python floats go through JSON by their shortest round-trip repr: no digit is lost."""
    text = json.dumps(_jsonable(data), allow_nan=True)
    path = name if folder is None else os.path.join(os.fspath(folder), name)
    return _result(_bsolid._fit_text(text, path, _options(**options)))


def _points(a, what: str) -> list:
    p = np.asarray(a, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] != 3:
        raise _data_error(what, "", f"expected an (n, 3) array of points, got shape {p.shape}")
    return p.tolist()


def fit_contours(contours: Sequence, units: str = "mm", name: str = "", **options) -> FitResult:
    """Fits a stack of transverse contours (Sect. 4): a list of (n_i, 3) arrays, bottom to top,
    each a closed loop (docs/formats/contours.md). Messages name "contours" and the JSON path of
    the equivalent file (e.g. ``contours: at /contours/3/points: ...`` for contours[3])."""
    d = {"type": "contours", "units": units, "name": name,
         "contours": [{"points": _points(c, f"contours[{i}]")} for i, c in enumerate(contours)]}
    return fit_input(d, name="contours", **options)


def fit_fibres(regions: Mapping[str, Sequence], units: str = "mm", name: str = "",
               fit_blocks: Mapping[str, Mapping] | None = None, **options) -> FitResult:
    """Fits digitised fibre sets (Sect. 5), one solid per region: ``regions`` maps a region's name
    to its layers (superficial to deep), a layer being a list of fibres, a fibre an (n, 3) array
    from origin to insertion (docs/formats/fibres.md). ``fit_blocks`` optionally gives a region's
    own {"control_points": ..., "degree": ...}."""
    rs = []
    for rname, layers in regions.items():
        r = {"name": rname, "layers": [[np.asarray(f, dtype=np.float64) for f in layer]
                                       for layer in layers]}
        if fit_blocks and rname in fit_blocks:
            r["fit"] = dict(fit_blocks[rname])
        rs.append(r)
    return fit_input({"type": "fibres", "units": units, "name": name, "regions": rs},
                     name="fibres", **options)


def fit_grid(points, degree: Sequence[int] = (2, 2, 2), periodic: Sequence[bool] = (False,) * 3,
             units: str = "mm", **options) -> FitResult:
    """Interpolates a lattice of points (nu, nv, nw, 3) indexed [i, j, k] at the basis maxima
    (Eq. 2; docs/formats/grid.md); a closed direction gives its distinct samples only."""
    p = np.asarray(points, dtype=np.float64)
    if p.ndim != 4 or p.shape[3] != 3:
        raise _data_error("grid", "", f"expected points of shape (nu, nv, nw, 3), got {p.shape}")
    flat = p.transpose(2, 1, 0, 3).reshape(-1, 3)  # u fastest, then v, then w
    d = {"type": "grid", "units": units, "degree": [int(x) for x in degree],
         "periodic": [bool(x) for x in periodic], "counts": list(p.shape[:3]), "points": flat}
    return fit_input(d, name="grid", **options)


def fit_profiles(origin, insertion, axial, middle=None, bones: Sequence = (), units: str = "mm",
                 name: str = "", fit_block: Mapping | None = None,
                 folder: str | os.PathLike | None = None, **options) -> FitResult:
    """Fits profile curves sketched on bones (Sect. 6): origin and insertion loops (n, 3), the
    axial curve (m, 3) between them, optionally a middle loop; ``bones`` are mesh files (or
    {"file", "scale"}) relative to ``folder`` (docs/formats/profiles.md)."""
    d: dict[str, Any] = {"type": "profiles", "units": units, "name": name,
                         "origin": _points(origin, "origin"),
                         "insertion": _points(insertion, "insertion"),
                         "axial": _points(axial, "axial")}
    if middle is not None:
        d["middle"] = _points(middle, "middle")
    if bones:
        d["bones"] = [_jsonable(b) for b in bones]
    if fit_block:
        d["fit"] = dict(fit_block)
    return fit_input(d, name="profiles", folder=folder, **options)


# NRRD types for the label dtypes bsfit reads.
_NRRD_TYPES = {"int8": "int8", "uint8": "uint8", "int16": "int16", "uint16": "uint16",
               "int32": "int32", "uint32": "uint32", "int64": "int64", "uint64": "uint64",
               "float32": "float", "float64": "double"}


def fit_labels(labels, affine=None, spacing=None, origin=None, name: str = "labels",
               **options) -> FitResult:
    """Fits one label of a segmentation given as a 3-D array indexed [i, j, k] (as nibabel's
    ``img.get_fdata()`` / ``np.asanyarray(img.dataobj)`` give it) with its 4x4 voxel-to-world
    ``affine`` (nibabel's ``img.affine``, mm), or ``spacing`` (3,) and ``origin`` (3,) for an axis-
    aligned grid. Voxel (i, j, k) sits at affine @ (i, j, k, 1). The array is handed to the same
    reader as ``bsfit mask.nrrd`` (through a temporary raw NRRD with the affine as its space
    directions), so the result equals bsfit's on a file with the same voxels and geometry.
    Options as for fit(): label, slice_axis, control, degree, smoothing, sample_at_maxima.
    Messages name ``name``."""
    a = np.asarray(labels)
    if a.ndim != 3:
        raise _data_error(name, "", f"a label volume is a 3-D array, got shape {a.shape}")
    if a.dtype == np.bool_:
        a = a.astype(np.uint8)
    t = _NRRD_TYPES.get(a.dtype.name)
    if t is None:
        raise _data_error(name, "", f"labels of dtype {a.dtype} are not supported (integers or floats)")
    if affine is not None:
        if spacing is not None or origin is not None:
            raise Error("fit_labels: give either affine or spacing and origin, not both")
        A = np.asarray(affine, dtype=np.float64)
        if A.shape not in ((4, 4), (3, 4)):
            raise _data_error(name, "", f"the affine must be 4 x 4 (or 3 x 4), got {A.shape}")
        directions, o = A[:3, :3], A[:3, 3]
    else:
        sp = np.ones(3) if spacing is None else np.asarray(spacing, dtype=np.float64).ravel()
        o = np.zeros(3) if origin is None else np.asarray(origin, dtype=np.float64).ravel()
        if sp.shape != (3,) or o.shape != (3,):
            raise _data_error(name, "", "spacing and origin must give three numbers each")
        directions = np.diag(sp)
    if not np.all(np.isfinite(directions)) or not np.all(np.isfinite(o)):
        raise _data_error(name, "", "the image's geometry is not finite")

    def vec(v):
        return "(" + ",".join(repr(float(x)) for x in v) + ")"

    # Column a of the affine is the step of index a: NRRD's space direction a.
    header = ("NRRD0004\n"
              f"type: {t}\ndimension: 3\nspace: right-anterior-superior\n"
              f"sizes: {a.shape[0]} {a.shape[1]} {a.shape[2]}\n"
              f"space directions: {vec(directions[:, 0])} {vec(directions[:, 1])} "
              f"{vec(directions[:, 2])}\n"
              f"space origin: {vec(o)}\n"
              "endian: little\nencoding: raw\n\n")
    data = np.asarray(a, dtype=a.dtype.newbyteorder("<")).tobytes(order="F")  # i fastest
    with tempfile.TemporaryDirectory(prefix="bsolid-") as tmp:
        path = os.path.join(tmp, "labels.nrrd")
        with open(path, "wb") as f:
            f.write(header.encode("ascii"))
            f.write(data)
        raw = _bsolid._fit_file(path, _options(**options), name)
    return _result(raw)


def fit_mesh(vertices, faces, name: str = "mesh", **options) -> FitResult:
    """Fits a closed surface mesh of a muscle: vertices (n, 3) in mm and faces, an (m, 3) integer
    array of triangles or a list of polygons (vertex indices from 0), consistently oriented. The
    mesh goes to the same reader as ``bsfit mesh.vtp`` (through a temporary VTK XML file with
    float64 points: no digit lost). Options as for fit(): axis, slices, control, degree,
    smoothing. Messages name ``name``."""
    v = np.asarray(vertices, dtype=np.float64)
    if v.ndim != 2 or v.shape[1] != 3:
        raise _data_error(name, "", f"vertices: expected an (n, 3) array, got shape {v.shape}")
    if isinstance(faces, np.ndarray) and faces.ndim == 2:
        polys = [faces[:, k] for k in range(faces.shape[1])]
        conn = np.stack(polys, axis=1).astype(np.int64).ravel()
        offsets = np.arange(1, faces.shape[0] + 1, dtype=np.int64) * faces.shape[1]
    else:
        lists = [np.asarray(f, dtype=np.int64).ravel() for f in faces]
        conn = np.concatenate(lists) if lists else np.zeros(0, dtype=np.int64)
        offsets = np.cumsum([len(f) for f in lists], dtype=np.int64)
    if conn.size and (conn.min() < 0 or conn.max() >= len(v)):
        raise _data_error(name, "", f"faces: a vertex index is outside 0 .. {len(v) - 1}")

    def numbers(x):
        return " ".join(repr(float(y)) if x.dtype.kind == "f" else str(int(y)) for y in x.ravel())

    xml = ('<?xml version="1.0"?>\n<VTKFile type="PolyData" version="1.0" byte_order="LittleEndian"'
           ' header_type="UInt64">\n<PolyData>\n'
           f'<Piece NumberOfPoints="{len(v)}" NumberOfPolys="{len(offsets)}">\n'
           '<Points><DataArray type="Float64" NumberOfComponents="3" format="ascii">\n'
           f"{numbers(v)}\n</DataArray></Points>\n<Polys>\n"
           f'<DataArray type="Int64" Name="connectivity" format="ascii">\n{numbers(conn)}\n'
           '</DataArray>\n'
           f'<DataArray type="Int64" Name="offsets" format="ascii">\n{numbers(offsets)}\n'
           "</DataArray>\n</Polys>\n</Piece>\n</PolyData>\n</VTKFile>\n")
    with tempfile.TemporaryDirectory(prefix="bsolid-") as tmp:
        path = os.path.join(tmp, "mesh.vtp")
        with open(path, "w") as f:
            f.write(xml)
        raw = _bsolid._fit_file(path, _options(**options), name)
    return _result(raw)


def write_contours(path: str | os.PathLike, contours: Sequence, units: str = "mm", name: str = "",
                   source: str = "") -> None:
    """Writes contours (a list of (n_i, 3) arrays) as a contours input file, atomically."""
    arrays = [np.ascontiguousarray(c, dtype=np.float64) for c in contours]
    _bsolid._write_contours(os.fspath(path), arrays, units, name, source)


# ---- fibres and architecture ----

def trace_fibres(solids: Sequence[Solid] | Solid, count: int = 500, seeds: str = "sobol",
                 seed: int = 0, samples: int = 64, line_of_action=None) -> Fibres:
    """Fibres as streamlines of dx/dw (Sect. 5.2), as ``bsfibres`` traces them: ``count`` seeds
    in the whole muscle shared out by volume, "sobol" (default; ``seed`` != 0 a digital shift),
    "random" (generator seed ``seed + region``) or "grid"; ``samples`` points per fibre; the line
    of action (x, y, z) for pennation defaults to the principal long axis. Runs without the GIL."""
    if isinstance(solids, Solid):
        solids = [solids]
    solids = list(solids)
    line = None
    if line_of_action is not None:
        line = tuple(float(x) for x in line_of_action)
        if len(line) != 3:
            raise Error("line_of_action: expected three numbers (x, y, z)")
    f = _bsolid._trace(solids, int(count), seeds, int(seed), int(samples), line)
    if solids:
        f.source = solids[0].source
    return f


def _architecture_of(f: Fibres, specific_tension: float, sarcomere_length: float | None) -> dict:
    units = f.units
    if units not in _METRES_PER_UNIT:
        raise Error(f'unknown units "{units}" (known: mm, cm, m)')
    m = _METRES_PER_UNIT[units]
    cm = m * 100
    parts = f._architectures(specific_tension * cm * cm, sarcomere_length)

    def one(a: dict) -> dict:
        L = a["optimal_fibre_length"] if a["optimal_fibre_length"] is not None else \
            a["fibre_length"]["mean"]
        a["opensim"] = {"max_isometric_force": a["max_isometric_force"],
                        "optimal_fiber_length": L * m,
                        "pennation_angle_at_optimal": a["pennation_at_optimal"]}
        return a

    out = one(parts[-1])
    if len(parts) > 2 or (len(parts) == 2 and f.region_names and f.region_names[0]):
        out["regions"] = {n: one(a) for n, a in zip(f.region_names, parts[:-1])}
    out["line_of_action"] = f.line_of_action
    return out


def architecture(solids: Sequence[Solid] | Solid, fibres: int = 200, seeds: str = "sobol",
                 seed: int = 0, line_of_action=None, specific_tension: float = 60.0,
                 sarcomere_length: float | None = None) -> dict:
    """Muscle architecture as ``bsinfo --architecture`` measures it: ``fibres`` fibres traced in
    the whole muscle, their length (units) and pennation (degrees) statistics, PCSA (units^2),
    maximum isometric force (N, from ``specific_tension`` in N/cm^2), the OpenSim parameters and,
    for several regions, each region's under "regions". ``sarcomere_length`` (um) normalises the
    fibre length to the optimal one (2.7 um)."""
    f = trace_fibres(solids, fibres, seeds=seeds, seed=seed, samples=16,
                     line_of_action=line_of_action)
    return _architecture_of(f, specific_tension, sarcomere_length)
