// Tiny glTF files written by the tests: accessors appended to one buffer, which
// becomes a base64 data URI (or a .bin file), and the JSON edited as a json value.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace trc::test {

inline std::string base64(const std::string &bytes) {
    static const char *table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    size_t i = 0;
    for (; i + 2 < bytes.size(); i += 3) {
        const uint32_t v = uint32_t(uint8_t(bytes[i])) << 16 | uint32_t(uint8_t(bytes[i + 1])) << 8 | uint8_t(bytes[i + 2]);
        for (int k = 3; k >= 0; --k) out.push_back(table[(v >> (6 * k)) & 63]);
    }
    if (i + 1 == bytes.size()) {
        const uint32_t v = uint32_t(uint8_t(bytes[i])) << 16;
        out += std::string{table[(v >> 18) & 63], table[(v >> 12) & 63], '=', '='};
    } else if (i + 2 == bytes.size()) {
        const uint32_t v = uint32_t(uint8_t(bytes[i])) << 16 | uint32_t(uint8_t(bytes[i + 1])) << 8;
        out += std::string{table[(v >> 18) & 63], table[(v >> 12) & 63], table[(v >> 6) & 63], '='};
    }
    return out;
}

constexpr int kFloat = 5126, kU8 = 5121, kU16 = 5123, kU32 = 5125;

struct GltfBuilder {
    nlohmann::json j = {{"asset", {{"version", "2.0"}}}, {"scene", 0}, {"scenes", {{{"nodes", nlohmann::json::array()}}}}};
    std::string bin;

    /// A bufferView and an accessor over `data`; returns the accessor's index.
    template <class T> int accessor(const std::vector<T> &data, int componentType, const char *type, size_t count) {
        while (bin.size() % 4) bin.push_back('\0');
        const size_t offset = bin.size();
        bin.append(reinterpret_cast<const char *>(data.data()), data.size() * sizeof(T));
        j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", data.size() * sizeof(T)}});
        j["accessors"].push_back({{"bufferView", j["bufferViews"].size() - 1}, {"componentType", componentType}, {"type", type}, {"count", count}});
        return int(j["accessors"].size()) - 1;
    }
    int vec3(const std::vector<float> &v) { return accessor(v, kFloat, "VEC3", v.size() / 3); }
    int vec4(const std::vector<float> &v) { return accessor(v, kFloat, "VEC4", v.size() / 4); }
    int scalars(const std::vector<float> &v) { return accessor(v, kFloat, "SCALAR", v.size()); }

    /// A mesh of one TRIANGLES primitive; indices < 0: not indexed, normals < 0: none, material < 0: none.
    int mesh(int positions, int indices = -1, int normals = -1, int material = -1) {
        nlohmann::json prim = {{"attributes", {{"POSITION", positions}}}};
        if (normals >= 0) prim["attributes"]["NORMAL"] = normals;
        if (indices >= 0) prim["indices"] = indices;
        if (material >= 0) prim["material"] = material;
        j["meshes"].push_back({{"primitives", {prim}}});
        return int(j["meshes"].size()) - 1;
    }
    int node(const nlohmann::json &n, bool root = true) {
        j["nodes"].push_back(n);
        const int i = int(j["nodes"].size()) - 1;
        if (root) j["scenes"][0]["nodes"].push_back(i);
        return i;
    }
    /// A perspective camera at eye looking down -Z, 90 degrees vertically, as a root node.
    int camera(const std::vector<double> &eye = {0, 0, 5}) {
        j["cameras"].push_back({{"type", "perspective"}, {"perspective", {{"yfov", 1.5707963267948966}, {"znear", 0.1}}}});
        return node({{"camera", j["cameras"].size() - 1}, {"translation", eye}});
    }
    /// The text with the buffer as a data URI (or as `binUri`, which the caller writes from `bin`).
    std::string text(const std::string &binUri = "") const {
        nlohmann::json k = j;
        if (!bin.empty())
            k["buffers"] = {{{"byteLength", bin.size()}, {"uri", binUri.empty() ? "data:application/octet-stream;base64," + base64(bin) : binUri}}};
        return k.dump(1);
    }
};

/// A unit quad in z = 0, counter-clockwise about +z: 4 positions.
inline std::vector<float> unitQuad() { return {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0}; }

} // namespace trc::test
