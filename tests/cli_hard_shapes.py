"""bsfit on label volumes as hard as real ones (tests/hard_shapes.py, issue 27): a crescent wrapping
180 degrees round a bone, a fan widening 4:1, a thin curved sheet 8x wider than thick and a
spindle oblique to every image axis, at 1 and 5 mm slices, far from the origin, and each once cut
by the field of view on the side face i = 0. Every case must fit, proven fold-free, with its volume
within 1% of the voxels kept, and the cut reported where it is and nowhere else.

BSOLID_SANITIZED=1 (set by tests/CMakeLists.txt in -DBSOLID_SANITIZE=ON builds, several times
slower) fits the same shapes at 5 mm slices only, the cut ones too, with the same checks."""
import os

import hard_shapes
from clitest import args

a = args()
quick = os.environ.get("BSOLID_SANITIZED") == "1"
hard_shapes.check_all(a, hard_shapes.write_all(a.work, quick), "cli_hard_shapes")
