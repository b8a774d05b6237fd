"""bsolid.Solid against independent references: the solid file as JSON (Python's json), scipy's
NdBSpline on the same knots and control points, Gauss-Legendre quadrature of scipy's derivatives,
Bernstein polynomials for the Bezier form, and bsinfo's figures and messages on the same file."""
import json

import numpy as np
import pytest
from scipy.interpolate import NdBSpline

import bsolid
from conftest import tool_error, tool_json


def reference(path):
    """scipy's tensor B-spline on the file's knots and control lattice. A closed direction stores
    its wrapped control points and extended knots, so a plain de Boor evaluation reads it as is."""
    f = json.load(open(path))
    counts = f["counts"]
    q = np.array(f["control_points"], dtype=float).reshape(counts[2], counts[1], counts[0], 3)
    c = q.transpose(2, 1, 0, 3)  # [i, j, k]
    return NdBSpline(tuple(np.array(t) for t in f["knots"]), c, tuple(f["degree"])), f


def size(solid):
    q = solid.control_points.reshape(-1, 3)
    return float(np.linalg.norm(q.max(axis=0) - q.min(axis=0)))


@pytest.fixture(scope="module", params=["contours", "fibres"])
def case(request, soleus_file, fibres_file):
    """A closed (v) degree 1, 2, 2 solid and an open degree 2, 2, 2 one (first region)."""
    if request.param == "contours":
        return bsolid.Solid.load(soleus_file), soleus_file
    solids = bsolid.load_regions(fibres_file)
    path = fibres_file.with_name("first-region.json")
    solids[0].region = ""  # a single unnamed solid, saved in the single-solid form
    solids[0].save(path)
    return bsolid.Solid.load(path), path


def test_file_fields_and_control_points_view(case):
    solid, path = case
    f = json.load(open(path))
    assert solid.degrees == f["degree"] and solid.closed == f["periodic"]
    assert list(solid.shape) == f["counts"]
    for d in range(3):
        np.testing.assert_array_equal(solid.knots[d], f["knots"][d])  # exact: same doubles
    q = solid.control_points
    nu, nv, nw = f["counts"]
    flat = np.array(f["control_points"])
    # [i, j, k] indexing over the file's u-fastest order, exactly.
    for i, j, k in [(0, 0, 0), (nu - 1, 0, 0), (0, nv - 1, 0), (1, 2, nw - 1), (nu - 1, nv - 1, nw - 1)]:
        np.testing.assert_array_equal(q[i, j, k], flat[(k * nv + j) * nu + i])
    # A view: the same memory on every access, read-only, alive while the solid is.
    assert np.shares_memory(q, solid.control_points)
    assert not q.flags.writeable
    with pytest.raises(ValueError):
        q[0, 0, 0, 0] = 1.0


def test_save_round_trip_is_byte_identical(case, tmp_path):
    solid, path = case
    out = tmp_path / "again.json"
    solid.save(out)
    assert out.read_text() == path.read_text()


def test_construct_from_arrays(case):
    solid, _ = case
    copy = bsolid.Solid(solid.knots, solid.degrees, solid.closed, np.array(solid.control_points),
                        units=solid.units)
    u = np.random.default_rng(1).random((100, 3))
    np.testing.assert_array_equal(copy.evaluate(u), solid.evaluate(u))  # same data, same code


def test_evaluate_equals_scipy_ndbspline(case):
    solid, path = case
    spl, _ = reference(path)
    u = np.random.default_rng(2).random((20000, 3))
    # 1e-13 of the model size: both sum the same products, in another order.
    np.testing.assert_allclose(solid.evaluate(u), spl(u), rtol=0, atol=1e-13 * size(solid))
    # Non-contiguous input (a column slice) is converted, not misread.
    wide = np.random.default_rng(3).random((500, 6))
    np.testing.assert_allclose(solid.evaluate(wide[:, ::2]), spl(wide[:, ::2]), rtol=0,
                               atol=1e-13 * size(solid))


def test_evaluate_rejects_wrong_shapes(case):
    solid, _ = case
    with pytest.raises(TypeError):
        solid.evaluate(np.zeros((10, 2)))
    with pytest.raises(TypeError):
        solid.evaluate(np.zeros(3))


