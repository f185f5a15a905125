#!/usr/bin/env bash
# Installs the Debian 12 packages Sextant builds and tests with. Idempotent and quiet when
# everything is already there; needs root only when something is missing.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libgrpc++-dev protobuf-compiler-grpc libprotobuf-dev protobuf-compiler grpc-proto
  libabsl-dev libboost-graph-dev libgtest-dev libgmock-dev libbenchmark-dev libsqlite3-dev
  libcli11-dev libspdlog-dev libfmt-dev
  clang-14 libclang-rt-14-dev
  libssl-dev openssl gnuplot-nox graphviz python3 python3-grpc-tools
  python3-grpcio python3-protobuf python3-setuptools python3-wheel python3-venv mypy
  libcpp-httplib-dev chromium nodejs
  postgresql-15 libpq-dev
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
# npm for the browser test's pinned puppeteer-core: a machine with NodeSource's nodejs has it
# already (and Debian's npm package conflicts with that nodejs); a stock Debian 12 needs npm.
if ! command -v npm >/dev/null 2>&1; then
  missing+=(npm)
fi
[ ${#missing[@]} -eq 0 ] && exit 0

echo "setup: installing ${missing[*]}" >&2
if [ "$(id -u)" -ne 0 ]; then
  echo "setup: missing packages and not root; run as root: $0" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
