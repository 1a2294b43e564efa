# sdk_examples.sh - steps 6 and 7 of sdk_install_test.sh, which sources it (with its variables:
# prefix, work, cmake, generator, cc, cxx, make, pkg_config, oiiotool; and its fail and step):
# every example of sdk/examples besides constant_material, built from the moved installation's
# copy of the sources with CMake and with Make, rendered, and its picture checked against the
# numbers its scene.mi derives by hand.
#
# Picture coordinates here are oiiotool's: x from the left, y from the TOP row (mirage's raster
# rows count from the bottom: raster row j is picture row 63 - j). Every scene is 64 x 64, seen
# by a camera at (0, 0, 5) looking down -z with aperture 2 at focal 2: the centre of pixel column
# i looks at x = (i + 0.5 - 32) / 32 * 2.5 on the plane z = 0. Scenes whose colour varies across
# a pixel take 16 stratified samples per pixel (samples 2 2): a pixel is then the mean over its
# area, which is the value at its centre to well within 1e-3 for these smooth pictures (the
# second-order term: -0.0004 under the point light, the steepest).

# folder -> library, and the library's exported functions (sorted).
declare -A example_lib=(
  [lambert_lights]=lambert_lights [checker_texture]=checker_texture [point_light]=point_light
  [tinted_shadow]=tinted_shadow [mirror_lens]=mirror_lens [sky_environment]=sky_environment
  [fog_volume]=fog_volume [vignette_output]=vignette_output [wave_displace]=wave_displace
  [striped_phenomenon]=stripe_texture [banded_userdata]=banded_ramp [cpp_light_iterator]=toon_material)
examples=(lambert_lights checker_texture point_light tinted_shadow mirror_lens sky_environment
          fog_volume vignette_output wave_displace striped_phenomenon banded_userdata cpp_light_iterator)
examples_src=$prefix/share/mirage/examples/sdk

# The example folders must be exactly the listed ones (a new example must get its checks here).
mapfile -t found < <(cd "$examples_src" && find . -mindepth 1 -maxdepth 1 -type d ! -name constant_material -printf '%f\n' | sort)
listed=$(printf '%s\n' "${examples[@]}" | sort | tr '\n' ' ')
[[ "${found[*]} " == "$listed" ]] || fail "the installed examples (${found[*]}) are not the checked ones ($listed)"

exports_of() {  # library -> its exported functions, sorted, one line
  nm -D --defined-only "$1" | awk '$2 ~ /^[TtWw]$/ {print $3}' | sort | tr '\n' ' '
}
check_example_exports() {  # example library
  command -v nm >/dev/null 2>&1 || return 0
  local lib=${example_lib[$1]} want got
  if [[ $1 == banded_userdata ]]; then
    want="$lib $lib""_exit $lib""_init $lib""_version "
  else
    want="$lib $lib""_version "
  fi
  got=$(exports_of "$2")
  [[ $got == "$want" ]] || fail "$2 exports '$got', expected the entry points '$want' only"
}

# dump_pixels IMAGE...: every pixel of each image into IMAGE.pixels ("Pixel (x, y): r g b a"
# lines), with one oiiotool run for all of them (starting it costs more than reading 64 x 64).
dump_pixels() {
  "$oiiotool" --dumpdata "$@" >"$work/pixels.txt" 2>&1 || { cat "$work/pixels.txt"; fail "oiiotool cannot read the pictures"; }
  awk '$1 != "Pixel" { file = $1 ".pixels"; printf "" > file; next } { print > file }' "$work/pixels.txt"
}
# expect IMAGE WxH+X+Y R G B A [TOL]: every pixel of the region is (R, G, B, A) within TOL
# (default 1e-3), read from IMAGE.pixels.
expect() {
  local image=$1 region=$2 r=$3 g=$4 b=$5 a=$6 tol=${7:-1e-3} dump=$1.pixels
  [[ -f $dump ]] || fail "no pixels of $image (was it rendered?)"
  awk -v want="$r $g $b $a" -v tol="$tol" -v region="$region" -v where="$image $region" '
    BEGIN {
      split(want, w, " ")
      split(region, p, /[x+]/); x0 = p[3]; y0 = p[4]; x1 = x0 + p[1]; y1 = y0 + p[2]
    }
    $1 == "Pixel" {
      x = $2; y = $3; gsub(/[(,]/, "", x); gsub(/[):]/, "", y); x += 0; y += 0
      if (x < x0 || x >= x1 || y < y0 || y >= y1) next
      n++
      for (c = 1; c <= 4; ++c) {
        v = $(c + 3) + 0
        if ((v < w[c] - tol || v > w[c] + tol) && bad < 4) {
          printf "sdk test: %s: pixel (%d, %d) channel %s is %s, expected %s (tolerance %s)\n", where, x, y, substr("RGBA", c, 1), v, w[c], tol > "/dev/stderr"
          bad++
        }
      }
    }
    END {
      if (n != p[1] * p[2]) { printf "sdk test: %s: %d pixels read, expected %d\n", where, n, p[1] * p[2] > "/dev/stderr"; bad = 1 }
      exit bad > 0
    }' "$dump" || fail "$image: region $region is not ($r, $g, $b, $a)"
}
# expect_pixel IMAGE X Y AWK-EXPR: the pixel is, within 1e-3, the colour the awk expression
# prints ("r g b a" from the pixel centre's plane coordinates px, py, its raster position rx, ry,
# and its column and raster row i, j).
expect_pixel() {
  local image=$1 x=$2 y=$3 want
  want=$(awk -v i="$x" -v j=$((63 - y)) "BEGIN { rx = i + 0.5; ry = j + 0.5; px = (rx - 32) / 32 * 2.5; py = (ry - 32) / 32 * 2.5; $4 }")
  # shellcheck disable=SC2086
  expect "$image" "1x1+$x+$y" $want 1e-3
}

