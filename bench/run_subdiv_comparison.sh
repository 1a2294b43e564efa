#!/usr/bin/env bash
# mirage's subdivision surfaces beside Embree's subdivision_geometry tutorial (Debian package
# embree-tools): both programs render one 512 x 512 picture of a subdivided cube with a crease,
# one sample per pixel, on THREADS threads; best wall time of ROUNDS runs each, start-up included.
#
# Comparable only roughly, and printed as such: Embree subdivides lazily inside its BVH
# (adaptive edge levels, a tessellation cache), mirage refines up front with OpenSubdiv (uniform
# level 4, limit positions and normals) and shades with plugin shaders. The tutorial's scene is
# built into it; bench/scenes/subdiv_cube.mi is mirage's nearest equivalent.
#
# Environment: MIRAGE_BENCH_BUILD_DIR (build-bench, must hold bin/mirage), MIRAGE_BENCH_ROUNDS (5),
# MIRAGE_BENCH_THREADS (2).
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$ROOT"
BUILD_DIR=${MIRAGE_BENCH_BUILD_DIR:-build-bench}
ROUNDS=${MIRAGE_BENCH_ROUNDS:-5}
THREADS=${MIRAGE_BENCH_THREADS:-2}
TUTORIAL=$(command -v subdivision_geometry || true)
[[ -n $TUTORIAL ]] || { echo "run_subdiv_comparison: needs subdivision_geometry (embree-tools)" >&2; exit 1; }
[[ -x $BUILD_DIR/bin/mirage ]] || { echo "run_subdiv_comparison: build $BUILD_DIR first" >&2; exit 1; }
work=$(mktemp -d "${TMPDIR:-/tmp}/mirage-subdiv.XXXXXX")
trap 'rm -rf "$work"' EXIT

best() {  # best wall seconds of ROUNDS runs of "$@"
  local best=1000000 t
  for ((r = 0; r < ROUNDS; ++r)); do
    local start=$(date +%s.%N)
    "$@" >/dev/null 2>&1
    t=$(echo "$(date +%s.%N) - $start" | bc -l)
    best=$(echo "if ($t < $best) $t else $best" | bc -l)
  done
  printf '%.3f' "$best"
}

embree=$(best "$TUTORIAL" --threads "$THREADS" --size 512 512 -o "$work/embree.ppm")
mirage=$(best "$BUILD_DIR/bin/mirage" bench/scenes/subdiv_cube.mi --threads "$THREADS" -o "$work/mirage.png")
echo "subdivision_geometry (Embree, lazy adaptive): ${embree} s"
echo "mirage (OpenSubdiv level 4, base shaders):     ${mirage} s"
echo "ratio mirage / Embree: $(echo "$mirage / $embree" | bc -l | cut -c1-5) (start-up included; not the same work)"
