#!/usr/bin/env bash
# Installs the Debian packages rvmedial builds against, only those that are missing.
# Debian packages only; nothing is downloaded at build time. Safe to run repeatedly.
set -euo pipefail

packages=(
  cmake g++ make pkg-config
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev   # CGAL 5.5 and its number types
  libeigen3-dev                                      # Eigen 3.4
  libinsighttoolkit5-dev                             # ITK 5.2: image I/O, connected components
  libvtk9-dev                                        # VTK 9.1: flying edges, mesh I/O, XML writers
  libtbb-dev                                         # oneTBB
  libcli11-dev nlohmann-json3-dev                    # argument parsing, JSON
  libgtest-dev libgmock-dev libbenchmark-dev         # tests and benchmarks
  zlib1g-dev
)
# `install-deps.sh sanitizers` (make test-asan, make fuzz): AFL++, whose afl-g++ wraps gcc
# (Debian's ITK 5.2 headers accept gcc only, so neither clang nor libFuzzer; and Debian 12's
# afl-g++-fast plugin refuses its own gcc: "GCC and plugin have incompatible versions").
if [[ "${1:-}" == "sanitizers" ]]; then
  packages+=(afl++)
fi

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$p")
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-deps: all ${#packages[@]} Debian packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo=()
if [[ $(id -u) -ne 0 ]]; then
  if command -v sudo >/dev/null 2>&1; then
    sudo=(sudo)
  else
    echo "install-deps: need root (or sudo) to install: ${missing[*]}" >&2
    exit 1
  fi
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -qq
"${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" </dev/null
