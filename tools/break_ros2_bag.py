#!/usr/bin/env python3
"""Copies a ROS 2 bag with rosbags' writer (so the copy's MCAP checksums
and index are valid; its definitions are rosbags' jazzy ones) and breaks one message, for showing that
tools/check_ros2_bag.py refuses it:

- `length`: the first /joint_states message's frame_id length is one too
  long, so its CDR reads past the string;
- `value`: the first /joint_states message's first position is changed
  by one unit in the last place (well-formed CDR, a wrong value).

    venv/bin/python tools/break_ros2_bag.py run.mcap broken MODE   # writes broken/broken.mcap
"""

import struct
import sys

from rosbags.rosbag2 import Reader, StoragePlugin, Writer
from rosbags.typesys import Stores, get_typestore


def broken(raw: bytes, mode: str) -> bytes:
    data = bytearray(raw)
    # After the 4-byte header: int32 sec, uint32 nanosec, then the frame_id.
    (length,) = struct.unpack_from("<I", data, 12)
    if mode == "length":
        struct.pack_into("<I", data, 12, length + 1)
        return bytes(data)
    # The string, padding to 4, the names' count and each name, padding to 4,
    # the positions' count, padding to 8, then the first position.
    def align(at, size):  # CDR aligns from after the header
        return at + (-(at - 4)) % size

    at = align(16 + length, 4)
    (names,) = struct.unpack_from("<I", data, at)
    at += 4
    for _ in range(names):
        at = align(at, 4)
        (n,) = struct.unpack_from("<I", data, at)
        at += 4 + n
    at = align(at, 4) + 4  # the positions' count
    at = align(at, 8)
    (q,) = struct.unpack_from("<d", data, at)
    (bits,) = struct.unpack("<q", struct.pack("<d", q))
    struct.pack_into("<d", data, at, struct.unpack("<d", struct.pack("<q", bits + 1))[0])
    return bytes(data)


def main(src: str, dst: str, mode: str) -> int:
    done = False
    store = get_typestore(Stores.ROS2_JAZZY)
    with Reader(src) as reader, Writer(dst, version=9, storage_plugin=StoragePlugin.MCAP) as writer:
        conns = {
            c.id: writer.add_connection(c.topic, c.msgtype, typestore=store)
            for c in reader.connections
        }
        for conn, timestamp, raw in reader.messages():
            if conn.topic == "/joint_states" and not done:
                raw, done = broken(bytes(raw), mode), True
            writer.write(conns[conn.id], timestamp, raw)
    return 0 if done else 1


if __name__ == "__main__":
    if len(sys.argv) != 4 or sys.argv[3] not in ("length", "value"):
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    sys.exit(main(*sys.argv[1:]))
