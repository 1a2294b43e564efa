#!/usr/bin/env bash
# mirage's test command (README "Testing"; also what .ci/run executes).
#
#   1. installs the dependencies (scripts/install-deps.sh; fast when nothing is missing),
#   2. configures a fresh RelWithDebInfo build in ./build (MIRAGE_BUILD_DIR overrides) and builds it,
#   3. runs ctest,
#   4. unless MIRAGE_SKIP_FUZZ is set (or clang is missing), builds the libFuzzer target
#      fuzz_reader with ASan+UBSan in ./build-fuzz and fuzzes the .mi reader for about 60 s
#      (MIRAGE_FUZZ_SECONDS overrides) from a copy of the seed corpus; any crash, leak, timeout
#      or out-of-memory fails the run, and the reproducer is kept in build-fuzz/fuzz-artifacts/.
#
# Works from any directory. Exits non-zero on any failure.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$ROOT"

BUILD_DIR=${MIRAGE_BUILD_DIR:-build}
FUZZ_BUILD_DIR=${MIRAGE_FUZZ_BUILD_DIR:-build-fuzz}
FUZZ_SECONDS=${MIRAGE_FUZZ_SECONDS:-60}
JOBS=$(nproc 2>/dev/null || echo 2)

passed=0
failed=0

summary() {
  # A plain closing line that any CI log reader understands.
  echo "summary: ${passed} passed, ${failed} failed"
}

echo "==> dependencies"
bash scripts/install-deps.sh

echo "==> configure ${BUILD_DIR} (fresh)"
cmake --fresh -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo

echo "==> build (${JOBS} jobs)"
cmake --build "$BUILD_DIR" --parallel "$JOBS"

echo "==> ctest"
ctest_log=$(mktemp "${TMPDIR:-/tmp}/mirage-ctest.XXXXXX")
set +e
ctest --test-dir "$BUILD_DIR" --output-on-failure --no-tests=error --parallel "$JOBS" 2>&1 | tee "$ctest_log"
ctest_rc=${PIPESTATUS[0]}
set -e
# "100% tests passed, 0 tests failed out of 42"
if counts=$(grep -Eo '[0-9]+ tests? failed out of [0-9]+' "$ctest_log" | tail -n 1) && [[ -n $counts ]]; then
  ctest_failed=$(awk '{print $1}' <<<"$counts")
  ctest_total=$(awk '{print $NF}' <<<"$counts")
  passed=$((passed + ctest_total - ctest_failed))
  failed=$((failed + ctest_failed))
fi
rm -f "$ctest_log"
if ((ctest_rc != 0)); then
  echo "test.sh: ctest failed (exit ${ctest_rc})" >&2
  ((failed == 0)) && failed=1
fi

if [[ -n ${MIRAGE_SKIP_FUZZ:-} ]]; then
  echo "==> fuzzing skipped (MIRAGE_SKIP_FUZZ is set)"
elif ! command -v clang >/dev/null 2>&1 || ! command -v clang++ >/dev/null 2>&1; then
  echo "==> fuzzing skipped (clang is not installed)"
else
  echo "==> configure ${FUZZ_BUILD_DIR} (clang, libFuzzer + ASan + UBSan)"
  cmake --fresh -S . -B "$FUZZ_BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    -DMIRAGE_FUZZ=ON -DMIRAGE_BUILD_TESTS=OFF -DMIRAGE_BUILD_BENCH=OFF
  echo "==> build fuzz_reader"
  cmake --build "$FUZZ_BUILD_DIR" --target fuzz_reader --parallel "$JOBS"
  fuzzer="$ROOT/$FUZZ_BUILD_DIR/bin/fuzz_reader"
  [[ $FUZZ_BUILD_DIR = /* ]] && fuzzer="$FUZZ_BUILD_DIR/bin/fuzz_reader"

  work=$(mktemp -d "${TMPDIR:-/tmp}/mirage-fuzz.XXXXXX")
  trap 'rm -rf "$work"' EXIT
  mkdir -p "$work/corpus" "$work/artifacts"
  shopt -s nullglob
  seeds=(tests/golden/*.mi tests/malformed/*.mi ../shared/corpus/*/*.mi)
  shopt -u nullglob
  i=0
  for seed in "${seeds[@]}"; do
    # Numbered so that files of the same name from different folders do not collide.
    cp -- "$seed" "$work/corpus/$(printf '%04d' "$i")-$(basename -- "$seed")"
    i=$((i + 1))
  done
  echo "==> fuzz_reader for ${FUZZ_SECONDS} s from ${#seeds[@]} seed files"
  # Run inside the scratch folder: "fuzz.mi" is the include base, so relative $include lines the
  # fuzzer invents resolve there and not in the work tree.
  set +e
  (cd "$work" && UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1} \
    "$fuzzer" -max_total_time="$FUZZ_SECONDS" -timeout=10 -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix="$work/artifacts/" "$work/corpus")
  fuzz_rc=$?
  set -e
  shopt -s nullglob
  artifacts=("$work"/artifacts/*)
  shopt -u nullglob
  if ((fuzz_rc != 0 || ${#artifacts[@]} != 0)); then
    failed=$((failed + 1))
    echo "test.sh: fuzz_reader failed (exit ${fuzz_rc})" >&2
    if ((${#artifacts[@]} != 0)); then
      keep="$FUZZ_BUILD_DIR/fuzz-artifacts"
      mkdir -p "$keep"
      cp -- "${artifacts[@]}" "$keep/"
      for a in "${artifacts[@]}"; do
        echo "test.sh: reproducer kept: $keep/$(basename -- "$a")  (rerun: $fuzzer $keep/$(basename -- "$a"))" >&2
      done
    fi
  else
    passed=$((passed + 1))
    echo "==> fuzz_reader: no crash, leak or timeout in ${FUZZ_SECONDS} s"
  fi
fi

summary
((failed == 0))
