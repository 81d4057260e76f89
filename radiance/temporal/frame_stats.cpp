#include "radiance/temporal/frame_stats.h"

#include "core/util/binary_io.h"

namespace trc {

void TemporalFrameStats::write(BinaryWriter &w) const {
    w.put(created);
    w.put(replaced);
    w.put(alive);
    w.put(expired);
    w.put(changeEnded);
    w.put(followEnded);
    w.put(updated);
    w.put(strataRetraced);
    w.put(strataReshaded);
    w.put(secondsFollow);
    w.put(embreeSecondsFollow);
    w.putVector(lifespanHistogram);
    w.put(neverExpire);
    w.put(secondsEstimate);
    w.put(secondsFrame);
    w.put(embreeSecondsEstimate);
    w.put(secondsChangeDetection);
    for (const Held &h : {heldIrradiance, heldRadiance}) {
        w.put(h.records);
        w.put(h.bytes);
    }
    cache.write(w);
}

TemporalFrameStats TemporalFrameStats::read(BinaryReader &in) {
    TemporalFrameStats s;
    in.get(s.created);
    in.get(s.replaced);
    in.get(s.alive);
    in.get(s.expired);
    in.get(s.changeEnded);
    in.get(s.followEnded);
    in.get(s.updated);
    in.get(s.strataRetraced);
    in.get(s.strataReshaded);
    in.get(s.secondsFollow);
    in.get(s.embreeSecondsFollow);
    s.lifespanHistogram = in.getVector<uint64_t>();
    in.get(s.neverExpire);
    in.get(s.secondsEstimate);
    in.get(s.secondsFrame);
    in.get(s.embreeSecondsEstimate);
    in.get(s.secondsChangeDetection);
    for (Held *h : {&s.heldIrradiance, &s.heldRadiance}) {
        in.get(h->records);
        in.get(h->bytes);
    }
    s.cache = CacheFrameStats::read(in);
    return s;
}

} // namespace trc
