#!/usr/bin/env python3
"""Regenerate the orientation feature's golden values with Pinocchio and SciPy.

    python3 -m venv /tmp/venv-o && /tmp/venv-o/bin/pip install scipy numpy pin
    /tmp/venv-o/bin/python tools/orientation_golden.py

For TEO's right arm and the UR5 fixture, 100 random configurations uniform
within the joint limits (clipped to [-pi, pi]) are evaluated by Pinocchio;
the tip frame's rotation R is converted by SciPy. Writes
tests/fixtures/orientation_<model>.csv: the joint values (rad), then
rx_deg,ry_deg,rz_deg (R.as_rotvec(degrees=True)), qx,qy,qz,qw (R.as_quat(),
scalar last, SciPy's sign), and rel_rx_deg,rel_ry_deg,rel_rz_deg, the
rotation vector of R * R0.inv() with R0 = 180 degrees about x (the
feature's `reference = [1, 0, 0, 0]`).
"""
from pathlib import Path

import numpy as np
import pinocchio as pin
import scipy
from scipy.spatial.transform import Rotation

ROOT = Path(__file__).resolve().parent.parent
FIXTURES = ROOT / "tests" / "fixtures"

# name, urdf, tip frame
MODELS = [
    ("teo", ROOT / "models" / "teo.urdf", "right_wrist_frontal_link"),
    ("ur5", FIXTURES / "ur5.urdf", "tool0"),
]
SAMPLES = 100
REFERENCE = Rotation.from_quat([1.0, 0.0, 0.0, 0.0])


def main():
    rng = np.random.default_rng(20261213)
    for name, urdf, tip in MODELS:
        model = pin.buildModelFromUrdf(str(urdf))
        data = model.createData()
        frame = model.getFrameId(tip)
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
            r = Rotation.from_matrix(data.oMf[frame].rotation)
            rows.append(
                values
                + list(r.as_rotvec(degrees=True))
                + list(r.as_quat())
                + list((r * REFERENCE.inv()).as_rotvec(degrees=True))
            )
        header = names + [
            "rx_deg", "ry_deg", "rz_deg", "qx", "qy", "qz", "qw",
            "rel_rx_deg", "rel_ry_deg", "rel_rz_deg",
        ]
        out = FIXTURES / f"orientation_{name}.csv"
        with out.open("w") as f:
            f.write(
                f"# Pinocchio {pin.__version__}, SciPy {scipy.__version__}: {urdf.name}, tip {tip}\n"
            )
            f.write(",".join(header) + "\n")
            for row in rows:
                f.write(",".join(repr(float(v)) for v in row) + "\n")
        print(f"wrote {out} ({len(rows)} configurations, {len(names)} joints)")


if __name__ == "__main__":
    main()
