#!/usr/bin/env bash
# Installs everything mirage's build and tests need, from Debian 12's own apt repositories.
#
# Idempotent and non-interactive. When every package is already installed it touches neither the
# network nor apt (a re-run takes a fraction of a second); otherwise it runs `apt-get update` once
# and installs only the missing packages. Uses sudo only when not run as root.
set -euo pipefail

PACKAGES=(
  # toolchain
  cmake ninja-build make g++ clang libclang-rt-14-dev pkg-config git
  # rendering libraries
  libembree-dev libopenimageio-dev openimageio-tools libopencolorio-dev libosd-dev libtbb-dev
  # command line, tests and benchmarks
  libcli11-dev libgtest-dev libgmock-dev libbenchmark-dev
  # the API reference (cmake --build build --target docs)
  doxygen
)

# One dpkg-query call for all of them: "name status" per installed or known package ("ii" =
# wanted install, currently installed). Absent, half-installed or removed ones count as missing.
declare -A status=()
while read -r name abbrev; do
  # A package known for several architectures is listed once per architecture; any "ii" wins.
  [[ ${status[$name]:-} == ii* ]] || status[$name]=$abbrev
done < <(dpkg-query -W -f='${Package} ${db:Status-Abbrev}\n' "${PACKAGES[@]}" 2>/dev/null || true)
missing=()
for pkg in "${PACKAGES[@]}"; do
  if [[ ${status[$pkg]:-} != ii* ]]; then
    missing+=("$pkg")
  fi
done

if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#PACKAGES[@]} packages are installed"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
as_root=()
if [[ $(id -u) -ne 0 ]]; then
  if ! command -v sudo >/dev/null 2>&1; then
    echo "install-deps: not root and sudo is not available; install as root: apt-get install ${missing[*]}" >&2
    exit 1
  fi
  as_root=(sudo)
fi
apt_env=(env DEBIAN_FRONTEND=noninteractive)
apt_opts=(-y -q -o DPkg::Lock::Timeout=600 -o Dpkg::Options::=--force-confdef -o Dpkg::Options::=--force-confold)

"${as_root[@]}" "${apt_env[@]}" apt-get update -q
"${as_root[@]}" "${apt_env[@]}" apt-get install "${apt_opts[@]}" "${missing[@]}"
echo "install-deps: done"