def test_evaluate_grid_and_derivatives_equal_scipy(case):
    solid, path = case
    spl, _ = reference(path)
    a, b, c = np.linspace(0, 1, 5), np.linspace(0, 1, 7, endpoint=False), np.linspace(0, 1, 9)
    g = solid.evaluate_grid(a, b, c, derivatives=True)
    pts = np.stack(np.meshgrid(a, b, c, indexing="ij"), axis=-1)
    assert g["x"].shape == (5, 7, 9, 3)
    tol = 1e-12 * size(solid)  # derivatives scale the values by about 1 / knot spacing
    np.testing.assert_allclose(g["x"], spl(pts.reshape(-1, 3)).reshape(pts.shape), rtol=0, atol=tol)
    for key, nu in (("xu", (1, 0, 0)), ("xv", (0, 1, 0)), ("xw", (0, 0, 1))):
        ref = spl(pts.reshape(-1, 3), nu=nu).reshape(pts.shape)
        np.testing.assert_allclose(g[key], ref, rtol=0, atol=tol * 100)
    u = np.random.default_rng(4).random((2000, 3))
    d = solid.derivatives(u)
    np.testing.assert_allclose(d["x"], spl(u), rtol=0, atol=tol)
    xu, xv, xw = (spl(u, nu=n) for n in ((1, 0, 0), (0, 1, 0), (0, 0, 1)))
    np.testing.assert_allclose(d["xw"], xw, rtol=0, atol=tol * 100)
    J = np.einsum("ni,ni->n", xu, np.cross(xv, xw))
    np.testing.assert_allclose(solid.jacobian_determinant(u), J, rtol=1e-10,
                               atol=1e-10 * np.abs(J).max())


def gauss_moments(spl, knots, degrees):
    """Volume, first and second moments by Gauss-Legendre on every knot span, 6 points per span:
    exact, since det J x x^T has degree at most 3p - 1 + 2p = 9 per direction for p <= 2 and 6
    points integrate degree 11."""
    gx, gw = np.polynomial.legendre.leggauss(6)
    xs, ws = [], []
    for d in range(3):
        t, p = np.asarray(knots[d]), degrees[d]
        br = np.unique(t[p:len(t) - p])
        x = ((br[1:, None] - br[:-1, None]) * (gx[None] + 1) / 2 + br[:-1, None]).ravel()
        w = ((br[1:, None] - br[:-1, None]) / 2 * gw[None]).ravel()
        xs.append(x), ws.append(w)
    pts = np.stack(np.meshgrid(*xs, indexing="ij"), -1).reshape(-1, 3)
    W = np.einsum("i,j,k->ijk", *ws).ravel()
    x = spl(pts)
    J = np.einsum("ni,ni->n", spl(pts, nu=(1, 0, 0)),
                  np.cross(spl(pts, nu=(0, 1, 0)), spl(pts, nu=(0, 0, 1))))
    V = np.sum(W * J)
    first = np.einsum("n,ni->i", W * J, x)
    second = np.einsum("n,ni,nj->ij", W * J, x, x)
    return V, first, second


def test_volume_mass_centroid_inertia_equal_quadrature_and_bsinfo(case):
    solid, path = case
    spl, f = reference(path)
    V, first, second = gauss_moments(spl, f["knots"], f["degree"])
    # Exact integrals of the same polynomial in another order: 1e-11 relative.
    assert solid.volume() == pytest.approx(V, rel=1e-11)
    rho = 1.056e-3  # g/mm^3
    m = solid.mass_properties(rho)
    assert m["mass"] == pytest.approx(rho * abs(V), rel=1e-11)
    c = first / V
    np.testing.assert_allclose(solid.centroid(), c, rtol=0, atol=1e-11 * size(solid))
    C = second / V - np.outer(c, c)  # covariance of the volume
    I = rho * abs(V) * (np.trace(C) * np.eye(3) - C)
    np.testing.assert_allclose(m["inertia"], I, rtol=0, atol=1e-9 * np.abs(I).max())
    np.testing.assert_allclose(solid.inertia(rho), I, rtol=0, atol=1e-9 * np.abs(I).max())
    # bsinfo on the same file: the same code, so the same doubles (printed exactly by its JSON).
    info = tool_json("bsinfo", path)
    # (volume() sums alone, mass_properties with the moments: rounding apart, 1e-13.)
    assert abs(m["volume"]) == info["volume"]
    assert abs(solid.volume()) == pytest.approx(info["volume"], rel=1e-13)
    assert solid.mass(1.056e-3) == pytest.approx(info["mass"], rel=1e-15)  # g/cm^3 -> g/mm^3
    np.testing.assert_array_equal(solid.centroid(), info["centroid"])
    c = solid.certify()
    assert (c["lower"], c["upper"]) == (info["detJ_certified_min"], info["detJ_certified_max"])
    assert (c["min_value"], c["max_value"]) == (info["detJ_min"], info["detJ_max"])


