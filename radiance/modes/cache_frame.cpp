#include "radiance/modes/cache_frame.h"

#include "core/util/binary_io.h"

#include <algorithm>
#include <cmath>
#include "radiance/modes/placement.h"
#include "radiance/modes/shading.h"

namespace trc {

// trc's choice, measured (docs/algorithms.md §6.5): the finer the records (smaller a), the more of what noise
// remains is direct light and the records' own light samples.
int cacheLightSamples(float accuracy) { return std::clamp(int(std::lround(4.0f / accuracy)), 1, 16); }

const EnumNames<LookupRate> &lookupRateNames() {
    static const EnumNames<LookupRate> names("lookups", {{LookupRate::PerPixel, "per-pixel"}, {LookupRate::PerSample, "per-sample"}});
    return names;
}

void LookupCounters::write(BinaryWriter &w) const {
    irradiance.write(w);
    radiance.write(w);
    rotation.write(w);
    w.put(samplesIrradiance);
    w.put(samplesRadiance);
    w.put(samplesSampled);
    w.put(reused);
}

LookupCounters LookupCounters::read(BinaryReader &in) {
    LookupCounters c;
    c.irradiance = CacheLookups::read(in);
    c.radiance = CacheLookups::read(in);
    c.rotation = ShRotationCounters::read(in);
    in.get(c.samplesIrradiance);
    in.get(c.samplesRadiance);
    in.get(c.samplesSampled);
    in.get(c.reused);
    return c;
}

void CacheFrameStats::write(BinaryWriter &w) const {
    w.put(recordsCreated);
    w.put(radianceRecordsCreated);
    w.put(candidatesComputed);
    w.put(rejectedRecords);
    lookups.write(w);
    radianceTimes.write(w);
    w.put(pixels);
    w.put(secondsRecords);
    w.put(secondsShading);
    w.put(embreeSecondsRecords);
    w.put(embreeSecondsShading);
    recordRays.write(w);
}

CacheFrameStats CacheFrameStats::read(BinaryReader &in) {
    CacheFrameStats s;
    in.get(s.recordsCreated);
    in.get(s.radianceRecordsCreated);
    in.get(s.candidatesComputed);
    in.get(s.rejectedRecords);
    s.lookups = LookupCounters::read(in);
    s.radianceTimes = RadianceRecordTimes::read(in);
    in.get(s.pixels);
    in.get(s.secondsRecords);
    in.get(s.secondsShading);
    in.get(s.embreeSecondsRecords);
    in.get(s.embreeSecondsShading);
    s.recordRays = RayCounters::read(in);
    return s;
}

FrameResult renderCacheFrame(Accel &accel, int frame, const RenderSettings &rs, const CacheModeSettings &cs, const ShadingPlan &plan,
                             ProgressReporter *progress, CacheFrameStats &stats, FrameRecords *recordsOut) {
    accel.setFrame(float(frame));
    const Emitters emitters(accel);
    const Camera camera = frameCamera(accel.scene(), frame, rs);
    const FrameContext c{accel, emitters, camera, frame, rs, cs, plan};
    FrameCaches caches(accel.bounds(), cs);
    placeRecords(c, caches, stats);
    FrameResult result = shadeFrame(c, caches, progress, stats);
    if (recordsOut) {
        recordsOut->irradiance = caches.irradiance.records();
        recordsOut->radiance = caches.radiance.records();
    }
    return result;
}

} // namespace trc
