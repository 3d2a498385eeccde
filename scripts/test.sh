#!/usr/bin/env bash
# Set up (packages + build), then run the default test suite (everything but the long
# validation runs, label `validation`). Extra arguments go to ctest.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$here/scripts/setup.sh"
cd "$here/build"
unset DISPLAY
ctest --output-on-failure -LE validation -j 2 "$@"