def bernstein(p, t):
    from math import comb
    return np.array([comb(p, r) * t**r * (1 - t) ** (p - r) for r in range(p + 1)])


def test_bezier_boxes_evaluate_to_the_solid(case):
    solid, _ = case
    b = solid.bezier()
    p = b["degrees"]
    P = b["points"]
    assert P.shape[:3] == tuple((len(b["breaks"][d]) - 1) * p[d] + 1 for d in range(3))
    rng = np.random.default_rng(5)
    u = rng.random((300, 3))
    x = solid.evaluate(u)
    for n in range(len(u)):
        box, tau = [], []
        for d in range(3):
            br = b["breaks"][d]
            e = min(np.searchsorted(br, u[n, d], side="right") - 1, len(br) - 2)
            box.append(e), tau.append((u[n, d] - br[e]) / (br[e + 1] - br[e]))
        net = P[box[0] * p[0]:box[0] * p[0] + p[0] + 1, box[1] * p[1]:box[1] * p[1] + p[1] + 1,
                box[2] * p[2]:box[2] * p[2] + p[2] + 1]
        y = np.einsum("a,b,c,abcx->x", bernstein(p[0], tau[0]), bernstein(p[1], tau[1]),
                      bernstein(p[2], tau[2]), net)
        # Knot insertion then Bernstein sums: rounding of a few operations, 1e-13 of the size.
        np.testing.assert_allclose(y, x[n], rtol=0, atol=1e-13 * size(solid))


def test_bad_files_raise_the_tools_message(tmp_path):
    missing = tmp_path / "missing.json"
    with pytest.raises(bsolid.DataError) as e:
        bsolid.Solid.load(missing)
    assert str(e.value) == f"{missing}: no such file"
    assert e.value.file == str(missing)
    assert isinstance(e.value, ValueError)

    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"format": "bsolid", "version": 1, "degree": [1, 2, 2],
                               "periodic": [False, True, False], "knots": [[0, 0, 1, 1]] * 3,
                               "control_points": [[0, 0, 0]]}))
    with pytest.raises(bsolid.DataError) as e:
        bsolid.Solid.load(bad)
    assert str(e.value) == tool_error("bsinfo", bad)
    assert e.value.file == str(bad) and e.value.json_path


def test_bad_construction_raises():
    t = [0, 0, 1, 1]
    with pytest.raises(bsolid.Error, match="axis 0 has 3 points"):
        bsolid.Solid([t, t, t], (1, 1, 1), (False,) * 3, np.zeros((3, 2, 2, 3)))
    with pytest.raises(bsolid.InvalidKnots, match="decrease"):
        bsolid.Solid([[0, 0, 1, 0.5], t, t], (1, 1, 1), (False,) * 3, np.zeros((2, 2, 2, 3)))
    q = np.zeros((2, 2, 2, 3))
    q[1, 1, 1, 2] = np.nan
    with pytest.raises(bsolid.Error, match=r"control_points\[1, 1, 1\] is not finite"):
        bsolid.Solid([t, t, t], (1, 1, 1), (False,) * 3, q)


def test_evaluate_releases_the_gil(case):
    """While another thread evaluates 4e6 points, this thread keeps running: the longest pause
    between its loop iterations stays well under the call's duration (with the GIL held it would
    be the whole call)."""
    import threading
    import time

    solid, _ = case
    u = np.random.default_rng(7).random((4_000_000, 3))
    span = {}

    def work():
        t0 = time.perf_counter()
        solid.evaluate(u)
        span["call"] = time.perf_counter() - t0

    t = threading.Thread(target=work)
    last = time.perf_counter()
    gap = 0.0
    t.start()
    while t.is_alive():
        now = time.perf_counter()
        gap, last = max(gap, now - last), now
    t.join()
    # Half the call: a shared machine may pause this thread, but not for the whole call.
    assert gap < 0.5 * span["call"], (gap, span["call"])
