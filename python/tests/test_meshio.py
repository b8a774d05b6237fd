"""Every .vtu the tools write opens in meshio (a common reader in Python pipelines), with its text
field data (units, region names) decoded from the UInt8 arrays the writers use: meshio refuses VTK's
String arrays (issue 15: "Illegal data type 'String'"). Out of meshio 5.3's reach whatever we
write: .vtp and .vts (its VTK XML reader is .vtu only) and the .bezier.vtu files (Bezier cells and
the XML version 2.2 that their degrees need); they carry the same UInt8 text arrays."""
import numpy as np
import pytest

from conftest import DATA, tool

meshio = pytest.importorskip("meshio")


def text(field):
    """The values of a text field array: UTF-8 bytes, each value ended by a 0 byte."""
    raw = bytes(np.asarray(field, dtype=np.uint8).ravel())
    assert raw.endswith(b"\0")
    return raw[:-1].decode().split("\0")


def test_vtu_outputs_open_in_meshio(tmp_path):
    # The fibre set has three named regions, so RegionNames is written too.
    mesh = tmp_path / "soleus.vtu"
    tool("bsfit", DATA / "soleus-fibres.json", "-o", mesh, "-q", "--allow-folds")  # marginal folds
    m = meshio.read(mesh)
    assert len(m.points) > 0 and sum(len(c.data) for c in m.cells) > 0
    assert text(m.field_data["Units"]) == ["mm"]
    assert text(m.field_data["RegionNames"]) == ["posterior", "marginal", "anterior"]
    assert {"Region", "JacobianDeterminant", "FoldSign"} <= set(m.cell_data) | set(m.point_data)
    # One unnamed solid: no RegionNames.
    single = tmp_path / "single.vtu"
    tool("bsfit", DATA / "soleus-contours.json", "-o", single, "-q")
    m = meshio.read(single)
    assert text(m.field_data["Units"]) == ["mm"] and "RegionNames" not in m.field_data
