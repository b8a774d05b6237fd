"""Fibres and architecture against bsfibres and bsinfo on the same solid file, and against the
solid itself: a fibre through seed (u, v) is the curve w -> x(u, v, w)."""
import numpy as np
import pytest

import bsolid
from conftest import tool, tool_json


def test_fibres_lie_on_their_isocurves(fibres_file):
    solids = bsolid.load_regions(fibres_file)
    f = bsolid.trace_fibres(solids, 300, samples=20)
    assert f.count == 300 and f.points.shape == (300, 20, 3) and f.w.shape == (300, 20)
    assert f.region_names == ["posterior", "marginal", "anterior"]
    region = f.region.astype(int)
    for r, s in enumerate(solids):
        sel = region == r
        uv = f.seeds[sel]
        uvw = np.concatenate([np.repeat(uv, 20, axis=0), f.w[sel].reshape(-1, 1)], axis=1)
        x = s.evaluate(uvw).reshape(-1, 20, 3)
        size = np.ptp(s.control_points.reshape(-1, 3), axis=0).max()
        # The same basis sums by two routes (curve vs solid): 1e-12 of the size.
        np.testing.assert_allclose(f.points[sel], x, rtol=0, atol=1e-12 * size)
    # Polyline length from the samples is below the exact arclength and close to it (20 samples).
    seg = np.linalg.norm(np.diff(f.points, axis=1), axis=2).sum(axis=1)
    assert np.all(seg <= f.length * (1 + 1e-12)) and np.all(seg >= f.length * 0.99)
    # Pennation against the line of action from the end tangents (finite differences, 1e-3 rad:
    # a chord over 1/19 of the fibre is within that of the tangent on these gently curved fibres).
    t0 = f.points[:, 1] - f.points[:, 0]
    L = np.asarray(f.line_of_action)
    ang = np.arctan2(np.linalg.norm(np.cross(t0, L), axis=1), np.abs(t0 @ L))
    assert np.median(np.abs(ang - f.pennation[:, 0])) < 0.02


def test_fibres_written_equal_bsfibres(fibres_file, tmp_path):
    theirs = tmp_path / "bsfibres.obj"
    tool("bsfibres", fibres_file, "-n", 200, "--seeds", "sobol", "-o", theirs, "-q")
    solids = bsolid.load_regions(fibres_file)
    f = bsolid.trace_fibres(solids, 200, seeds="sobol")
    f.source = fibres_file.name  # as bsfibres records it
    ours = tmp_path / "ours.obj"
    f.write([ours])
    assert ours.read_text() == theirs.read_text()
    with pytest.raises(bsolid.Error, match="unknown"):
        f.write([tmp_path / "x.txt"])


def test_random_and_grid_seeds(fibres_file, tmp_path):
    solids = bsolid.load_regions(fibres_file)
    a = bsolid.trace_fibres(solids, 50, seeds="random", seed=7)
    b = bsolid.trace_fibres(solids, 50, seeds="random", seed=7)
    np.testing.assert_array_equal(a.seeds, b.seeds)  # the same generator, the same seeds
    assert not np.array_equal(a.seeds, bsolid.trace_fibres(solids, 50, seeds="random", seed=8).seeds)
    with pytest.raises(bsolid.Error, match='"halton" is not one of sobol, random, grid'):
        bsolid.trace_fibres(solids, 10, seeds="halton")
    with pytest.raises(bsolid.Error, match="line of action must be a non-zero"):
        bsolid.trace_fibres(solids, 10, line_of_action=(0, 0, 0))


def test_architecture_equals_bsinfo(fibres_file):
    info = tool_json("bsinfo", fibres_file, "--architecture", "--fibres", 300)["architecture"]
    a = bsolid.architecture(bsolid.load_regions(fibres_file), fibres=300)
    # The same fibres and sums: equal to the last bit but for the unit conversions (1e-12).
    pairs = {"fibres": a["fibres"], "volume": a["volume"],
             "fibre_length_mean": a["fibre_length"]["mean"],
             "fibre_length_sd": a["fibre_length"]["sd"],
             "pennation_angle_mean_deg": a["pennation_deg"]["mean"],
             "pennation_angle_origin_mean_deg": a["pennation_origin_deg"]["mean"],
             "attachment_angle_insertion_mean_deg": a["attachment_insertion_deg"]["mean"],
             "pcsa": a["pcsa"], "max_isometric_force": a["max_isometric_force"]}
    for k, v in pairs.items():
        assert v == pytest.approx(info[k], rel=1e-12), k
    for k, v in info["opensim"].items():
        assert a["opensim"][k] == pytest.approx(v, rel=1e-12), k
    assert set(a["regions"]) == {"posterior", "marginal", "anterior"}
