#!/usr/bin/env bash
# The farm tests' reference: the script captured by one plain `flarelab capture` process, which the frames of
# the Slurm array jobs must equal byte for byte. Skips (77) where Slurm is not installed, like the tests.
#   tests/farm/reference.sh FLARELAB SCRIPT OUT
set -euo pipefail
if ! command -v sbatch >/dev/null 2>&1; then
    echo "reference: SKIPPED: Slurm is not installed (sbatch not found); scripts/setup.sh installs slurm-wlm"
    exit 77
fi
rm -rf "${3:?usage: reference.sh FLARELAB SCRIPT OUT}"
exec "$1" capture "$2" --out "$3"
