#!/usr/bin/env python3
"""The synthetic hard shapes (tests/hard_shapes.py, issue 27) fitted by bsfit, as a table: control
points, volume against the voxels kept, the fold certificate (and untangling), whether the cut by
the field of view is reported, wall and CPU time and peak memory. tests/cli_hard_shapes.py checks
the same cases.

    bench/hard_shapes.py [--thigh] [BUILD_DIR] [WORK_DIR]

--thigh fits the harder thigh-like shapes instead (hard_shapes.THIGH: a 270-degree wrap whose tips
turn round the bone, a spiralling strap, a sliding and turning broad fan, a bent triangular fan).
BUILD_DIR defaults to ./build (bsfit in BUILD_DIR/tools); WORK_DIR (default: a temporary folder,
removed after) keeps the NRRD files and the fitted solids. BSFIT_ARGS adds arguments to every fit.
One fit at a time, so that the times are comparable with bench/real_cases.sh's.
"""
import os
import re
import shutil
import sys
import tempfile

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "tests"))
import hard_shapes  # noqa: E402  (the one copy of the generator, beside the test that uses it)


def main():
    argv = sys.argv[1:]
    shapes = hard_shapes.SHAPES
    if argv[:1] == ["--thigh"]:
        shapes, argv = hard_shapes.THIGH, argv[1:]
    build = argv[0] if argv else os.path.join(here, "..", "build")
    bsfit = os.path.join(build, "tools", "bsfit")
    if not os.access(bsfit, os.X_OK):
        sys.exit(f"no bsfit at {bsfit} (build it first)")
    work = argv[1] if len(argv) > 1 else tempfile.mkdtemp()
    extra = os.environ.get("BSFIT_ARGS", "").split()
    try:
        print("| hard shape | voxels | control | volume vs voxels | fold certificate | cut reported "
              "| time (CPU) | memory |")
        print("|---|---|---|---|---|---|---|---|")
        for c in hard_shapes.write_all(work, shapes=shapes):
            code, o, err, secs, cpu, mb = hard_shapes.fit(bsfit, c, work, extra)
            if o is None:
                last = (err.strip().splitlines() or [""])[-1]
                print(f"| {c['file']} | {c['voxels']} | FAILED ({code}): {last} | | | | {secs:.1f} s | |")
                continue
            vol = o["volume_error"]
            cert = {"positive": "proven fold-free", "negative": "proven fold-free (left-handed)"}.get(
                o["sign"], o["sign"].upper())
            moved = hard_shapes.untangling(o) or ""
            m = re.search(r"at most ([0-9.e+-]+) mm\); the boundary moved at most ([0-9.e+-]+) mm", moved)
            if m:
                cert += f", untangled (control points moved max {m.group(1)}, boundary {m.group(2)} mm)"
            elif moved:
                cert += f", {moved}"
            # cut_faces where bsfit reports them, else only whether it saw a cut.
            want = "i=0" if c["cut_side"] else "no"
            if "cut_faces" in o:
                got = ",".join(o["cut_faces"]) or "no"
            else:
                got = "yes" if o["cut_by_field_of_view"] else "no"
            print(f"| {c['file']} | {c['voxels']} | {' x '.join(map(str, o['control_points']))} | "
                  f"{100 * vol:+.2f}% ({'ok' if abs(vol) <= 0.01 else 'over 1%'}) | {cert} | "
                  f"{got} (want {want}) | {secs:.1f} s ({cpu:.1f}) | {mb:.0f} MB |", flush=True)
    finally:
        if len(argv) <= 1:
            shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
