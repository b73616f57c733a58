#!/usr/bin/env bash
# Installs what rvmedial builds against, only what is missing: Debian packages, then the
# report page's npm packages at the versions web/package-lock.json pins (npm ci). Nothing
# else is downloaded, and nothing at build time. Safe to run repeatedly.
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
  chromium                                           # headless: the report's test, figures
  python3-dev pybind11-dev python3-pybind11          # the Python module (src/python/)
  python3-numpy python3-pytest                       # ... its arrays and its tests
  python3-pandas python3-matplotlib                  # load() as DataFrames; examples/*.py
  python3-pip python3-venv python3-setuptools python3-wheel  # pip install . (tested)
  snakemake                                          # cohorts (workflow/Snakefile)
)
# Node.js and npm bundle the report page's script (web/): Debian's packages where the machine
# has no node of its own (a newer Node.js from elsewhere is used as it is).
command -v node >/dev/null 2>&1 || packages+=(nodejs)
command -v npm >/dev/null 2>&1 || packages+=(npm)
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

web_packages() {
  # npm ci when web/node_modules is missing or was installed from another lockfile.
  local web
  web="$(cd "$(dirname "$0")/.." && pwd)/web"
  local stamp="$web/node_modules/.rvmedial-lock"
  if [[ -f "$stamp" ]] && cmp -s "$stamp" "$web/package-lock.json"; then
    echo "install-deps: web packages present"
    return
  fi
  echo "install-deps: npm ci in web/ (the versions package-lock.json pins)"
  (cd "$web" && npm ci --no-audit --no-fund --loglevel=error </dev/null)
  cp "$web/package-lock.json" "$stamp"
}

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-deps: all ${#packages[@]} Debian packages present"
  web_packages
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
web_packages
