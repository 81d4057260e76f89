// Opt-in timing of the Embree queries Accel makes (single rays and packets), for
// `trc bench frame`: how many calls and how long inside them, per thread, summed on
// request. Off by default; off, a query pays one predictable branch on a relaxed
// atomic load. On, two time-stamp counter reads per query (rdtsc, about 11 ns each on
// the development machine against 29 ns for steady_clock) into the calling thread's own
// accumulator, which no other thread writes; totals() converts the ticks to seconds by
// the counter's rate (invariant TSC), measured once against steady_clock over 20 ms the
// first time there are ticks to convert.
#pragma once

#include <x86intrin.h>

#include <atomic>
#include <cstdint>

namespace trc {

/// Embree queries made while timing was on, summed over threads.
struct RayTimes {
    uint64_t intersect = 0; ///< closest-hit rays (one per rtcIntersect1 call, a packet's active rays)
    uint64_t occluded = 0;  ///< shadow rays (one per rtcOccluded1 call, a packet's active rays)
    double seconds = 0.0;   ///< time inside those calls, summed over threads (thread-seconds)

    uint64_t queries() const { return intersect + occluded; }
    /// What was counted between two totals (this one the later).
    RayTimes operator-(const RayTimes &earlier) const;
};

class RayTiming {
public:
    enum class Query { Intersect, Occluded };

    /// Turns the timer on or off for every thread (default off). Set it between frames, not during one.
    static void enable(bool on) { on_.store(on, std::memory_order_relaxed); }
    static bool enabled() { return on_.load(std::memory_order_relaxed); }

    /// The counts of every thread so far (they only grow). Exact when no query is in flight, e.g. after a
    /// frame; differences of two totals give what happened between them.
    static RayTimes totals();

    /// Runs `query` (one Embree call of `rays` rays: 1, or a packet's active ones), counting them and its time
    /// when the timer is on.
    template <class F> static void run(Query kind, F &&query, uint64_t rays = 1) {
        if (!enabled()) {
            query();
            return;
        }
        const uint64_t t0 = __rdtsc();
        query();
        record(kind, __rdtsc() - t0, rays);
    }

private:
    /// Adds `rays` queries of `ticks` time-stamp counter ticks in all to the calling thread's accumulator.
    static void record(Query kind, uint64_t ticks, uint64_t rays);

    static inline std::atomic<bool> on_{false};
};

} // namespace trc
