#!/usr/bin/env bash
# Set up (packages + the build of gransph alone: its libraries and the renderer, not the tests,
# which scripts/test.sh builds), then run the default case and render its frames.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
GRANSPH_TARGETS=gransph "$here/scripts/setup.sh"
cd "$here"
./build/src/gransph run cases/inclined_collapse.toml --overwrite --render
