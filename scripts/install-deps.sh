#!/usr/bin/env bash
# Installs what ftcsim's tool and its main job need from Debian 12 packages; with --report also what the report
# draws with (python3-plotly, python3-matplotlib; scripts/report.sh asks for them); with --bench Google Benchmark
# (scripts/bench.sh); with --python what the Python module builds with (pybind11-dev, python3-dev, python3-numpy;
# docs/python.md); with --test all that and what
# only the tests and benchmarks use (Catch2, Google Benchmark, pytest; a local Slurm cluster: slurmctld, slurmd,
# slurm-client, munge; Chromium, which opens the report headless; numpy and scipy for the independent
# implementation of the dynamic plant, tests/reference; PyYAML for the Python module's tests).
# Idempotent; needs root (or sudo).
set -euo pipefail
report=(python3-plotly python3-matplotlib)
python=(pybind11-dev python3-dev python3-numpy)
case ${1:-} in
  "") extra=() ;;
  --report) extra=("${report[@]}") ;;
  --bench) extra=(libbenchmark-dev) ;;
  --python) extra=("${python[@]}") ;;
  --test) extra=("${report[@]}" "${python[@]}" catch2 libbenchmark-dev python3-pytest python3-yaml
                 slurmctld slurmd slurm-client munge chromium python3-scipy) ;;
  *) echo "install-deps: unknown option $1 (expected --report, --bench, --python or --test)" >&2; exit 2 ;;
esac
packages=(
  build-essential cmake git
  libeigen3-dev libcli11-dev libyaml-cpp-dev nlohmann-json3-dev libfmt-dev libssl-dev
  parallel
  python3
  gnuplot-nox
  "${extra[@]}"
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
