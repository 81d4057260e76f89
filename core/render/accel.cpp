#include "core/render/accel.h"

#include "core/render/ray_timing.h"
#include "core/util/timer.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

namespace trc {

// Embree reports errors through a C callback, which must not throw: an Embree
// error is an internal error (exit status 1).
static void embreeError(void *, RTCError code, const char *message) {
    std::fprintf(stderr, "trc: internal error: Embree error %d: %s\n", int(code), message ? message : "");
    std::_Exit(1);
}

/// True when some triangle of `obj` has a cut-out material.
static bool hasCutout(const Scene &scene, const Object &obj) {
    if (obj.isSphere) return false;
    for (int m : obj.mesh.triangleMaterial)
        if (scene.materials[size_t(m)].cutout) return true;
    return false;
}

/// Embree's intersection and occlusion filter for cut-out triangles: a candidate hit where the material's
/// coverage at the hit's texture coordinates is below its cutoff is no hit (docs/algorithms.md §7.8).
static void cutoutFilter(const RTCFilterFunctionNArguments *args) {
    const auto *c = static_cast<const Accel::CutoutGeometry *>(args->geometryUserPtr);
    const TriangleMesh &m = c->object->mesh;
    for (unsigned i = 0; i < args->N; ++i) {
        if (args->valid[i] != -1) continue;
        const unsigned prim = RTCHitN_primID(args->hit, args->N, i);
        const Material &mat = c->scene->materials[size_t(m.triangleMaterial[prim])];
        if (!mat.cutout) continue;
        if (mat.cutout->removes(m.uvAt(prim, RTCHitN_u(args->hit, args->N, i), RTCHitN_v(args->hit, args->N, i)))) args->valid[i] = 0;
    }
}

/// The Embree geometry of an object, in model space, or placed by `world` (static objects); `cutout`, when not null,
/// is the user data of its cut-out filter.
static RTCGeometry buildGeometry(RTCDevice device, const Object &obj, const Similarity &world, const Accel::CutoutGeometry *cutout) {
    RTCGeometry geom;
    if (obj.isSphere) {
        geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_SPHERE_POINT);
        float *v = static_cast<float *>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 4 * sizeof(float), 1));
        const Point3f c = world.point(obj.sphere.center);
        std::memcpy(v, c.data(), 3 * sizeof(float));
        v[3] = obj.sphere.radius * world.scale;
    } else {
        const TriangleMesh &m = obj.mesh;
        geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
        float *v = static_cast<float *>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), m.positions.size()));
        for (size_t i = 0; i < m.positions.size(); ++i) {
            const Point3f p = world.point(m.positions[i]);
            std::memcpy(v + 3 * i, p.data(), 3 * sizeof(float));
        }
        unsigned *idx = static_cast<unsigned *>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), m.triangles.size()));
        for (size_t i = 0; i < m.triangles.size(); ++i)
            for (int k = 0; k < 3; ++k) idx[3 * i + size_t(k)] = unsigned(m.triangles[i][k]);
        if (cutout) {
            rtcSetGeometryUserData(geom, const_cast<Accel::CutoutGeometry *>(cutout));
            rtcSetGeometryIntersectFilterFunction(geom, cutoutFilter);
            rtcSetGeometryOccludedFilterFunction(geom, cutoutFilter);
        }
    }
    rtcCommitGeometry(geom);
    return geom;
}

static RTCScene newScene(RTCDevice device) {
    RTCScene scene = rtcNewScene(device);
    rtcSetSceneFlags(scene, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_HIGH);
    return scene;
}

