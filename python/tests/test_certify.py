import pytest
"""Solid.certify (fold_certificate.hpp) against scipy: dense samples of det J from NdBSpline's
derivatives lie within the certified bounds, and a planted fold is found where scipy sees det J
change sign."""
import numpy as np

import bsolid
from test_solid import reference


def scipy_det_j(spl, uvw):
    xu, xv, xw = (spl(uvw, nu=n) for n in ((1, 0, 0), (0, 1, 0), (0, 0, 1)))
    return np.einsum("ni,ni->n", xu, np.cross(xv, xw))


def test_fold_free_bounds_hold_on_dense_samples(soleus_file):
    s = bsolid.Solid.load(soleus_file)
    c = s.certify()
    assert c["sign"] == "positive" and c["fold_free"] and not c["folds"]
    assert [f["direction"] for f in c["collapsed"]] == ["u"]  # the contour solid's axis
    spl, _ = reference(soleus_file)
    J = scipy_det_j(spl, np.random.default_rng(6).random((200000, 3)))
    # Certified bounds are bounds: every sample inside, up to the samples' rounding (1e-9 rel).
    scale = np.abs(J).max()
    assert J.min() >= c["lower"] - 1e-9 * scale and J.max() <= c["upper"] + 1e-9 * scale
    assert c["min_value"] <= J.min() + 1e-9 * scale  # attained values bracket the samples
    # Exact integrals of det J by two quadratures (Bernstein sums, Gauss-Legendre): 1e-12.
    assert abs(c["volume"] - s.volume()) < 1e-12 * abs(s.volume())
    # One sign per knot-span box (degrees 1, 2, 2: u has count - 1 spans), every one proven +1.
    assert c["span_sign"].ndim == 3 and c["span_sign"].shape[0] == np.array(s.control_points).shape[0] - 1
    assert np.all(c["span_sign"] == 1)


def test_planted_fold_is_found_where_scipy_sees_it(soleus_file, tmp_path):
    s = bsolid.Solid.load(soleus_file)
    q = np.array(s.control_points)
    j, k = q.shape[1] // 4, q.shape[2] // 2  # a point off the ends and off the closing seam
    centre = q[0, j, k]
    # Push an inner control point far beyond the boundary one: the u layers cross there.
    q[1, j, k] = centre + 3.0 * (q[2, j, k] - centre)
    folded = bsolid.Solid(s.knots, s.degrees, s.closed, q)
    c = folded.certify()
    assert c["sign"] == "folded" and c["folded"] and c["folds"]
    assert 0 < c["folded_volume_fraction"] < 0.5
    worst = c["folds"][0]
    # The worst point's det J is negative by the package and by scipy alike.
    path = tmp_path / "folded.json"
    folded.save(path)
    spl, _ = reference(path)
    p = np.array([worst["point"]])
    assert worst["det_j"] < 0 and scipy_det_j(spl, p)[0] < 0
    np.testing.assert_allclose(folded.jacobian_determinant(p), scipy_det_j(spl, p), rtol=1e-9)
    # The fold sits next to the moved point: its w range overlaps the control point's support.
    tw = np.asarray(s.knots[2])
    lo, hi = tw[k], tw[k + s.degrees[2] + 1]
    assert worst["range"][2][0] < hi and worst["range"][2][1] > lo
