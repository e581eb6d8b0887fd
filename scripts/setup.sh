#!/usr/bin/env bash
# Installs the Debian 12 packages the project needs (only those missing), then
# configures and builds a Release tree in build/. Run as root or with sudo rights.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  cmake g++ make
  libvulkan-dev libvulkan-volk-dev mesa-vulkan-drivers vulkan-validationlayers
  glslang-tools spirv-tools
  libeigen3-dev libcli11-dev googletest libgtest-dev libbenchmark-dev
  libstb-dev nlohmann-json3-dev libtinyobjloader-dev
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  sudo=()
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "error: need root or sudo to install ${missing[*]}" >&2; exit 1; }
    sudo=(sudo)
  fi
  "${sudo[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DPTN_WERROR=ON
cmake --build build -j"$(nproc)"
