#!/usr/bin/env bash
# mirage against Embree's own pathtracer tutorial on the Cornell box that embree-tools ships:
# same view, resolution, samples per pixel and thread count, direct lighting only (pathtracer
# --max-path-length 1: an eye ray and a shadow ray per sample; mirage: mib_illum_lambert with a
# shadowed mib_light_point). Prints the best times and the ratio mirage / pathtracer (target <= 1).
#
#   bench/run_embree_comparison.sh
#
# Builds bench_render, the mirage program and base.so in Release in $MIRAGE_BENCH_BUILD_DIR,
# converts cornell_box.ecs/.obj with bench/obj_to_mi.py, then runs ROUNDS rounds, alternating the
# two renderers so the VM's drift hits both alike. Two figures per renderer, best over all rounds:
#   frame    the render alone: pathtracer's --benchmark per-frame time (1 / the best fps over
#            FRAMES frames after one warm-up frame), mirage's Renderer::render wall time
#            (bench_render --no-replay, best of FRAMES renders)
#   frame cpu  CPU time (user + sys, all threads) per frame, from two runs of each program that
#            differ only in the frame count: (cpu(1 + FRAMES frames) - cpu(1 frame)) / FRAMES, so
#            start-up, loading and the BVH build cancel. Robust when other work shares the cores
#            (wall time then depends on what else runs).
#   process  the whole program writing one image: read the scene, build the BVH, render once,
#            write (pathtracer -o out.ppm; mirage -o out.png)
#
# Environment: MIRAGE_BENCH_BUILD_DIR (build-bench), MIRAGE_BENCH_ROUNDS (3),
# MIRAGE_BENCH_FRAMES (5), MIRAGE_BENCH_THREADS (2), MIRAGE_BENCH_SIZE ("512 512"),
# MIRAGE_BENCH_SAMPLES (1: 4^1 = 4 samples per pixel), MIRAGE_BENCH_SKIP_BUILD=1 (use the build as
# it is), MIRAGE_BENCH_KEEP_IMAGES=DIR (copy both pictures there), MIRAGE_BENCH_STRICT=1 (exit 1
# when the frame ratio is above 1).
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$ROOT"

BUILD_DIR=${MIRAGE_BENCH_BUILD_DIR:-build-bench}
ROUNDS=${MIRAGE_BENCH_ROUNDS:-3}
FRAMES=${MIRAGE_BENCH_FRAMES:-5}
THREADS=${MIRAGE_BENCH_THREADS:-2}
read -r WIDTH HEIGHT <<<"${MIRAGE_BENCH_SIZE:-512 512}"
LEVEL=${MIRAGE_BENCH_SAMPLES:-1}
SPP=$((1 << (2 * LEVEL)))

PATHTRACER=$(command -v pathtracer || true)
MODELS=/usr/share/doc/embree3/models
ECS=$MODELS/cornell_box.ecs
if [[ -z $PATHTRACER || ! -f $ECS ]]; then
  echo "run_embree_comparison: needs Embree's tutorials and models (Debian package embree-tools)" >&2
  exit 1
fi

if [[ ${MIRAGE_BENCH_SKIP_BUILD:-0} != 1 ]]; then
  echo "==> build (Release) in ${BUILD_DIR}"
  cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DMIRAGE_BUILD_TESTS=OFF -DMIRAGE_BUILD_BENCH=ON -DMIRAGE_FUZZ=OFF >/dev/null
  cmake --build "$BUILD_DIR" --target bench_render mirage mirage_base_shaders mirage_base_mi --parallel 2
fi

WORK=$(mktemp -d "${TMPDIR:-/tmp}/mirage-embree-cmp.XXXXXX")
trap 'rm -rf -- "$WORK"' EXIT
SCENE=$WORK/cornell_box.mi
python3 bench/obj_to_mi.py "$ECS" "$SCENE" --size "$WIDTH" "$HEIGHT" --samples "$LEVEL"

