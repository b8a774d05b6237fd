"""to_pyvista (optional: skipped without pyvista): the grid and the fibres it hands over are the
package's own arrays, in pyvista's point order."""
import numpy as np
import pytest

import bsolid

pv = pytest.importorskip("pyvista")


def test_solid_to_pyvista(soleus_file):
    s = bsolid.Solid.load(soleus_file)
    g = s.to_pyvista(resolution=(3, 8, 5))
    # v is closed: 8 samples around plus the repeated seam, so the picture closes.
    assert g.dimensions == (3, 9, 5)
    uvw = g.point_data["MaterialCoordinates"]
    # pyvista's points are the solid at those material coordinates (1e-12 of the ~250 mm size:
    # evaluate_grid and evaluate sum in another order).
    np.testing.assert_allclose(g.points, s.evaluate(np.ascontiguousarray(uvw)), rtol=0,
                               atol=1e-12 * 250)
    np.testing.assert_allclose(g.point_data["JacobianDeterminant"],
                               s.jacobian_determinant(np.ascontiguousarray(uvw)), rtol=1e-9,
                               atol=1e-9 * np.abs(g.point_data["JacobianDeterminant"]).max())


def test_fibres_to_pyvista(fibres_file):
    f = bsolid.trace_fibres(bsolid.load_regions(fibres_file), 40, samples=10)
    poly = f.to_pyvista()
    assert poly.n_cells == 40 and poly.n_points == 400
    np.testing.assert_array_equal(poly.points, f.points.reshape(-1, 3))
    np.testing.assert_array_equal(poly.cell_data["Length"], f.length)
    # The first line runs through the first fibre's points in order.
    first = poly.get_cell(0).point_ids
    np.testing.assert_array_equal(first, np.arange(10))
