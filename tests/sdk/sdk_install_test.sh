#!/usr/bin/env bash
# The shader SDK, end to end (ctest: sdk.install_build_render, label sdk):
#
#   1. `cmake --install` this build into a scratch prefix, then move the prefix elsewhere (a
#      relocated installation must work: nothing may remember where it was built or installed);
#   2. the moved mirage finds its own base.so and base.mi with no flags;
#   3. sdk/examples/constant_material built with its Makefile and pkg-config, rendered with the
#      moved mirage and -L/-I pointing at the fresh library;
#   4. the same example built with its CMakeLists.txt (find_package(mirage) +
#      mirage_add_shader_library), installed into the moved prefix, rendered with no flags;
#   5. both pictures must be the scene's constant colour (0.25, 0.5, 0.75, 1) in every pixel
#      (oiiotool --stats: the minimum and the maximum of every channel); the moved mirage reads
#      its own OpenColorIO config; the moved tools work: mirage-shaderinfo lists base.so,
#      mirage-shadertest renders mib_illum_lambert, and the C test-kit program
#      (testkit/tests/testkit_c_test.c) builds with pkg-config and passes;
#   6. every other example of sdk/examples, from the moved prefix's share/mirage/examples/sdk:
#      all of them built in one CMake project (each folder's CMakeLists.txt, added with
#      add_subdirectory, so find_package(mirage) runs in each), and each with its own Makefile
#      and pkg-config (two at a time); only the DLLEXPORT entry points exported;
#   7. each example's scene rendered with the moved mirage against each build (-L/-I), and its
#      picture checked against the values derived by hand in the scene's head comment
#      (oiiotool --printstats over pixel regions: every pixel within a tolerance).
set -euo pipefail
script_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)

build_dir= config= source_dir= work= keep= cmake=cmake generator= cc=cc cxx=c++ oiiotool=oiiotool pkg_config=pkg-config make=make
while (($#)); do
  case $1 in
    --build-dir) build_dir=$2 ;;
    --config) config=$2 ;;
    --source-dir) source_dir=$2 ;;
    --work-dir) work=$2 ;;
    --cmake) cmake=$2 ;;
    --generator) generator=$2 ;;
    --cc) cc=$2 ;;
    --cxx) cxx=$2 ;;
    --oiiotool) oiiotool=$2 ;;
    --pkg-config) pkg_config=$2 ;;
    --make) make=$2 ;;
    --keep) keep=1; shift; continue ;;  # keep the scratch folder even when the test passes
    *) echo "sdk test: unknown argument $1" >&2; exit 2 ;;
  esac
  shift 2
done
[[ -n $build_dir && -n $source_dir ]] || { echo "sdk test: --build-dir and --source-dir are required" >&2; exit 2; }
for tool in "$cmake" "$cc" "$cxx" "$oiiotool" "$pkg_config" "$make"; do
  if [[ -z $tool ]] || ! command -v "$tool" >/dev/null 2>&1; then
    echo "sdk test: a required tool is missing ('$tool'; scripts/install-deps.sh installs them)" >&2
    exit 1
  fi
done

fail() { echo "sdk test: FAIL: $*" >&2; exit 1; }
step() { echo "==> $*"; }

# Nothing from the caller's environment may point mirage or the builds elsewhere.
unset MI_LIBRARY_PATH MI_RAY_INCPATH PKG_CONFIG_PATH CMAKE_PREFIX_PATH mirage_DIR
unset CFLAGS CPPFLAGS LDFLAGS

# A scratch folder outside the build tree (--work-dir overrides); kept when the test fails.
if [[ -z $work ]]; then
  work=$(mktemp -d "${TMPDIR:-/tmp}/mirage-sdk-test.XXXXXX")
else
  rm -rf "$work"
  mkdir -p "$work"
fi
trap 'rc=$?; if ((rc != 0)); then echo "sdk test: the scratch folder is kept: $work" >&2; fi' EXIT
stage=$work/stage
prefix=$work/moved/mirage-prefix

step "install the build into $stage"
install_args=(--install "$build_dir" --prefix "$stage")
[[ -n $config ]] && install_args+=(--config "$config")
"$cmake" "${install_args[@]}" >"$work/install.log" || { cat "$work/install.log"; fail "cmake --install failed"; }

step "relocate it to $prefix"
mkdir -p "$(dirname "$prefix")"
mv "$stage" "$prefix"
[[ ! -e $stage ]] || fail "the staging prefix is still there"

