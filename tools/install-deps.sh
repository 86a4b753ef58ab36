#!/usr/bin/env bash
# Installs what slagdem needs from Debian packages (only what is missing), then prepares the
# OpenFOAM v1912 headers of the gas solver from Debian's source package (tools/openfoam/prepare.sh,
# cached in build-openfoam/; skipped when done).
set -euo pipefail
PACKAGES=(
  ca-certificates g++ make cmake pkg-config ccache
  libeigen3-dev libyaml-cpp-dev libcli11-dev libfmt-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  liggghts
  openfoam libopenfoam dpkg-dev xz-utils
  libopenmpi-dev openmpi-bin
  clang libclang-rt-14-dev
  python3 python3-numpy python3-matplotlib python3-vtk9
)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all packages present"
else
  echo "install-deps: installing ${missing[*]}"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update
  $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
fi
"$(dirname "$0")/openfoam/prepare.sh"
