#!/usr/bin/env python3
"""TEO's real body for cgda, from its public meshes.

Regenerates, from a fetched copy of roboticslab-uc3m/teo-bullet-models
(bullet/TEO.urdf and its STL meshes, LGPL-2.1):

- models/teo-body.toml: the capsules of the `teo` preset's body, fitted by
  `cgda robot collision` to the right arm's collision meshes placed in
  cgda's link frames, with the provenance;
- tests/fixtures/teo-body/: the meshes' distinct vertices (vertices.bin,
  little-endian f32 triples as the STL files hold them) and manifest.toml
  (per mesh: file, cgda link, joints, offset into that link's frame), for
  the coverage and population tests; NOTICE gives the licence;
- the fixed body (issue 28): every link of the bullet model that the right
  arm's chain does not move (torso, head, legs, left arm), at the zero
  pose of its joints, fitted the same way in cgda's base frame and
  appended to models/teo-body.toml as capsules with `joints = 0`; their
  vertices in tests/fixtures/teo-body/fixed.bin and fixed.toml (offsets
  into cgda's base frame);
- tests/fixtures/teo-body/frames.csv: the check of the frames, and
  clearances.csv: pybullet's closest distances of each arm link's convex
  hull to a box, the golden values the Rust test compares with.

The frames: cgda's models/teo.urdf (from TEO's OpenRAVE model) and the
bullet URDF place the same joints differently (cgda puts the frontal
shoulder joint 84 mm inboard along its own axis, the axial shoulder joint
at the elbow's height, and two joints turn the other way). pybullet loads
both; for random configurations (bullet's joint = sign x cgda's) each
bullet link's frame, seen from its cgda link's frame, must stay the same
transform: that transform carries the meshes into cgda's frames. Its
largest change over the configurations is written to frames.csv.

Usage (numpy and pybullet in a virtual environment):
    python tools/teo_body.py CHECKOUT COMMIT [--cgda target/release/cgda]
"""

import argparse
import os
import struct
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

import numpy as np
import pybullet as p

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
REPO = "roboticslab-uc3m/teo-bullet-models"

# cgda joint -> (bullet joint, sign): bullet's elbow and axial wrist axes
# point the other way (0 -1 0 and 0 0 -1).
JOINTS = [
    ("FrontalRightShoulder", "r_shoulder_pitch", 1.0),
    ("SagittalRightShoulder", "r_shoulder_roll", 1.0),
    ("AxialRightShoulder", "r_shoulder_yaw", 1.0),
    ("FrontalRightElbow", "r_elbow_pitch", -1.0),
    ("AxialRightWrist", "r_wrist_yaw", -1.0),
    ("FrontalRightWrist", "r_wrist_pitch", 1.0),
]
# bullet link -> (cgda link, joints of cgda's chain that carry it)
LINKS = {
    "r_shoulder_pitch_link": ("right_shoulder_frontal_link", 1),
    "r_shoulder_roll_link": ("right_shoulder_sagittal_link", 2),
    "r_shoulder_yaw_link": ("right_shoulder_axial_link", 3),
    "r_elbow_pitch_link": ("right_elbow_frontal_link", 4),
    "r_wrist_yaw_link": ("right_wrist_axial_link", 5),
    "r_wrist_pitch_link": ("right_wrist_frontal_link", 6),
}
# bullet's base link (waist) sits on cgda's pedestal, 0.3 m up: cgda's
# `waist` is 0.1932 m above it, as bullet's waist_yaw_link is above waist.
BULLET_BASE = [0.0, 0.0, 0.3]
# The clean scene's table, for the closest-distance golden values.
TABLE = ([0.5, -0.35, 0.15], [0.25, 0.3, 0.15])


def frame(body, link_index):
    if link_index < 0:
        pos, orn = p.getBasePositionAndOrientation(body)
    else:
        s = p.getLinkState(body, link_index, computeForwardKinematics=True)
        pos, orn = s[4], s[5]
    r = np.array(p.getMatrixFromQuaternion(orn)).reshape(3, 3)
    return r, np.array(pos)


def index_of(body, kind):
    out = {}
    for j in range(p.getNumJoints(body)):
        info = p.getJointInfo(body, j)
        out[info[1].decode() if kind == "joint" else info[12].decode()] = j
    return out


def stl_vertices(path):
    data = open(path, "rb").read()
    n = struct.unpack("<I", data[80:84])[0]
    if len(data) != 84 + 50 * n:
        sys.exit(f"{path}: not a binary STL of {n} triangles")
    tri = np.frombuffer(
        b"".join(data[84 + 50 * i + 12 : 84 + 50 * i + 48] for i in range(n)),
        dtype="<f4",
    ).reshape(-1, 3)
    return np.unique(tri, axis=0)


