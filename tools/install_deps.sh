#!/usr/bin/env bash
# Installs the Debian packages pullbounds needs, only those missing.
# Idempotent: a second run installs nothing. Uses sudo when not root.
# usage: install_deps.sh [--slurm | --docs]
set -euo pipefail
packages=(
  cmake g++ make pkg-config
  libeigen3-dev libhdf5-dev hdf5-tools libcgal-dev libgmp-dev libmpfr-dev libboost-dev
  libyaml-cpp-dev libgtest-dev libgmock-dev pybind11-dev libompl-dev
  python3 python3-dev python3-numpy python3-h5py python3-matplotlib
  python3-pip python3-venv python3-setuptools python3-wheel
)
# --slurm: also Slurm and MUNGE, for `make cluster-test` only.
# --docs: also Doxygen and help2man, for `make docs` only.
case ${1:-} in
  "") ;;
  --slurm) packages+=(slurm-wlm munge) ;;
  --docs) packages+=(doxygen help2man) ;;
  *) echo "install_deps.sh: unknown option '$1' (--slurm or --docs)" >&2; exit 2 ;;
esac
missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$p")
done
if [[ ${#missing[@]} -eq 0 ]]; then
  exit 0
fi
echo "install_deps: installing ${missing[*]}"
sudo=""
if [[ $(id -u) -ne 0 ]]; then sudo="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
