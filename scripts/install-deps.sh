#!/usr/bin/env bash
# Installs ftcsim's build and test dependencies from Debian 12 packages. Idempotent; needs root (or sudo).
set -euo pipefail
packages=(
  build-essential cmake git
  libeigen3-dev libcli11-dev libyaml-cpp-dev nlohmann-json3-dev libfmt-dev catch2
  libbenchmark-dev
  parallel
  python3
  gnuplot-nox
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "install-deps: installing ${missing[*]}" >&2
  SUDO=""
  [[ $(id -u) -eq 0 ]] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
