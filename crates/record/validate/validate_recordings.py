#!/usr/bin/env python3
"""Checks antnav recordings with independent readers.

For each .mcap file: the Python `mcap` reader must find a summary with statistics, and log
times must not run backwards within a channel. A Foxglove-profile file (profile "") must have a
protobuf schema on every channel and every message must decode through its schema
(`iter_decoded_messages` with `mcap-protobuf-support`); a ROS 2-profile file (profile "ros2")
must have `ros2msg` schemas and CDR messages, and every message must decode with the `rosbags`
package (its AnyReader reads the file as a rosbag2 bag, its typestore decodes each message by
the schema in the file), with the transforms in REP 105's frames (map, odom, base_link). The
decoded count must equal the summary's message count, and `rerun mcap check --full` must report
no issue. For each .rrd file: `rerun rrd verify` must pass. Optional `--expect-topics T1,T2,...`
requires those topics in every .mcap file.

Usage: validate_recordings.py [--expect-topics LIST] FILE...   (exit 0 when every check passes)
"""

import argparse
import collections
import os
import shutil
import subprocess
import sys

from pathlib import Path

from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory


def rerun_exe():
    """The `rerun` CLI of this interpreter's environment, else the one on PATH."""
    here = os.path.join(os.path.dirname(sys.executable), "rerun")
    return here if os.path.exists(here) else shutil.which("rerun")


def check_ros2(path, summary, expect_topics):
    """Decodes every message of a ros2-profile file with rosbags; returns (failures, counts)."""
    from rosbags.highlevel import AnyReader

    failures = []
    for cid, channel in summary.channels.items():
        schema = summary.schemas.get(channel.schema_id)
        if schema is None or schema.encoding != "ros2msg" or channel.message_encoding != "cdr":
            failures.append(f"{path}: {channel.topic}: not a ros2msg/cdr channel")
    counts = collections.Counter()
    last_time = {}
    frames = set()
    with AnyReader([Path(path)]) as reader:
        for connection, timestamp, rawdata in reader.messages():
            try:
                msg = reader.deserialize(rawdata, connection.msgtype)
            except Exception as e:  # every failure is reported, none stops the check
                failures.append(f"{path}: {connection.topic}: did not decode: {e}")
                continue
            counts[connection.topic] += 1
            prev = last_time.get(connection.topic)
            if prev is not None and timestamp < prev:
                failures.append(f"{path}: {connection.topic}: log time runs backwards at {timestamp}")
            last_time[connection.topic] = timestamp
            if connection.msgtype == "tf2_msgs/msg/TFMessage":
                for t in msg.transforms:
                    frames.add((t.header.frame_id, t.child_frame_id))
    if counts and "/tf" in counts and not {("map", "odom"), ("odom", "base_link")} <= frames:
        failures.append(f"{path}: /tf does not hold map -> odom -> base_link: {sorted(frames)}")
    return failures, counts


def check_mcap(path, expect_topics):
    failures = []
    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        profile = reader.get_header().profile
        summary = reader.get_summary()
        if summary is None or summary.statistics is None:
            return [f"{path}: no summary with statistics"]
        if profile == "ros2":
            ros2_failures, counts = check_ros2(path, summary, expect_topics)
            failures += ros2_failures
            decoded = sum(counts.values())
        else:
            for cid, channel in summary.channels.items():
                schema = summary.schemas.get(channel.schema_id)
                if schema is None or schema.encoding != "protobuf" or channel.message_encoding != "protobuf":
                    failures.append(f"{path}: {channel.topic}: not a protobuf channel")
            counts = collections.Counter()
            last_time = {}
            decoded = 0
            for schema, channel, message, proto in reader.iter_decoded_messages(log_time_order=False):
                if proto is None:
                    failures.append(f"{path}: {channel.topic}: message {message.sequence} did not decode")
                    continue
                decoded += 1
                counts[channel.topic] += 1
                prev = last_time.get(channel.id)
                if prev is not None and message.log_time < prev:
                    failures.append(f"{path}: {channel.topic}: log time runs backwards at {message.log_time}")
                last_time[channel.id] = message.log_time
        stats = summary.statistics
        if decoded != stats.message_count:
            failures.append(f"{path}: decoded {decoded} messages, summary says {stats.message_count}")
        for topic in expect_topics:
            if counts[topic] == 0:
                failures.append(f"{path}: expected topic {topic} has no message")
        print(f"{path} (profile {profile or 'foxglove'}): {decoded} messages decoded on {len(counts)} channels, "
              f"{len(summary.chunk_indexes)} chunks, {stats.attachment_count} attachments, "
              f"{stats.metadata_count} metadata records")
        for cid in sorted(summary.channels):
            ch = summary.channels[cid]
            print(f"  {ch.topic:20s} {counts[ch.topic]:6d}  {summary.schemas[ch.schema_id].name}")
    exe = rerun_exe()
    if exe is None:
        failures.append(f"{path}: no rerun CLI found for `rerun mcap check`")
    else:
        r = subprocess.run([exe, "mcap", "check", "--full", path], capture_output=True, text=True)
        sys.stdout.write(r.stdout)
        if r.returncode != 0:
            sys.stdout.write(r.stderr)
            failures.append(f"{path}: rerun mcap check exited {r.returncode}")
    return failures


def check_rrd(path):
    exe = rerun_exe()
    if exe is None:
        return [f"{path}: no rerun CLI found for `rerun rrd verify`"]
    r = subprocess.run([exe, "rrd", "verify", path], capture_output=True, text=True)
    sys.stdout.write(f"{path}: rerun rrd verify: {(r.stdout + r.stderr).strip()}\n")
    return [] if r.returncode == 0 else [f"{path}: rerun rrd verify exited {r.returncode}"]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--expect-topics", default="", help="comma-separated topics every .mcap must have")
    parser.add_argument("files", nargs="+")
    args = parser.parse_args()
    expect = [t for t in args.expect_topics.split(",") if t]
    failures = []
    checked = 0
    for path in args.files:
        if path.endswith(".mcap"):
            failures += check_mcap(path, expect)
        elif path.endswith(".rrd"):
            failures += check_rrd(path)
        else:
            failures.append(f"{path}: neither .mcap nor .rrd")
            continue
        checked += 1
    for f in failures:
        print("FAIL", f)
    passed = checked - len({f.split(":")[0] for f in failures})
    print(f"recordings: {passed} passed, {checked - passed} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
