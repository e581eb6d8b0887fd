#!/usr/bin/env bash
# Installs the Debian 12 packages the project needs (only those missing), then
# configures and builds a Release tree in build/. Run as root or with sudo rights.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/install-packages.sh \
  cmake g++ make \
  libvulkan-dev libvulkan-volk-dev mesa-vulkan-drivers vulkan-validationlayers \
  glslang-tools spirv-tools \
  libeigen3-dev libcli11-dev googletest libgtest-dev libbenchmark-dev \
  libstb-dev nlohmann-json3-dev libtinyobjloader-dev \
  libopenmpi-dev openmpi-bin \
  python3

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DPTN_WERROR=ON
cmake --build build -j"$(nproc)"