check_example() {  # example output-folder
  local o=$2
  case $1 in
    lambert_lights) expect "$o/lambert_lights.exr" 64x64+0+0 0.35 0.05 0.65 1 ;;
    checker_texture)
      expect "$o/checker_texture.exr" 32x32+32+0 0.8 0.4 0.1 1
      expect "$o/checker_texture.exr" 32x32+0+32 0.8 0.4 0.1 1
      expect "$o/checker_texture.exr" 32x32+0+0 0.1 0.2 0.6 1
      expect "$o/checker_texture.exr" 32x32+32+32 0.1 0.2 0.6 1 ;;
    point_light)
      local f='v = 8 / (px * px + py * py + 4) ^ 1.5; print v, v, v, 1'
      expect_pixel "$o/point_light.exr" 32 31 "$f"
      expect_pixel "$o/point_light.exr" 57 31 "$f"
      expect_pixel "$o/point_light.exr" 0 0 "$f"
      expect_pixel "$o/point_light.exr" 45 50 "$f" ;;
    tinted_shadow)
      expect "$o/tinted_shadow.exr" 11x10+39+27 0.1 0.3 0.5 1
      expect "$o/tinted_shadow.exr" 11x10+14+27 0 0 0 1
      expect "$o/tinted_shadow.exr" 64x20+0+0 0.5 0.5 0.5 1
      expect "$o/tinted_shadow.exr" 64x20+0+44 0.5 0.5 0.5 1 ;;
    mirror_lens)
      expect "$o/mirror_lens.exr" 32x64+0+0 0.2 0.2 0.8 1
      expect "$o/mirror_lens.exr" 32x64+32+0 0.8 0.2 0.2 1 ;;
    sky_environment)
      local f='n = sqrt(((rx - 32) / 32) ^ 2 + ((ry - 32) / 32) ^ 2 + 4); t = ((ry - 32) / 32 / n + 1) / 2; print 1 - t, 0.5, t, 1'
      expect_pixel "$o/sky_environment.exr" 32 0 "$f"
      expect "$o/sky_environment.exr" 1x1+32+0 0.279207 0.5 0.720793 1
      expect_pixel "$o/sky_environment.exr" 0 63 "$f"
      expect_pixel "$o/sky_environment.exr" 50 20 "$f"
      expect_pixel "$o/sky_environment.exr" 10 40 "$f" ;;
    fog_volume)
      local f='a = exp(-0.2 * sqrt(px * px + py * py + 25)); print 0.8 * a + 0.2 * (1 - a), 0.8 * a + 0.3 * (1 - a), 0.8 * a + 0.5 * (1 - a), 1'
      expect_pixel "$o/fog_volume.exr" 31 32 "$f"
      expect "$o/fog_volume.exr" 1x1+31+32 0.420714 0.483928 0.610357 1
      expect_pixel "$o/fog_volume.exr" 0 0 "$f"
      expect_pixel "$o/fog_volume.exr" 20 50 "$f"
      expect "$o/fog_volume.exr" 32x64+32+0 0.2 0.3 0.5 1 ;;
    vignette_output)
      local f='v = 0.8 * (1 - 0.5 * ((rx - 32) ^ 2 + (ry - 32) ^ 2) / 2048); print v, v, v, 1'
      expect "$o/vignette_before.exr" 64x64+0+0 0.8 0.8 0.8 1
      expect "$o/vignette_output.exr" 2x2+31+31 0.799902 0.799902 0.799902 1 1e-5
      expect "$o/vignette_output.exr" 1x1+0+0 0.412402 0.412402 0.412402 1 1e-5
      expect "$o/vignette_output.exr" 1x1+63+63 0.412402 0.412402 0.412402 1 1e-5
      expect_pixel "$o/vignette_output.exr" 10 20 "$f"
      expect_pixel "$o/vignette_output.exr" 60 33 "$f" ;;
    wave_displace)
      # The displaced waves' shading (scene.mi derives it; tessellation costs < 0.005).
      expect "$o/wave_displace.exr" 2x40+7+12 0.6894 0.6894 0.6894 1 0.005
      expect "$o/wave_displace.exr" 2x40+15+12 0.3776 0.3776 0.3776 1 0.005 ;;
    striped_phenomenon)
      expect "$o/striped_phenomenon.exr" 16x64+0+0 0.77 0.53 0.21 1
      expect "$o/striped_phenomenon.exr" 16x64+16+0 0.21 0.29 0.61 1
      expect "$o/striped_phenomenon.exr" 16x64+32+0 0.77 0.53 0.21 1
      expect "$o/striped_phenomenon.exr" 16x64+48+0 0.21 0.29 0.61 1 ;;
    banded_userdata)
      expect "$o/banded_ramp.exr" 32x32+0+0 0 0 0 1
      expect "$o/banded_ramp.exr" 32x32+32+0 1 1 1 1
      expect "$o/banded_ramp.exr" 16x32+0+32 0 0 0 1
      expect "$o/banded_ramp.exr" 16x32+16+32 0.333333 0 0 1
      expect "$o/banded_ramp.exr" 16x32+32+32 0.666667 0 0 1
      expect "$o/banded_ramp.exr" 16x32+48+32 1 0 0 1 ;;
    cpp_light_iterator) expect "$o/toon_material.exr" 64x64+0+0 0.25 0.05 0.85 1 ;;
    *) fail "no checks for example $1" ;;
  esac
}

