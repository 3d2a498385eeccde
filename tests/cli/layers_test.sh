#!/usr/bin/env bash
# The layers (top-level CMakeLists.txt): src/ (the solver library) < analysis/ < render/ < cli/.
# No #include goes from a lower layer to a higher one, and CLI11 is included in cli/ alone.
# Usage: layers_test.sh SOURCE_DIR
set -uo pipefail
src=${1:?usage: layers_test.sh SOURCE_DIR}
cd "$src" || exit 2
fails=0
# includes LAYER: every #include line of the layer's C++ files, as "file:line:text".
includes() { grep -rnE '^\s*#\s*include' "$1" --include='*.cpp' --include='*.hpp' 2>/dev/null; }
# The renderer's own headers, by name (render/src is on no other layer's include path).
render_headers=$(cd render && ls src/*.hpp include/gransph/render/*.hpp 2>/dev/null | xargs -n1 basename | paste -sd'|' -)
forbid() {  # forbid LAYER REGEX WHAT
  local hits
  hits=$(includes "$1" | grep -E "$2")
  if [ -n "$hits" ]; then
    echo "FAILED: $1 includes $3:"
    echo "$hits" | sed 's/^/  /'
    fails=$((fails + 1))
  else
    echo "ok: $1 includes no $3"
  fi
}
forbid src '#\s*include\s*[<"](analysis/|gransph/render/|CLI/)' "analysis, render or CLI11 header"
above_analysis="#\s*include\s*[<\"](gransph/render/|CLI/|render/|cli/|($render_headers)\")"
forbid analysis "$above_analysis" "render, cli or CLI11 header"
forbid render '#\s*include\s*[<"](CLI/|cli/|options\.hpp")' "cli or CLI11 header"
# Nothing but cli/ links CLI11 or includes it.
if grep -rn "CLI11::" src/CMakeLists.txt analysis/CMakeLists.txt render/CMakeLists.txt >/dev/null 2>&1; then
  echo "FAILED: a library below cli/ links CLI11"; fails=$((fails + 1))
else
  echo "ok: only cli/ links CLI11"
fi
# The check itself can fail: a made-up include of the renderer from the analysis is caught.
probe=$(mktemp -d)
mkdir -p "$probe/analysis" && printf '#include "scene.hpp"\n' > "$probe/analysis/probe.cpp"
(cd "$probe" && includes analysis | grep -qE "$above_analysis") &&
  echo "ok: the check catches a probe" || { echo "FAILED: the check misses a probe include"; fails=$((fails + 1)); }
rm -rf "$probe"
[ "$fails" -eq 0 ]
