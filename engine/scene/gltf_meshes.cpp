#include "scene/gltf_internal.h"
#include "scene/mesh_geometry.h"

#include "core/input_limits.h"

#include <cstring>

namespace fl::scene::gltf {
namespace {

int componentCount(int type) {
    switch (type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: return 4;
    default: return 0;
    }
}

int componentBytes(int componentType) {
    switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    default: return 0;
    }
}

// One component as double; normalized integers map to [0,1] or [-1,1].
double readComponent(const unsigned char* p, int componentType, bool normalized) {
    switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: { float f; std::memcpy(&f, p, 4); return f; }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: { uint32_t v; std::memcpy(&v, p, 4); return v; }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        uint16_t v; std::memcpy(&v, p, 2); return normalized ? v / 65535.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
        int16_t v; std::memcpy(&v, p, 2); return normalized ? std::max(v / 32767.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? p[0] / 255.0 : p[0];
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
        int8_t v = int8_t(p[0]); return normalized ? std::max(v / 127.0, -1.0) : v;
    }
    default: return 0.0;
    }
}

// The bufferView's bytes that `count` elements of n components at byteOffset with the given stride read,
// checked against the view and the buffer before anything is allocated. Every sum and product is bounded
// first (count <= kMaxGltfAccessorCount, stride <= 255 bytes by the glTF schema, offsets <= the buffer),
// so none can wrap in 64 bits.
const unsigned char* checkedElements(const Context& c, const std::string& where, int bufferViewIndex,
                                     size_t byteOffset, size_t count, int n, int componentType,
                                     size_t strideOverride, size_t& stride) {
    checkIndex(c, where, "bufferView", bufferViewIndex, c.model.bufferViews.size());
    const tinygltf::BufferView& view = c.model.bufferViews[size_t(bufferViewIndex)];
    checkIndex(c, where + ": bufferView " + std::to_string(bufferViewIndex), "buffer", view.buffer,
               c.model.buffers.size());
    const tinygltf::Buffer& buffer = c.model.buffers[size_t(view.buffer)];
    const std::string viewName = "bufferView " + std::to_string(bufferViewIndex);
    if (view.byteOffset > buffer.data.size() || view.byteLength > buffer.data.size() - view.byteOffset)
        fail(c, where, viewName + " (offset " + std::to_string(view.byteOffset) + ", length " +
                           std::to_string(view.byteLength) + ") lies outside buffer " + std::to_string(view.buffer) +
                           " of " + std::to_string(buffer.data.size()) + " bytes");
    limits::checkAtMost(c.file, 0, where + ": count", count, limits::kMaxGltfAccessorCount);
    const size_t elementBytes = size_t(n) * size_t(componentBytes(componentType));
    stride = strideOverride ? strideOverride : (view.byteStride ? view.byteStride : elementBytes);
    if (stride > 255) fail(c, where, viewName + ": byteStride " + std::to_string(stride) + " is above 252");
    if (byteOffset > view.byteLength)
        fail(c, where, "byteOffset " + std::to_string(byteOffset) + " lies past the end of " + viewName + " (" +
                           std::to_string(view.byteLength) + " bytes)");
    const size_t needed = count == 0 ? 0 : (count - 1) * stride + elementBytes;
    if (needed > view.byteLength - byteOffset)
        fail(c, where, "reads " + std::to_string(byteOffset + needed) + " bytes of " + viewName + " which holds " +
                           std::to_string(view.byteLength) + " (buffer " + std::to_string(view.buffer) + " has " +
                           std::to_string(buffer.data.size()) + ")");
    return buffer.data.data() + view.byteOffset + byteOffset;
}

// Reads `count * n` components starting at bufferView + offset with the given stride, checking bounds.
void readStrided(const Context& c, const std::string& where, int bufferViewIndex, size_t byteOffset, size_t count,
                 int n, int componentType, bool normalized, std::vector<double>& out) {
    size_t stride = 0;
    const unsigned char* base =
        checkedElements(c, where, bufferViewIndex, byteOffset, count, n, componentType, 0, stride);
    out.assign(count * size_t(n), 0.0);
    for (size_t i = 0; i < count; ++i)
        for (int k = 0; k < n; ++k)
            out[i * n + k] =
                readComponent(base + i * stride + k * componentBytes(componentType), componentType, normalized);
}

