"""Shared fixtures: the bundled data, the real data in ../shared/data (tests skip without it) and
the command-line tools whose results the package must equal (BSOLID_TOOLS, default build/tools)."""
import json
import os
import pathlib
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
DATA = REPO / "data"
SHARED = pathlib.Path(os.environ.get("BSOLID_SHARED_DATA", REPO.parent / "shared" / "data"))
TOOLS = pathlib.Path(os.environ.get("BSOLID_TOOLS", REPO / "build" / "tools"))


def tool(name, *args, check=True):
    """Runs a tool; returns (exit code, stdout, stderr)."""
    exe = TOOLS / name
    if not exe.exists():
        pytest.fail(f"{exe} is missing: build the tools first (cmake --build build) or set BSOLID_TOOLS")
    p = subprocess.run([str(exe), *map(str, args)], capture_output=True, text=True)
    if check and p.returncode != 0:
        pytest.fail(f"{name} {' '.join(map(str, args))} failed: {p.stderr}")
    return p.returncode, p.stdout, p.stderr


def tool_json(name, *args):
    return json.loads(tool(name, *args, "--json")[1])


def tool_error(name, *args):
    """The message a tool prints for an error ("<tool>: error: MESSAGE")."""
    rc, _, err = tool(name, *args, check=False)
    assert rc != 0, f"{name} accepted {args}"
    prefix = f"{name}: error: "
    line = [l for l in err.splitlines() if l.startswith(prefix)]
    assert line, err
    return line[0][len(prefix):]


def shared(*parts):
    p = SHARED.joinpath(*parts)
    if not p.exists():
        pytest.skip(f"real data not here: {p}")
    return p


@pytest.fixture(scope="session")
def soleus_file(tmp_path_factory):
    """The bundled soleus contours fitted by bsfit: a solid file (degrees 1, 2, 2, v closed)."""
    out = tmp_path_factory.mktemp("soleus") / "soleus.json"
    tool("bsfit", DATA / "soleus-contours.json", "-o", out, "-q")
    return out


@pytest.fixture(scope="session")
def fibres_file(tmp_path_factory):
    """The bundled three-region fibre-set soleus fitted by bsfit (degrees 2, 2, 2, all open)."""
    out = tmp_path_factory.mktemp("fibres") / "soleus-fibres.json"
    tool("bsfit", DATA / "soleus-fibres.json", "-o", out, "-q", "--allow-folds")  # marginal folds
    return out