Accel::Accel(const Scene &scene) : scene_(scene) {
    device_ = rtcNewDevice(nullptr);
    if (!device_) throw std::runtime_error("cannot create Embree device");
    rtcSetDeviceErrorFunction(device_, embreeError, nullptr);
    packetWidth_ = rtcGetDeviceProperty(device_, RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED) ? 16
                   : rtcGetDeviceProperty(device_, RTC_DEVICE_PROPERTY_NATIVE_RAY8_SUPPORTED) ? 8
                                                                                              : 4;
    const Timer build;
    // A scene where nothing moves is one world-space BVH. Otherwise every object is its
    // own model-space scene, instanced with its transform at the current frame.
    // (Measured with trc bench pt: flattening the static cornell-box gives 1.3x the
    // rays/s of instancing, while sharing one BVH among the static objects of an
    // animated scene is slower than one instance per object.)
    bool anyAnimated = false;
    for (const Object &obj : scene.objects) anyAnimated = anyAnimated || obj.track.animated();
    // The top level holds the triangles themselves (robust traversal, as every geometry
    // scene) or only instances (default flags: robust mode slows instance traversal).
    top_ = anyAnimated ? rtcNewScene(device_) : newScene(device_);
    instances_.assign(scene.objects.size(), nullptr);
    cutouts_.reserve(scene.objects.size());
    for (size_t i = 0; i < scene.objects.size(); ++i) {
        const Object &obj = scene.objects[i];
        const CutoutGeometry *cutout = nullptr;
        if (hasCutout(scene, obj)) {
            cutouts_.push_back({&obj, &scene});
            cutout = &cutouts_.back();
        }
        if (!anyAnimated) {
            RTCGeometry geom = buildGeometry(device_, obj, obj.track.eval(0.0f), cutout);
            rtcAttachGeometryByID(top_, geom, unsigned(i));
            rtcReleaseGeometry(geom);
            continue;
        }
        RTCScene proto = newScene(device_);
        RTCGeometry geom = buildGeometry(device_, obj, Similarity(), cutout);
        rtcAttachGeometryByID(proto, geom, 0);
        rtcReleaseGeometry(geom);
        rtcCommitScene(proto);
        prototypes_.push_back(proto);
        RTCGeometry inst = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_INSTANCE);
        rtcSetGeometryInstancedScene(inst, proto);
        rtcSetGeometryTimeStepCount(inst, 1);
        rtcAttachGeometryByID(top_, inst, unsigned(i));
        instances_[i] = inst;
    }
    transforms_.resize(scene.objects.size());
    inverses_.resize(scene.objects.size());
    placements_.resize(scene.objects.size());
    setFrame(0.0f);
    buildSeconds_ = build.seconds();
}

Accel::~Accel() {
    for (RTCGeometry g : instances_)
        if (g) rtcReleaseGeometry(g);
    for (RTCScene s : prototypes_) rtcReleaseScene(s);
    if (top_) rtcReleaseScene(top_);
    if (device_) rtcReleaseDevice(device_);
}

void Accel::setFrame(float t) {
    if (t == frame_ && committed_) return;
    frame_ = t;
    if (committed_ && prototypes_.empty()) return; // nothing moves
    committed_ = true;
    for (size_t i = 0; i < instances_.size(); ++i) {
        transforms_[i] = scene_.objects[i].track.eval(t);
        inverses_[i] = transforms_[i].inverse();
        placements_[i].rotation = transforms_[i].rotation.toRotationMatrix();
        placements_[i].linear = placements_[i].rotation * transforms_[i].scale;
        placements_[i].translate = transforms_[i].translate;
        if (!instances_[i]) continue;
        float m[12];
        transforms_[i].toRowMajor3x4(m);
        rtcSetGeometryTransform(instances_[i], 0, RTC_FORMAT_FLOAT3X4_ROW_MAJOR, m);
        rtcCommitGeometry(instances_[i]);
    }
    rtcCommitScene(top_);
    RTCBounds b;
    rtcGetSceneBounds(top_, &b);
    bounds_ = instances_.empty() ? Eigen::AlignedBox3f(Point3f::Zero(), Point3f::Zero())
                                 : Eigen::AlignedBox3f(Point3f(b.lower_x, b.lower_y, b.lower_z), Point3f(b.upper_x, b.upper_y, b.upper_z));
    float scale = std::numeric_limits<float>::min() * 1e6f;
    if (!instances_.empty())
        for (float c : {b.lower_x, b.lower_y, b.lower_z, b.upper_x, b.upper_y, b.upper_z})
            if (std::isfinite(c)) scale = std::max(scale, std::abs(c));
    sceneScale_ = scale;
}

static RTCRayHit toEmbree(const Ray &ray) {
    RTCRayHit rh;
    rh.ray.org_x = ray.o.x();
    rh.ray.org_y = ray.o.y();
    rh.ray.org_z = ray.o.z();
    rh.ray.dir_x = ray.d.x();
    rh.ray.dir_y = ray.d.y();
    rh.ray.dir_z = ray.d.z();
    rh.ray.tnear = ray.tmin;
    rh.ray.tfar = ray.tmax;
    rh.ray.time = 0.0f;
    rh.ray.mask = 0xFFFFFFFFu;
    rh.ray.id = 0;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    return rh;
}

bool Accel::intersect(const Ray &ray, Hit &hit) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRayHit rh = toEmbree(ray);
    RayTiming::run(RayTiming::Query::Intersect, [&] { rtcIntersect1(top_, &ctx, &rh); });
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
    fillHit({rh.hit.geomID, rh.hit.instID[0], rh.hit.primID, rh.hit.u, rh.hit.v, rh.ray.tfar}, ray, hit);
    return true;
}

