// Unidirectional path tracing with next-event estimation (the `pt` mode).
#pragma once

#include "core/shading.h"

namespace trc {

struct PathTracerSettings {
    /// Indirect bounces: 0 = direct light only (Mitsuba max_depth = bounces + 2). Default 3.
    int bounces = 3;
    /// Russian roulette starts at this bounce (never before bounce 5). Default 5.
    int rrDepth = 5;
};

/// Radiance along a camera ray. Emitters seen directly contribute their
/// radiance; every later vertex gets direct light by next-event estimation and
/// continues along a cosine-distributed direction (BSDF eval weights).
Color3f tracePath(const Accel &accel, const Emitters &emitters, const PathTracerSettings &settings, Ray ray, PCG32 &rng,
                  RayCounters &rays);

} // namespace trc
