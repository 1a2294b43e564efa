#!/usr/bin/env bash
# Reader benchmark: how fast mirage reads a large polygon .mi file, and how much memory it needs
# compared with the geometry it keeps.
#
#   bench/run_reader_bench.sh
#
# Generates a 220 MiB mi3 scene into ${TMPDIR:-/tmp} unless it is already there, builds the two
# bench programs (Release) in ./build-bench, reads the file 3 times on one core and prints the
# best throughput and the peak-RSS / geometry ratio against the targets (>= 200 MiB/s, <= 2x).
#
# Environment: MIRAGE_BENCH_SIZE_MB (220), MIRAGE_BENCH_SCENE (the file to read/generate),
# MIRAGE_BENCH_RUNS (3), MIRAGE_BENCH_BUILD_DIR (build-bench), MIRAGE_BENCH_STRICT=1 to exit 1
# when a target is missed (otherwise the exit status only reflects errors).
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$ROOT"

SIZE_MB=${MIRAGE_BENCH_SIZE_MB:-220}
SCENE=${MIRAGE_BENCH_SCENE:-${TMPDIR:-/tmp}/mirage-bench-polygons-${SIZE_MB}mb.mi}
RUNS=${MIRAGE_BENCH_RUNS:-3}
BUILD_DIR=${MIRAGE_BENCH_BUILD_DIR:-build-bench}
JOBS=$(nproc 2>/dev/null || echo 2)
TARGET_RATE=200   # MiB/s
TARGET_RATIO=2    # peak RSS / geometry

bash scripts/install-deps.sh

echo "==> build (Release) in ${BUILD_DIR}"
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DMIRAGE_BUILD_TESTS=OFF -DMIRAGE_BUILD_BENCH=ON -DMIRAGE_FUZZ=OFF >/dev/null
cmake --build "$BUILD_DIR" --target mirage_gen_polygon_scene mirage_bench_reader --parallel "$JOBS"

if [[ ! -s $SCENE ]]; then
  echo "==> generating ${SCENE} (${SIZE_MB} MiB)"
  # Written under a temporary name so an interrupted run never leaves a truncated scene behind.
  "$BUILD_DIR/bin/mirage_gen_polygon_scene" "$SCENE.partial" "$SIZE_MB"
  mv -f -- "$SCENE.partial" "$SCENE"
else
  echo "==> reusing ${SCENE}"
fi

# One core: the reader is single-threaded; pinning keeps the runs comparable.
pin=()
if command -v taskset >/dev/null 2>&1; then
  pin=(taskset -c 0)
fi

best_rate=0
worst_ratio=0
for ((run = 1; run <= RUNS; run++)); do
  echo "==> run ${run}/${RUNS}"
  out=$("${pin[@]}" "$BUILD_DIR/bin/mirage_bench_reader" "$SCENE")
  echo "$out"
  result=$(grep '^RESULT ' <<<"$out" | tail -n 1)
  rate=$(sed -E 's/.* mib_per_s=([0-9.]+).*/\1/' <<<"$result")
  ratio=$(sed -E 's/.* rss_per_geometry=([0-9.]+).*/\1/' <<<"$result")
  best_rate=$(awk -v a="$best_rate" -v b="$rate" 'BEGIN { print (b > a ? b : a) }')
  worst_ratio=$(awk -v a="$worst_ratio" -v b="$ratio" 'BEGIN { print (b > a ? b : a) }')
done

rate_ok=$(awk -v r="$best_rate" -v t="$TARGET_RATE" 'BEGIN { print (r >= t ? "yes" : "NO") }')
ratio_ok=$(awk -v r="$worst_ratio" -v t="$TARGET_RATIO" 'BEGIN { print (r > 0 && r <= t ? "yes" : "NO") }')
echo
echo "reader benchmark: $(basename -- "$SCENE"), best of ${RUNS}"
printf '  throughput      %8.1f MiB/s   (target >= %s MiB/s: %s)\n' "$best_rate" "$TARGET_RATE" "$rate_ok"
printf '  peak RSS / geom %8.2f         (target <= %sx: %s)\n' "$worst_ratio" "$TARGET_RATIO" "$ratio_ok"

if [[ -n ${MIRAGE_BENCH_STRICT:-} && ( $rate_ok != yes || $ratio_ok != yes ) ]]; then
  exit 1
fi
