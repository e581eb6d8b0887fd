#!/usr/bin/env bash
# fetch-mesa25.sh DIR: lavapipe of Mesa 25.0.7 from bookworm-backports (built against
# Debian 12's LLVM 15), downloaded and extracted into DIR, not installed, with its ICD file
# DIR/lvp.json. Run a program on it with
#   VK_ICD_FILENAMES=DIR/lvp.json LD_LIBRARY_PATH=DIR/usr/lib/x86_64-linux-gnu PROGRAM
set -euo pipefail
dir=$1
"$(dirname "$0")/install-packages.sh" curl
pool=http://deb.debian.org/debian/pool/main
for deb in m/mesa/mesa-vulkan-drivers_25.0.7-2~bpo12+1_amd64.deb libd/libdrm/libdrm2_2.4.123-1~bpo12+1_amd64.deb \
  libd/libdrm/libdrm-amdgpu1_2.4.123-1~bpo12+1_amd64.deb; do
  curl -sf -o "$dir/p.deb" "$pool/$deb" && dpkg-deb -x "$dir/p.deb" "$dir"
done
rm -f "$dir/p.deb"
echo "{\"ICD\": {\"api_version\": \"1.4.305\", \"library_path\": \"$dir/usr/lib/x86_64-linux-gnu/libvulkan_lvp.so\"}, \
\"file_format_version\": \"1.0.0\"}" >"$dir/lvp.json"
