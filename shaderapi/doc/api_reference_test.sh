#!/usr/bin/env bash
# The API reference (ctest: docs.api_reference, labels docs and sdk): builds the `docs` target
# and checks that Doxygen printed no warning and that the reference documents the ABI's central
# names: mi_eval (with its comment), miState and its members, mi_query, and the C++ light
# iterator (mi::shader::LightIterator).
set -euo pipefail

cmake=cmake build_dir= out=
while (($#)); do
  case $1 in
    --cmake) cmake=$2 ;;
    --build-dir) build_dir=$2 ;;
    --output-dir) out=$2 ;;
    *) echo "docs test: unknown argument $1" >&2; exit 2 ;;
  esac
  shift 2
done
[[ -n $build_dir && -n $out ]] || { echo "docs test: --build-dir and --output-dir are required" >&2; exit 2; }
fail() { echo "docs test: FAIL: $*" >&2; exit 1; }

log=$(mktemp)
trap 'rm -f "$log"' EXIT
"$cmake" --build "$build_dir" --target docs >"$log" 2>&1 || { cat "$log"; fail "the docs target failed"; }

warnings=$out/doxygen-warnings.log
[[ -f $warnings ]] || fail "no warning log $warnings"
[[ ! -s $warnings ]] || { cat "$warnings"; fail "Doxygen printed warnings"; }

html=$out/html xml=$out/xml
for f in "$html/index.html" "$html/shader_8h.html" "$html/structmiState.html" \
         "$html/classmi_1_1shader_1_1LightIterator.html" "$xml/index.xml" "$xml/shader_8h.xml" \
         "$xml/structmiState.xml"; do
  [[ -s $f ]] || fail "missing from the reference: $f"
done
# Names the reference must carry, each with its own documentation.
grep -q '<name>mi_eval</name>' "$xml/shader_8h.xml" || fail "mi_eval is not in the XML"
grep -q 'Address of the current value of the parameter' "$xml/shader_8h.xml" \
  || fail "mi_eval's comment did not reach the XML (is the input filter applied?)"
grep -q '<name>mi_query</name>' "$xml/shader_8h.xml" || fail "mi_query is not in the XML"
grep -q '<name>raster_x</name>' "$xml/structmiState.xml" || fail "miState's members are not in the XML"
grep -q 'raster (pixel) x position of the sample' "$xml/structmiState.xml" \
  || fail "miState's member comments did not reach the XML"
grep -q 'mi_eval' "$html/shader_8h.html" || fail "mi_eval is not on shader.h's HTML page"
grep -q 'miState' "$html/structmiState.html" || fail "the miState page does not name miState"
echo "docs test: passed ($(grep -c '<memberdef' "$xml/shader_8h.xml") members documented in shader.h)"
