#!/usr/bin/env bash
# Validates antnav recordings with independent readers (see validate_recordings.py).
# Creates the Python venv on first use, as design.md's "Validating recordings" says:
#   python3 -m venv V && V/bin/pip install mcap mcap-protobuf-support "rerun-sdk==0.36.3" rosbags
# Usage: validate.sh [--expect-topics LIST] FILE.mcap|FILE.rrd ...
# The venv lives in $ANTNAV_VALIDATE_VENV (default: $CARGO_TARGET_DIR or target/, + validate-venv).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
venv="${ANTNAV_VALIDATE_VENV:-${CARGO_TARGET_DIR:-$here/../../../target}/validate-venv}"
if [ ! -x "$venv/bin/rerun" ] || ! "$venv/bin/python" -c 'import mcap, mcap_protobuf, rosbags' 2>/dev/null; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet mcap mcap-protobuf-support "rerun-sdk==0.36.3" rosbags
  "$venv/bin/rerun" analytics disable >/dev/null 2>&1 || true
fi
exec "$venv/bin/python" "$here/validate_recordings.py" "$@"
