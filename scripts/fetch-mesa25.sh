#!/usr/bin/env bash
# fetch-mesa25.sh [--debian13] DIR: lavapipe of Mesa 25 downloaded and extracted into DIR,
# not installed, with its ICD file DIR/lvp.json and DIR/run, which runs a program on it:
#   DIR/run build/trainer/ptn-selfcheck --list-devices
# By default bookworm-backports' build, against Debian 12's LLVM 15, on the host's
# libraries. --debian13: Debian 13's own, against LLVM 19, with Debian 13's C library,
# which DIR/run loads in place of the host's (the driver needs glibc 2.39): PROGRAM must
# then be a binary, and the programs it starts run on the host's libraries. Each takes the
# version its suite lists now and its dependencies from that suite
# (scripts/debian-closure.py); prints the version.
set -euo pipefail
suite=bookworm-backports llvm=15 roots=(mesa-vulkan-drivers)
if [ "${1:-}" = --debian13 ]; then
  suite=trixie llvm=19 roots=(mesa-vulkan-drivers libc6 libstdc++6)
  shift
fi
dir=${1:?usage: scripts/fetch-mesa25.sh [--debian13] DIR}
case $dir in -*) echo "fetch-mesa25: unknown option $dir; usage: scripts/fetch-mesa25.sh [--debian13] DIR" >&2; exit 2 ;; esac
mkdir -p "$dir"
dir=$(cd "$dir" && pwd)
here=$(dirname "$0")
"$here/install-packages.sh" curl python3
debian=http://deb.debian.org/debian
curl -sf -o "$dir/Packages.xz" "$debian/dists/$suite/main/binary-amd64/Packages.xz"
mapfile -t debs < <("$here/debian-closure.py" "$dir/Packages.xz" "${roots[@]}" --llvm "$llvm")
[ ${#debs[@]} -gt 0 ] || { echo "fetch-mesa25: $suite lists no Mesa 25 built against LLVM $llvm" >&2; exit 1; }
for deb in "${debs[@]}"; do
  curl -sf -o "$dir/p.deb" "$debian/$deb"
  dpkg-deb -x "$dir/p.deb" "$dir"
done
version=${debs[0]#*_} version=${version%_*}
rm -f "$dir/p.deb" "$dir/Packages.xz"
lib=$dir/usr/lib/x86_64-linux-gnu
echo "{\"ICD\": {\"api_version\": \"1.4.305\", \"library_path\": \"$lib/libvulkan_lvp.so\"}, \
\"file_format_version\": \"1.0.0\"}" >"$dir/lvp.json"
if [ "$suite" = trixie ]; then
  launch="exec $lib/ld-linux-x86-64.so.2 --library-path $lib:/usr/lib/x86_64-linux-gnu:/lib/x86_64-linux-gnu \"\$@\""
else
  launch="LD_LIBRARY_PATH=$lib exec \"\$@\""
fi
printf '#!/bin/sh\n# Runs a program on the lavapipe in %s.\nexport VK_ICD_FILENAMES=%s/lvp.json\n%s\n' \
  "$dir" "$dir" "$launch" >"$dir/run"
chmod +x "$dir/run"
echo "lavapipe of mesa-vulkan-drivers $version ($suite, LLVM $llvm) in $dir"
