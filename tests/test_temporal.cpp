// Temporal radiance caching: the lifespan formula and its hard cases.
#include "radiance/temporal.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

using namespace trc;

TEST_CASE("lifespan: Gautron et al.'s n = clamp(floor(a^t / |tau - 1|), 1, dt_max) and its hard cases", "[temporal][lifespan]") {
    CHECK(lifespan(0.01, 0.1, 20) == 10);
    CHECK(lifespan(0.03, 0.1, 20) == 3);
    CHECK(lifespan(0.2, 0.1, 20) == 1);   // changes faster than a^t in one frame: at least the frame of creation
    CHECK(lifespan(0.001, 0.1, 20) == 20); // capped at dt_max
    CHECK(lifespan(0.0, 0.1, 20) == 20);   // tau = 1 exactly: dt_max
    CHECK(lifespan(std::numeric_limits<double>::quiet_NaN(), 0.1, 20) == 1);
    CHECK(lifespan(HUGE_VAL, 0.1, 20) == 1);
    // temporalChange: the floor keeps dark records finite.
    const double f = 1e-3;
    CHECK(temporalChange(1.0, 1.0, f) == 0.0);
    CHECK(temporalChange(1.0, 1.1, f) == Approx(0.1 / (1.0 + f)));
    CHECK(temporalChange(0.0, 0.0, f) == 0.0);        // E(t) = 0 and E(t+1) = 0: dark stays dark, lifespan dt_max
    CHECK(lifespan(temporalChange(0.0, 0.0, f), 0.1, 20) == 20);
    CHECK(std::isfinite(temporalChange(0.0, 1.0, f))); // E(t) = 0, light arrives: huge change, lifespan 1
    CHECK(lifespan(temporalChange(0.0, 1.0, f), 0.1, 20) == 1);
    CHECK(temporalChange(1.0, 0.0, f) == Approx(1.0).epsilon(1e-2)); // E(t+1) = 0: the light goes away
    CHECK(lifespan(temporalChange(1.0, 0.0, f), 0.1, 20) == 1);
    // coefficientChange: relative L2 change.
    CHECK(coefficientChange({3.0f, 4.0f}, {3.0f, 4.0f}, 0.0) == 0.0);
    CHECK(coefficientChange({3.0f, 4.0f}, {3.0f, 4.5f}, 0.0) == Approx(0.1));
    CHECK(coefficientChange({0.0f, 0.0f}, {0.0f, 0.0f}, 0.0) == 0.0);
    CHECK(std::isfinite(coefficientChange({0.0f, 0.0f}, {1.0f, 0.0f}, 1e-6)));
}
