#!/usr/bin/env bash
# fetch-mesa25.sh DIR: lavapipe of Mesa 25 from bookworm-backports (built against Debian
# 12's LLVM 15), downloaded and extracted into DIR, not installed, with its ICD file
# DIR/lvp.json; prints the version. 25.0.7, which the benchmark rounds measured, where the
# archive still has it, else the version bookworm-backports has now if it still needs
# LLVM 15. Run a program on it with
#   VK_ICD_FILENAMES=DIR/lvp.json LD_LIBRARY_PATH=DIR/usr/lib/x86_64-linux-gnu PROGRAM
set -euo pipefail
dir=${1:?usage: scripts/fetch-mesa25.sh DIR}
mkdir -p "$dir"
"$(dirname "$0")/install-packages.sh" curl
debian=http://deb.debian.org/debian
version=
fetch() {  # fetch POOL_PATH...: downloads and extracts each, or fails
  for deb in "$@"; do
    curl -sf -o "$dir/p.deb" "$debian/$deb" && dpkg-deb -x "$dir/p.deb" "$dir" || return 1
    case $deb in */mesa-vulkan-drivers_*) version=$(dpkg-deb -f "$dir/p.deb" Version) ;; esac
  done
}
if ! fetch pool/main/m/mesa/mesa-vulkan-drivers_25.0.7-2~bpo12+1_amd64.deb \
  pool/main/libd/libdrm/libdrm2_2.4.123-1~bpo12+1_amd64.deb pool/main/libd/libdrm/libdrm-amdgpu1_2.4.123-1~bpo12+1_amd64.deb; then
  # The pool keeps only the versions the suites list: take bookworm-backports' own.
  curl -sf -o "$dir/Packages.xz" "$debian/dists/bookworm-backports/main/binary-amd64/Packages.xz"
  mapfile -t debs < <(python3 - "$dir/Packages.xz" <<'PY'
import lzma, sys
stanzas = [dict(l.split(': ', 1) for l in s.split('\n') if ': ' in l and not l.startswith(' '))
           for s in lzma.open(sys.argv[1]).read().decode().split('\n\n')]
want = {s['Package']: s for s in stanzas if s.get('Package') in ('mesa-vulkan-drivers', 'libdrm2', 'libdrm-amdgpu1')}
mesa = want.get('mesa-vulkan-drivers')
if mesa and mesa['Version'].startswith('25.') and 'libllvm15' in mesa.get('Depends', ''):
    for p in ('mesa-vulkan-drivers', 'libdrm2', 'libdrm-amdgpu1'):
        if p in want: print(want[p]['Filename'])
PY
  )
  [ ${#debs[@]} -gt 0 ] && fetch "${debs[@]}"
fi
rm -f "$dir/p.deb" "$dir/Packages.xz"
echo "{\"ICD\": {\"api_version\": \"1.4.305\", \"library_path\": \"$dir/usr/lib/x86_64-linux-gnu/libvulkan_lvp.so\"}, \
\"file_format_version\": \"1.0.0\"}" >"$dir/lvp.json"
echo "lavapipe of mesa-vulkan-drivers $version in $dir"