bool Accel::intersectDistance(const Ray &ray, float &t) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRayHit rh = toEmbree(ray);
    RayTiming::run(RayTiming::Query::Intersect, [&] { rtcIntersect1(top_, &ctx, &rh); });
    t = rh.ray.tfar;
    return rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
}

bool Accel::occluded(const Ray &ray) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRay r = toEmbree(ray).ray;
    RayTiming::run(RayTiming::Query::Occluded, [&] { rtcOccluded1(top_, &ctx, &r); });
    return r.tfar < 0.0f; // Embree sets tfar to -inf on a hit
}

namespace {

/// Embree's packet types and calls of width W (4, 8, 16).
template <int W> struct Packet;
template <> struct Packet<4> {
    using RayHit = RTCRayHit4;
    using Rays = RTCRay4;
    static void intersect(const int *valid, RTCScene s, RTCIntersectContext *c, RayHit &rh) { rtcIntersect4(valid, s, c, &rh); }
    static void occluded(const int *valid, RTCScene s, RTCIntersectContext *c, Rays &r) { rtcOccluded4(valid, s, c, &r); }
};
template <> struct Packet<8> {
    using RayHit = RTCRayHit8;
    using Rays = RTCRay8;
    static void intersect(const int *valid, RTCScene s, RTCIntersectContext *c, RayHit &rh) { rtcIntersect8(valid, s, c, &rh); }
    static void occluded(const int *valid, RTCScene s, RTCIntersectContext *c, Rays &r) { rtcOccluded8(valid, s, c, &r); }
};
template <> struct Packet<16> {
    using RayHit = RTCRayHit16;
    using Rays = RTCRay16;
    static void intersect(const int *valid, RTCScene s, RTCIntersectContext *c, RayHit &rh) { rtcIntersect16(valid, s, c, &rh); }
    static void occluded(const int *valid, RTCScene s, RTCIntersectContext *c, Rays &r) { rtcOccluded16(valid, s, c, &r); }
};

/// Lane i of a packet's rays: the same fields toEmbree sets for one ray.
template <class Rays> void setLane(Rays &r, int i, const Ray &ray) {
    r.org_x[i] = ray.o.x();
    r.org_y[i] = ray.o.y();
    r.org_z[i] = ray.o.z();
    r.dir_x[i] = ray.d.x();
    r.dir_y[i] = ray.d.y();
    r.dir_z[i] = ray.d.z();
    r.tnear[i] = ray.tmin;
    r.tfar[i] = ray.tmax;
    r.time[i] = 0.0f;
    r.mask[i] = 0xFFFFFFFFu;
    r.id[i] = unsigned(i);
    r.flags[i] = 0;
}

/// Loads rayAt(0), ..., rayAt(m - 1) into a packet's first m lanes; the others repeat the last ray and are masked off.
template <int W, class Rays, class RayAt> void loadPacket(Rays &r, int (&valid)[W], int m, RayAt &&rayAt) {
    for (int i = 0; i < W; ++i) {
        valid[i] = i < m ? -1 : 0;
        setLane(r, i, rayAt(std::min(i, m - 1)));
    }
}

} // namespace

template <int W> void Accel::intersectPackets(const Ray *rays, size_t n, Hit *hits, uint8_t *found) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    for (size_t b = 0; b < n; b += W) {
        const int m = int(std::min<size_t>(W, n - b));
        alignas(64) typename Packet<W>::RayHit rh;
        alignas(64) int valid[W];
        loadPacket(rh.ray, valid, m, [&](int i) -> const Ray & { return rays[b + size_t(i)]; });
        for (int i = 0; i < W; ++i) rh.hit.geomID[i] = rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
        RayTiming::run(RayTiming::Query::Intersect, [&] { Packet<W>::intersect(valid, top_, &ctx, rh); }, uint64_t(m));
        for (int i = 0; i < m; ++i) {
            found[b + size_t(i)] = rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID;
            if (found[b + size_t(i)])
                fillHit({rh.hit.geomID[i], rh.hit.instID[0][i], rh.hit.primID[i], rh.hit.u[i], rh.hit.v[i], rh.ray.tfar[i]}, rays[b + size_t(i)],
                        hits[b + size_t(i)]);
        }
    }
}

template <int W> void Accel::occludedPackets(const Ray *rays, size_t n, size_t stride, uint8_t *blocked) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    for (size_t b = 0; b < n; b += W) {
        const int m = int(std::min<size_t>(W, n - b));
        alignas(64) typename Packet<W>::Rays r;
        alignas(64) int valid[W];
        loadPacket(r, valid, m, [&](int i) -> const Ray & { return *reinterpret_cast<const Ray *>(reinterpret_cast<const char *>(rays) + (b + size_t(i)) * stride); });
        RayTiming::run(RayTiming::Query::Occluded, [&] { Packet<W>::occluded(valid, top_, &ctx, r); }, uint64_t(m));
        for (int i = 0; i < m; ++i) blocked[b + size_t(i)] = r.tfar[i] < 0.0f; // Embree sets tfar to -inf on a hit
    }
}

