#pragma once
// Geometry the glTF file may leave out. Flat normals as the specification requires when NORMAL is
// missing (the triangles are unwelded); tangents by the per-triangle UV-derivative method (Lengyel 2001,
// "Computing Tangent Space Basis Vectors for an Arbitrary Mesh"), accumulated per vertex, then
// Gram-Schmidt against the normal, w = handedness. Not MikkTSpace: normal maps baked with MikkTSpace
// match closely on smooth meshes but not exactly at UV seams.

#include "scene/scene.h"

#include <vector>

namespace fl::scene {

// Replaces vertices/indices (one triangle list) with unwelded vertices carrying face normals.
void generateFlatNormals(std::vector<Vertex>& vertices, std::vector<uint32_t>& indices);
// Smooth normals: area-weighted face normals accumulated per (welded) vertex.
void generateSmoothNormals(std::vector<Vertex>& vertices, const std::vector<uint32_t>& indices);
void generateTangents(std::vector<Vertex>& vertices, const std::vector<uint32_t>& indices);

} // namespace fl::scene
