#!/usr/bin/env bash
# Installs every Debian package Flarelab needs to build, test and run. Idempotent and non-interactive.
# usage: scripts/setup.sh            (as root, or with sudo available)
set -euo pipefail

packages=(
    build-essential cmake pkg-config git
    libglfw3-dev libvulkan-dev vulkan-validationlayers mesa-vulkan-drivers vulkan-tools
    glslang-tools glslang-dev spirv-tools libspirv-cross-c-shared-dev
    libglm-dev libtinygltf-dev libstb-dev nlohmann-json3-dev libcli11-dev libvkfft-dev
    libopenexr-dev libimath-dev openexr
    libgtest-dev
    clang-14 libclang-rt-14-dev
    xvfb xauth
    imagemagick ffmpeg gnuplot-nox
    slurm-wlm munge
    blender
)

sudo=()
if [[ $(id -u) -ne 0 ]]; then
    sudo=(sudo -E)
fi

missing=()
for p in "${packages[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
        missing+=("$p")
    fi
done

if ((${#missing[@]} == 0)); then
    echo "setup: all ${#packages[@]} packages already installed"
    exit 0
fi

echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -q
"${sudo[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
echo "setup: done"
