"""Radiosity does not depend on where the scene is or on its unit of length.

The exact radiosity is invariant under translation and uniform scaling: form
factors depend only on angles and ratios of distances, and B, E (W/m^2 of
the scene's unit) and rho do not change. The filter recentres the scene
before it rounds coordinates to float and sizes every ray offset from the
triangle's own coordinates, so the solve should not see the change either.
Two levels of test, same seed, every strategy, the Cornell box (76 patches):

1. Exact transforms: the points quantised to multiples of 2^-24, then
   translated by 1e6 (exact in double: 44 significant bits) or scaled by
   2^20 or 2^-20 (exact: a power of two). Every floating-point operation of
   the solve then sees the same numbers, scaled by a power of two: the output
   must be bitwise identical. An absolute epsilon anywhere would break it.

2. Real transforms of the double-precision scene: translated by 1e6, scaled
   by 1e-6 and 1e6. Rounding now differs by an ulp here and there; where
   patches have exactly equal power (equal areas, as in the Cornell box) an
   ulp breaks a tie in the systematic ray allocation, a ray moves to another
   patch, and from there that patch's random streams differ: the two solves
   can be as different as two seeds. So the bound must hold for any
   correlation. Each result is an unbiased estimate of the same B, with
   standard deviations s_a and s_b; whatever their correlation,
   sd(B_a - B_b) <= s_a + s_b (Cauchy-Schwarz). RadiosityStdError estimates
   s from Batches = 16 batch means, so |B_a - B_b| / (SE_a + SE_b) is at
   worst (correlation -1) a Student t with 15 degrees of freedom, and about
   a t with 30 dof times sqrt(2)/2 for independent runs.
   P(|t_15| > 10) = 5e-8: over 76 patches x 11 strategies x 3 transforms a
   false failure has a probability below 1.5e-4 even in that worst case
   (below 1e-12 for independent runs). A real scale or translation bug (a
   leak through gaps at 1e6, self-hits at 1e-6) is caught by the exact
   furnace answers of test_corpus.py at the same transforms, and here by the
   bitwise tests.
"""
import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy

import corpus
from hemirad import vtkCornellBoxSource
from stress import CONFIGS, check_balance, check_finite, check_messages, config_label, solve
from testing import cell_array, check, field, finish

K = 10.0
PROPS = {"Rays": 40000, "Batches": 16, "Seed": 4}
OUTPUTS = ("Radiosity", "Irradiance", "RadiosityStdError", "TransportRays", "SubdivisionRays",
           "VisualComplexity")

src = vtkCornellBoxSource()
src.SetResolution(2)
src.Update()
box = corpus.transformed(src.GetOutput())  # double precision
P = vtk_to_numpy(box.GetPoints().GetData())
q = 2.0 ** -24
quantised = corpus.transformed(box)
vtk_to_numpy(quantised.GetPoints().GetData())[:] = np.round(P / q) * q
Q = vtk_to_numpy(quantised.GetPoints().GetData())
check(np.array_equal((Q + 1e6) - 1e6, Q) and np.array_equal((Q * 2.0 ** 20) / 2.0 ** 20, Q),
      "the exact transforms are exact in double precision")

for cfg in CONFIGS:
    label = config_label(cfg)
    # 1. Bitwise.
    ref, _, _ = solve(quantised, cfg, **PROPS)
    for name, scale, shift in (("+1e6", 1.0, 1e6), ("x2^20", 2.0 ** 20, 0.0),
                               ("x2^-20", 2.0 ** -20, 0.0)):
        out, glyphs, msgs = solve(corpus.transformed(quantised, scale, shift), cfg, **PROPS)
        same = [n for n in OUTPUTS if np.array_equal(cell_array(out, n), cell_array(ref, n))]
        check(len(same) == len(OUTPUTS) and field(out, "Iterations") == field(ref, "Iterations"),
              "%s, quantised box %s: bitwise-identical outputs (identical: %s)"
              % (label, name, ", ".join(same)))
    # 2. Statistical.
    ref, _, _ = solve(box, cfg, **PROPS)
    B0, s0 = cell_array(ref, "Radiosity"), cell_array(ref, "RadiosityStdError")
    for name, scale, shift in corpus.TRANSFORMS:
        out, glyphs, msgs = solve(corpus.transformed(box, scale, shift), cfg, **PROPS)
        tag = "%s, box %s" % (label, name)
        check_finite(out, glyphs, tag)
        check_balance(out, tag)
        B1, s1 = cell_array(out, "Radiosity"), cell_array(out, "RadiosityStdError")
        ratio = np.abs(B1 - B0) / np.maximum(s0 + s1, 1e-300)
        ratio[(B1 == B0)] = 0.0
        check(ratio.max() <= K, "%s: |dB| <= %g (SE_a + SE_b) on every patch (worst %.3g; "
              "max relative difference %.2g)" % (tag, K, ratio.max(),
                                                 (np.abs(B1 - B0) / np.maximum(B0, 1e-300)).max()))
        emitted = field(out, "TotalEmittedPower")[0] / (scale * scale)
        check(abs(emitted - field(ref, "TotalEmittedPower")[0]) <= 1e-9 * emitted,
              "%s: emitted power scales with scale^2" % tag)
finish()
