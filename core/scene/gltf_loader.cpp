#include "core/scene/gltf_loader.h"

#include "core/scene/gltf_sampler.h"
#include "core/scene/material_factory.h"
#include "core/scene/texture_library.h"
#include "core/util/content_hash.h"
#include "core/util/error.h"
#include "core/util/json_reader.h"

#include <tiny_gltf.h>

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>

namespace trc {

namespace {

using Matrix4d = Eigen::Matrix4d;
using Matrix3d = Eigen::Matrix3d;
using Vector3d = Eigen::Vector3d;
using Vector4d = Eigen::Vector4d;

constexpr int kMaxFrames = 100000;

/// Fails with one line: "FILE: PATH: what".
struct Failer {
    std::string file;
    [[noreturn]] void operator()(const std::string &path, const std::string &what) const {
        throw InputError(file + ": " + (path.empty() ? std::string("(top level)") : path) + ": " + what);
    }
};

std::string idx(const std::string &base, size_t i) { return base + "/" + std::to_string(i); }

std::string lowerExtension(const std::string &path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

std::string directoryOf(const std::string &path) {
    const size_t slash = path.find_last_of('/');
    return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

std::string firstLine(const std::string &s) {
    std::string line = s.substr(0, s.find('\n'));
    if (line.size() > 300) line = line.substr(0, 300) + "...";
    return line;
}

bool allFinite(const std::vector<double> &v) {
    return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

// ---- Before tinygltf: the JSON text, the GLB container and the buffers, so that each problem names its JSON path.

struct Container {
    std::string json;             ///< the JSON text
    const unsigned char *bin = nullptr;
    size_t binSize = 0;           ///< a GLB's BIN chunk
    bool binary = false;
};

uint32_t readU32(const std::string &bytes, size_t at) {
    uint32_t v;
    std::memcpy(&v, bytes.data() + at, 4);
    return v; // GLB is little-endian, as trc's targets
}

Container unpack(const std::string &bytes, bool binary, const Failer &fail) {
    Container c;
    c.binary = binary;
    if (!binary) {
        c.json = bytes;
        return c;
    }
    if (bytes.size() < 20 || bytes.compare(0, 4, "glTF") != 0) fail("", "not a GLB file (no 'glTF' header)");
    if (readU32(bytes, 4) != 2) fail("", "GLB version " + std::to_string(readU32(bytes, 4)) + " (trc reads version 2)");
    const size_t length = readU32(bytes, 8);
    if (length < 20 || length > bytes.size()) fail("", "GLB header says " + std::to_string(length) + " bytes, the file has " + std::to_string(bytes.size()));
    const size_t jsonLength = readU32(bytes, 12);
    if (readU32(bytes, 16) != 0x4E4F534Au) fail("", "GLB: the first chunk is not JSON");
    if (jsonLength > length - 20) fail("", "GLB: the JSON chunk runs past the end of the file");
    c.json = bytes.substr(20, jsonLength);
    size_t at = 20 + ((jsonLength + 3) & ~size_t(3));
    if (at + 8 <= length) {
        const size_t binLength = readU32(bytes, at);
        if (readU32(bytes, at + 4) == 0x004E4942u) {
            if (binLength > length - at - 8) fail("", "GLB: the BIN chunk runs past the end of the file");
            c.bin = reinterpret_cast<const unsigned char *>(bytes.data() + at + 8);
            c.binSize = binLength;
        }
    }
    return c;
}

/// The value of each base64 digit (A-Z a-z 0-9 + /), -1 for every other byte.
const signed char *base64Digits() {
    static const auto table = [] {
        std::array<signed char, 256> t;
        t.fill(-1);
        const char *digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
        for (int i = 0; i < 64; ++i) t[static_cast<unsigned char>(digits[i])] = static_cast<signed char>(i);
        return t;
    }();
    return table.data();
}

/// Decoded size of base64 text, or -1 when it is not base64.
long long base64Size(const std::string &s, size_t from) {
    const signed char *digit = base64Digits();
    size_t n = 0, pad = 0;
    for (size_t i = from; i < s.size(); ++i) {
        const unsigned char ch = static_cast<unsigned char>(s[i]);
        if (ch == '=') {
            ++pad;
            continue;
        }
        if (pad > 0 || digit[ch] < 0) return -1;
        ++n;
    }
    if (pad > 2 || (n + pad) % 4 == 1) return -1;
    return (long long)(n * 6 / 8);
}

/// The bytes of base64 text that base64Size accepted (its base64Size bytes).
std::vector<unsigned char> decodeBase64(const std::string &s, size_t from, size_t size) {
    const signed char *digit = base64Digits();
    std::vector<unsigned char> out;
    out.reserve(size);
    uint32_t acc = 0; // only its low 14 bits matter: it may wrap
    int bits = 0;
    for (size_t i = from; i < s.size(); ++i) {
        const int v = digit[static_cast<unsigned char>(s[i])];
        if (v < 0) break; // the padding
        acc = (acc << 6) | uint32_t(v);
        bits += 6;
        if (bits >= 8) {
            bits -= 8;
            out.push_back(static_cast<unsigned char>(acc >> bits));
        }
    }
    return out;
}

/// A .gltf file's base64 data URIs, decoded by precheck: tinygltf reads them as files of these names through
/// readerCallbacks, from the JSON text with the URIs replaced by the names. (tinygltf's own decoder searches a
/// string for every character: a third of the load time of a 1 M-triangle file; docs/performance.md, "glTF load time".)
struct DataUris {
    std::string json;                                          ///< the rewritten JSON text; empty: none to replace
    std::map<std::string, std::vector<unsigned char>> buffers; ///< by name
    /// The buffer `path` (as tinygltf joins it to the base directory) names, or null.
    const std::vector<unsigned char> *find(const std::string &path) const {
        const size_t slash = path.find_last_of('/');
        auto it = buffers.find(slash == std::string::npos ? path : path.substr(slash + 1));
        return it == buffers.end() ? nullptr : &it->second;
    }
};

/// A name no real file has: a control character starts it.
std::string dataUriName(size_t buffer) { return "\x01trc-data-uri-" + std::to_string(buffer); }

tinygltf::FsCallbacks readerCallbacks(const DataUris &uris) {
    tinygltf::FsCallbacks fs;
    fs.FileExists = [](const std::string &path, void *user) { return static_cast<const DataUris *>(user)->find(path) || tinygltf::FileExists(path, nullptr); };
    fs.ExpandFilePath = [](const std::string &path, void *user) {
        return static_cast<const DataUris *>(user)->find(path) ? path : tinygltf::ExpandFilePath(path, nullptr);
    };
    fs.ReadWholeFile = [](std::vector<unsigned char> *out, std::string *err, const std::string &path, void *user) {
        if (const std::vector<unsigned char> *b = static_cast<const DataUris *>(user)->find(path)) {
            *out = *b;
            return true;
        }
        return tinygltf::ReadWholeFile(out, err, path, nullptr);
    };
    fs.WriteWholeFile = tinygltf::WriteWholeFile;
    fs.user_data = const_cast<DataUris *>(&uris);
    return fs;
}

const char *const kSupportedRequired[] = {"KHR_lights_punctual", "KHR_materials_emissive_strength", "KHR_texture_transform"};

/// What tinygltf would otherwise report without a JSON path, or not at all: syntax, required extensions, buffers.
/// Returns a .gltf file's base64 data URIs decoded (DataUris).
DataUris precheck(const Container &c, const std::string &path, const Failer &fail) {
    DataUris uris;
    nlohmann::json j = parseJsonText(c.json, path);
    if (!j.is_object()) fail("", std::string("expected a glTF object, got ") + j.type_name());
    if (j.contains("extensionsRequired")) {
        const nlohmann::json &req = j["extensionsRequired"];
        if (!req.is_array()) fail("/extensionsRequired", "expected an array");
        for (size_t i = 0; i < req.size(); ++i) {
            const std::string name = req[i].is_string() ? req[i].get<std::string>() : req[i].dump();
            bool known = false;
            for (const char *k : kSupportedRequired) known = known || name == k;
            if (!known)
                fail(idx("/extensionsRequired", i), "extension '" + name + "' is required but not supported (trc reads KHR_lights_punctual, KHR_materials_emissive_strength and KHR_texture_transform)");
        }
    }
    if (!j.contains("asset") || !j["asset"].is_object() || !j["asset"].contains("version")) fail("/asset/version", "missing (a glTF 2.0 file has one)");
    const nlohmann::json &version = j["asset"]["version"];
    if (!version.is_string() || version.get<std::string>().rfind("2.", 0) != 0) fail("/asset/version", "expected \"2.0\", got " + version.dump());
    if (!j.contains("buffers")) return uris;
    nlohmann::json &buffers = j["buffers"];
    if (!buffers.is_array()) fail("/buffers", "expected an array");
    const std::string base = directoryOf(path);
    for (size_t i = 0; i < buffers.size(); ++i) {
        const std::string where = idx("/buffers", i);
        nlohmann::json &b = buffers[i];
        if (!b.is_object()) fail(where, "expected an object");
        if (!b.contains("byteLength") || !b["byteLength"].is_number_integer() || b["byteLength"].get<long long>() < 1)
            fail(where + "/byteLength", "expected an integer >= 1");
        const long long need = b["byteLength"].get<long long>();
        if (!b.contains("uri")) {
            if (!c.binary || i != 0) fail(where, "no uri (only a GLB's first buffer may use the BIN chunk)");
            if (!c.bin) fail(where, "the GLB has no BIN chunk");
            if ((unsigned long long)need > c.binSize)
                fail(where + "/byteLength", std::to_string(need) + " bytes, but the GLB's BIN chunk has " + std::to_string(c.binSize));
            continue;
        }
        if (!b["uri"].is_string()) fail(where + "/uri", "expected a string");
        const std::string uri = b["uri"].get<std::string>();
        if (uri.rfind("data:", 0) == 0) {
            const std::string prefixes[] = {"data:application/octet-stream;base64,", "data:application/gltf-buffer;base64,"};
            long long have = -1;
            size_t from = 0;
            for (const std::string &p : prefixes)
                if (uri.rfind(p, 0) == 0) have = base64Size(uri, from = p.size());
            if (have < 0) fail(where + "/uri", "not a base64 data URI of type application/octet-stream or application/gltf-buffer");
            if (have != need) fail(where + "/byteLength", std::to_string(need) + " bytes, but its data URI holds " + std::to_string(have));
            if (!c.binary) {
                uris.buffers[dataUriName(i)] = decodeBase64(uri, from, size_t(have));
                b["uri"] = dataUriName(i);
            }
            continue;
        }
        if (uri.find("://") != std::string::npos) fail(where + "/uri", "'" + uri + "': only relative file paths and data URIs are read");
        const std::string file = !uri.empty() && uri[0] == '/' ? uri : base + uri;
        std::error_code ec;
        if (!std::filesystem::is_regular_file(file, ec)) fail(where + "/uri", "cannot open '" + file + "'");
        const auto size = std::filesystem::file_size(file, ec);
        if (ec) fail(where + "/uri", "cannot read '" + file + "'");
        if ((long long)size != need)
            fail(where + "/byteLength", std::to_string(need) + " bytes, but '" + file + "' has " + std::to_string(size) + " (they must match)");
    }
    if (!uris.buffers.empty()) uris.json = j.dump();
    return uris;
}

/// Keeps an embedded image's encoded bytes (a GLB buffer view or a data URI): the loader decodes each
/// with the encoding of the slot that uses it (sRGB colour, linear data). External images are read by the loader.
bool keepEncodedImage(tinygltf::Image *image, const int, std::string *, std::string *, int, int, const unsigned char *bytes, int size, void *) {
    image->image.assign(bytes, bytes + size);
    image->width = image->height = -1; // not decoded
    return true;
}

/// A URI's percent-escapes decoded (RFC 3986, as glTF URIs are written): "a%20b.png" is "a b.png".
std::string percentDecoded(const std::string &uri) {
    std::string out;
    for (size_t i = 0; i < uri.size(); ++i) {
        if (uri[i] == '%' && i + 2 < uri.size() && std::isxdigit(static_cast<unsigned char>(uri[i + 1])) && std::isxdigit(static_cast<unsigned char>(uri[i + 2]))) {
            out += char(std::stoi(uri.substr(i + 1, 2), nullptr, 16));
            i += 2;
        } else {
            out += uri[i];
        }
    }
    return out;
}

/// glTF sampler wrap codes (10497 REPEAT, 33071 CLAMP_TO_EDGE, 33648 MIRRORED_REPEAT).
TextureWrap wrapOf(int code) { return code == 33071 ? TextureWrap::ClampToEdge : code == 33648 ? TextureWrap::MirroredRepeat : TextureWrap::Repeat; }

// ---- Accessors

struct Loader {
    const tinygltf::Model &m;
    Failer fail;
    const MaterialFactory &factory;
    SceneOptions options;
    GltfContent out;

    Loader(const tinygltf::Model &model, Failer failer, const MaterialFactory &materials, SceneOptions opts)
        : m(model), fail(std::move(failer)), factory(materials), options(std::move(opts)) {}

    static std::string typeName(int type) {
        switch (type) {
        case TINYGLTF_TYPE_SCALAR: return "SCALAR";
        case TINYGLTF_TYPE_VEC3: return "VEC3";
        case TINYGLTF_TYPE_VEC4: return "VEC4";
        default: return "type " + std::to_string(type);
        }
    }

    /// The element size and whether the component type is one of `allowed`.
    size_t elementSize(const tinygltf::Accessor &a) const {
        return size_t(tinygltf::GetComponentSizeInBytes(uint32_t(a.componentType))) * size_t(tinygltf::GetNumComponentsInType(uint32_t(a.type)));
    }

    /// Checks accessor `i` (referenced at `where`) and returns a pointer to its element 0 and the stride.
    const unsigned char *locate(int i, const std::string &where, int type, std::initializer_list<int> componentTypes, size_t &stride) const {
        if (i < 0 || size_t(i) >= m.accessors.size())
            fail(where, "accessor " + std::to_string(i) + " out of range (" + std::to_string(m.accessors.size()) + " accessors)");
        const tinygltf::Accessor &a = m.accessors[size_t(i)];
        const std::string at = idx("/accessors", size_t(i));
        if (a.type != type) fail(at + "/type", "expected " + typeName(type) + " here (" + where + ")");
        if (std::find(componentTypes.begin(), componentTypes.end(), a.componentType) == componentTypes.end())
            fail(at + "/componentType", "component type " + std::to_string(a.componentType) + " is not allowed here (" + where + ")");
        if (a.sparse.isSparse) fail(at + "/sparse", "sparse accessors are not supported");
        if (a.count < 1 || a.count > (size_t(1) << 31)) fail(at + "/count", "expected 1 .. 2^31 elements (got " + std::to_string(a.count) + ")");
        const size_t elem = elementSize(a);
        stride = elem;
        if (a.bufferView < 0) fail(at + "/bufferView", "missing (accessors without a bufferView, zeros or sparse, are not supported)");
        if (size_t(a.bufferView) >= m.bufferViews.size())
            fail(at + "/bufferView", "bufferView " + std::to_string(a.bufferView) + " out of range (" + std::to_string(m.bufferViews.size()) + " bufferViews)");
        const tinygltf::BufferView &v = m.bufferViews[size_t(a.bufferView)];
        const std::string vat = idx("/bufferViews", size_t(a.bufferView));
        if (v.buffer < 0 || size_t(v.buffer) >= m.buffers.size())
            fail(vat + "/buffer", "buffer " + std::to_string(v.buffer) + " out of range (" + std::to_string(m.buffers.size()) + " buffers)");
        const tinygltf::Buffer &b = m.buffers[size_t(v.buffer)];
        if (v.byteOffset > b.data.size() || v.byteLength > b.data.size() - v.byteOffset)
            fail(vat + "/byteLength", "bytes " + std::to_string(v.byteOffset) + " + " + std::to_string(v.byteLength) + " run past the end of buffer " +
                                          std::to_string(v.buffer) + " (" + std::to_string(b.data.size()) + " bytes)");
        if (v.byteStride != 0) {
            if (v.byteStride < elem || v.byteStride > 252) fail(vat + "/byteStride", "stride " + std::to_string(v.byteStride) + " is below the element size " + std::to_string(elem) + " or above 252");
            stride = v.byteStride;
        }
        const unsigned long long need = (unsigned long long)a.byteOffset + (unsigned long long)stride * (a.count - 1) + elem;
        if (a.byteOffset > v.byteLength || need > v.byteLength)
            fail(at + "/count", std::to_string(a.count) + " elements from byte " + std::to_string(a.byteOffset) + " need " + std::to_string(need) +
                                    " bytes, bufferView " + std::to_string(a.bufferView) + " has " + std::to_string(v.byteLength));
        return b.data.data() + v.byteOffset + a.byteOffset;
    }

    /// Accessor i as floats, n components per element; normalized integer types allowed where `normalizedInts`.
    std::vector<float> floats(int i, const std::string &where, int type, bool normalizedInts) const {
        size_t stride = 0;
        const unsigned char *p = normalizedInts ? locate(i, where, type,
                                                         {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                                                          TINYGLTF_COMPONENT_TYPE_SHORT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
                                                         stride)
                                                : locate(i, where, type, {TINYGLTF_COMPONENT_TYPE_FLOAT}, stride);
        const tinygltf::Accessor &a = m.accessors[size_t(i)];
        if (a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT && !a.normalized)
            fail(idx("/accessors", size_t(i)) + "/normalized", "an integer accessor here must be normalized (" + where + ")");
        const size_t n = size_t(tinygltf::GetNumComponentsInType(uint32_t(a.type)));
        std::vector<float> v(a.count * n, 0.0f);
        for (size_t e = 0; e < a.count; ++e) {
            const unsigned char *q = p + e * stride;
            for (size_t c = 0; c < n; ++c) {
                float x = 0.0f;
                switch (a.componentType) {
                case TINYGLTF_COMPONENT_TYPE_FLOAT: std::memcpy(&x, q + 4 * c, 4); break;
                case TINYGLTF_COMPONENT_TYPE_BYTE: x = std::max(float(int8_t(q[c])) / 127.0f, -1.0f); break;
                case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: x = float(q[c]) / 255.0f; break;
                case TINYGLTF_COMPONENT_TYPE_SHORT: {
                    int16_t s;
                    std::memcpy(&s, q + 2 * c, 2);
                    x = std::max(float(s) / 32767.0f, -1.0f);
                    break;
                }
                default: {
                    uint16_t s;
                    std::memcpy(&s, q + 2 * c, 2);
                    x = float(s) / 65535.0f;
                }
                }
                if (!std::isfinite(x)) fail(idx("/accessors", size_t(i)), "element " + std::to_string(e) + " is not finite (" + where + ")");
                v[e * n + c] = x;
            }
        }
        return v;
    }

    std::vector<uint32_t> indices(int i, const std::string &where) const {
        size_t stride = 0;
        const unsigned char *p = locate(i, where, TINYGLTF_TYPE_SCALAR,
                                        {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT}, stride);
        const tinygltf::Accessor &a = m.accessors[size_t(i)];
        std::vector<uint32_t> v(a.count, 0u);
        for (size_t e = 0; e < a.count; ++e) {
            const unsigned char *q = p + e * stride;
            if (a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) {
                v[e] = q[0];
            } else if (a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
                uint16_t s;
                std::memcpy(&s, q, 2);
                v[e] = s;
            } else {
                std::memcpy(&v[e], q, 4);
            }
        }
        return v;
    }

    // ---- Animation

    struct NodeMotion {
        const GltfSampler *channel[3] = {nullptr, nullptr, nullptr}; ///< translation, rotation, scale
        std::string scalePath;                                       ///< the scale channel's JSON path
        bool any() const { return channel[0] || channel[1] || channel[2]; }
    };
    std::vector<GltfSampler> samplers;  // storage; motions point into it
    std::vector<NodeMotion> motion;     // per node
    double t0 = 0.0;

    void readAnimations() {
        motion.assign(m.nodes.size(), NodeMotion());
        size_t total = 0;
        for (const tinygltf::Animation &a : m.animations) total += a.channels.size();
        samplers.reserve(total); // one a channel at most: pointers into it stay valid
        bool morphWarned = false;
        double lo = INFINITY, hi = -INFINITY;
        for (size_t ai = 0; ai < m.animations.size(); ++ai) {
            const tinygltf::Animation &a = m.animations[ai];
            const std::string at = idx("/animations", ai);
            std::vector<int> samplerOf(a.samplers.size(), -1);
            for (size_t ci = 0; ci < a.channels.size(); ++ci) {
                const tinygltf::AnimationChannel &ch = a.channels[ci];
                const std::string cat = idx(at + "/channels", ci);
                if (ch.target_path == "weights") {
                    if (!morphWarned) out.warnings.push_back(fail.file + ": " + cat + ": morph target weights are not animated (the rest pose is rendered)");
                    morphWarned = true;
                    continue;
                }
                const int slot = ch.target_path == "translation" ? 0 : ch.target_path == "rotation" ? 1 : ch.target_path == "scale" ? 2 : -1;
                if (slot < 0) fail(cat + "/target/path", "unknown path '" + ch.target_path + "' (translation, rotation, scale, weights)");
                if (ch.target_node < 0) continue; // targets defined by an extension: not ours
                if (size_t(ch.target_node) >= m.nodes.size())
                    fail(cat + "/target/node", "node " + std::to_string(ch.target_node) + " out of range (" + std::to_string(m.nodes.size()) + " nodes)");
                if (!m.nodes[size_t(ch.target_node)].matrix.empty())
                    fail(cat + "/target/node", "node " + std::to_string(ch.target_node) + " has a matrix; an animated node must use translation, rotation and scale");
                if (ch.sampler < 0 || size_t(ch.sampler) >= a.samplers.size())
                    fail(cat + "/sampler", "sampler " + std::to_string(ch.sampler) + " out of range (" + std::to_string(a.samplers.size()) + " samplers)");
                GltfSampler s = readSampler(a.samplers[size_t(ch.sampler)], idx(at + "/samplers", size_t(ch.sampler)), slot == 1);
                if (slot == 2) {
                    for (size_t k = 0; k < s.values.size(); ++k) {
                        const Vector4d &v = s.values[k];
                        const bool isValue = s.interpolation != GltfInterpolation::CubicSpline || k % 3 == 1;
                        if (isValue && !(v[0] > 0.0 && v[1] > 0.0 && v[2] > 0.0))
                            fail(cat, "animated scale (" + std::to_string(v[0]) + ", " + std::to_string(v[1]) + ", " + std::to_string(v[2]) + ") must be > 0");
                        const double mx = v.head<3>().cwiseAbs().maxCoeff(), mn = v.head<3>().cwiseAbs().minCoeff();
                        if (mx - mn > 1e-5 * std::max(1.0, mx))
                            fail(cat, "animated scale (" + std::to_string(v[0]) + ", " + std::to_string(v[1]) + ", " + std::to_string(v[2]) +
                                          ") is not uniform (trc moves objects by translation, rotation and uniform scale)");
                    }
                    motion[size_t(ch.target_node)].scalePath = cat;
                }
                lo = std::min(lo, s.times.front());
                hi = std::max(hi, s.times.back());
                samplers.push_back(std::move(s));
                motion[size_t(ch.target_node)].channel[slot] = &samplers.back();
            }
        }
        if (samplers.empty()) return;
        t0 = lo;
        const double frames = std::floor((hi - lo) * options.fps) + 1.0;
        if (!(frames <= kMaxFrames))
            fail("/animations", "the time range " + std::to_string(lo) + " .. " + std::to_string(hi) + " s at " + std::to_string(options.fps) +
                                    " fps is more than " + std::to_string(kMaxFrames) + " frames");
        out.frames = int(frames);
    }

    GltfSampler readSampler(const tinygltf::AnimationSampler &s, const std::string &at, bool rotation) const {
        GltfSampler g;
        g.rotation = rotation;
        if (s.interpolation == "LINEAR" || s.interpolation.empty()) g.interpolation = GltfInterpolation::Linear;
        else if (s.interpolation == "STEP") g.interpolation = GltfInterpolation::Step;
        else if (s.interpolation == "CUBICSPLINE") g.interpolation = GltfInterpolation::CubicSpline;
        else fail(at + "/interpolation", "unknown interpolation '" + s.interpolation + "' (LINEAR, STEP, CUBICSPLINE)");
        const std::vector<float> t = floats(s.input, at + "/input", TINYGLTF_TYPE_SCALAR, false);
        for (size_t k = 0; k < t.size(); ++k) {
            if (k > 0 && !(t[k] > t[k - 1])) fail(at + "/input", "key times must increase (key " + std::to_string(k) + ": " + std::to_string(t[k]) + ")");
            g.times.push_back(t[k]);
        }
        const int n = rotation ? 4 : 3;
        const std::vector<float> v = floats(s.output, at + "/output", rotation ? TINYGLTF_TYPE_VEC4 : TINYGLTF_TYPE_VEC3, rotation);
        const size_t per = g.interpolation == GltfInterpolation::CubicSpline ? 3 : 1;
        if (v.size() != t.size() * per * size_t(n))
            fail(at + "/output", std::to_string(v.size() / size_t(n)) + " values for " + std::to_string(t.size()) + " key times (need " +
                                     std::to_string(t.size() * per) + ")");
        for (size_t k = 0; k < v.size() / size_t(n); ++k) {
            Vector4d x(v[k * n], v[k * n + 1], v[k * n + 2], rotation ? v[k * n + 3] : 0.0f);
            const bool isValue = per == 1 || k % 3 == 1;
            if (rotation && isValue) {
                if (!(x.norm() > 1e-6)) fail(at + "/output", "key " + std::to_string(k / per) + " is a zero quaternion");
                x.normalize();
            }
            g.values.push_back(x);
        }
        return g;
    }

    // ---- Nodes

    std::vector<int> parent;     // per node, -1 for a root
    std::vector<int> order;      // the scene's nodes, depth first

    void readHierarchy(int sceneIndex) {
        parent.assign(m.nodes.size(), -1);
        std::vector<char> seen(m.nodes.size(), 0);
        const tinygltf::Scene &s = m.scenes[size_t(sceneIndex)];
        std::vector<std::pair<int, std::string>> stack; // node, the JSON path that names it
        for (size_t i = s.nodes.size(); i-- > 0;) stack.push_back({s.nodes[i], idx(idx("/scenes", size_t(sceneIndex)) + "/nodes", i)});
        while (!stack.empty()) {
            auto [n, where] = stack.back();
            stack.pop_back();
            if (n < 0 || size_t(n) >= m.nodes.size()) fail(where, "node " + std::to_string(n) + " out of range (" + std::to_string(m.nodes.size()) + " nodes)");
            if (seen[size_t(n)]) fail(where, "node " + std::to_string(n) + " is reached twice (a node has one parent and the hierarchy no cycle)");
            seen[size_t(n)] = 1;
            order.push_back(n);
            checkNode(n);
            const tinygltf::Node &node = m.nodes[size_t(n)];
            for (size_t c = node.children.size(); c-- > 0;) {
                const int child = node.children[c];
                if (child >= 0 && size_t(child) < m.nodes.size() && !seen[size_t(child)]) parent[size_t(child)] = n;
                stack.push_back({child, idx(idx("/nodes", size_t(n)) + "/children", c)});
            }
        }
    }

    void checkNode(int n) const {
        const tinygltf::Node &node = m.nodes[size_t(n)];
        const std::string at = idx("/nodes", size_t(n));
        auto check = [&](const std::vector<double> &v, size_t size, const char *key) {
            if (v.empty()) return;
            if (v.size() != size) fail(at + "/" + key, "expected " + std::to_string(size) + " numbers (got " + std::to_string(v.size()) + ")");
            if (!allFinite(v)) fail(at + "/" + key, "not finite");
        };
        check(node.matrix, 16, "matrix");
        check(node.translation, 3, "translation");
        check(node.rotation, 4, "rotation");
        check(node.scale, 3, "scale");
        if (node.rotation.size() == 4 && !(Vector4d(node.rotation[0], node.rotation[1], node.rotation[2], node.rotation[3]).norm() > 1e-6))
            fail(at + "/rotation", "a zero quaternion");
    }

    /// The node's translation, rotation (x, y, z, w) and scale at time t: its own, or its channels'.
    void trs(int n, double t, Vector3d &T, Eigen::Quaterniond &R, Vector3d &S) const {
        const tinygltf::Node &node = m.nodes[size_t(n)];
        T = node.translation.size() == 3 ? Vector3d(node.translation[0], node.translation[1], node.translation[2]) : Vector3d::Zero();
        R = node.rotation.size() == 4 ? Eigen::Quaterniond(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]).normalized()
                                      : Eigen::Quaterniond::Identity();
        S = node.scale.size() == 3 ? Vector3d(node.scale[0], node.scale[1], node.scale[2]) : Vector3d::Ones();
        const NodeMotion &mo = motion[size_t(n)];
        if (mo.channel[0]) T = mo.channel[0]->eval(t).head<3>();
        if (mo.channel[1]) {
            const Vector4d q = mo.channel[1]->eval(t);
            R = Eigen::Quaterniond(q[3], q[0], q[1], q[2]);
        }
        if (mo.channel[2]) S = mo.channel[2]->eval(t).head<3>();
    }

    Matrix4d local(int n, double t) const {
        const tinygltf::Node &node = m.nodes[size_t(n)];
        Matrix4d M = Matrix4d::Identity();
        if (node.matrix.size() == 16) {
            for (int c = 0; c < 4; ++c)
                for (int r = 0; r < 4; ++r) M(r, c) = node.matrix[size_t(4 * c + r)]; // column-major
            return M;
        }
        Vector3d T, S;
        Eigen::Quaterniond R;
        trs(n, t, T, R, S);
        M.topLeftCorner<3, 3>() = R.toRotationMatrix() * S.asDiagonal();
        M.topRightCorner<3, 1>() = T;
        return M;
    }

    /// Node transforms evaluated so far, bounded so that no file takes more than a few seconds to sample.
    mutable size_t transforms = 0;
    static constexpr size_t kMaxTransforms = 20000000;

    Matrix4d world(int n, double t) const {
        Matrix4d W = Matrix4d::Identity();
        for (int k = n; k >= 0; k = parent[size_t(k)]) {
            if (++transforms > kMaxTransforms)
                fail("/nodes", "more than " + std::to_string(kMaxTransforms) + " node transforms to evaluate (frames x moving nodes x hierarchy depth)");
            W = local(k, t) * W;
        }
        return W;
    }

    bool chainAnimated(int n) const {
        for (int k = n; k >= 0; k = parent[size_t(k)])
            if (motion[size_t(k)].any()) return true;
        return false;
    }

    double frameTime(int f) const { return t0 + double(f) / options.fps; }

    // ---- Materials

    std::vector<int> materialSlot; // glTF material -> index in out.materials (-1: not made yet); the last entry is the default material
    int materialFor(int gi, const std::string &where) {
        if (materialSlot.empty()) materialSlot.assign(m.materials.size() + 1, -1);
        if (gi >= int(m.materials.size())) fail(where, "material " + std::to_string(gi) + " out of range (" + std::to_string(m.materials.size()) + " materials)");
        const size_t slot = gi < 0 ? m.materials.size() : size_t(gi);
        if (materialSlot[slot] < 0) {
            materialSlot[slot] = int(out.materials.size());
            out.materials.push_back(makeMaterial(gi));
        }
        return materialSlot[slot];
    }

    // ---- Textures

    std::map<std::pair<int, TextureEncoding>, std::shared_ptr<const Texture>> decoded;

    /// The decoded image of texture `ti` (with `encoding`) and its sampler; `at` is the JSON path of the slot naming it.
    std::shared_ptr<const Texture> texture(int ti, TextureEncoding encoding, const std::string &at, TextureSampler &sampler) {
        if (ti < 0 || size_t(ti) >= m.textures.size()) fail(at + "/index", "texture " + std::to_string(ti) + " out of range (" + std::to_string(m.textures.size()) + " textures)");
        const tinygltf::Texture &t = m.textures[size_t(ti)];
        sampler = {};
        if (t.sampler >= 0) {
            if (size_t(t.sampler) >= m.samplers.size()) fail(idx("/textures", size_t(ti)) + "/sampler", "sampler " + std::to_string(t.sampler) + " out of range");
            const tinygltf::Sampler &s = m.samplers[size_t(t.sampler)];
            sampler.wrapS = wrapOf(s.wrapS);
            sampler.wrapT = wrapOf(s.wrapT);
            sampler.filter = s.magFilter == 9728 ? TextureFilter::Nearest : TextureFilter::Bilinear; // 9728 NEAREST; no mipmaps
        }
        const int src = t.source;
        if (src < 0 || size_t(src) >= m.images.size()) fail(idx("/textures", size_t(ti)) + "/source", "image " + std::to_string(src) + " out of range (" + std::to_string(m.images.size()) + " images)");
        auto [it, inserted] = decoded.try_emplace({src, encoding});
        if (!inserted) return it->second;
        const tinygltf::Image &image = m.images[size_t(src)];
        const std::string where = fail.file + ": " + idx("/images", size_t(src));
        std::vector<unsigned char> bytes = image.image;
        if (bytes.empty()) {
            if (image.uri.empty()) fail(idx("/images", size_t(src)), "no image data (no uri and no buffer view)");
            if (image.uri.find("://") != std::string::npos) fail(idx("/images", size_t(src)) + "/uri", "'" + image.uri + "': only relative file paths and data URIs are read");
            const std::string file = directoryOf(fail.file) + percentDecoded(image.uri);
            std::ifstream in(file, std::ios::binary);
            if (!in) fail(idx("/images", size_t(src)) + "/uri", "cannot open '" + file + "'");
            bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
            out.contentHash = hashBytes(bytes.data(), bytes.size(), out.contentHash);
        }
        try {
            it->second = std::make_shared<const Texture>(decodeTexture(bytes.data(), bytes.size(), encoding, where));
        } catch (const InputError &) {
            decoded.erase(it);
            throw;
        }
        return it->second;
    }

    /// One texture slot of a material (a textureInfo): its texture, the texture coordinate set it reads and its
    /// KHR_texture_transform (none where the extension is absent or the identity).
    struct TextureSlot {
        std::string at;           ///< the textureInfo's JSON path
        int index = -1;           ///< the texture
        int texCoord = 0;         ///< TEXCOORD_n
        std::string texCoordPath; ///< the JSON path that names the set
        std::optional<UvTransform> transform;
    };

    /// The number at `key` of the object `v` (JSON path `at`), `def` where absent.
    double extensionNumber(const tinygltf::Value &v, const char *key, double def, const std::string &at) const {
        if (!v.Has(key)) return def;
        const tinygltf::Value &x = v.Get(key);
        if (!x.IsNumber() || !std::isfinite(x.GetNumberAsDouble())) fail(at + "/" + key, "expected a finite number");
        return x.GetNumberAsDouble();
    }

    /// The two numbers at `key` of the object `v` (JSON path `at`), `def` where absent.
    Vector2f extensionPair(const tinygltf::Value &v, const char *key, const Vector2f &def, const std::string &at) const {
        if (!v.Has(key)) return def;
        const tinygltf::Value &x = v.Get(key);
        if (!x.IsArray() || x.ArrayLen() != 2) fail(at + "/" + key, "expected an array of two numbers");
        Vector2f out;
        for (int i = 0; i < 2; ++i) {
            const tinygltf::Value &c = x.Get(i);
            if (!c.IsNumber() || !std::isfinite(c.GetNumberAsDouble())) fail(at + "/" + key + "/" + std::to_string(i), "expected a finite number");
            out[i] = float(c.GetNumberAsDouble());
        }
        return out;
    }

    /// A textureInfo's set and its KHR_texture_transform: offset, rotation (radians), scale (non-zero) and a texCoord
    /// that overrides the textureInfo's (docs/algorithms.md §7.8).
    template <class Info> TextureSlot slotOf(const Info &info, const std::string &at) const {
        TextureSlot slot{at, info.index, info.texCoord, at + "/texCoord", std::nullopt};
        if (info.texCoord < 0) fail(slot.texCoordPath, "expected an integer >= 0 (got " + std::to_string(info.texCoord) + ")");
        auto ext = info.extensions.find("KHR_texture_transform");
        if (ext == info.extensions.end()) return slot;
        const std::string tat = at + "/extensions/KHR_texture_transform";
        const tinygltf::Value &v = ext->second;
        if (!v.IsObject()) fail(tat, "expected an object");
        const Vector2f offset = extensionPair(v, "offset", Vector2f::Zero(), tat), scale = extensionPair(v, "scale", Vector2f::Ones(), tat);
        const float rotation = float(extensionNumber(v, "rotation", 0.0, tat));
        if (!(scale.x() != 0.0f && scale.y() != 0.0f)) fail(tat + "/scale", "components must be non-zero (a zero scale maps the surface to one line of texels)");
        if (v.Has("texCoord")) {
            const tinygltf::Value &t = v.Get("texCoord");
            slot.texCoordPath = tat + "/texCoord";
            if (!t.IsInt() || t.GetNumberAsInt() < 0) fail(slot.texCoordPath, "expected an integer >= 0");
            slot.texCoord = t.GetNumberAsInt();
        }
        if (offset != Vector2f::Zero() || rotation != 0.0f || scale != Vector2f::Ones()) slot.transform = UvTransform::fromOffsetRotationScale(offset, rotation, scale);
        return slot;
    }

    TextureSlot baseColorSlot(int gi) const {
        return slotOf(m.materials[size_t(gi)].pbrMetallicRoughness.baseColorTexture, idx("/materials", size_t(gi)) + "/pbrMetallicRoughness/baseColorTexture");
    }
    TextureSlot metallicRoughnessSlot(int gi) const {
        return slotOf(m.materials[size_t(gi)].pbrMetallicRoughness.metallicRoughnessTexture,
                      idx("/materials", size_t(gi)) + "/pbrMetallicRoughness/metallicRoughnessTexture");
    }
    TextureSlot emissiveSlot(int gi) const { return slotOf(m.materials[size_t(gi)].emissiveTexture, idx("/materials", size_t(gi)) + "/emissiveTexture"); }
    TextureSlot normalSlot(int gi) const { return slotOf(m.materials[size_t(gi)].normalTexture, idx("/materials", size_t(gi)) + "/normalTexture"); }

    /// The decoded texture of `slot` and its sampler, with the slot's transform.
    std::shared_ptr<const Texture> slotTexture(const TextureSlot &slot, TextureEncoding encoding, TextureSampler &sampler) {
        std::shared_ptr<const Texture> t = texture(slot.index, encoding, slot.at, sampler);
        sampler.transform = slot.transform;
        return t;
    }

    /// The textured slots trc reads of glTF material gi made into `made`, the base colour's first.
    std::vector<TextureSlot> readSlots(int gi, const Material &made) const {
        std::vector<TextureSlot> slots;
        const bool emitter = made.isEmitter();
        auto add = [&](const TextureSlot &s, bool read) {
            if (s.index >= 0 && read) slots.push_back(s);
        };
        add(baseColorSlot(gi), !emitter || (made.cutout && made.cutout->texture)); // an emitter reads it for its cut-out only
        add(metallicRoughnessSlot(gi), !emitter);
        add(emissiveSlot(gi), emitter);
        add(normalSlot(gi), !emitter);
        return slots;
    }

    /// The slot's key ("baseColorTexture" ...).
    static std::string slotName(const TextureSlot &s) { return s.at.substr(s.at.find_last_of('/') + 1); }

    std::vector<int> uvSetOf; // per glTF material: the TEXCOORD_n its primitives read (-1: not decided yet)

    /// The texture coordinate set the primitives of glTF material gi (made into `made`) read: the one its textured slots
    /// name, or where they differ the base colour's (the first slot's), with one warning naming the material.
    int uvSetFor(int gi, const Material &made) {
        if (gi < 0) return 0;
        if (uvSetOf.empty()) uvSetOf.assign(m.materials.size(), -1);
        int &set = uvSetOf[size_t(gi)];
        if (set >= 0) return set;
        const std::vector<TextureSlot> slots = readSlots(gi, made);
        set = slots.empty() ? 0 : slots.front().texCoord;
        std::string sets;
        for (const TextureSlot &s : slots) sets += (sets.empty() ? "" : ", ") + slotName(s) + " " + std::to_string(s.texCoord);
        if (std::any_of(slots.begin(), slots.end(), [&](const TextureSlot &s) { return s.texCoord != set; }))
            out.warnings.push_back(fail.file + ": " + idx("/materials", size_t(gi)) + " ('" + made.name + "'): its textures name different texture coordinate sets (" +
                                   sets + "): all read TEXCOORD_" + std::to_string(set) + ", the " + slotName(slots.front()) + "'s (trc keeps one set per primitive)");
        return set;
    }

    /// The JSON path that names material gi's set `set` (for a primitive lacking TEXCOORD_set).
    std::string uvSetPath(int gi, const Material &made, int set) const {
        for (const TextureSlot &s : readSlots(gi, made))
            if (s.texCoord == set) return s.texCoordPath;
        return idx("/materials", size_t(gi));
    }

    /// The metallic-roughness model's diffuse, specular and alpha at each texel (docs/algorithms.md §7.6, §7.8), registered
    /// as textures under "#gltf/materials/N/..." and named in `j`: the base colour and metallic-roughness textures are read
    /// at the texel centres of the larger, so at equal sizes the baked values are the model's at each texel exactly.
    void bakeMetallicRoughness(int gi, const std::vector<double> &base, double metallic, double roughness, nlohmann::json &j) {
        const tinygltf::Material &g = m.materials[size_t(gi)];
        const tinygltf::PbrMetallicRoughness &pbr = g.pbrMetallicRoughness;
        const std::string at = idx("/materials", size_t(gi)) + "/pbrMetallicRoughness";
        TextureSampler baseSampler, mrSampler;
        std::shared_ptr<const Texture> baseTex, mrTex;
        const TextureSlot baseSlot = baseColorSlot(gi), mrSlot = metallicRoughnessSlot(gi);
        if (pbr.baseColorTexture.index >= 0) baseTex = slotTexture(baseSlot, TextureEncoding::Srgb, baseSampler);
        if (pbr.metallicRoughnessTexture.index >= 0) mrTex = slotTexture(mrSlot, TextureEncoding::Linear, mrSampler);
        const int w = std::max(baseTex ? baseTex->width() : 1, mrTex ? mrTex->width() : 1);
        const int h = std::max(baseTex ? baseTex->height() : 1, mrTex ? mrTex->height() : 1);
        const TextureSampler sampler = baseTex ? baseSampler : mrSampler; // the baked textures': the lead slot's wrap, filter and transform
        if (baseTex && mrTex && (baseSampler.wrapS != mrSampler.wrapS || baseSampler.wrapT != mrSampler.wrapT || baseSampler.filter != mrSampler.filter))
            out.warnings.push_back(fail.file + ": " + at + ": the base colour and metallic-roughness textures' samplers differ; both read with the base colour's");
        // Texel centres of the lead slot's image: each texture is read where the same surface point maps it, the other slot
        // through its transform after the inverse of the lead's (the identity where the two agree: then exact as before).
        baseSampler.transform.reset();
        if (baseTex && mrTex && baseSlot.transform != mrSlot.transform) {
            const UvTransform identity;
            mrSampler.transform = mrSlot.transform.value_or(identity).after(baseSlot.transform.value_or(identity).inverse());
            out.warnings.push_back(fail.file + ": " + at + ": the base colour and metallic-roughness textures' KHR_texture_transform differ: metallic-roughness is "
                                   "baked at the base colour's texels through the two transforms (exact while the base colour's transformed coordinates stay in [0, 1])");
        } else {
            mrSampler.transform.reset();
        }
        std::vector<Texel> diffuse, specular, alpha;
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const Point2f uv((float(x) + 0.5f) / float(w), (float(y) + 0.5f) / float(h));
                const Texel b = baseTex ? baseTex->sample(uv, baseSampler) : Texel(Texel::Ones());
                const Texel mr = mrTex ? mrTex->sample(uv, mrSampler) : Texel(Texel::Ones());
                const float mt = float(metallic) * mr[2], r = float(roughness) * mr[1];
                Texel d, s;
                for (int c = 0; c < 3; ++c) {
                    const float bc = float(base[size_t(c)]) * b[c];
                    // docs/algorithms.md §7.6: diffuse = base (1 - metallic), F0 = mix(0.04, base, metallic), alpha = roughness^2.
                    d[c] = bc * (1.0f - mt);
                    s[c] = 0.04f * (1.0f - mt) + bc * mt;
                }
                d[3] = s[3] = 1.0f;
                diffuse.push_back(d);
                specular.push_back(s);
                const float a = std::max(r * r, kGltfMinAlpha);
                alpha.push_back(Texel(a, a, a, 1.0f));
            }
        const std::string key = "#gltf" + idx("/materials", size_t(gi));
        auto entry = [&](const char *name, std::vector<Texel> &texels) {
            textures.add(key + "/" + name, std::make_shared<const Texture>(w, h, std::move(texels)));
            j[name] = {{"texture", key + "/" + name}, {"encoding", "linear"}};
            writeSamplerJson(sampler, j[name]);
        };
        entry("diffuse", diffuse);
        entry("specular", specular);
        entry("alpha", alpha);
    }

    /// An emissive texture (sRGB) scaling the emitter's radiance, registered as "#gltf/materials/N/emission" and named in `j`.
    void emissionTexture(int gi, nlohmann::json &j) {
        TextureSampler sampler;
        const std::string key = "#gltf" + idx("/materials", size_t(gi)) + "/emission";
        textures.add(key, slotTexture(emissiveSlot(gi), TextureEncoding::Srgb, sampler));
        j["radiance"] = {{"texture", key}, {"scale", j["radiance"]}};
        writeSamplerJson(sampler, j["radiance"]);
    }

    /// glTF's alpha mode as a cut-out: MASK removes the surface where base colour alpha (factor times texture) is
    /// below alphaCutoff (docs/algorithms.md §7.8); BLEND is rendered opaque, with a warning (trc has no transparency).
    std::optional<Cutout> cutoutOf(int gi, double alphaFactor) {
        const tinygltf::Material &g = m.materials[size_t(gi)];
        const std::string at = idx("/materials", size_t(gi));
        if (g.alphaMode == "BLEND") out.warnings.push_back(fail.file + ": " + at + "/alphaMode: BLEND rendered opaque (trc has no transparency)");
        if (g.alphaMode != "MASK") return std::nullopt;
        if (!(g.alphaCutoff >= 0.0 && g.alphaCutoff <= 1.0)) fail(at + "/alphaCutoff", "expected a number in [0, 1]");
        Cutout c;
        c.factor = float(alphaFactor);
        c.cutoff = float(g.alphaCutoff);
        if (g.pbrMetallicRoughness.baseColorTexture.index >= 0) c.texture = slotTexture(baseColorSlot(gi), TextureEncoding::Srgb, c.sampler);
        return c;
    }

    /// glTF's normalTexture (linear) with its scale; tangents come from the texture coordinates (docs/algorithms.md §7.8).
    NormalMap normalMapOf(int gi) {
        const TextureSlot slot = normalSlot(gi);
        NormalMap n;
        n.texture = slotTexture(slot, TextureEncoding::Linear, n.sampler);
        n.scale = float(m.materials[size_t(gi)].normalTexture.scale);
        if (!std::isfinite(n.scale)) fail(slot.at + "/scale", "expected a finite number");
        return n;
    }

    Material makeMaterial(int gi) {
        // glTF's default material: base colour 1, metallic 1, roughness 1, no emission.
        std::vector<double> base = {1, 1, 1, 1}, emissive = {0, 0, 0};
        double metallic = 1.0, roughness = 1.0, strength = 1.0;
        std::string name = "default", at = "/materials";
        if (gi >= 0) {
            const tinygltf::Material &g = m.materials[size_t(gi)];
            at = idx("/materials", size_t(gi));
            name = g.name.empty() ? "material" + std::to_string(gi) : g.name;
            const tinygltf::PbrMetallicRoughness &pbr = g.pbrMetallicRoughness;
            base = pbr.baseColorFactor;
            metallic = pbr.metallicFactor;
            roughness = pbr.roughnessFactor;
            emissive = g.emissiveFactor;
            auto unit = [&](const std::vector<double> &v, size_t n, const std::string &key) {
                if (v.size() != n) fail(at + key, "expected " + std::to_string(n) + " numbers");
                for (double x : v)
                    if (!(x >= 0.0 && x <= 1.0)) fail(at + key, "components must be in [0, 1] (got " + std::to_string(x) + ")");
            };
            unit(base, 4, "/pbrMetallicRoughness/baseColorFactor");
            unit({metallic}, 1, "/pbrMetallicRoughness/metallicFactor");
            unit({roughness}, 1, "/pbrMetallicRoughness/roughnessFactor");
            unit(emissive, 3, "/emissiveFactor");
            auto ext = g.extensions.find("KHR_materials_emissive_strength");
            if (ext != g.extensions.end() && ext->second.Has("emissiveStrength")) {
                const tinygltf::Value &v = ext->second.Get("emissiveStrength");
                strength = v.IsNumber() ? v.GetNumberAsDouble() : -1.0;
                if (!(strength >= 0.0 && std::isfinite(strength)))
                    fail(at + "/extensions/KHR_materials_emissive_strength/emissiveStrength", "expected a finite number >= 0");
            }
            // Ambient occlusion is what trc's light transport computes; a baked occlusion map would count it twice.
            if (g.occlusionTexture.index >= 0) out.warnings.push_back(fail.file + ": " + at + "/occlusionTexture: ignored (trc traces occlusion)");
        }
        nlohmann::json j;
        const Color3f radiance = Color3f(float(emissive[0]), float(emissive[1]), float(emissive[2])) * float(strength);
        if ((radiance > 0.0f).any()) {
            j = {{"type", "emitter"}, {"radiance", {radiance[0], radiance[1], radiance[2]}}};
            if (gi >= 0 && m.materials[size_t(gi)].emissiveTexture.index >= 0) emissionTexture(gi, j);
        } else {
            // docs/algorithms.md §7.6: the metallic-roughness model as trc's ggx.
            const float mt = float(metallic), a = std::max(float(roughness * roughness), kGltfMinAlpha);
            nlohmann::json diffuse = nlohmann::json::array(), specular = nlohmann::json::array();
            for (int c = 0; c < 3; ++c) {
                diffuse.push_back(float(base[size_t(c)]) * (1.0f - mt));
                specular.push_back(0.04f * (1.0f - mt) + float(base[size_t(c)]) * mt);
            }
            j = {{"type", "ggx"}, {"diffuse", diffuse}, {"specular", specular}, {"alpha", a}};
            if (gi >= 0 && (m.materials[size_t(gi)].pbrMetallicRoughness.baseColorTexture.index >= 0 ||
                            m.materials[size_t(gi)].pbrMetallicRoughness.metallicRoughnessTexture.index >= 0))
                bakeMetallicRoughness(gi, base, metallic, roughness, j);
        }
        const std::string type = j["type"];
        auto reader = factory.readers.find(type);
        if (reader == factory.readers.end()) fail(at, "the material table has no '" + type + "' material");
        Material mat = reader->second(JsonReader(j, fail.file, at), textures);
        if (gi >= 0) mat.cutout = cutoutOf(gi, base[3]);
        if (gi >= 0 && m.materials[size_t(gi)].normalTexture.index >= 0 && !mat.isEmitter()) mat.normalMap = normalMapOf(gi);
        mat.name = name;
        mat.type = type;
        return mat;
    }

    static constexpr float kGltfMinAlpha = 1e-3f;
    TextureLibrary textures; ///< the file's images, baked into material parameters

    // ---- Meshes

    bool morphWarned = false;

    /// The triangles of mesh `mi` with `bake` applied (normals by its inverse transpose).
    TriangleMesh readMesh(int mi, const std::string &where, const Matrix4d &bake) {
        if (mi < 0 || size_t(mi) >= m.meshes.size()) fail(where, "mesh " + std::to_string(mi) + " out of range (" + std::to_string(m.meshes.size()) + " meshes)");
        const tinygltf::Mesh &mesh = m.meshes[size_t(mi)];
        const std::string at = idx("/meshes", size_t(mi));
        const Matrix3d L = bake.topLeftCorner<3, 3>();
        const double det = L.determinant();
        if (!(std::abs(det) > 1e-12) || !std::isfinite(det)) fail(where, "the node's world transform is singular or not finite");
        const Matrix3d normalMatrix = L.inverse().transpose();
        const bool flip = det < 0.0; // a mirror: keep the counter-clockwise side the front
        TriangleMesh tm;
        bool anyNormals = false, allNormals = true, anyUvs = false;
        struct Part {
            std::vector<float> p, n, uv;
            std::vector<uint32_t> idx;
            int material;
        };
        std::vector<Part> parts;
        for (size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
            const tinygltf::Primitive &prim = mesh.primitives[pi];
            const std::string pat = idx(at + "/primitives", pi);
            if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1)
                fail(pat + "/mode", "mode " + std::to_string(prim.mode) + " is not supported (trc reads TRIANGLES, mode 4)");
            if (!prim.targets.empty() && !morphWarned) {
                out.warnings.push_back(fail.file + ": " + pat + "/targets: morph targets are ignored (the rest pose is rendered)");
                morphWarned = true;
            }
            auto pos = prim.attributes.find("POSITION");
            if (pos == prim.attributes.end()) fail(pat + "/attributes", "no POSITION");
            Part part;
            part.p = floats(pos->second, pat + "/attributes/POSITION", TINYGLTF_TYPE_VEC3, false);
            const size_t nv = part.p.size() / 3;
            auto nor = prim.attributes.find("NORMAL");
            if (nor != prim.attributes.end()) {
                part.n = floats(nor->second, pat + "/attributes/NORMAL", TINYGLTF_TYPE_VEC3, false);
                if (part.n.size() != part.p.size())
                    fail(pat + "/attributes/NORMAL", std::to_string(part.n.size() / 3) + " normals for " + std::to_string(nv) + " positions");
            }
            part.material = materialFor(prim.material, pat + "/material");
            const Material &made = out.materials[size_t(part.material)];
            const int set = uvSetFor(prim.material, made);
            const std::string texcoord = "TEXCOORD_" + std::to_string(set), tat = pat + "/attributes/" + texcoord;
            auto tex = prim.attributes.find(texcoord);
            if (tex == prim.attributes.end() && set > 0)
                fail(uvSetPath(prim.material, made, set), "names " + texcoord + ", which " + pat + "/attributes does not have");
            if (tex != prim.attributes.end()) {
                part.uv = floats(tex->second, tat, TINYGLTF_TYPE_VEC2, true);
                if (part.uv.size() / 2 != nv) fail(tat, std::to_string(part.uv.size() / 2) + " texture coordinates for " + std::to_string(nv) + " positions");
                for (float x : part.uv)
                    if (!std::isfinite(x)) fail(idx("/accessors", size_t(tex->second)), "a texture coordinate is not finite (" + tat + ")");
            }
            anyUvs = anyUvs || !part.uv.empty();
            anyNormals = anyNormals || !part.n.empty();
            allNormals = allNormals && !part.n.empty();
            if (prim.indices >= 0) {
                part.idx = indices(prim.indices, pat + "/indices");
                for (size_t e = 0; e < part.idx.size(); ++e)
                    if (part.idx[e] >= nv)
                        fail(idx("/accessors", size_t(prim.indices)), "index " + std::to_string(part.idx[e]) + " (element " + std::to_string(e) +
                                                                         ") is beyond the vertex count " + std::to_string(nv) + " (" + pat + "/indices)");
            } else {
                part.idx.resize(nv);
                for (size_t e = 0; e < nv; ++e) part.idx[e] = uint32_t(e);
            }
            if (part.idx.size() % 3 != 0)
                fail(prim.indices >= 0 ? idx("/accessors", size_t(prim.indices)) + "/count" : pat + "/attributes/POSITION",
                     std::to_string(part.idx.size()) + " vertices do not make whole triangles");
            parts.push_back(std::move(part));
        }
        if (anyNormals && !allNormals)
            out.warnings.push_back(fail.file + ": " + at + ": some primitives have no NORMAL: the whole mesh is flat shaded");
        for (const Part &part : parts) {
            const int first = int(tm.positions.size());
            for (size_t v = 0; v < part.p.size() / 3; ++v) {
                const Vector4d p = bake * Vector4d(part.p[3 * v], part.p[3 * v + 1], part.p[3 * v + 2], 1.0);
                tm.positions.push_back(p.head<3>().cast<float>());
                if (allNormals) {
                    const Vector3d n = normalMatrix * Vector3d(part.n[3 * v], part.n[3 * v + 1], part.n[3 * v + 2]);
                    // A zero normal in the file stays zero: the renderer then uses the geometric one.
                    tm.normals.push_back(n.norm() > 0.0 ? Normal3f(n.normalized().cast<float>()) : Normal3f(Normal3f::Zero()));
                }
                // A primitive without its TEXCOORD_n (n = 0) in a mesh with some reads (0, 0): its textures show their first texel.
                if (anyUvs) tm.uvs.push_back(part.uv.empty() ? Point2f(Point2f::Zero()) : Point2f(part.uv[2 * v], part.uv[2 * v + 1]));
            }
            for (size_t t = 0; t + 2 < part.idx.size(); t += 3) {
                Eigen::Vector3i tri(first + int(part.idx[t]), first + int(part.idx[t + 1]), first + int(part.idx[t + 2]));
                if (flip) std::swap(tri[1], tri[2]);
                tm.triangles.push_back(tri);
                tm.triangleMaterial.push_back(part.material);
                const float area = tm.area(tm.triangles.size() - 1);
                if (!(area > 0.0f) || !std::isfinite(area)) {
                    tm.triangles.pop_back();
                    tm.triangleMaterial.pop_back();
                    ++out.skippedDegenerateTriangles;
                }
            }
            for (const Point3f &p : tm.positions)
                if (!p.allFinite()) fail(where, "a vertex is not finite after the node's transform");
        }
        if (tm.triangles.empty()) fail(at, "no (non-degenerate) triangles");
        return tm;
    }

    /// The similarity nearest a matrix, or false when it is not one (shear, non-uniform scale, mirror).
    static bool toSimilarity(const Matrix4d &A, Similarity &s) {
        const Matrix3d L = A.topLeftCorner<3, 3>();
        const double det = L.determinant();
        if (!(det > 0.0) || !std::isfinite(det)) return false;
        const double scale = std::cbrt(det);
        const Matrix3d R = L / scale;
        if ((R.transpose() * R - Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-4) return false;
        s.translate = A.topRightCorner<3, 1>().cast<float>();
        s.rotation = Quaternionf(Eigen::Quaterniond(R).normalized().cast<float>());
        s.scale = float(scale);
        return true;
    }

    std::string nodeName(int n) const {
        const std::string &name = m.nodes[size_t(n)].name;
        return name.empty() ? "node" + std::to_string(n) : name;
    }

    std::set<std::string> objectNames;
    std::string uniqueName(const std::string &want, int n) {
        std::string name = want;
        if (objectNames.count(name)) name = want + "#" + std::to_string(n);
        for (int k = 2; objectNames.count(name); ++k) name = want + "#" + std::to_string(n) + "." + std::to_string(k);
        objectNames.insert(name);
        return name;
    }

    void readMeshNode(int n) {
        const tinygltf::Node &node = m.nodes[size_t(n)];
        const std::string at = idx("/nodes", size_t(n));
        Object obj;
        obj.name = uniqueName(nodeName(n), n);
        // The deepest animated node on the way from the root: what lies below it is baked into the vertices.
        std::vector<int> chain;
        for (int k = n; k >= 0; k = parent[size_t(k)]) chain.push_back(k);
        std::reverse(chain.begin(), chain.end());
        int deepest = -1;
        for (size_t i = 0; i < chain.size(); ++i)
            if (motion[size_t(chain[i])].any()) deepest = int(i);
        if (deepest < 0) {
            obj.mesh = readMesh(node.mesh, at + "/mesh", world(n, t0));
        } else {
            const int k = chain[size_t(deepest)];
            const bool scaleAnimated = motion[size_t(k)].channel[2] != nullptr;
            Matrix4d below = Matrix4d::Identity();
            if (!scaleAnimated) {
                Vector3d T, S;
                Eigen::Quaterniond R;
                trs(k, t0, T, R, S);
                below.topLeftCorner<3, 3>() = S.asDiagonal();
            }
            for (size_t i = size_t(deepest) + 1; i < chain.size(); ++i) below = below * local(chain[i], t0);
            obj.mesh = readMesh(node.mesh, at + "/mesh", below);
            const Matrix4d belowInv = below.inverse();
            for (int f = 0; f < out.frames; ++f) {
                const Matrix4d A = world(n, frameTime(f)) * belowInv;
                TransformKey key;
                key.frame = float(f);
                if (!toSimilarity(A, key.value)) {
                    for (int c : chain)
                        if (!motion[size_t(c)].scalePath.empty())
                            fail(motion[size_t(c)].scalePath, "animated scale makes node " + std::to_string(n) + "'s motion more than a similarity");
                    fail(at, "its animated transform is not a translation, rotation and uniform scale at frame " + std::to_string(f) +
                                 " (a non-uniform scale or shear of a node above an animated one)");
                }
                obj.track.keys.push_back(key);
            }
        }
        if (node.skin >= 0) out.warnings.push_back(fail.file + ": " + at + "/skin: skinning is not supported: the rest pose is rendered");
        out.objects.push_back(std::move(obj));
    }

    // ---- Lights

    /// A spot's pose at one frame: its node's world position, and the rotation that takes -Z to the node's -Z axis and
    /// +Y to its +Y axis made orthogonal to that (the node's rotation where it has no shear or non-uniform scale).
    bool spotPose(const Matrix4d &W, Similarity &pose) const {
        const Vector3d z = -(W.topLeftCorner<3, 3>() * Vector3d(0, 0, -1)), y0 = W.topLeftCorner<3, 3>() * Vector3d(0, 1, 0);
        if (!(z.norm() > 1e-12) || !z.allFinite()) return false;
        const Vector3d zn = z.normalized();
        Vector3d y = y0 - y0.dot(zn) * zn;
        if (!(y.norm() > 1e-9 * y0.norm()) || !y.allFinite()) y = zn.unitOrthogonal();
        Eigen::Matrix3d R;
        R.col(1) = y.normalized();
        R.col(2) = zn;
        R.col(0) = R.col(1).cross(zn);
        pose.translate = W.topRightCorner<3, 1>().cast<float>();
        pose.rotation = Quaternionf(Eigen::Quaterniond(R).normalized().cast<float>());
        return pose.translate.allFinite();
    }

    void readLight(int n, int li, const std::string &where) {
        if (li < 0 || size_t(li) >= m.lights.size()) fail(where, "light " + std::to_string(li) + " out of range (" + std::to_string(m.lights.size()) + " lights)");
        const tinygltf::Light &l = m.lights[size_t(li)];
        const std::string at = "/extensions/KHR_lights_punctual/lights/" + std::to_string(li);
        if (l.type != "point" && l.type != "spot") {
            out.warnings.push_back(fail.file + ": " + at + ": " + (l.type.empty() ? std::string("untyped") : l.type) +
                                   " light skipped (trc renders point and spot lights only)");
            return;
        }
        std::vector<double> color = l.color.empty() ? std::vector<double>{1, 1, 1} : l.color;
        if (color.size() != 3) fail(at + "/color", "expected 3 numbers");
        for (double c : color)
            if (!(c >= 0.0 && std::isfinite(c))) fail(at + "/color", "components must be finite and >= 0");
        if (!(l.intensity >= 0.0 && std::isfinite(l.intensity))) fail(at + "/intensity", "must be finite and >= 0");
        if (l.range != 0.0) out.warnings.push_back(fail.file + ": " + at + "/range: ignored (trc's lights have no range)");
        PointLight p;
        // Candela taken as W/sr, one to one (docs/scene-format.md, glTF).
        p.intensity = Color3f(float(color[0] * l.intensity), float(color[1] * l.intensity), float(color[2] * l.intensity));
        if (l.type == "spot") {
            const double inner = l.spot.innerConeAngle, outer = l.spot.outerConeAngle;
            if (!(outer > 0.0 && outer <= 0.5 * M_PI))
                fail(at + "/spot/outerConeAngle", "must be in (0, pi/2] radians (got " + std::to_string(outer) + ")");
            if (!(inner >= 0.0 && inner < outer))
                fail(at + "/spot/innerConeAngle", "must be in [0, outerConeAngle) = [0, " + std::to_string(outer) + ") radians (got " + std::to_string(inner) + ")");
            // glTF's cone angles are Mitsuba's beam width and cutoff angle (docs/algorithms.md §8.5).
            p.spot = SpotCone{-Vector3f::UnitZ(), float(inner), float(outer)};
        }
        if (!chainAnimated(n)) {
            const Matrix4d W = world(n, t0);
            p.position = W.topRightCorner<3, 1>().cast<float>();
            Similarity pose;
            if (p.spot) {
                if (!spotPose(W, pose)) fail(idx("/nodes", size_t(n)), "the spot light's transform is degenerate");
                p.spot->direction = pose.vector(-Vector3f::UnitZ()).normalized();
            }
        } else {
            for (int f = 0; f < out.frames; ++f) {
                TransformKey key;
                key.frame = float(f);
                const Matrix4d W = world(n, frameTime(f));
                if (p.spot) {
                    if (!spotPose(W, key.value)) fail(idx("/nodes", size_t(n)), "the spot light's transform is degenerate at frame " + std::to_string(f));
                } else {
                    key.value.translate = W.topRightCorner<3, 1>().cast<float>();
                }
                p.track.keys.push_back(key);
            }
        }
        if (!p.position.allFinite()) fail(idx("/nodes", size_t(n)), "the light's position is not finite");
        out.lights.push_back(p);
    }

    // ---- Default camera and light (docs/scene-format.md, "glTF")

    /// The centre and the bounding sphere's radius of the box around every vertex at frame 0.
    std::pair<Vector3f, float> frameZeroBounds() const {
        Eigen::AlignedBox3f box;
        for (const Object &o : out.objects) {
            const Similarity at = o.track.eval(0.0f);
            for (const Point3f &p : o.mesh.positions) box.extend(at.point(p));
        }
        if (box.isEmpty()) fail("/nodes", "the scene has no mesh for a default camera or light to frame");
        return {box.center(), 0.5f * box.diagonal().norm()};
    }

    static constexpr float kDefaultFovDegrees = 45.0f;

    /// The default camera's eye: on +Z from the bounds' centre, where a 45 degree field of view holds the bounding sphere,
    /// d = r / sin(fov / 2) (docs/scene-format.md, "glTF").
    Vector3f defaultEye(const Vector3f &centre, float radius) const {
        return centre + Vector3f(0.0f, 0.0f, std::max(radius, 1e-6f) / std::sin(0.5f * degToRad(kDefaultFovDegrees)));
    }

    std::string vec3Text(const Vector3f &v) const {
        char buf[128];
        std::snprintf(buf, sizeof buf, "(%.4g, %.4g, %.4g)", double(v.x()), double(v.y()), double(v.z()));
        return buf;
    }

    void addDefaultCamera() {
        const auto [centre, radius] = frameZeroBounds();
        CameraKey key;
        key.frame = 0.0f;
        key.eye = defaultEye(centre, radius);
        key.target = centre;
        key.up = Vector3f::UnitY();
        out.camera.keys = {key};
        out.width = out.height = 256; // square: the horizontal field of view is the vertical one
        out.fov = kDefaultFovDegrees;
        out.hasCamera = true;
        out.notes.push_back(fail.file + ": no perspective camera: added one at " + vec3Text(key.eye) + " looking down -Z at the bounds' centre " +
                            vec3Text(centre) + ", 45 degree field of view (--default-camera)");
    }

    void addDefaultLight() {
        const auto [centre, radius] = frameZeroBounds();
        PointLight p;
        p.position = defaultEye(centre, radius);
        // Irradiance 1 at the bounds' centre, I = d^2 (about the shipped scenes' 0.2 - 0.35 at their camera targets).
        p.intensity = Color3f::Constant((p.position - centre).squaredNorm());
        out.lights.push_back(p);
        out.notes.push_back(fail.file + ": no light and no emitter: added a white point light of " + std::to_string(p.intensity[0]) + " W/sr at " +
                            vec3Text(p.position) + ", the default camera's eye (--default-light)");
    }

    // ---- Camera

    bool cameraKey(int n, int f, CameraKey &key) const {
        const Matrix4d W = world(n, frameTime(f));
        key.frame = float(f);
        key.eye = W.topRightCorner<3, 1>().cast<float>();
        const Vector3d fwd = W.topLeftCorner<3, 3>() * Vector3d(0, 0, -1), up = W.topLeftCorner<3, 3>() * Vector3d(0, 1, 0);
        if (!(fwd.norm() > 1e-12) || !(up.norm() > 1e-12) || !key.eye.allFinite()) return false;
        key.target = key.eye + fwd.normalized().cast<float>();
        key.up = up.normalized().cast<float>();
        const Vector3f dir = (key.target - key.eye).normalized();
        return dir.allFinite() && dir.cross(key.up).norm() > 1e-6f;
    }

    void readCamera(int n) {
        const int ci = m.nodes[size_t(n)].camera;
        const tinygltf::Camera &c = m.cameras[size_t(ci)];
        const std::string at = idx("/cameras", size_t(ci)) + "/perspective";
        const double yfov = c.perspective.yfov, aspect = c.perspective.aspectRatio;
        if (!(yfov > 0.0 && yfov < kPi)) fail(at + "/yfov", "must be in (0, pi) radians (got " + std::to_string(yfov) + ")");
        if (!(aspect >= 0.0 && aspect < 1e4)) fail(at + "/aspectRatio", "must be > 0 (got " + std::to_string(aspect) + ")");
        const double a = aspect > 0.0 ? aspect : 1.0;
        if (aspect > 0.0) {
            out.height = 256;
            out.width = std::clamp(int(std::lround(256.0 * a)), 1, 16384);
        }
        out.fov = float(2.0 * std::atan(std::tan(0.5 * yfov) * a) * 180.0 / kPi);
        if (!(out.fov > 0.0f && out.fov < 180.0f)) fail(at + "/aspectRatio", "gives a horizontal field of view of " + std::to_string(out.fov) + " degrees");
        const int frames = chainAnimated(n) ? out.frames : 1;
        for (int f = 0; f < frames; ++f) {
            CameraKey key;
            if (!cameraKey(n, f, key)) fail(idx("/nodes", size_t(n)), "the camera's transform is degenerate at frame " + std::to_string(f));
            out.camera.keys.push_back(key);
        }
        out.hasCamera = true;
    }

    int pickCamera() const {
        for (int n : order) {
            const int ci = m.nodes[size_t(n)].camera;
            if (ci < 0) continue;
            const tinygltf::Camera &c = m.cameras[size_t(ci)];
            if (!options.camera.empty()) {
                if (c.name != options.camera && m.nodes[size_t(n)].name != options.camera) continue;
                if (c.type != "perspective") fail(idx("/cameras", size_t(ci)) + "/type", "camera '" + options.camera + "' is " + c.type + " (trc has perspective cameras only)");
                return n;
            }
            if (c.type == "perspective") return n;
        }
        return -1;
    }

    void run(bool requireCamera) {
        if (m.scenes.empty()) fail("/scenes", "the file has no scene");
        const int sceneIndex = m.defaultScene >= 0 ? m.defaultScene : 0;
        if (size_t(sceneIndex) >= m.scenes.size()) fail("/scene", "scene " + std::to_string(sceneIndex) + " out of range (" + std::to_string(m.scenes.size()) + " scenes)");
        readAnimations();
        readHierarchy(sceneIndex);
        for (int n : order) {
            const tinygltf::Node &node = m.nodes[size_t(n)];
            const std::string at = idx("/nodes", size_t(n));
            if (node.camera >= 0 && size_t(node.camera) >= m.cameras.size())
                fail(at + "/camera", "camera " + std::to_string(node.camera) + " out of range (" + std::to_string(m.cameras.size()) + " cameras)");
            if (node.mesh >= 0) readMeshNode(n);
            auto ext = node.extensions.find("KHR_lights_punctual");
            if (ext != node.extensions.end()) {
                const tinygltf::Value &li = ext->second.Get("light");
                if (!li.IsInt()) fail(at + "/extensions/KHR_lights_punctual/light", "expected a light index");
                readLight(n, li.GetNumberAsInt(), at + "/extensions/KHR_lights_punctual/light");
            }
        }
        const int cam = pickCamera();
        if (cam >= 0) readCamera(cam);
        else if (!options.camera.empty()) fail("/cameras", "no camera or camera node named '" + options.camera + "' in the scene");
        else if (requireCamera && options.defaultCamera) addDefaultCamera();
        else if (requireCamera) fail("/cameras", "the scene has no perspective camera (trc needs one to render a glTF file; --default-camera frames its bounds)");
        // Only a file that is the whole scene can be unlit: as an object of a JSON scene the scene's lights light it.
        const bool unlit = out.lights.empty() && std::none_of(out.materials.begin(), out.materials.end(), [](const Material &x) { return x.isEmitter(); });
        if (requireCamera && unlit && options.defaultLight) addDefaultLight();
        else if (requireCamera && unlit)
            out.warnings.push_back(fail.file + ": the scene has no point or spot light and no emissive material: it renders black (--default-light adds one)");
        if (out.skippedDegenerateTriangles > 0)
            out.warnings.push_back(fail.file + ": skipped " + std::to_string(out.skippedDegenerateTriangles) + " degenerate triangles");
    }
};

} // namespace

bool isGltfPath(const std::string &path) {
    const std::string ext = lowerExtension(path);
    return ext == ".gltf" || ext == ".glb";
}

GltfContent parseGltf(const std::string &bytes, const std::string &path, const MaterialFactory &materials, const SceneOptions &options,
                      bool requireCamera) {
    const Failer fail{path};
    if (!(options.fps > 0.0 && options.fps <= 1000.0)) throw InputError(path + ": fps must be in (0, 1000] (got " + std::to_string(options.fps) + ")");
    const bool binary = lowerExtension(path) == ".glb";
    const Container c = unpack(bytes, binary, fail);
    const DataUris uris = precheck(c, path, fail);

    tinygltf::TinyGLTF gltf;
    gltf.SetImageLoader(keepEncodedImage, nullptr);
    if (!uris.buffers.empty()) gltf.SetFsCallbacks(readerCallbacks(uris));
    const std::string &json = uris.buffers.empty() ? c.json : uris.json;
    tinygltf::Model model;
    std::string err, warn;
    const std::string base = directoryOf(path);
    const bool ok = binary ? gltf.LoadBinaryFromMemory(&model, &err, &warn, reinterpret_cast<const unsigned char *>(bytes.data()), unsigned(bytes.size()), base)
                           : gltf.LoadASCIIFromString(&model, &err, &warn, json.data(), unsigned(json.size()), base);
    if (!ok || !err.empty()) throw InputError(path + ": " + firstLine(err.empty() ? std::string("tinygltf could not read the file") : err));

    Loader loader(model, fail, materials, options);
    loader.out.contentHash = hashString(bytes);
    for (const tinygltf::Buffer &b : model.buffers)
        if (!uris.buffers.count(b.uri)) // a data URI's bytes are in the file's text, hashed above
            loader.out.contentHash = hashBytes(b.data.data(), b.data.size(), loader.out.contentHash);
    loader.run(requireCamera);
    return std::move(loader.out);
}

GltfContent loadGltf(const std::string &path, const MaterialFactory &materials, const SceneOptions &options, bool requireCamera) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path + ": cannot open glTF file");
    std::ostringstream bytes;
    bytes << in.rdbuf();
    if (in.bad()) throw InputError(path + ": cannot read glTF file");
    return parseGltf(bytes.str(), path, materials, options, requireCamera);
}

Scene gltfScene(const std::string &bytes, const std::string &path, const MaterialFactory &materials, const SceneOptions &options) {
    GltfContent g = parseGltf(bytes, path, materials, options, true);
    Scene scene;
    scene.path = path;
    scene.name = std::filesystem::path(path).stem().string();
    scene.frames = g.frames;
    scene.width = g.width;
    scene.height = g.height;
    scene.fov = g.fov;
    scene.camera = std::move(g.camera);
    scene.materials = std::move(g.materials);
    scene.objects = std::move(g.objects);
    scene.lights = std::move(g.lights);
    scene.warnings = std::move(g.warnings);
    scene.notes = std::move(g.notes);
    scene.skippedDegenerateTriangles = g.skippedDegenerateTriangles;
    scene.contentHash = g.contentHash;
    return scene;
}

} // namespace trc
