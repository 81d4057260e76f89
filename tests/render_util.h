// Rendering helpers shared by the tests.
#pragma once

#include "core/renderer.h"
#include "core/threads.h"

namespace trc::test {

/// Small render settings: size x size (or w x h), spp samples, B bounces.
inline RenderSettings smallSettings(int w, int h, int spp, int bounces, uint64_t seed = 0) {
    RenderSettings rs;
    rs.width = w;
    rs.height = h;
    rs.spp = spp;
    rs.seed = seed;
    rs.pt.bounces = bounces;
    return rs;
}

/// Frame 0 of a scene in pt mode on `threads` threads.
inline Image renderPt(const Scene &scene, const RenderSettings &rs, int threads = 2) {
    RenderThreads t(threads);
    Accel accel(scene);
    return renderFrame(accel, 0, rs, nullptr).image;
}

} // namespace trc::test