step "check the layout"
for f in bin/mirage lib/mirage/shaders/base.so share/mirage/include/base.mi share/mirage/ocio/config.ocio \
         include/mirage/shader.h include/mirage/mirage_abi.h include/mirage/mi_shader_if.h \
         lib/cmake/mirage/mirageConfig.cmake lib/cmake/mirage/mirageConfigVersion.cmake \
         lib/cmake/mirage/mirageTargets.cmake lib/cmake/mirage/mirageShaderLibrary.cmake \
         lib/pkgconfig/mirage-shader.pc share/mirage/examples/cornell_mi3.mi \
         share/mirage/examples/sdk/constant_material/constant_material.c \
         share/mirage/examples/sdk/README.md \
         share/doc/mirage/README.md share/doc/mirage/shader-sdk.md share/doc/mirage/shader-authors-guide.md; do
  [[ -e $prefix/$f ]] || fail "missing from the installation: $f"
done
[[ -x $prefix/bin/mirage ]] || fail "bin/mirage is not executable"
# The package files must not remember the build, the source or the staging folder.
for d in "$build_dir" "$source_dir" "$stage"; do
  if hits=$(grep -rlF -- "$d" "$prefix/lib/cmake" "$prefix/lib/pkgconfig"); then
    fail "package files name the absolute path $d: $hits"
  fi
done

# Runs from a scratch folder, so that nothing is found in the current folder by accident.
mkdir -p "$work/run"
cd "$work/run"

step "the moved mirage finds base.so and base.mi with no flags"
"$prefix/bin/mirage" --version >/dev/null || fail "the moved mirage does not run"
"$prefix/bin/mirage" --check-shaders "$prefix/share/mirage/examples/cornell_mi3.mi" \
  || fail "the moved mirage does not find its own shader library or declarations"

# The example scene in a folder of its own: the scene's folder is searched first for `link`, so
# it must hold no library.
mkdir -p "$work/scene"
cp "$source_dir/sdk/examples/constant_material/scene.mi" "$work/scene/scene.mi"

check_colour() {  # image
  local stats
  stats=$("$oiiotool" --stats "$1") || fail "oiiotool cannot read $1"
  awk -v file="$1" '
    function check(kind, i, want) {
      if (kind !~ /^(Min|Max)$/) return
      if ($(i) + 0 < want - 1e-3 || $(i) + 0 > want + 1e-3) {
        printf "sdk test: %s: %s %s is %s, expected %s\n", file, substr("RGBA", i - 2, 1), kind, $(i), want > "/dev/stderr"
        bad = 1
      }
    }
    $1 == "Stats" && ($2 == "Min:" || $2 == "Max:") {
      kind = substr($2, 1, 3); seen[kind] = 1
      if (NF < 6) { print "sdk test: " file ": expected 4 channels: " $0 > "/dev/stderr"; bad = 1; next }
      check(kind, 3, 0.25); check(kind, 4, 0.5); check(kind, 5, 0.75); check(kind, 6, 1)
    }
    END {
      if (!seen["Min"] || !seen["Max"]) { print "sdk test: no Min/Max statistics for " file > "/dev/stderr"; bad = 1 }
      exit bad
    }' <<<"$stats" || fail "$1 is not the constant colour (0.25, 0.5, 0.75, 1):"$'\n'"$stats"
  echo "    $1: every pixel is (0.25, 0.5, 0.75, 1)"
}

check_exports() {  # library
  # Hidden visibility with DLLEXPORT: the two entry points are the library's only exported code.
  command -v nm >/dev/null 2>&1 || return 0
  local exports
  exports=$(nm -D --defined-only "$1" | awk '$2 ~ /^[TtWw]$/ {print $3}' | sort | tr '\n' ' ')
  [[ $exports == "constant_material constant_material_version " ]] \
    || fail "$1 exports '$exports', expected the two entry points only"
}

