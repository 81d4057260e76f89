// Light sources at one frame: area emitters (triangles and spheres with an
// emitter material) chosen in proportion to area times luminance, and point
// and spot lights at their animated positions (and a spot's direction).
#pragma once

#include "core/render/accel.h"

#include <vector>

namespace trc {

struct EmitterSample {
    Point3f p = Point3f::Zero();
    Normal3f n = Normal3f::UnitZ(); ///< the emitting side's normal
    Color3f radiance = Color3f::Zero();
    float pdfArea = 0.0f;            ///< density per unit area, selection included
};

/// Mitsuba 3's spot falloff (docs/algorithms.md §8.5): 1 within the beam width of the axis, (cutoff - theta) / (cutoff -
/// beam) from there to the cutoff angle, 0 beyond it.
struct SpotFalloff {
    float beam = 0.0f, cutoff = 0.0f;      ///< radians, 0 <= beam <= cutoff <= pi
    float cosBeam = 1.0f, cosCutoff = 1.0f;
    SpotFalloff() = default;
    SpotFalloff(float beamWidth, float cutoffAngle);
    /// The falloff at angle theta from the axis, given cos theta.
    float operator()(float cosTheta) const;
};

/// A point or spot light placed at one frame.
struct PointLightState {
    Point3f position;
    Color3f intensity;
    Vector3f axis = Vector3f::Zero(); ///< a spot's direction in world space (unit); zero for a point light
    SpotFalloff falloff;
    /// The share of the intensity sent along unit direction w (from the light): 1 for a point light.
    float toward(const Vector3f &w) const { return axis == Vector3f::Zero() ? 1.0f : falloff(axis.dot(w)); }
};

class Emitters {
public:
    /// Collects the emitters of accel's scene at accel's current frame.
    explicit Emitters(const Accel &accel);

    bool hasArea() const { return !prims_.empty(); }
    /// Samples a point on an area emitter; u picks the primitive and (u2) the point.
    EmitterSample sampleArea(float u, const Point2f &u2) const;
    /// Density per unit area of sampleArea choosing a point on (object, prim).
    float pdfArea(uint32_t object, uint32_t prim) const;
    const std::vector<PointLightState> &pointLights() const { return points_; }

private:
    /// One emitting primitive placed at this frame: a triangle (p0, e1, e2) or
    /// a sphere (p0 = centre, radius).
    struct Prim {
        uint32_t object, prim;
        bool sphere;
        Point3f p0;
        Vector3f e1, e2;
        Normal3f n; ///< triangle normal
        float radius, area;
        const Material *material;
        const TriangleMesh *mesh; ///< a triangle's mesh, for its texture coordinates
        Matrix3f toModel;       ///< a sphere's world-to-model rotation, for its texture coordinates
    };
    std::vector<Prim> prims_;
    std::vector<float> cdf_; ///< normalized, cdf_.back() == 1
    std::vector<std::pair<uint64_t, float>> pdfArea_; ///< (object<<32|prim) -> area density of choosing it, sorted
    std::vector<PointLightState> points_;
};

} // namespace trc