// The accessor as doubles, n components each, sparse substitution applied.
std::vector<double> readAccessor(const Context& c, const std::string& where, int index, int expectedComponents) {
    checkIndex(c, where, "accessor", index, c.model.accessors.size());
    const tinygltf::Accessor& a = c.model.accessors[size_t(index)];
    const std::string at = where + ": accessor " + std::to_string(index);
    int n = componentCount(a.type);
    if (n == 0 || componentBytes(a.componentType) == 0) fail(c, at, "unsupported type or componentType");
    if (expectedComponents && n != expectedComponents)
        fail(c, at, "has " + std::to_string(n) + " components, expected " + std::to_string(expectedComponents));
    limits::checkAtMost(c.file, 0, at + ": count", a.count, limits::kMaxGltfAccessorCount);
    std::vector<double> out;
    if (a.bufferView >= 0)
        readStrided(c, at, a.bufferView, a.byteOffset, a.count, n, a.componentType, a.normalized, out);
    else
        out.assign(a.count * size_t(n), 0.0); // no bufferView: zeros (glTF 2.0, accessors)
    if (a.sparse.isSparse) {
        if (a.sparse.count < 1 || size_t(a.sparse.count) > a.count)
            fail(c, at + ".sparse.count", std::to_string(a.sparse.count) + " is not in 1.." +
                                              std::to_string(a.count) + " (the accessor's count)");
        size_t m = size_t(a.sparse.count);
        std::vector<double> idx, val;
        readStrided(c, at + ".sparse.indices", a.sparse.indices.bufferView, a.sparse.indices.byteOffset, m, 1,
                    a.sparse.indices.componentType, false, idx);
        readStrided(c, at + ".sparse.values", a.sparse.values.bufferView, a.sparse.values.byteOffset, m, n,
                    a.componentType, a.normalized, val);
        for (size_t i = 0; i < m; ++i) {
            // Also negative ones (a signed or float componentType): converting them to size_t is undefined.
            if (!(idx[i] >= 0.0 && idx[i] < double(a.count))) fail(c, at + ".sparse.indices", "index out of range");
            size_t target = size_t(idx[i]);
            for (int k = 0; k < n; ++k) out[target * n + k] = val[i * n + k];
        }
    }
    return out;
}

// Triangle list from the primitive's mode; false for points and lines.
bool triangulate(int mode, std::vector<uint32_t>& idx) {
    if (mode == TINYGLTF_MODE_TRIANGLES || mode == -1) {
        idx.resize(idx.size() / 3 * 3);
        return true;
    }
    std::vector<uint32_t> out;
    if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
        for (size_t i = 2; i < idx.size(); ++i) {
            bool even = (i % 2) == 0;
            out.insert(out.end(), {idx[i - 2], even ? idx[i - 1] : idx[i], even ? idx[i] : idx[i - 1]});
        }
    } else if (mode == TINYGLTF_MODE_TRIANGLE_FAN) {
        for (size_t i = 2; i < idx.size(); ++i) out.insert(out.end(), {idx[0], idx[i - 1], idx[i]});
    } else {
        return false;
    }
    idx = std::move(out);
    return true;
}

} // namespace

