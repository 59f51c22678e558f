#pragma once
// Shared by the gltf_*.cpp files: the tinygltf model, the file name for messages, and small helpers.

#include "scene/scene.h"

#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#include <tiny_gltf.h>

#include <filesystem>
#include <string>

namespace fl::scene::gltf {

struct Context {
    const tinygltf::Model& model;
    std::string file;                 // file name as the user gave it, for messages
    std::filesystem::path directory;  // for relative URIs in extras
    Scene& scene;
};

// "file: where: what" as a UserError.
[[noreturn]] void fail(const Context& c, const std::string& where, const std::string& what);
// Index check with the message "where: <kind> N out of range (the file has M)".
void checkIndex(const Context& c, const std::string& where, const char* kind, int index, size_t count);

// Optional members of tinygltf::Value.
double numberOr(const tinygltf::Value& object, const char* key, double fallback);
const tinygltf::Value* member(const tinygltf::Value& object, const char* key);
const tinygltf::Value* extension(const tinygltf::ExtensionMap& map, const char* name);

void loadImagesSamplersTextures(Context& c);
void loadMaterials(Context& c);
void loadMeshes(Context& c);
void loadLights(Context& c); // after the nodes have world transforms

} // namespace fl::scene::gltf
