// Error metrics between a test image and a reference.
#pragma once

#include "core/image.h"

namespace trc {

struct ImageDiff {
    double rmse = 0.0;   ///< sqrt(mean over pixels and RGB channels of (a - b)^2)
    double relmse = 0.0; ///< mean over pixels of (Ya - Yb)^2 / (Yb^2 + 0.01), Y = luminance
    double mae = 0.0;    ///< mean over pixels and RGB channels of |a - b|
};

/// Per-pixel relative squared error of luminance, the relMSE summand.
inline double relativeSquaredError(const Color3f &a, const Color3f &b) {
    const double ya = luminance(a), yb = luminance(b);
    return (ya - yb) * (ya - yb) / (yb * yb + 0.01);
}

/// b is the reference. Both images must have the same size (checked by the caller).
ImageDiff compareImages(const Image &a, const Image &b);

/// A false-colour map of relativeSquaredError: log10 scale from 1e-4 (black)
/// through blue, red and yellow to 1 and above (white).
Image errorHeatmap(const Image &a, const Image &b);

} // namespace trc
