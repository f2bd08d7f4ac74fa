#!/usr/bin/env python3
"""Checks antnav recordings with independent readers.

For each .mcap file: the Python `mcap` reader must find a summary with statistics, every
channel must have a protobuf schema, every message of every channel must decode through its
schema (`iter_decoded_messages` with `mcap-protobuf-support`), the decoded count must equal the
summary's message count, log times must not run backwards within a channel, and
`rerun mcap check --full` must report no issue. For each .rrd file: `rerun rrd verify` must pass.
Optional `--expect-topics T1,T2,...` requires those topics in every .mcap file.

Usage: validate_recordings.py [--expect-topics LIST] FILE...   (exit 0 when every check passes)
"""

import argparse
import collections
import os
import shutil
import subprocess
import sys

from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory


def rerun_exe():
    """The `rerun` CLI of this interpreter's environment, else the one on PATH."""
    here = os.path.join(os.path.dirname(sys.executable), "rerun")
    return here if os.path.exists(here) else shutil.which("rerun")


def check_mcap(path, expect_topics):
    failures = []
    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        summary = reader.get_summary()
        if summary is None or summary.statistics is None:
            return [f"{path}: no summary with statistics"]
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
        print(f"{path}: {decoded} messages decoded on {len(counts)} channels, "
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
