#include "radiance/temporal/frame_stats.h"

#include "core/util/binary_io.h"

namespace trc {

void TemporalFrameStats::write(BinaryWriter &w) const {
    w.put(created);
    w.put(replaced);
    w.put(alive);
    w.put(expired);
    w.put(changeEnded);
    w.putVector(lifespanHistogram);
    w.put(neverExpire);
    w.put(secondsEstimate);
    w.put(secondsFrame);
    w.put(embreeSecondsEstimate);
    w.put(secondsChangeDetection);
    cache.write(w);
}

TemporalFrameStats TemporalFrameStats::read(BinaryReader &in) {
    TemporalFrameStats s;
    in.get(s.created);
    in.get(s.replaced);
    in.get(s.alive);
    in.get(s.expired);
    in.get(s.changeEnded);
    s.lifespanHistogram = in.getVector<uint64_t>();
    in.get(s.neverExpire);
    in.get(s.secondsEstimate);
    in.get(s.secondsFrame);
    in.get(s.embreeSecondsEstimate);
    in.get(s.secondsChangeDetection);
    s.cache = CacheFrameStats::read(in);
    return s;
}

} // namespace trc
