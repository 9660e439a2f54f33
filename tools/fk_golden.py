#!/usr/bin/env python3
"""Regenerate the forward-kinematics golden values with Pinocchio.

    python3 -m venv /tmp/venv && /tmp/venv/bin/pip install pin numpy
    /tmp/venv/bin/python tools/fk_golden.py

For each model, 200 random configurations uniform within the joint limits
(clipped to [-pi, pi] for the wide UR5 limits) are evaluated by Pinocchio;
the tool point is the tip frame's placement applied to the tool offset.
Writes tests/fixtures/fk_<model>.csv: the joint values, then x,y,z (metres,
base frame) and the tip orientation qx,qy,qz,qw with qw >= 0.
"""
from pathlib import Path

import numpy as np
import pinocchio as pin

ROOT = Path(__file__).resolve().parent.parent
FIXTURES = ROOT / "tests" / "fixtures"

# name, urdf, tip frame, tool offset in the tip frame (metres)
MODELS = [
    ("teo", ROOT / "models" / "teo.urdf", "right_wrist_frontal_link", (0.0, 0.00892, -0.2672)),
    ("ur5", FIXTURES / "ur5.urdf", "tool0", (0.01, 0.02, 0.03)),
    ("panda", FIXTURES / "panda.urdf", "panda_hand", (0.0, 0.0, 0.1034)),
]
SAMPLES = 200


def main():
    rng = np.random.default_rng(20261212)
    for name, urdf, tip, tool in MODELS:
        model = pin.buildModelFromUrdf(str(urdf))
        data = model.createData()
        frame = model.getFrameId(tip)
        # Only the joints that support the tip frame move; others stay at 0.
        support = set(model.supports[model.frames[frame].parentJoint])
        joints = [j for j in range(1, model.njoints) if j in support]
        names = [model.names[j] for j in joints]
        rows = []
        for _ in range(SAMPLES):
            q = pin.neutral(model)
            values = []
            for j in joints:
                idx = model.joints[j].idx_q
                lo = max(model.lowerPositionLimit[idx], -np.pi)
                hi = min(model.upperPositionLimit[idx], np.pi)
                q[idx] = rng.uniform(lo, hi)
                values.append(q[idx])
            pin.forwardKinematics(model, data, q)
            pin.updateFramePlacements(model, data)
            placement = data.oMf[frame]
            point = placement.act(np.array(tool))
            quat = pin.Quaternion(placement.rotation).coeffs()  # x, y, z, w
            if quat[3] < 0:
                quat = -quat
            rows.append(values + list(point) + list(quat))
        header = names + ["x", "y", "z", "qx", "qy", "qz", "qw"]
        out = FIXTURES / f"fk_{name}.csv"
        with out.open("w") as f:
            f.write(f"# Pinocchio {pin.__version__}: {urdf.name}, tip {tip}, tool {tool}\n")
            f.write(",".join(header) + "\n")
            for r in rows:
                f.write(",".join(repr(float(v)) for v in r) + "\n")
        print(f"wrote {out} ({len(rows)} configurations, {len(names)} joints)")


if __name__ == "__main__":
    main()
