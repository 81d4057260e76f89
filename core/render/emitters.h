// Light sources at one frame: area emitters (triangles and spheres with an
// emitter material) chosen in proportion to area times luminance, and point
// lights at their animated positions.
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

struct PointLightState {
    Point3f position;
    Color3f intensity;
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
        Point2f uv0, uv1, uv2;  ///< a triangle's texture coordinates (zero without any)
        Matrix3f toModel;       ///< a sphere's world-to-model rotation, for its texture coordinates
    };
    std::vector<Prim> prims_;
    std::vector<float> cdf_; ///< normalized, cdf_.back() == 1
    std::vector<std::pair<uint64_t, float>> pdfArea_; ///< (object<<32|prim) -> area density of choosing it, sorted
    std::vector<PointLightState> points_;
};

} // namespace trc
