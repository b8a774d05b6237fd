"""bsfit on label volumes as hard as real ones (tests/hard_shapes.py, issue 27): a crescent wrapping
180 degrees round a bone, a fan widening 4:1, a thin curved sheet 8x wider than thick and a
spindle oblique to every image axis, at 1 and 5 mm slices, far from the origin, and each once cut
by the field of view on the side face i = 0. Every case must fit, proven fold-free, with its volume
within 1% of the voxels kept, and the cut reported where it is and nowhere else.

BSOLID_SANITIZED=1 (set by tests/CMakeLists.txt in -DBSOLID_SANITIZE=ON builds, several times
slower) fits the same shapes at 5 mm slices only, the cut ones too, with the same checks."""
import concurrent.futures
import os
import time

import hard_shapes
from clitest import args, check, finish

a = args()
quick = os.environ.get("BSOLID_SANITIZED") == "1"
listing = hard_shapes.write_all(a.work, quick)
bsfit = os.path.join(a.bin, "bsfit")

# Two fits at a time: bsfit fits one label on one thread, and ctest reserves two processors for
# this test (PROCESSORS 2). The 1 mm cases, the slowest, go first.
listing.sort(key=lambda c: c["slice_mm"])
t0 = time.monotonic()
with concurrent.futures.ThreadPoolExecutor(2) as pool:
    results = list(pool.map(lambda c: (c, *hard_shapes.fit(bsfit, c, a.work)), listing))
print(f"{len(results)} fits in {time.monotonic() - t0:.1f} s, {sum(r[5] for r in results):.1f} s CPU")

for c, code, o, err, seconds, cpu, mb in results:
    name = c["file"]
    if not check(code == 0 and o is not None, f"{name}: bsfit exit code {code}: {err.strip()[-400:]}"):
        continue
    moved = hard_shapes.untangling(o)
    print(f"{name}: {seconds:.1f} s ({cpu:.1f} s CPU), {mb:.0f} MB, control {o.get('control_points')}, "
          f"sign {o.get('sign')}, volume {100 * o.get('volume_error', float('nan')):+.2f}%, cut "
          f"{o.get('cut_by_field_of_view')} {o.get('cut_faces', '')}{', ' + moved if moved else ''}")
    # The certificate is a proof (Bezier bounds of det J over every knot span), not a sample: a
    # proven sign is the only pass. "folded" and "undetermined" fail; so does an untangling that failed.
    check(o.get("sign") in ("positive", "negative") and o.get("fold_free") is True,
          f"{name}: fold certificate {o.get('sign')}, fold_free {o.get('fold_free')}"
          f"{': ' + moved if moved else ''}")
    # volume_error is against the voxels kept (the part in view): exactly the generator's count.
    check(o.get("voxels") == c["voxels"], f"{name}: {o.get('voxels')} voxels, wrote {c['voxels']}")
    # 1%, issue 27's target: the control counts are chosen to keep the contour stack's volume within
    # 0.5%, and these fits measured within 0.7% of the voxels; a fit 1% off has lost the shape.
    err_v = o.get("volume_error")
    check(err_v is not None and abs(err_v) <= 0.01, f"{name}: volume against the voxels {err_v}")
    # The label touches the image's face i = 0 in the cut cases and is two voxels clear of every
    # other face in all of them: the cut is reported exactly there (cut_faces, where bsfit gives it).
    check(o.get("cut_by_field_of_view") is c["cut_side"],
          f"{name}: cut_by_field_of_view {o.get('cut_by_field_of_view')}, expected {c['cut_side']}")
    if "cut_faces" in o:
        faces = ["i=0"] if c["cut_side"] else []
        check(o["cut_faces"] == faces, f"{name}: cut_faces {o['cut_faces']}, expected {faces}")

finish("cli_hard_shapes")
