#!/usr/bin/env bash
# Installs the Debian 12 packages ehmsph builds, tests and plots with (run as root).
set -euo pipefail
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends \
    build-essential cmake ninja-build pkg-config \
    clang-14 libclang-rt-14-dev libomp-14-dev \
    libeigen3-dev libtomlplusplus-dev libcli11-dev libfmt-dev nlohmann-json3-dev libpng-dev \
    libgtest-dev libgmock-dev libbenchmark-dev libopenmpi-dev openmpi-bin petsc-dev \
    python3 python3-dev python3-numpy python3-matplotlib python3-pytest pybind11-dev >/dev/null