step "Make + pkg-config build of sdk/examples/constant_material"
cp -r "$source_dir/sdk/examples/constant_material" "$work/make-src"
rm -f "$work/make-src"/*.so
PKG_CONFIG_PATH=$prefix/lib/pkgconfig "$make" -C "$work/make-src" CC="$cc" PKG_CONFIG="$pkg_config" \
  >"$work/make.log" 2>&1 || { cat "$work/make.log"; fail "make failed"; }
[[ -f $work/make-src/constant_material.so ]] || fail "make built no constant_material.so"
check_exports "$work/make-src/constant_material.so"
[[ ! -e $prefix/lib/mirage/shaders/constant_material.so ]] || fail "the prefix already holds constant_material.so"
"$prefix/bin/mirage" -L "$work/make-src" -I "$work/make-src" "$work/scene/scene.mi" -o "$work/make.exr" -v 2 \
  || fail "rendering with the make-built library failed"
check_colour "$work/make.exr"

step "CMake (find_package + mirage_add_shader_library) build of sdk/examples/constant_material"
configure=(-S "$source_dir/sdk/examples/constant_material" -B "$work/cmake-build"
           -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_C_COMPILER="$cc" -DCMAKE_BUILD_TYPE=Release)
[[ -n $generator ]] && configure+=(-G "$generator")
"$cmake" "${configure[@]}" >"$work/cmake-configure.log" 2>&1 \
  || { cat "$work/cmake-configure.log"; fail "configuring the example failed"; }
found=$(sed -n 's/^mirage_DIR:PATH=//p' "$work/cmake-build/CMakeCache.txt")
[[ $found == "$prefix/lib/cmake/mirage" ]] || fail "find_package(mirage) found '$found', not the moved prefix"
"$cmake" --build "$work/cmake-build" >"$work/cmake-build.log" 2>&1 \
  || { cat "$work/cmake-build.log"; fail "building the example failed"; }
[[ -f $work/cmake-build/lib/mirage/shaders/constant_material.so ]] || fail "no build-tree lib/mirage/shaders/constant_material.so"
[[ -f $work/cmake-build/share/mirage/include/constant_material.mi ]] || fail "no build-tree share/mirage/include/constant_material.mi"
check_exports "$work/cmake-build/lib/mirage/shaders/constant_material.so"
"$cmake" --install "$work/cmake-build" --prefix "$prefix" >"$work/cmake-install.log" 2>&1 \
  || { cat "$work/cmake-install.log"; fail "installing the example failed"; }
[[ -f $prefix/lib/mirage/shaders/constant_material.so ]] || fail "the example's library was not installed into lib/mirage/shaders"
[[ -f $prefix/share/mirage/include/constant_material.mi ]] || fail "the example's declarations were not installed into share/mirage/include"
"$prefix/bin/mirage" "$work/scene/scene.mi" -o "$work/cmake.exr" -v 2 \
  || fail "rendering with the installed example library (no flags) failed"
check_colour "$work/cmake.exr"

step "the moved program reads its own OpenColorIO config"
colour_line=$(OCIO= "$prefix/bin/mirage" "$work/scene/scene.mi" -o "$work/colour.exr" -v 4 2>&1 | grep "colour    config") \
  || fail "no colour line in the render summary"
[[ $colour_line == *"$prefix/share/mirage/ocio/config.ocio, mirage's own)"* ]] \
  || fail "the moved mirage does not read its own config: $colour_line"

step "the moved tools: mirage-shaderinfo, mirage-shadertest and the C test kit"
for f in bin/mirage-shaderinfo bin/mirage-shadertest include/mirage/mirage_testkit.h lib/pkgconfig/mirage-testkit.pc \
         share/mirage/testkit/rig.mi share/mirage/testkit/stage.mi; do
  [[ -e $prefix/$f ]] || fail "the installation has no $f"
done
compgen -G "$prefix/lib/libmirage_testkit.so*" >/dev/null || fail "the installation has no lib/libmirage_testkit.so"
# base.mi declares shaders base.so does not implement (the geometry shaders): exit 1, and the
# implemented ones listed as found.
set +e
"$prefix/bin/mirage-shaderinfo" --json "$prefix/lib/mirage/shaders/base.so" >"$work/shaderinfo.json" 2>"$work/shaderinfo.err"
info_rc=$?
set -e
[[ $info_rc == 1 ]] || { cat "$work/shaderinfo.err"; fail "mirage-shaderinfo on the moved base.so exited $info_rc, not 1"; }
grep -q '"mib_illum_lambert"' "$work/shaderinfo.json" || fail "mirage-shaderinfo does not list mib_illum_lambert"
"$prefix/bin/mirage-shadertest" mib_illum_lambert --resolution 32 24 --threads 2 -o "$work/shadertest.exr" \
  >"$work/shadertest.log" 2>&1 || { cat "$work/shadertest.log"; fail "mirage-shadertest failed in the moved prefix"; }
[[ -s $work/shadertest.exr ]] || fail "mirage-shadertest wrote no picture"
# shellcheck disable=SC2046
"$cc" -std=c99 $(PKG_CONFIG_PATH=$prefix/lib/pkgconfig "$pkg_config" --cflags mirage-testkit) \
  "$source_dir/testkit/tests/testkit_c_test.c" -o "$work/testkit_c_test" \
  $(PKG_CONFIG_PATH=$prefix/lib/pkgconfig "$pkg_config" --libs mirage-testkit) -lm >"$work/testkit-build.log" 2>&1 \
  || { cat "$work/testkit-build.log"; fail "building the C test-kit program with pkg-config failed"; }
"$work/testkit_c_test" >"$work/testkit-run.log" 2>&1 || { cat "$work/testkit-run.log"; fail "the C test-kit program failed"; }

# Steps 6 and 7: the other examples (a file of its own: the list and each picture's numbers).
source "$script_dir/sdk_examples.sh"

cd /
if [[ -n $keep ]]; then
  echo "sdk test: the scratch folder is kept: $work"
else
  rm -rf "$work"
fi
echo "sdk test: passed"
