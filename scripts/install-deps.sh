#!/usr/bin/env bash
# installs every debian bookworm package lemca needs; idempotent, skips apt when all are present.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config patch
  libmujoco-dev libqhull-dev libeigen3-dev libtbb-dev
  libhdf5-dev hdf5-tools libyaml-cpp-dev libcurl4-openssl-dev catch2
  libmuparser-dev nlohmann-json3-dev libcli11-dev libfmt-dev libcpp-httplib-dev
  python3-h5py python3-matplotlib python3-numpy python3-pandas
  slurm-wlm munge
  strace clang-format
  chromium
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo_cmd=()
if [[ $(id -u) -ne 0 ]]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq || true
"${sudo_cmd[@]}" apt-get install -y --no-install-recommends "${missing[@]}"
