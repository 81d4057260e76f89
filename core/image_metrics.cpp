#include "core/image_metrics.h"

namespace trc {

ImageDiff compareImages(const Image &a, const Image &b) {
    ImageDiff d;
    const size_t n = a.pixels.size();
    if (n == 0) return d;
    double se = 0.0, ae = 0.0, rel = 0.0;
    for (size_t i = 0; i < n; ++i) {
        for (int c = 0; c < 3; ++c) {
            const double diff = double(a.pixels[i][c]) - double(b.pixels[i][c]);
            se += diff * diff;
            ae += std::abs(diff);
        }
        rel += relativeSquaredError(a.pixels[i], b.pixels[i]);
    }
    d.rmse = std::sqrt(se / double(3 * n));
    d.mae = ae / double(3 * n);
    d.relmse = rel / double(n);
    return d;
}

Image errorHeatmap(const Image &a, const Image &b) {
    // Colour stops of the map at t = 0, 1/4, 1/2, 3/4, 1 (sRGB-ish display values, written linear).
    static const Color3f stops[5] = {Color3f(0, 0, 0), Color3f(0.05f, 0.1f, 0.8f), Color3f(0.85f, 0.1f, 0.1f), Color3f(1.0f, 0.9f, 0.1f),
                                     Color3f(1, 1, 1)};
    Image out(a.width, a.height);
    for (size_t i = 0; i < out.pixels.size(); ++i) {
        const double e = relativeSquaredError(a.pixels[i], b.pixels[i]);
        const float t = clamp(float((std::log10(std::max(e, 1e-12)) + 4.0) / 4.0), 0.0f, 1.0f) * 4.0f;
        const int k = std::min(3, int(t));
        out.pixels[i] = stops[k] + (t - float(k)) * (stops[k + 1] - stops[k]);
    }
    return out;
}

} // namespace trc
