#!/usr/bin/env bash
# Installs every Debian package hotrack needs to build, test and benchmark.
# Idempotent and non-interactive: packages already present are skipped, so a
# second run does no network work at all.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev
  libopencv-dev  # the meta package: only it ships OpenCVConfig.cmake
  libgtest-dev libgmock-dev googletest
  libbenchmark-dev
  libbenchmark-tools  # compare.py: scripts/bench.sh --compare
  libcli11-dev
  libhwy-dev
  zlib1g-dev  # crc32 of the forest files and PNG headers
  abigail-tools  # abidw/abidiff: the ABI check (scripts/abi-check.sh, ctest packaging/abi_check)
  xz-utils  # the ABI baseline in abi/ is xz-compressed
  clang libclang-rt-14-dev  # libFuzzer, AddressSanitizer and UBSan runtimes: scripts/check.sh asan
  libtsan2  # gcc's ThreadSanitizer runtime: scripts/check.sh tsan
  nlohmann-json3-dev  # summary.json and eval --json; tinygltf's JSON parser
  libtinygltf-dev  # tiny_gltf.h: the skinned glTF hand mesh (src/sim/mesh_hand.cc)
  libopenni2-dev  # the OpenNI2 capture example (examples/openni2), optional for the library
  pybind11-dev python3-dev python3-numpy  # the Python bindings (python/, docs/python.md)
  python3-venv  # pip install . into a fresh environment (ctest python/pip_install)
  python3-pytest  # their tests (ctest python/pytest)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages already installed"
  exit 0
fi

echo "setup: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
