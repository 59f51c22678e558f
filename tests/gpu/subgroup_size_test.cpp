// The same images at every subgroup size. llvmpipe's SIMD width sets the subgroup size as a GPU's does (4 lanes at
// LP_NATIVE_VECTOR_WIDTH=128, 8 at 256, 16 at 512; NVIDIA 32, AMD 32 or 64): each render below runs at the three
// widths and the EXRs must be the same byte for byte. No shader of ours uses subgroup operations, and every
// reduction (the splat's sums) is in fixed point, so nothing may depend on the width. At 128 bits llvmpipe is
// also told to use AVX2's instructions only (GALLIUM_OVERRIDE_CPU_CAPS=avx): Mesa 22.3's vertex pipeline
// corrupts the heap at 128 bits with AVX-512 (docs/GPU.md, tests/lavapipe/).
#include "support/run_cli.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace fl::test {
namespace {

std::vector<char> fileBytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::vector<char>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::vector<std::string> widthEnvironment(int bits) {
    std::vector<std::string> env = {"FLARELAB_VALIDATE=1", "LP_NATIVE_VECTOR_WIDTH=" + std::to_string(bits)};
    if (bits == 128) env.push_back("GALLIUM_OVERRIDE_CPU_CAPS=avx");
    return env;
}

// Renders `args` at 128, 256 and 512 bits and expects the same EXR bytes (and a non-trivial file) from each.
void expectSameAtEveryWidth(const std::string& name, std::vector<std::string> args) {
    const std::string dir = makeTempDir("subgroup-" + name);
    std::vector<std::vector<char>> images;
    for (int bits : {256, 128, 512}) {
        const std::string out = dir + "/" + std::to_string(bits) + ".exr";
        std::vector<std::string> a = args;
        a.insert(a.end(), {"--width", "160", "--height", "90", "--out", out});
        CliResult r = runFlarelab(a, widthEnvironment(bits));
        ASSERT_EQ(r.exitCode, 0) << name << " at " << bits << " bits:\n" << r.output;
        images.push_back(fileBytes(out));
        ASSERT_GT(images.back().size(), 1000u) << out;
    }
    EXPECT_TRUE(images[1] == images[0]) << name << ": the image at 128 bits (4 lanes) differs from 256 (8 lanes)";
    EXPECT_TRUE(images[2] == images[0]) << name << ": the image at 512 bits (16 lanes) differs from 256 (8 lanes)";
}

TEST(SubgroupSize, SceneIsTheSameAtEveryWidth) {
    expectSameAtEveryWidth("scene", {"render", repoPath("scenes/outdoor.gltf")});
}

TEST(SubgroupSize, TracedFlareIsTheSameAtEveryWidth) {
    expectSameAtEveryWidth("flare", {"render", repoPath("scenes/outdoor.gltf"), "--lens",
                                     repoPath("lenses/nikon-28-75mm.lens"), "--sun-deg", "4,2", "--flare", "ghosts"});
}

TEST(SubgroupSize, StarburstIsTheSameAtEveryWidth) {
    expectSameAtEveryWidth("starburst",
                           {"render", repoPath("scenes/outdoor.gltf"), "--lens", repoPath("lenses/nikon-28-75mm.lens"),
                            "--sun-deg", "4,2", "--flare", "starburst"});
}

TEST(SubgroupSize, DiffractionIsTheSameAtEveryWidth) {
    expectSameAtEveryWidth("diffraction",
                           {"render", repoPath("scenes/outdoor.gltf"), "--lens", repoPath("lenses/nikon-28-75mm.lens"),
                            "--sun-deg", "4,2", "--flare", "diffraction"});
}

TEST(SubgroupSize, ScreenFlaresAreTheSameAtEveryWidth) {
    expectSameAtEveryWidth("screen",
                           {"render", repoPath("scenes/outdoor_night.gltf"), "--lens",
                            repoPath("lenses/nikon-28-75mm.lens"), "--exposure-ev100", "4", "--flare", "screen"});
}

} // namespace
} // namespace fl::test