now() { date +%s.%N; }
# CPU seconds (user + sys of the process and its threads) of a command.
cpu_of() {
  python3 -c 'import resource, subprocess, sys
subprocess.run(sys.argv[1:], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
r = resource.getrusage(resource.RUSAGE_CHILDREN)
print(r.ru_utime + r.ru_stime)' "$@"
}
per_frame() { awk -v a="$1" -v b="$2" -v n="$FRAMES" 'BEGIN { print (b - a) / n }'; }
min() { awk -v a="$1" -v b="$2" 'BEGIN { print (a == "" || b < a ? b : a) }'; }

# pathtracer reads the .ecs relative to its own folder; it runs headless with -o or --benchmark.
PT=("$PATHTRACER" -c "$ECS" --size "$WIDTH" "$HEIGHT" --spp "$SPP" --max-path-length 1 --threads "$THREADS")

echo "==> ${WIDTH}x${HEIGHT}, ${SPP} samples/pixel, ${THREADS} thread(s), ${ROUNDS} rounds of ${FRAMES} frames"
pt_frame="" pt_proc="" mi_frame="" mi_proc="" pt_cpu="" mi_cpu=""
for ((round = 1; round <= ROUNDS; round++)); do
  out=$("${PT[@]}" --benchmark 1 "$FRAMES" --legacy 2>&1)
  fps=$(grep '^BENCHMARK_RENDER_MAX ' <<<"$out" | awk '{ print $2 }')
  [[ -n $fps ]] || { echo "$out" >&2; echo "run_embree_comparison: no pathtracer benchmark figure" >&2; exit 1; }
  f=$(awk -v f="$fps" 'BEGIN { print 1 / f }')
  pt_frame=$(min "$pt_frame" "$f")

  out=$("$BUILD_DIR/bin/bench_render" --no-replay --threads "$THREADS" --runs "$FRAMES" "$SCENE")
  f=$(grep '^RESULT ' <<<"$out" | sed -E 's/.* render_wall=([0-9.]+).*/\1/')
  mi_frame=$(min "$mi_frame" "$f")

  a=$(cpu_of "${PT[@]}" --benchmark 0 1 --legacy)
  b=$(cpu_of "${PT[@]}" --benchmark 0 $((1 + FRAMES)) --legacy)
  pt_cpu=$(min "$pt_cpu" "$(per_frame "$a" "$b")")
  a=$(cpu_of "$BUILD_DIR/bin/bench_render" --no-replay --threads "$THREADS" --runs 1 "$SCENE")
  b=$(cpu_of "$BUILD_DIR/bin/bench_render" --no-replay --threads "$THREADS" --runs $((1 + FRAMES)) "$SCENE")
  mi_cpu=$(min "$mi_cpu" "$(per_frame "$a" "$b")")

  t0=$(now)
  "${PT[@]}" -o "$WORK/pathtracer.ppm" >/dev/null 2>&1
  t1=$(now)
  pt_proc=$(min "$pt_proc" "$(awk -v a="$t0" -v b="$t1" 'BEGIN { print b - a }')")

  t0=$(now)
  if ! "$BUILD_DIR/bin/mirage" -v 2 --threads "$THREADS" -o "$WORK/mirage.png" "$SCENE" 2>"$WORK/mirage.log"; then
    cat "$WORK/mirage.log" >&2
    exit 1
  fi
  t1=$(now)
  mi_proc=$(min "$mi_proc" "$(awk -v a="$t0" -v b="$t1" 'BEGIN { print b - a }')")
  echo "    round ${round}: best so far: frame pathtracer ${pt_frame} s, mirage ${mi_frame} s;" \
    "frame cpu ${pt_cpu} s, ${mi_cpu} s; process ${pt_proc} s, ${mi_proc} s"
done

frame_ratio=$(awk -v m="$mi_frame" -v p="$pt_frame" 'BEGIN { printf "%.2f", m / p }')
cpu_ratio=$(awk -v m="$mi_cpu" -v p="$pt_cpu" 'BEGIN { printf "%.2f", m / p }')
proc_ratio=$(awk -v m="$mi_proc" -v p="$pt_proc" 'BEGIN { printf "%.2f", m / p }')
printf '\n%-10s %14s %14s %18s\n' "" "pathtracer" "mirage" "mirage/pathtracer"
printf '%-10s %12.4f s %12.4f s %18s\n' "frame" "$pt_frame" "$mi_frame" "$frame_ratio"
printf '%-10s %12.4f s %12.4f s %18s\n' "frame cpu" "$pt_cpu" "$mi_cpu" "$cpu_ratio"
printf '%-10s %12.4f s %12.4f s %18s\n' "process" "$pt_proc" "$mi_proc" "$proc_ratio"
echo "RESULT width=${WIDTH} height=${HEIGHT} spp=${SPP} threads=${THREADS} pathtracer_frame=${pt_frame}" \
  "mirage_frame=${mi_frame} frame_ratio=${frame_ratio} pathtracer_frame_cpu=${pt_cpu} mirage_frame_cpu=${mi_cpu}" \
  "frame_cpu_ratio=${cpu_ratio} pathtracer_process=${pt_proc} mirage_process=${mi_proc}" \
  "process_ratio=${proc_ratio}"
if [[ -n ${MIRAGE_BENCH_KEEP_IMAGES:-} ]]; then
  cp -f "$WORK/pathtracer.ppm" "$WORK/mirage.png" "$MIRAGE_BENCH_KEEP_IMAGES"/
  echo "images in ${MIRAGE_BENCH_KEEP_IMAGES}"
fi
if [[ ${MIRAGE_BENCH_STRICT:-0} == 1 ]] && awk -v r="$frame_ratio" 'BEGIN { exit !(r > 1) }'; then
  echo "run_embree_comparison: mirage is slower than pathtracer (target: ratio <= 1)" >&2
  exit 1
fi
