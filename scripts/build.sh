#!/usr/bin/env bash
# Configures and builds Flarelab into build/ (Release). The program lands at build/bin/flarelab.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
