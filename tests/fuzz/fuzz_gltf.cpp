// glTF through the project's loader (tinygltf parses, gltf_*.cpp check and convert), images
// decoded. FLARELAB_FUZZ_EXT: ".gltf" (JSON, buffers as data URIs) or ".glb".
#include "fuzz_input.h"

#include "core/error.h"
#include "scene/scene.h"

#include <cmath>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string path =
        fl::fuzz::inputFile(data, size, std::string("input") + FLARELAB_FUZZ_EXT);
    try {
        const fl::scene::Scene s = fl::scene::loadGltf(path);
        // What the GPU upload relies on: every range inside the arrays, every index inside its
        // primitive.
        for (const fl::scene::Primitive& p : s.primitives) {
            if (uint64_t(p.firstVertex) + p.vertexCount > s.vertices.size() ||
                uint64_t(p.firstIndex) + p.indexCount > s.indices.size())
                std::abort();
            for (uint32_t k = 0; k < p.indexCount; ++k)
                if (s.indices[p.firstIndex + k] >= p.vertexCount)
                    std::abort();
        }
    } catch (const fl::UserError&) {
    }
    return 0;
}
