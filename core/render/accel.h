// Embree 3 ray tracing of a Scene at one frame. A scene where nothing moves is
// one world-space BVH; otherwise each object is its own Embree scene (built
// once, in model space) instanced with its transform at the current frame, so
// rigid animation only re-commits the top level. Every Embree query goes through
// RayTiming (core/render/ray_timing.h), which counts and times them when a benchmark turns it on.
#pragma once

#include "core/scene/ray.h"
#include "core/scene/scene.h"

#include <embree3/rtcore.h>

#include <vector>

namespace trc {

struct Hit {
    float t = 0.0f;
    Point3f p = Point3f::Zero();   ///< world-space hit point
    Normal3f ng = Normal3f::UnitZ(); ///< unit geometric normal (triangle winding / sphere outward)
    Normal3f ns = Normal3f::UnitZ(); ///< unit shading normal (interpolated vertex normals, else ng)
    uint32_t object = 0, prim = 0;
    Vector3f dpdu = Vector3f::Zero(); ///< world tangent along u on a normal-mapped triangle (zero elsewhere)
    Point2f uv = Point2f::Zero();    ///< texture coordinates (interpolated per vertex; a sphere's by its angles; else 0)
};

/// A sphere's texture coordinates at model-space unit normal n: (phi / 2 pi, theta / pi), as Mitsuba 3's sphere
/// (docs/algorithms.md §7.8).
Point2f sphereUv(const Vector3f &n);

class Accel {
public:
    explicit Accel(const Scene &scene);
    ~Accel();
    Accel(const Accel &) = delete;
    Accel &operator=(const Accel &) = delete;

    /// Places every object at time t (in frames) and rebuilds the top level.
    void setFrame(float t);
    float frame() const { return frame_; }

    /// Closest hit in (ray.tmin, ray.tmax).
    bool intersect(const Ray &ray, Hit &hit) const;
    /// Closest hit distance only (no hit record): Embree's raw rtcIntersect1, for benchmarks.
    bool intersectDistance(const Ray &ray, float &t) const;
    /// Any hit in (ray.tmin, ray.tmax).
    bool occluded(const Ray &ray) const;

    /// The closest hits of n rays at once, in packets of packetWidth() (docs/algorithms.md §8.6): found[i] says
    /// whether rays[i] hit, and hits[i] holds its hit when it did. The same hits as intersect() ray by ray.
    void intersect(const Ray *rays, size_t n, Hit *hits, uint8_t *found) const;
    /// Whether each of n rays is blocked (any hit in (tmin, tmax)), in packets of packetWidth(); ray i is at byte
    /// offset i * stride from the first (stride sizeof(Ray) for an array of rays, more for a member of a struct).
    void occluded(const Ray *rays, size_t n, size_t stride, uint8_t *blocked) const;
    /// The packet width: Embree's widest native packet on this CPU, 16 (AVX-512), 8 (AVX, AVX2) or 4 (SSE), asked at
    /// run time, unless setPacketWidth chose another.
    int packetWidth() const { return packetWidth_; }
    /// Traces packets of 4, 8 or 16 rays (Embree emulates a width the CPU lacks), for the tests and benchmarks that
    /// compare them.
    void setPacketWidth(int width);

    const Similarity &transform(size_t object) const { return transforms_[object]; }

    /// An object's placement at this frame as matrices, for the per-hit transforms.
    struct Placement {
        Matrix3f linear = Matrix3f::Identity();   ///< rotation * scale
        Matrix3f rotation = Matrix3f::Identity(); ///< for normals
        Vector3f translate = Vector3f::Zero();
        Point3f point(const Point3f &p) const { return linear * p + translate; }
    };
    const Placement &placement(size_t object) const { return placements_[object]; }
    /// The largest coordinate magnitude of the scene at this frame (>= a tiny
    /// positive value), the unit of offsetRayOrigin.
    float sceneScale() const { return sceneScale_; }
    /// World-space bounding box of the scene at this frame.
    const Eigen::AlignedBox3f &bounds() const { return bounds_; }
    const Scene &scene() const { return scene_; }
    /// Wall seconds the constructor spent building Embree's BVHs (geometry buffers, every commit, the first top level).
    double buildSeconds() const { return buildSeconds_; }

    /// An object with cut-out triangles and its scene: the user data of its Embree filter functions.
    struct CutoutGeometry {
        const Object *object;
        const Scene *scene;
    };

    /// What Embree reports of one closest hit: the ids and barycentrics fillHit turns into a Hit.
    struct EmbreeHit {
        unsigned geomID, instID, primID;
        float u, v, t;
    };

private:
    void fillHit(const EmbreeHit &eh, const Ray &ray, Hit &hit) const;
    template <int W> void intersectPackets(const Ray *rays, size_t n, Hit *hits, uint8_t *found) const;
    template <int W> void occludedPackets(const Ray *rays, size_t n, size_t stride, uint8_t *blocked) const;

    const Scene &scene_;
    RTCDevice device_ = nullptr;
    RTCScene top_ = nullptr;
    std::vector<RTCScene> prototypes_;
    std::vector<RTCGeometry> instances_; ///< per object; null when nothing moves
    std::vector<Similarity> transforms_, inverses_;
    std::vector<Placement> placements_;
    float frame_ = -1.0f, sceneScale_ = 1.0f;
    int packetWidth_ = 4;
    double buildSeconds_ = 0.0;
    bool committed_ = false; ///< the top level has been built once
    Eigen::AlignedBox3f bounds_;
    std::vector<CutoutGeometry> cutouts_; ///< reserved once: the filter functions hold pointers into it
};

} // namespace trc
