#!/usr/bin/env python3
"""Reads an MCAP file written by `cgda export --to mcap` (the JSON one; the
ROS 2 bag of `--to ros2-bag` is checked by tools/check_ros2_bag.py) with the Python
`mcap` package (an independent reader) and prints its channels, schemas
and message counts, then checks that every message decodes as JSON and
that the log times never decrease per channel.

    python3 -m venv /tmp/mcap-venv && /tmp/mcap-venv/bin/pip install mcap
    /tmp/mcap-venv/bin/python tools/read_mcap.py out.mcap
"""

import json
import sys
from collections import Counter

from mcap.reader import make_reader


def main(path: str) -> int:
    with open(path, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        header = reader.get_header()
        print(f"{path}: profile {header.profile!r}, library {header.library!r}")
        counts = Counter()
        last = {}
        first_time, last_time = None, None
        for schema, channel, message in reader.iter_messages(log_time_order=False):
            json.loads(message.data)
            counts[channel.topic] += 1
            if message.log_time < last.get(channel.topic, 0):
                print(f"error: {channel.topic}: log time goes back", file=sys.stderr)
                return 1
            last[channel.topic] = message.log_time
            first_time = message.log_time if first_time is None else min(first_time, message.log_time)
            last_time = message.log_time if last_time is None else max(last_time, message.log_time)
        for channel_id in sorted(summary.channels):
            channel = summary.channels[channel_id]
            schema = summary.schemas[channel.schema_id]
            json.loads(schema.data)
            print(
                f"  {channel.topic:<16} {schema.name:<32} {channel.message_encoding}/{schema.encoding:<11}"
                f" {counts[channel.topic]:>6} messages"
            )
        stats = summary.statistics
        print(
            f"  {stats.message_count} messages on {stats.channel_count} channels,"
            f" log times {first_time / 1e9:.3f} s to {last_time / 1e9:.3f} s"
        )
        if stats.message_count != sum(counts.values()):
            print("error: the statistics disagree with the messages read", file=sys.stderr)
            return 1
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    sys.exit(main(sys.argv[1]))
