"""bsfit on the harder, thigh-like label volumes (hard_shapes.THIGH, issue 27): a sheet wrapping up
to 270 degrees round a femur whose tips turn round it along the length (vasti), a strap spiralling
a quarter turn round the thigh (sartorius), a broad thick fan that slides and turns from slice to
slice (gluteus maximus) and a bent triangular fan (adductor magnus), far from the origin. At 5 mm
slices, whole and cut by the field of view on the side face i = 0, with cli_hard_shapes's checks:
proven fold-free, volume within 1% of the voxels kept, the cut reported exactly where it is.
The 1 mm cases are in bench/hard_shapes.py --thigh (a few minutes of voxelising in pure Python)."""
import hard_shapes
from clitest import args

a = args()
hard_shapes.check_all(a, hard_shapes.write_all(a.work, quick=True, shapes=hard_shapes.THIGH),
                      "cli_hard_shapes_thigh")