void Accel::setPacketWidth(int width) {
    if (width != 4 && width != 8 && width != 16) throw std::invalid_argument("packet width " + std::to_string(width) + " is not 4, 8 or 16");
    packetWidth_ = width;
}

void Accel::intersect(const Ray *rays, size_t n, Hit *hits, uint8_t *found) const {
    if (packetWidth_ == 16) intersectPackets<16>(rays, n, hits, found);
    else if (packetWidth_ == 8) intersectPackets<8>(rays, n, hits, found);
    else intersectPackets<4>(rays, n, hits, found);
}

void Accel::occluded(const Ray *rays, size_t n, size_t stride, uint8_t *blocked) const {
    if (packetWidth_ == 16) occludedPackets<16>(rays, n, stride, blocked);
    else if (packetWidth_ == 8) occludedPackets<8>(rays, n, stride, blocked);
    else occludedPackets<4>(rays, n, stride, blocked);
}

Point2f sphereUv(const Vector3f &n) {
    // (phi / 2 pi, theta / pi) of the model-space normal, as Mitsuba 3's sphere (docs/algorithms.md §7.8).
    const float phi = std::atan2(n.y(), n.x());
    return Point2f((phi < 0.0f ? phi + 2.0f * kPi : phi) * (0.5f * kInvPi), std::acos(std::clamp(n.z(), -1.0f, 1.0f)) * kInvPi);
}

void Accel::fillHit(const EmbreeHit &eh, const Ray &ray, Hit &hit) const {
    // Geometry in the top level (a static scene) carries the object index as its geomID.
    const uint32_t oi = eh.instID != RTC_INVALID_GEOMETRY_ID ? eh.instID : eh.geomID;
    const Object &obj = scene_.objects[oi];
    const Placement &pl = placements_[oi];
    hit.t = eh.t;
    hit.object = oi;
    hit.prim = eh.primID;
    if (obj.isSphere) {
        // Re-project onto the sphere in model space: exact normal, tighter point.
        const Point3f local = inverses_[oi].point(ray.o + hit.t * ray.d);
        Vector3f n = local - obj.sphere.center;
        const float len = n.norm();
        n = len > 0.0f ? Vector3f(n / len) : Vector3f::UnitZ();
        hit.p = pl.point(obj.sphere.center + obj.sphere.radius * n);
        hit.ng = hit.ns = pl.rotation * n;
        hit.uv = sphereUv(n);
        return;
    }
    const TriangleMesh &m = obj.mesh;
    const Eigen::Vector3i &tri = m.triangles[hit.prim];
    const float u = eh.u, v = eh.v, w = 1.0f - u - v;
    const Point3f &p0 = m.positions[tri[0]], &p1 = m.positions[tri[1]], &p2 = m.positions[tri[2]];
    hit.p = pl.point(w * p0 + u * p1 + v * p2);
    hit.ng = (pl.rotation * (p1 - p0).cross(p2 - p0)).normalized();
    hit.ns = hit.ng;
    hit.uv = m.uvAt(hit.prim, u, v);
    if (const auto &normalMap = scene_.materials[size_t(m.triangleMaterial[hit.prim])].normalMap; !m.uvs.empty() && normalMap) {
        // dp/du of the triangle: solve [e1 e2] = [dpdu dpdv] [d1 d2] (docs/algorithms.md §7.8), u the normal map's
        // transformed coordinate where its sampler maps uv (the tangent follows the image's u axis).
        const Eigen::Matrix2f uvMap = normalMap->sampler.transform ? normalMap->sampler.transform->linear : Eigen::Matrix2f::Identity();
        const Point2f d1 = uvMap * (m.uvs[tri[1]] - m.uvs[tri[0]]), d2 = uvMap * (m.uvs[tri[2]] - m.uvs[tri[0]]);
        const float det = d1.x() * d2.y() - d1.y() * d2.x();
        if (std::abs(det) > 1e-12f) hit.dpdu = pl.linear * (((p1 - p0) * d2.y() - (p2 - p0) * d1.y()) / det);
    }
    if (!m.normals.empty()) {
        const Vector3f n = w * m.normals[tri[0]] + u * m.normals[tri[1]] + v * m.normals[tri[2]];
        const float len = n.norm();
        if (len > 1e-6f && std::isfinite(len)) hit.ns = pl.rotation * (n / len);
    }
}

} // namespace trc