step "CMake: every example in one project (add_subdirectory of each installed example folder)"
super=$work/examples-cmake-src
mkdir -p "$super"
{
  echo 'cmake_minimum_required(VERSION 3.20)'
  echo 'project(mirage_sdk_examples LANGUAGES C CXX)'
  for ex in "${examples[@]}"; do echo "add_subdirectory(\"$examples_src/$ex\" \"$ex\")"; done
} >"$super/CMakeLists.txt"
configure=(-S "$super" -B "$work/examples-cmake" -DCMAKE_PREFIX_PATH="$prefix"
           -DCMAKE_C_COMPILER="$cc" -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=Release)
[[ -n $generator ]] && configure+=(-G "$generator")
"$cmake" "${configure[@]}" >"$work/examples-configure.log" 2>&1 \
  || { cat "$work/examples-configure.log"; fail "configuring the examples failed"; }
"$cmake" --build "$work/examples-cmake" --parallel 2 >"$work/examples-build.log" 2>&1 \
  || { cat "$work/examples-build.log"; fail "building the examples failed"; }
cmake_libs=$work/examples-cmake/lib/mirage/shaders cmake_mis=$work/examples-cmake/share/mirage/include

step "Make + pkg-config: every example with its own Makefile"
cp -r "$examples_src" "$work/examples-make"
printf '%s\n' "${examples[@]}" |
  PKG_CONFIG_PATH=$prefix/lib/pkgconfig xargs -P 2 -I '{}' \
    "$make" -C "$work/examples-make/{}" CC="$cc" CXX="$cxx" PKG_CONFIG="$pkg_config" \
    >"$work/examples-make.log" 2>&1 || { cat "$work/examples-make.log"; fail "make failed for an example"; }

step "render every example with both builds (two at a time)"
# The scenes name their outputs relative to the current folder: each render runs in its own.
render_example() {  # example kind libdir midir out
  (cd "$5" && "$prefix/bin/mirage" -L "$3" -I "$4" "$work/scenes/$1/scene.mi" -v 2) >"$5/render.log" 2>&1 \
    || echo "$1 ($2 build)" >>"$work/render-failures"
}
: >"$work/render-failures"
running=0
for ex in "${examples[@]}"; do
  lib=${example_lib[$ex]}
  # The scene in a folder of its own (the scene's folder is searched first for `link`).
  mkdir -p "$work/scenes/$ex"
  cp "$examples_src/$ex/scene.mi" "$work/scenes/$ex/scene.mi"
  for kind in cmake make; do
    if [[ $kind == cmake ]]; then libdir=$cmake_libs midir=$cmake_mis; else libdir=$work/examples-make/$ex midir=$libdir; fi
    [[ -f $libdir/$lib.so ]] || fail "the $kind build made no $lib.so"
    check_example_exports "$ex" "$libdir/$lib.so"
    out=$work/out/$kind/$ex
    mkdir -p "$out"
    render_example "$ex" "$kind" "$libdir" "$midir" "$out" &
    if ((++running >= 2)); then wait -n || true; ((running--)); fi
  done
done
wait
if [[ -s $work/render-failures ]]; then
  while read -r what; do
    ex=${what%% *}; kind=${what##*(}; kind=${kind%% *}
    echo "--- $what:"; cat "$work/out/$kind/$ex/render.log"
  done <"$work/render-failures"
  fail "rendering failed: $(tr '\n' ' ' <"$work/render-failures")"
fi

step "check every picture"
mapfile -t pictures < <(find "$work/out" -name '*.exr' | sort)
((${#pictures[@]} == 2 * (${#examples[@]} + 1))) \
  || fail "expected $((2 * (${#examples[@]} + 1))) pictures (vignette_output writes two), found ${#pictures[@]}"
dump_pixels "${pictures[@]}"
for ex in "${examples[@]}"; do
  for kind in cmake make; do check_example "$ex" "$work/out/$kind/$ex"; done
  echo "    $ex: both builds render the expected picture"
done
