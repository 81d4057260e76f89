#include "core/render/ray_timing.h"

#include <chrono>
#include <deque>
#include <mutex>

namespace trc {

namespace {

/// One thread's counts. Only its thread writes them (load + store, no locked add); totals() reads them.
struct Accumulator {
    std::atomic<uint64_t> intersect{0}, occluded{0}, ticks{0};
};

/// Every thread's accumulator. They outlive their threads, so what a finished thread counted stays counted.
struct Registry {
    std::mutex mutex;
    std::deque<Accumulator> accumulators; ///< a deque never moves its elements
};

Registry &registry() {
    static Registry r;
    return r;
}

Accumulator &threadAccumulator() {
    thread_local Accumulator *mine = [] {
        Registry &r = registry();
        std::lock_guard<std::mutex> lock(r.mutex);
        return &r.accumulators.emplace_back();
    }();
    return *mine;
}

void addOwn(std::atomic<uint64_t> &counter, uint64_t amount) {
    counter.store(counter.load(std::memory_order_relaxed) + amount, std::memory_order_relaxed);
}

/// Time-stamp counter ticks per second, measured once against steady_clock over 20 ms.
double ticksPerSecond() {
    static const double rate = [] {
        const auto t0 = std::chrono::steady_clock::now();
        const uint64_t ticks0 = __rdtsc();
        auto t1 = t0;
        while (t1 - t0 < std::chrono::milliseconds(20)) t1 = std::chrono::steady_clock::now();
        return double(__rdtsc() - ticks0) / std::chrono::duration<double>(t1 - t0).count();
    }();
    return rate;
}

} // namespace

RayTimes RayTimes::operator-(const RayTimes &earlier) const {
    RayTimes d;
    d.intersect = intersect - earlier.intersect;
    d.occluded = occluded - earlier.occluded;
    d.seconds = seconds - earlier.seconds;
    return d;
}

RayTimes RayTiming::totals() {
    Registry &r = registry();
    std::lock_guard<std::mutex> lock(r.mutex);
    RayTimes t;
    uint64_t ticks = 0;
    for (const Accumulator &a : r.accumulators) {
        t.intersect += a.intersect.load(std::memory_order_relaxed);
        t.occluded += a.occluded.load(std::memory_order_relaxed);
        ticks += a.ticks.load(std::memory_order_relaxed);
    }
    t.seconds = ticks ? double(ticks) / ticksPerSecond() : 0.0;
    return t;
}

void RayTiming::record(Query kind, uint64_t ticks, uint64_t rays) {
    Accumulator &a = threadAccumulator();
    addOwn(kind == Query::Intersect ? a.intersect : a.occluded, rays);
    addOwn(a.ticks, ticks);
}

} // namespace trc