void loadMeshes(Context& c) {
    Scene& s = c.scene;
    for (size_t mi = 0; mi < c.model.meshes.size(); ++mi) {
        const tinygltf::Mesh& mesh = c.model.meshes[mi];
        Mesh out;
        out.name = mesh.name;
        out.firstPrimitive = uint32_t(s.primitives.size());
        for (size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
            const tinygltf::Primitive& p = mesh.primitives[pi];
            const std::string where = "meshes[" + std::to_string(mi) + "].primitives[" + std::to_string(pi) + "]";
            auto attr = [&](const char* name) {
                auto it = p.attributes.find(name);
                return it == p.attributes.end() ? -1 : it->second;
            };
            if (attr("POSITION") < 0) fail(c, where, "no POSITION attribute");
            std::vector<double> pos = readAccessor(c, where + ".attributes.POSITION", attr("POSITION"), 3);
            size_t count = pos.size() / 3;
            std::vector<Vertex> v(count, Vertex{glm::vec3(0), glm::vec3(0, 0, 1), glm::vec4(0), glm::vec2(0)});
            for (size_t i = 0; i < count; ++i) v[i].position = {pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]};
            auto readInto = [&](const char* name, int n, auto assign) {
                if (attr(name) < 0) return false;
                std::vector<double> d = readAccessor(c, where + ".attributes." + name, attr(name), n);
                if (d.size() / n != count)
                    fail(c, where + ".attributes." + name, "has " + std::to_string(d.size() / n) +
                                                               " elements, POSITION has " + std::to_string(count));
                for (size_t i = 0; i < count; ++i) assign(v[i], &d[i * n]);
                return true;
            };
            bool hasNormals = readInto("NORMAL", 3, [](Vertex& x, const double* d) { x.normal = {d[0], d[1], d[2]}; });
            bool hasTangents = readInto("TANGENT", 4, [](Vertex& x, const double* d) {
                x.tangent = {d[0], d[1], d[2], d[3] < 0.0 ? -1.0 : 1.0};
            });
            readInto("TEXCOORD_0", 2, [](Vertex& x, const double* d) { x.uv0 = {d[0], d[1]}; });

            std::vector<uint32_t> idx;
            if (p.indices >= 0) {
                // glTF 2.0: indices are UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT. A signed type gave
                // negative indices, whose conversion to uint32_t is undefined (a fuzzing finding).
                checkIndex(c, where + ".indices", "accessor", p.indices, c.model.accessors.size());
                const int type = c.model.accessors[size_t(p.indices)].componentType;
                if (type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
                    type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
                    fail(c, where + ".indices", "componentType " + std::to_string(type) +
                                                    ": indices must be unsigned (5121, 5123 or 5125)");
                std::vector<double> d = readAccessor(c, where + ".indices", p.indices, 1);
                idx.resize(d.size());
                for (size_t i = 0; i < d.size(); ++i) {
                    if (d[i] >= double(count))
                        fail(c, where + ".indices", "index " + std::to_string(size_t(d[i])) + " at position " +
                                                        std::to_string(i) + " out of range (" +
                                                        std::to_string(count) + " vertices)");
                    idx[i] = uint32_t(d[i]);
                }
            } else {
                idx.resize(count);
                for (size_t i = 0; i < count; ++i) idx[i] = uint32_t(i);
            }
            if (!triangulate(p.mode, idx)) {
                s.warnings.push_back(c.file + ": " + where + ": mode " + std::to_string(p.mode) +
                                     " (points or lines) skipped");
                continue;
            }
            Primitive prim;
            if (p.material >= 0) checkIndex(c, where + ".material", "material", p.material, c.model.materials.size());
            prim.material = p.material;
            if (!hasNormals) {
                generateFlatNormals(v, idx);
                prim.generatedNormals = true;
            }
            for (Vertex& x : v) x.normal = glm::length(x.normal) > 0 ? glm::normalize(x.normal) : glm::vec3(0, 0, 1);
            if (!hasTangents || !hasNormals) {
                generateTangents(v, idx);
                prim.generatedTangents = true;
            }
            for (const Vertex& x : v) prim.boundsMesh.add(x.position);
            prim.firstIndex = uint32_t(s.indices.size());
            prim.indexCount = uint32_t(idx.size());
            prim.firstVertex = uint32_t(s.vertices.size());
            prim.vertexCount = uint32_t(v.size());
            s.vertices.insert(s.vertices.end(), v.begin(), v.end());
            s.indices.insert(s.indices.end(), idx.begin(), idx.end());
            s.primitives.push_back(prim);
        }
        out.primitiveCount = uint32_t(s.primitives.size()) - out.firstPrimitive;
        s.meshes.push_back(out);
    }
}

} // namespace fl::scene::gltf
