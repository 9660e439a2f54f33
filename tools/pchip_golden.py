"""Golden values for `timing::Path` (monotone cubic Hermite, PCHIP).

SciPy's PchipInterpolator on samples at s = 0, 1, ..., n-1: the values and
first and second derivatives at fractional s. Prints Rust arrays for
src/timing/tests.rs. Run: python tools/pchip_golden.py (SciPy 1.x).
"""
import numpy as np
from scipy.interpolate import PchipInterpolator

# Two joints: a turn with a reversal and a flat stretch; a monotone ramp
# with an uneven step.
samples = np.array([
    [0.0, 0.0],
    [0.1, 0.05],
    [0.3, 0.06],
    [0.25, 0.30],
    [0.25, 0.31],
    [0.25, 0.70],
    [-0.2, 0.71],
])
at = [0.0, 0.3, 1.0, 1.5, 2.25, 2.9, 3.5, 4.0, 4.75, 5.5, 6.0]
p = PchipInterpolator(np.arange(len(samples)), samples, axis=0)
d1, d2 = p.derivative(1), p.derivative(2)
print("const SAMPLES: [[f64; 2]; %d] = [" % len(samples))
for row in samples:
    print("    [%r, %r]," % tuple(float(v) for v in row))
print("];")
print("// (s, [q, dq, ddq] per joint)")
print("const GOLDEN: [(f64, [[f64; 3]; 2]); %d] = [" % len(at))
for s in at:
    q, a, b = [[float(v) for v in f(s)] for f in (p, d1, d2)]
    print("    (%r, [[%r, %r, %r], [%r, %r, %r]])," % (s, q[0], a[0], b[0], q[1], a[1], b[1]))
print("];")