def fixed_body(tree, body, link_index, checkout):
    """The collision elements of every link the right arm's chain does not
    move, at the zero pose: (link.mesh, offset of the mesh's frame in cgda's
    base frame, mesh path under bullet/). The bullet model's joints carry
    no rotation (checked), so a link's frame is the base's translated by
    its joints' origins; pybullet's link frames must agree."""
    parent = {}
    for j in tree.getroot().iter("joint"):
        if j.find("parent") is None:
            continue  # transmission entries reuse the joint names
        origin = j.find("origin")
        if any(float(v) for v in origin.get("rpy", "0 0 0").split()):
            sys.exit(f"joint {j.get('name')}: a rotated origin; extend this script")
        xyz = np.array([float(v) for v in origin.get("xyz", "0 0 0").split()])
        parent[j.find("child").get("link")] = (j.find("parent").get("link"), xyz)
    def frame_of(link):
        t = np.array(BULLET_BASE, dtype=float)
        while link in parent:
            link, xyz = parent[link][0], parent[link][1]
            t = t + xyz
        return t
    arm = set(LINKS)
    out = []
    for link in tree.getroot().iter("link"):
        name = link.get("name")
        if name in arm:
            continue
        t = frame_of(name)
        if name in link_index:
            pb = np.array(p.getLinkState(body, link_index[name], computeForwardKinematics=True)[4])
            if np.abs(pb - t).max() > 1e-6:
                sys.exit(f"{name}: pybullet puts its frame at {pb}, not {t}")
        for col in link.iter("collision"):
            origin = col.find("origin")
            xyz = np.array([float(v) for v in origin.get("xyz", "0 0 0").split()])
            if any(float(v) for v in origin.get("rpy", "0 0 0").split()):
                sys.exit(f"{name}: a rotated collision origin; extend this script")
            mesh = col.find("geometry/mesh")
            if mesh.get("scale") not in (None, "1 1 1"):
                sys.exit(f"{name}: a scaled mesh; extend this script")
            rel = mesh.get("filename").replace("package://", "")
            # One cgda link per mesh: a link's meshes fitted apart (the
            # torso's link holds the torso and both shoulder housings, which
            # one set of capsules would hold loosely).
            stem = os.path.splitext(os.path.basename(rel))[0]
            out.append((f"{name}.{stem}", t + xyz, rel))
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("checkout")
    ap.add_argument("commit")
    ap.add_argument("--cgda", default=os.path.join(ROOT, "target/release/cgda"))
    args = ap.parse_args()
    bullet_urdf = os.path.join(args.checkout, "bullet", "TEO.urdf")
    cgda_urdf = os.path.join(ROOT, "models", "teo.urdf")

    p.connect(p.DIRECT)
    b = p.loadURDF(bullet_urdf, basePosition=BULLET_BASE, useFixedBase=True)
    c = p.loadURDF(cgda_urdf, useFixedBase=True)
    bj, bl = index_of(b, "joint"), index_of(b, "link")
    cj, cl = index_of(c, "joint"), index_of(c, "link")

    rng = np.random.default_rng(28)
    transforms = {name: [] for name in LINKS}
    configs = []
    for _ in range(50):
        q = [rng.uniform(-1.5, 1.5) for _ in JOINTS]
        configs.append(q)
        for (cn, bn, sign), v in zip(JOINTS, q):
            p.resetJointState(c, cj[cn], v)
            p.resetJointState(b, bj[bn], sign * v)
        for bname, (cname, _) in LINKS.items():
            rc, tc = frame(c, cl[cname])
            rb, tb = frame(b, bl[bname])
            transforms[bname].append((rc.T @ rb, rc.T @ (tb - tc)))
    rows = ["bullet_link,cgda_link,x_m,y_m,z_m,rotation_dev,translation_dev_m"]
    fixed = {}
    worst = 0.0
    for bname, ts in transforms.items():
        r0, t0 = ts[0]
        rdev = max(np.abs(r - r0).max() for r, _ in ts)
        tdev = max(np.abs(t - t0).max() for _, t in ts)
        # pybullet reports link frames to about 1e-7 m; and the bullet
        # model's elbow is 0.01 mm lower on the upper arm (0.32901 against
        # 0.329 m), so its frame moves by up to 2e-5 m in cgda's: the
        # capsules' radii get the largest such change added (below).
        if rdev > 1e-6 or tdev > 1e-4 or np.abs(r0 - np.eye(3)).max() > 1e-6:
            sys.exit(f"{bname}: not a fixed translation of its cgda link ({rdev}, {tdev})")
        fixed[bname] = t0
        worst = max(worst, tdev)
        rows.append(
            f"{bname},{LINKS[bname][0]},{t0[0]:.9f},{t0[1]:.9f},{t0[2]:.9f},{rdev:.3e},{tdev:.3e}"
        )

    # The collision elements of the bullet links, carried into cgda's frames.
    tree = ET.parse(bullet_urdf)
    elements = []  # (cgda link, joints, offset, mesh path, package path)
    for link in tree.getroot().iter("link"):
        name = link.get("name")
        if name not in LINKS:
            continue
        for col in link.iter("collision"):
            origin = col.find("origin")
            xyz = np.array([float(v) for v in origin.get("xyz", "0 0 0").split()])
            rpy = [float(v) for v in origin.get("rpy", "0 0 0").split()]
            if any(rpy):
                sys.exit(f"{name}: a rotated collision origin; extend this script")
            mesh = col.find("geometry/mesh")
            filename = mesh.get("filename")
            if mesh.get("scale") not in (None, "1 1 1"):
                sys.exit(f"{name}: a scaled mesh; extend this script")
            rel = filename.replace("package://", "")
            cname, k = LINKS[name]
            elements.append((cname, k, fixed[name] + xyz, rel))

    # A URDF with cgda's kinematics and the meshes in its frames.
    work = tempfile.mkdtemp()
    text = open(cgda_urdf).read()
    for cname in sorted({e[0] for e in elements}):
        cols = "".join(
            f'<collision><origin xyz="{o[0]:.9f} {o[1]:.9f} {o[2]:.9f}" rpy="0 0 0"/>'
            f'<geometry><mesh filename="package://{rel}"/></geometry></collision>'
            for (n, _, o, rel) in elements
            if n == cname
        )
        text = text.replace(f'<link name="{cname}"/>', f'<link name="{cname}">{cols}</link>')
    arm = os.path.join(work, "teo-arm.urdf")
    open(arm, "w").write(text)
    out = os.path.join(work, "body.toml")
    subprocess.run(
        [args.cgda, "robot", "collision", "--robot", arm, "--package-path",
         os.path.join(args.checkout, "bullet"), "--write", out],
        check=True,
    )
    # Each radius grows by the frames' largest disagreement, rounded up to
    # 0.01 mm, so the capsules hold the meshes wherever bullet's model puts
    # them too.
    pad = float(np.ceil(worst / 1e-5) * 1e-5)
    body = "".join(
        f"radius = {float(line.split('=')[1]) + pad!r}\n" if line.startswith("radius = ") else line
        for line in open(out).readlines()
    )
    # The fixed body: the links the arm's chain does not move, at zero.
    fixed_elements = fixed_body(tree, b, bl, args.checkout)
    fixed_urdf = os.path.join(work, "teo-fixed.urdf")
    links = sorted({e[0] for e in fixed_elements})
    text = '<robot name="teo_fixed_body"><link name="world"/><link name="tip"/>'
    text += (
        '<joint name="dummy" type="revolute"><parent link="world"/><child link="tip"/>'
        '<axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>'
    )
    for name in links:
        cols = "".join(
            f'<collision><origin xyz="{o[0]:.9f} {o[1]:.9f} {o[2]:.9f}" rpy="0 0 0"/>'
            f'<geometry><mesh filename="package://{rel}"/></geometry></collision>'
            for (n, o, rel) in fixed_elements
            if n == name
        )
        text += f'<link name="{name}">{cols}</link>'
        text += (
            f'<joint name="fix_{name}" type="fixed"><parent link="world"/>'
            f'<child link="{name}"/><origin xyz="0 0 0"/></joint>'
        )
    open(fixed_urdf, "w").write(text + "</robot>")
    fixed_out = os.path.join(work, "fixed.toml")
    subprocess.run(
        [args.cgda, "robot", "collision", "--robot", fixed_urdf, "--base", "world",
         "--tip", "tip", "--package-path", os.path.join(args.checkout, "bullet"),
         "--write", fixed_out],
        check=True,
    )
    fixed_text = open(fixed_out).read()
    fixed_caps = fixed_text[fixed_text.index("[[capsules]]"):]
    if "joints = 1" in fixed_caps:
        sys.exit("the fixed body's fit has a capsule on the dummy joint")
    body = body.rstrip("\n") + "\n\n" + (
        "# The fixed body (joints = 0: in the base frame): the bullet model's\n"
        "# links the right arm does not move, at the zero pose of their joints.\n"
    ) + fixed_caps

    files = sorted({"bullet/" + e[3] for e in elements} | {"bullet/" + e[2] for e in fixed_elements})
    files += ["bullet/TEO.urdf"]
    header = (
        "# The `teo` preset's body: capsules holding every vertex of the right\n"
        "# arm's collision meshes in TEO's public model, roboticslab-uc3m/\n"
        "# teo-bullet-models (LGPL-2.1), placed in cgda's link frames (checked\n"
        "# with pybullet) and fitted by `cgda robot collision`. Regenerate with\n"
        "# tools/teo_body.py. Ends in the frame of each link after its joints, m.\n"
        f"# Radii include {pad * 1000:.2f} mm for the two models' frames' largest\n"
        "# disagreement (tests/fixtures/teo-body/frames.csv). The capsules with\n"
        "# joints = 0 are the fixed body, in the base frame (see below).\n"
    )
    source = (
        "[source]\n"
        f'repository = "{REPO}"\n'
        f'commit = "{args.commit}"\n'
        f"files = [{', '.join(repr(f).replace(chr(39), chr(34)) for f in files)}]\n"
        'licence = "LGPL-2.1"\n\n'
    )
    at = body.index("[[capsules]]")
    open(os.path.join(ROOT, "models", "teo-body.toml"), "w").write(
        header + body[:at] + source + body[at:]
    )

    # The vendored vertex sets and the golden values.
    fixtures = os.path.join(ROOT, "tests", "fixtures", "teo-body")
    os.makedirs(fixtures, exist_ok=True)
    manifest = ["# The right arm's mesh vertices (vertices.bin, in this order), see NOTICE.\n"]
    blob = bytearray()
    for cname, k, o, rel in elements:
        v = stl_vertices(os.path.join(args.checkout, "bullet", rel))
        blob += v.astype("<f4").tobytes()
        manifest.append(
            f'[[meshes]]\nfile = "bullet/{rel}"\nlink = "{cname}"\njoints = {k}\n'
            f"offset = [{o[0]:.9f}, {o[1]:.9f}, {o[2]:.9f}]\nvertices = {len(v)}\n"
        )
    open(os.path.join(fixtures, "vertices.bin"), "wb").write(bytes(blob))
    open(os.path.join(fixtures, "manifest.toml"), "w").write("\n".join(manifest))
    open(os.path.join(fixtures, "frames.csv"), "w").write("\n".join(rows) + "\n")
    fixed_manifest = [
        "# The fixed body's mesh vertices (fixed.bin, in this order), see NOTICE.\n"
        "# offset: into cgda's base frame (the zero pose of every joint).\n"
    ]
    fixed_blob = bytearray()
    for name, o, rel in fixed_elements:
        v = stl_vertices(os.path.join(args.checkout, "bullet", rel))
        fixed_blob += v.astype("<f4").tobytes()
        fixed_manifest.append(
            f'[[meshes]]\nfile = "bullet/{rel}"\nlink = "{name}"\n'
            f"offset = [{o[0]:.9f}, {o[1]:.9f}, {o[2]:.9f}]\nvertices = {len(v)}\n"
        )
    open(os.path.join(fixtures, "fixed.bin"), "wb").write(bytes(fixed_blob))
    open(os.path.join(fixtures, "fixed.toml"), "w").write("\n".join(fixed_manifest))

    # pybullet's closest distances between each arm link (its meshes'
    # convex hulls) and the clean table, at the first configurations.
    box = p.createCollisionShape(p.GEOM_BOX, halfExtents=TABLE[1])
    table = p.createMultiBody(baseCollisionShapeIndex=box, basePosition=TABLE[0])
    golden = ["config," + ",".join(j[0] for j in JOINTS) + ",cgda_link,distance_m"]
    for i, q in enumerate(configs[:12]):
        for (cn, bn, sign), v in zip(JOINTS, q):
            p.resetJointState(b, bj[bn], sign * v)
        p.performCollisionDetection()
        for bname, (cname, _) in LINKS.items():
            pts = p.getClosestPoints(b, table, 10.0, linkIndexA=bl[bname])
            if pts:
                d = min(x[8] for x in pts)
                golden.append(f"{i}," + ",".join(f"{v:.12f}" for v in q) + f",{cname},{d:.9f}")
    open(os.path.join(fixtures, "clearances.csv"), "w").write("\n".join(golden) + "\n")
    print(f"wrote models/teo-body.toml and tests/fixtures/teo-body/ ({len(blob) // 12} vertices)")


if __name__ == "__main__":
    main()
