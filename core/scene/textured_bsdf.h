// Materials whose BSDF parameters vary over the surface (textures; docs/algorithms.md §7.8).
// core knows no BSDF, so a textured material is an interface brdf/ implements: at each surface
// point it builds the BSDF its textures give there, in storage the caller holds (pbrt-v4 builds
// its per-intersection BSDF in a scratch buffer; here the storage is a member of the shading point).
#pragma once

#include "core/scene/bsdf.h"

#include <cstddef>

namespace trc {

/// Room for one per-point BSDF; brdf/ checks at compile time that its BSDFs fit.
struct BsdfStorage {
    static constexpr size_t kBytes = 160;
    alignas(16) unsigned char bytes[kBytes];
};

class TexturedBsdf {
public:
    virtual ~TexturedBsdf() = default;
    /// The BSDF at texture coordinates uv, constructed in `storage`; the caller destroys it before reusing the storage.
    virtual const Bsdf *at(const Point2f &uv, BsdfStorage &storage) const = 0;
};

/// The BSDF at one surface point: the material's own, or the one its textures give there,
/// built in place. Copies rebuild theirs from the same texture coordinates, so they are equal.
class PointBsdf {
public:
    PointBsdf() = default;
    /// Becomes the BSDF of a material (`uniform`, or `textured` when not null) at texture coordinates uv.
    void bind(const Bsdf *uniform, const TexturedBsdf *textured, const Point2f &uv) {
        release();
        textured_ = textured;
        uv_ = uv;
        bsdf_ = textured ? textured->at(uv, storage_) : uniform;
    }
    PointBsdf(const PointBsdf &o) : textured_(o.textured_), uv_(o.uv_) { bsdf_ = textured_ ? textured_->at(uv_, storage_) : o.bsdf_; }
    PointBsdf &operator=(const PointBsdf &o) {
        if (this != &o) bind(o.bsdf_, o.textured_, o.uv_);
        return *this;
    }
    ~PointBsdf() { release(); }

    const Bsdf *get() const { return bsdf_; }
    const Bsdf &operator*() const { return *bsdf_; }
    const Bsdf *operator->() const { return bsdf_; }

private:
    void release() {
        if (textured_ && bsdf_) bsdf_->~Bsdf();
        bsdf_ = nullptr;
    }
    const TexturedBsdf *textured_ = nullptr;
    Point2f uv_ = Point2f::Zero();
    const Bsdf *bsdf_ = nullptr;
    BsdfStorage storage_;
};

} // namespace trc
