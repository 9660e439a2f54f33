#!/usr/bin/env python3
"""Checks a ROS 2 bag written by `cgda export --to ros2-bag` with rosbags
(an independent reader, deserializer and serializer of ROS 2 bags)
against the joints CSV of the same solution (`cgda export --to csv`).

For each of rosbags' type stores for humble and jazzy:
- the bag opens as a bare .mcap with rosbags' rosbag2 Reader;
- every connection's embedded definition parses, and each type it holds
  has the store's fields (names, types, order);
- every message deserializes with the store, and serializing it again
  gives the bag's bytes exactly;
- /joint_states and /joint_trajectory hold the CSV's rows (positions,
  velocities, accelerations; stamps and time_from_start the CSV's t to
  the nanosecond), /tool_point and each /features/<column> one message
  per row; every header names the same frame, a string without a NUL.
Any difference is printed and the exit status is 1.

    python3 -m venv venv && venv/bin/pip install rosbags
    venv/bin/python tools/check_ros2_bag.py run.mcap joints.csv
"""

import csv
import sys
from collections import Counter

from rosbags.rosbag2 import Reader
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

STORES = {"humble": Stores.ROS2_HUMBLE, "jazzy": Stores.ROS2_JAZZY}


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], [[float(v) for v in r] for r in rows[1:]]
    return header, body


def check(bag_path, csv_path):
    header, rows = read_csv(csv_path)
    joints = [h for h in header[1:] if not h.endswith(("_vel", "_acc"))]
    col = {h: i for i, h in enumerate(header)}
    errors = []

    def expect(what, got, want):
        if got != want:
            errors.append(f"{what}: {got!r} != {want!r}")

    def ns(t):
        return round(t * 1e9)

    for distro, store_id in STORES.items():
        store = get_typestore(store_id)
        counts = Counter()
        frames = set()
        with Reader(bag_path) as reader:
            for conn in reader.connections:
                types = get_types_from_msg(conn.msgdef.data, conn.msgtype)
                for name, fields in types.items():
                    expect(f"{distro} {conn.topic}: definition of {name}", fields, store.fielddefs[name])
            for conn, timestamp, raw in reader.messages():
                msg = store.deserialize_cdr(raw, conn.msgtype)
                again = bytes(store.serialize_cdr(msg, conn.msgtype))
                if again != bytes(raw):
                    errors.append(f"{distro} {conn.topic}: re-serialized bytes differ")
                k = counts[conn.topic]
                counts[conn.topic] += 1
                frame = getattr(getattr(msg, "header", None), "frame_id", None)
                if frame is not None:
                    if "\x00" in frame or not frame:
                        errors.append(f"{distro} {conn.topic} {k}: frame_id {frame!r}")
                    frames.add(frame)
                if conn.topic == "/joint_states":
                    row = rows[k]
                    expect(f"{distro} row {k} names", list(msg.name), joints)
                    expect(f"{distro} row {k} positions", list(msg.position), [row[col[j]] for j in joints])
                    expect(f"{distro} row {k} velocities", list(msg.velocity), [row[col[j + "_vel"]] for j in joints])
                    stamp = msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec
                    expect(f"{distro} row {k} stamp", stamp, ns(row[0]))
                    expect(f"{distro} row {k} log time", timestamp, ns(row[0]))
                elif conn.topic == "/joint_trajectory":
                    expect(f"{distro} trajectory names", list(msg.joint_names), joints)
                    expect(f"{distro} trajectory points", len(msg.points), len(rows))
                    for r, (p, row) in enumerate(zip(msg.points, rows)):
                        expect(f"{distro} point {r} positions", list(p.positions), [row[col[j]] for j in joints])
                        expect(f"{distro} point {r} velocities", list(p.velocities), [row[col[j + "_vel"]] for j in joints])
                        expect(f"{distro} point {r} accelerations", list(p.accelerations), [row[col[j + "_acc"]] for j in joints])
                        d = p.time_from_start
                        expect(f"{distro} point {r} time", d.sec * 10**9 + d.nanosec, ns(row[0]))
                elif conn.topic == "/tool_point" or conn.topic.startswith("/features/"):
                    expect(f"{distro} {conn.topic} {k} log time", timestamp, ns(rows[k][0]))
                else:
                    errors.append(f"{distro}: unexpected topic {conn.topic}")
                if len(errors) > 20:
                    break
        if len(frames) != 1:
            errors.append(f"{distro}: the headers name frames {sorted(frames)}, not one")
        features = [t for t in counts if t.startswith("/features/")]
        for topic in ["/joint_states", "/tool_point", *features]:
            expect(f"{distro} {topic} messages", counts[topic], len(rows))
        expect(f"{distro} /joint_trajectory messages", counts["/joint_trajectory"], 1)
        if not features:
            errors.append(f"{distro}: no /features/ topic")
        print(
            f"{distro}: {sum(counts.values())} messages on {len(counts)} topics"
            f" ({', '.join(sorted(counts))}) deserialized and compared with {len(rows)} rows"
        )
    for e in errors[:20]:
        print(f"error: {e}", file=sys.stderr)
    return 1 if errors else 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    try:
        sys.exit(check(sys.argv[1], sys.argv[2]))
    except Exception as e:  # a bag rosbags cannot read is a failed check
        print(f"error: {type(e).__name__}: {e}", file=sys.stderr)
        sys.exit(1)
