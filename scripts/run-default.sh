#!/usr/bin/env bash
# Set up (packages + build), then run the default case and render its frames.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$here/scripts/setup.sh"
cd "$here"
./build/src/gransph run cases/inclined_collapse.toml --overwrite --render
