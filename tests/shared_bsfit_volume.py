"""bsfit on the shared real label volume and mesh (../shared/data), one section per run (--section,
one ctest test each: tests/CMakeLists.txt); a section exits 77 (skipped) when its data is absent.
  tibialis_anterior: the tibialis anterior mask (NRRD): the fit, and the certificate against an
                     independent evaluation of det J;
  anconeus:          the anconeus quad mesh (OBJ): fidelity, time, and its own .obj fitted again."""
import json
import os

from clitest import args, check, det_j, finish, require_shared, run

a = args()
w = a.work


def tibialis_anterior():
    ta = require_shared(a, "tibialis-anterior", "mask.nrrd")
    code, out, _ = run(a, "bsfit", ta, "-o", os.path.join(w, "ta.vtu"), "--json")
    t = json.loads(out) if code == 0 else {}
    check(t.get("fold_free") is True and abs(t.get("volume_error", 1)) < 0.01, f"TA fit: {out}")
    check(abs(t.get("source_volume", 0) - 94374) < 1, f"TA voxel volume 94,374 mm^3: {t.get('source_volume')}")
    # As fitted (no untangling) the certificate proves the TA fold-free (measured 2026-12-22: sign
    # positive, certified min 0 on the collapsed axis). Pinned, so that the independent check below
    # always runs; the fold side of the agreement is the fibre soleus's (cli_bsfit.py), whose
    # marginal region folds as fitted.
    raw_path = os.path.join(w, "ta-raw.json")
    code, out, _ = run(a, "bsfit", ta, "-o", raw_path, "--json", "--no-untangle", "--allow-folds")
    t = json.loads(out) if code == 0 else {}
    check(t.get("sign") == "positive" and t.get("fold_free") is True,
          f"TA as fitted: proven fold-free: {t.get('sign')}")
    raw = json.load(open(raw_path)) if code == 0 else None
    if check(raw is not None, "TA as fitted: the solid file is written"):
        # det J by central differences (clitest.det_j) is positive at a grid of points off the
        # collapsed axis u = 0 (where it vanishes by construction), and the certificate's lower
        # bound is below every value found, allowing 1e-6 relative for the differences' error.
        values = [det_j(raw, u, v, ww) for u in (0.3, 0.7, 1.0) for v in (0.05, 0.4, 0.75)
                  for ww in (0.0, 0.5, 1.0)]
        check(min(values) > 0 and t.get("detJ_certified_min", 1) <= min(values) * (1 + 1e-6),
              f"TA as fitted: det J {min(values)} independently, bound {t.get('detJ_certified_min')}")


def anconeus():
    # A quad mesh with uneven vertex spacing (it used to run without end): it fits within issue
    # 13's targets (volume 1% of the mesh's, boundary RMS 1% of the mean section diameter, about
    # 0.18 mm here), says how it chose its counts, prints no progress when stderr is not a
    # terminal, and its own .obj output is a closed mesh that fits again.
    anc = require_shared(a, "anconeus", "anconeus.obj")
    anc_obj = os.path.join(w, "anconeus-fit.obj")
    code, out, err = run(a, "bsfit", anc, "-o", os.path.join(w, "anc.vtu"), "-o", anc_obj, "--json")
    t = json.loads(out) if code == 0 else {}
    check(abs(t.get("volume_error", 1)) < 0.01, f"anconeus volume within 1%: {t.get('volume_error')}")
    check(t.get("surface_rms", 1) < 0.18, f"anconeus boundary RMS < 0.18 mm: {t.get('surface_rms')}")
    check(t.get("fold_free") is True, f"anconeus proven fold-free: {t.get('sign')}")
    check(any("chosen for a tolerance" in n for n in t.get("notes", [])), "anconeus counts explained")
    check(err == "", f"no progress on a non-terminal stderr: {err!r}")
    code, out, _ = run(a, "bsfit", anc_obj, "-o", os.path.join(w, "anc2.json"), "--json")
    t2 = json.loads(out) if code == 0 else {}
    check(abs(t2.get("volume_error", 1)) < 0.01, f"bsfit's own .obj fits again: {out[-400:]}")
    code, out, _ = run(a, "bsfit", anc, "-o", os.path.join(w, "anc3.json"), "--tolerance", "0.05")
    check("tolerance of 0.050 mm RMS (--tolerance" in out, f"--tolerance said: {out}")
    target = os.path.join(w, "bad-tolerance.vtu")
    code, _, err = run(a, "bsfit", anc, "--tolerance", "0", "-o", target, expect_ok=False)
    check(code == 2 and "--tolerance" in err and not os.path.exists(target), f"--tolerance 0: exit {code}: {err}")


{"tibialis_anterior": tibialis_anterior, "anconeus": anconeus}[a.section]()
finish(f"shared_bsfit_volume {a.section}")
