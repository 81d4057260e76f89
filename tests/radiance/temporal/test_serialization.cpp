// Checkpoint serialization (core/util/binary_io.h): every type that goes into
// a checkpoint, written and read back, gives back every field exactly (each
// field holds its own non-default value, so a field that write or read skips
// fails), and every cut of its bytes is one InputError naming the file, never
// a crash. Reads refuse the values that would crash a resumed render.
#include "core/util/binary_io.h"
#include "core/util/error.h"
#include "radiance/temporal/record_store.h"
#include "radiance/temporal/gather_update.h"
#include "radiance/temporal/journal.h"

#include <catch2/catch.hpp>

using namespace trc;

namespace {

// The plain counters were once copied byte for byte: a field added to one of them must be written, read and
// compared here too (the sizes count their 8-byte fields).
static_assert(sizeof(RayCounters) == 3 * 8, "a new RayCounters field: write, read and compare it");
static_assert(sizeof(CacheLookups) == 4 * 8, "a new CacheLookups field: write, read and compare it");
static_assert(sizeof(ShRotationCounters) == 2 * 8, "a new ShRotationCounters field: write, read and compare it");
static_assert(sizeof(RadianceRecordTimes) == 2 * 8, "a new RadianceRecordTimes field: write, read and compare it");
static_assert(sizeof(LookupCounters) == 2 * sizeof(CacheLookups) + sizeof(ShRotationCounters) + 4 * 8, "a new LookupCounters field");
static_assert(sizeof(CacheFrameStats) == 5 * 8 + sizeof(LookupCounters) + sizeof(RadianceRecordTimes) + 4 * 8 + sizeof(RayCounters),
              "a new CacheFrameStats field: write, read and compare it");

/// Distinct values, one a call: no two fields of a sample hold the same value, and none its default.
struct Values {
    int k = 0;
    template <class T> T next() { return T(++k) + T(0.25); }
    template <class M> M fixed() {
        M m;
        for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = next<typename M::Scalar>();
        return m;
    }
    std::vector<float> floats(size_t n) {
        std::vector<float> v(n);
        for (float &x : v) x = next<float>();
        return v;
    }
};

// ---- Samples with every field set, and field-by-field comparisons.

RayCounters sample(Values &v, const RayCounters *) { return {v.next<uint64_t>(), v.next<uint64_t>(), v.next<uint64_t>()}; }
void checkSame(const RayCounters &a, const RayCounters &b) {
    CHECK(a.camera == b.camera);
    CHECK(a.shadow == b.shadow);
    CHECK(a.indirect == b.indirect);
}

Frame sample(Values &v, const Frame *) { return Frame{v.fixed<Vector3f>(), v.fixed<Vector3f>(), v.fixed<Vector3f>()}; }
void checkSame(const Frame &a, const Frame &b) {
    CHECK(a.s == b.s);
    CHECK(a.t == b.t);
    CHECK(a.n == b.n);
}

Similarity sample(Values &v, const Similarity *) {
    Similarity s;
    s.translate = v.fixed<Vector3f>();
    s.rotation.coeffs() = v.fixed<Eigen::Vector4f>();
    s.scale = v.next<float>();
    return s;
}
void checkSame(const Similarity &a, const Similarity &b) {
    CHECK(a.translate == b.translate);
    CHECK(a.rotation.coeffs() == b.rotation.coeffs());
    CHECK(a.scale == b.scale);
}

CacheLookups sample(Values &v, const CacheLookups *) { return {v.next<uint64_t>(), v.next<uint64_t>(), v.next<uint64_t>(), v.next<double>()}; }
void checkSame(const CacheLookups &a, const CacheLookups &b) {
    CHECK(a.lookups == b.lookups);
    CHECK(a.recordsUsed == b.recordsUsed);
    CHECK(a.fallbacks == b.fallbacks);
    CHECK(a.seconds == b.seconds);
}

RecordSupport sample(Values &v, const RecordSupport *) {
    RecordSupport r;
    r.p = v.fixed<Point3f>();
    r.n = v.fixed<Normal3f>();
    r.harmonicMeanDistance = v.next<float>();
    r.minHitDistance = v.next<float>();
    r.unclampedRadius = v.next<float>();
    r.radius = v.next<float>();
    r.rMin = v.next<float>();
    r.rMax = v.next<float>();
    return r;
}
void checkSame(const RecordSupport &a, const RecordSupport &b) {
    CHECK(a.p == b.p);
    CHECK(a.n == b.n);
    CHECK(a.harmonicMeanDistance == b.harmonicMeanDistance);
    CHECK(a.minHitDistance == b.minHitDistance);
    CHECK(a.unclampedRadius == b.unclampedRadius);
    CHECK(a.radius == b.radius);
    CHECK(a.rMin == b.rMin);
    CHECK(a.rMax == b.rMax);
}

IrradianceRecord sample(Values &v, const IrradianceRecord *) {
    IrradianceRecord r;
    static_cast<RecordSupport &>(r) = sample(v, (const RecordSupport *)nullptr);
    r.E = v.fixed<Color3f>();
    r.rotationalGradient = v.fixed<Eigen::Matrix3f>();
    r.translationalGradient = v.fixed<Eigen::Matrix3f>();
    return r;
}
void checkSame(const IrradianceRecord &a, const IrradianceRecord &b) {
    checkSame(static_cast<const RecordSupport &>(a), static_cast<const RecordSupport &>(b));
    CHECK((a.E == b.E).all());
    CHECK(a.rotationalGradient == b.rotationalGradient);
    CHECK(a.translationalGradient == b.translationalGradient);
}

RadianceRecord sample(Values &v, const RadianceRecord *) {
    RadianceRecord r;
    static_cast<RecordSupport &>(r) = sample(v, (const RecordSupport *)nullptr);
    r.frame = sample(v, (const Frame *)nullptr);
    r.order = 3;
    r.lambda = v.floats(27);
    r.gradS = v.floats(27);
    r.gradT = v.floats(27);
    return r;
}
void checkSame(const RadianceRecord &a, const RadianceRecord &b) {
    checkSame(static_cast<const RecordSupport &>(a), static_cast<const RecordSupport &>(b));
    checkSame(a.frame, b.frame);
    CHECK(a.order == b.order);
    CHECK(a.lambda == b.lambda);
    CHECK(a.gradS == b.gradS);
    CHECK(a.gradT == b.gradT);
}

constexpr size_t kObjects = 1000; ///< the scene the records' objects must fit

RecordPlacement sample(Values &v, const RecordPlacement *) {
    return {v.fixed<Point3f>(), v.fixed<Normal3f>(), v.fixed<Normal3f>(), v.next<float>(), uint32_t(v.next<int>())};
}
void checkSame(const RecordPlacement &a, const RecordPlacement &b) {
    CHECK(a.p == b.p);
    CHECK(a.n == b.n);
    CHECK(a.ng == b.ng);
    CHECK(a.footprint == b.footprint);
    CHECK(a.object == b.object);
}

template <class R> Persistent<R> sample(Values &v, const Persistent<R> *) {
    Persistent<R> p;
    p.born = sample(v, (const R *)nullptr);
    p.at = sample(v, (const RecordPlacement *)nullptr);
    p.pixel = v.next<uint64_t>();
    p.moves = true;
    p.bornPose = sample(v, (const Similarity *)nullptr);
    p.t0 = v.next<int>();
    p.n = v.next<int>();
    p.estimate = sample(v, (const R *)nullptr);
    p.successor = v.next<int>();
    p.view.view = Box3f(Point3f(v.next<float>(), v.next<float>(), v.next<float>()), Point3f(v.next<float>(), v.next<float>(), v.next<float>()));
    p.view.hits = Box3f(Point3f(v.next<float>(), v.next<float>(), v.next<float>()), Point3f(v.next<float>(), v.next<float>(), v.next<float>()));
    p.view.samples = {Point3f(v.next<float>(), v.next<float>(), v.next<float>()), Point3f(v.next<float>(), v.next<float>(), v.next<float>())};
    p.view.touched = v.next<uint64_t>();
    p.end = sample(v, (const R *)nullptr);
    p.narrowed = {{p.t0 + 1, v.next<float>(), v.next<float>()}, {p.t0 + 3, v.next<float>(), v.next<float>()}};
    p.followed = true;
    p.checkAt = v.next<int>();
    return p;
}
template <class R> void checkSame(const Persistent<R> &a, const Persistent<R> &b) {
    checkSame(a.born, b.born);
    checkSame(a.at, b.at);
    CHECK(a.pixel == b.pixel);
    CHECK(a.moves == b.moves);
    checkSame(a.bornPose, b.bornPose);
    CHECK(a.t0 == b.t0);
    CHECK(a.n == b.n);
    REQUIRE(a.estimate.has_value() == b.estimate.has_value());
    if (a.estimate) checkSame(*a.estimate, *b.estimate);
    CHECK(a.successor == b.successor);
    CHECK(a.view.view.min() == b.view.view.min());
    CHECK(a.view.view.max() == b.view.view.max());
    CHECK(a.view.hits.min() == b.view.hits.min());
    CHECK(a.view.hits.max() == b.view.hits.max());
    CHECK(a.view.samples == b.view.samples);
    CHECK(a.view.touched == b.view.touched);
    REQUIRE(a.end.has_value() == b.end.has_value());
    if (a.end) checkSame(*a.end, *b.end);
    REQUIRE(a.narrowed.size() == b.narrowed.size());
    for (size_t i = 0; i < a.narrowed.size(); ++i) {
        CHECK(a.narrowed[i].from == b.narrowed[i].from);
        CHECK(a.narrowed[i].radius == b.narrowed[i].radius);
        CHECK(a.narrowed[i].unclampedRadius == b.narrowed[i].unclampedRadius);
    }
    CHECK(a.followed == b.followed);
    CHECK(a.checkAt == b.checkAt);
}

/// A gather trace of 3 x 4 strata with every field set (hits on object 1, one miss).
GatherTrace sampleTrace(Values &v) {
    GatherTrace g;
    g.strata = HemisphereStrata(3, 4, StrataKind::UniformSolidAngle);
    const size_t n = g.strata.dirs.size();
    g.hits.resize(n);
    g.direct.resize(n);
    g.directTraced.resize(n);
    for (size_t i = 0; i < n; ++i) {
        g.strata.dirs[i] = v.fixed<Vector3f>();
        g.strata.radiance[i] = v.fixed<Color3f>() * 10.0f;
        g.strata.distance[i] = v.next<float>();
        g.hits[i] = Hit{v.next<float>(), v.fixed<Point3f>(), v.fixed<Normal3f>(), v.fixed<Normal3f>(), 1, v.next<uint32_t>()};
        g.direct[i] = v.fixed<Color3f>();
        g.directTraced[i] = v.fixed<Color3f>();
    }
    g.hits[n - 1] = Hit{std::numeric_limits<float>::infinity()};
    g.key = v.next<uint64_t>();
    return g;
}
void checkSame(const GatherTrace &a, const GatherTrace &b) {
    REQUIRE(a.hits.size() == b.hits.size());
    CHECK(a.strata.M == b.strata.M);
    CHECK(a.strata.N == b.strata.N);
    CHECK(a.strata.kind == b.strata.kind);
    CHECK(a.strata.dirs == b.strata.dirs);
    CHECK(a.key == b.key);
    size_t differing = 0;
    for (size_t i = 0; i < a.hits.size(); ++i) {
        const Hit &x = a.hits[i], &y = b.hits[i];
        const bool hitSame = (x.t == y.t || (std::isnan(x.t) && std::isnan(y.t))) && x.p == y.p && x.ng == y.ng && x.ns == y.ns && x.object == y.object &&
                             x.prim == y.prim;
        differing += !hitSame || (a.strata.radiance[i] != b.strata.radiance[i]).any() || a.strata.distance[i] != b.strata.distance[i] ||
                     (a.direct[i] != b.direct[i]).any() || (a.directTraced[i] != b.directTraced[i]).any();
    }
    CHECK(differing == 0);
}

ShRotationCounters sample(Values &v, const ShRotationCounters *) { return {v.next<uint64_t>(), v.next<double>()}; }
void checkSame(const ShRotationCounters &a, const ShRotationCounters &b) {
    CHECK(a.rotations == b.rotations);
    CHECK(a.seconds == b.seconds);
}

LookupCounters sample(Values &v, const LookupCounters *) {
    LookupCounters c;
    c.irradiance = sample(v, (const CacheLookups *)nullptr);
    c.radiance = sample(v, (const CacheLookups *)nullptr);
    c.rotation = sample(v, (const ShRotationCounters *)nullptr);
    c.samplesIrradiance = v.next<uint64_t>();
    c.samplesRadiance = v.next<uint64_t>();
    c.samplesSampled = v.next<uint64_t>();
    c.reused = v.next<uint64_t>();
    return c;
}
void checkSame(const LookupCounters &a, const LookupCounters &b) {
    checkSame(a.irradiance, b.irradiance);
    checkSame(a.radiance, b.radiance);
    checkSame(a.rotation, b.rotation);
    CHECK(a.samplesIrradiance == b.samplesIrradiance);
    CHECK(a.samplesRadiance == b.samplesRadiance);
    CHECK(a.samplesSampled == b.samplesSampled);
    CHECK(a.reused == b.reused);
}

RadianceRecordTimes sample(Values &v, const RadianceRecordTimes *) { return {v.next<double>(), v.next<double>()}; }
void checkSame(const RadianceRecordTimes &a, const RadianceRecordTimes &b) {
    CHECK(a.projection == b.projection);
    CHECK(a.gradients == b.gradients);
}

CacheFrameStats sample(Values &v, const CacheFrameStats *) {
    CacheFrameStats s;
    s.recordsCreated = v.next<uint64_t>();
    s.radianceRecordsCreated = v.next<uint64_t>();
    s.candidatesComputed = v.next<uint64_t>();
    s.rejectedRecords = v.next<uint64_t>();
    s.lookups = sample(v, (const LookupCounters *)nullptr);
    s.radianceTimes = sample(v, (const RadianceRecordTimes *)nullptr);
    s.pixels = v.next<uint64_t>();
    s.secondsRecords = v.next<double>();
    s.secondsShading = v.next<double>();
    s.embreeSecondsRecords = v.next<double>();
    s.embreeSecondsShading = v.next<double>();
    s.recordRays = sample(v, (const RayCounters *)nullptr);
    return s;
}
void checkSame(const CacheFrameStats &a, const CacheFrameStats &b) {
    CHECK(a.recordsCreated == b.recordsCreated);
    CHECK(a.radianceRecordsCreated == b.radianceRecordsCreated);
    CHECK(a.candidatesComputed == b.candidatesComputed);
    CHECK(a.rejectedRecords == b.rejectedRecords);
    checkSame(a.lookups, b.lookups);
    checkSame(a.radianceTimes, b.radianceTimes);
    CHECK(a.pixels == b.pixels);
    CHECK(a.secondsRecords == b.secondsRecords);
    CHECK(a.secondsShading == b.secondsShading);
    CHECK(a.embreeSecondsRecords == b.embreeSecondsRecords);
    CHECK(a.embreeSecondsShading == b.embreeSecondsShading);
    checkSame(a.recordRays, b.recordRays);
}

TemporalFrameStats sample(Values &v, const TemporalFrameStats *) {
    TemporalFrameStats s;
    s.created = v.next<uint64_t>();
    s.replaced = v.next<uint64_t>();
    s.alive = v.next<uint64_t>();
    s.expired = v.next<uint64_t>();
    s.changeEnded = v.next<uint64_t>();
    s.followEnded = v.next<uint64_t>();
    s.updated = v.next<uint64_t>();
    s.strataRetraced = v.next<uint64_t>();
    s.strataReshaded = v.next<uint64_t>();
    s.secondsFollow = v.next<double>();
    s.embreeSecondsFollow = v.next<double>();
    s.lifespanHistogram = {v.next<uint64_t>(), v.next<uint64_t>(), v.next<uint64_t>()};
    s.neverExpire = v.next<uint64_t>();
    s.secondsEstimate = v.next<double>();
    s.secondsFrame = v.next<double>();
    s.embreeSecondsEstimate = v.next<double>();
    s.secondsChangeDetection = v.next<double>();
    s.cache = sample(v, (const CacheFrameStats *)nullptr);
    return s;
}
void checkSame(const TemporalFrameStats &a, const TemporalFrameStats &b) {
    CHECK(a.created == b.created);
    CHECK(a.replaced == b.replaced);
    CHECK(a.alive == b.alive);
    CHECK(a.expired == b.expired);
    CHECK(a.changeEnded == b.changeEnded);
    CHECK(a.followEnded == b.followEnded);
    CHECK(a.updated == b.updated);
    CHECK(a.strataRetraced == b.strataRetraced);
    CHECK(a.strataReshaded == b.strataReshaded);
    CHECK(a.secondsFollow == b.secondsFollow);
    CHECK(a.embreeSecondsFollow == b.embreeSecondsFollow);
    CHECK(a.lifespanHistogram == b.lifespanHistogram);
    CHECK(a.neverExpire == b.neverExpire);
    CHECK(a.secondsEstimate == b.secondsEstimate);
    CHECK(a.secondsFrame == b.secondsFrame);
    CHECK(a.embreeSecondsEstimate == b.embreeSecondsEstimate);
    CHECK(a.secondsChangeDetection == b.secondsChangeDetection);
    checkSame(a.cache, b.cache);
}

// ---- Reading back.

template <class T> T readBack(BinaryReader &in, const T *) { return T::read(in); }
RecordPlacement readBack(BinaryReader &in, const RecordPlacement *) { return RecordPlacement::read(in, kObjects); }
template <class R> Persistent<R> readBack(BinaryReader &in, const Persistent<R> *) { return Persistent<R>::read(in, kObjects); }

template <class T> std::string bytesOf(const T &x) {
    BinaryWriter w;
    x.write(w);
    return w.bytes();
}

/// Reading `bytes` as a T throws an InputError "t.ckpt: corrupt checkpoint at byte N: ..." that contains `what`
/// (any other exception fails the test case).
template <class T> void checkFails(const std::string &bytes, const std::string &what) {
    BinaryReader in(bytes, "t.ckpt");
    try {
        readBack(in, (const T *)nullptr);
        FAIL_CHECK("read " << bytes.size() << " bytes without an error");
    } catch (const InputError &e) {
        CHECK_THAT(e.what(), Catch::Contains("t.ckpt: corrupt checkpoint at byte") && Catch::Contains(what));
    }
}

/// x written and read back is x, field by field, with nothing left over; every shorter prefix of its bytes is
/// one InputError.
template <class T> void checkRoundTrip(const T &x) {
    const std::string bytes = bytesOf(x);
    BinaryReader in(bytes, "t.ckpt");
    checkSame(x, readBack(in, &x));
    CHECK(in.atEnd());
    for (size_t cut = 0; cut < bytes.size(); ++cut) {
        INFO("the first " << cut << " of " << bytes.size() << " bytes");
        checkFails<T>(bytes.substr(0, cut), "");
    }
}

template <class T> void checkRoundTrip() {
    Values v;
    checkRoundTrip(sample(v, (const T *)nullptr));
}

/// Reading x's bytes fails with a message that contains `what`.
template <class T> void checkRefused(const T &x, const std::string &what) { checkFails<T>(bytesOf(x), what); }

} // namespace

TEST_CASE("serialization: the counters and statistics round-trip field by field", "[serialization]") {
    checkRoundTrip<RayCounters>();
    checkRoundTrip<CacheLookups>();
    checkRoundTrip<ShRotationCounters>();
    checkRoundTrip<LookupCounters>();
    checkRoundTrip<RadianceRecordTimes>();
    checkRoundTrip<CacheFrameStats>();
    checkRoundTrip<TemporalFrameStats>();
}

TEST_CASE("serialization: records, their placement and chains round-trip field by field", "[serialization]") {
    checkRoundTrip<Frame>();
    checkRoundTrip<Similarity>();
    checkRoundTrip<RecordSupport>();
    checkRoundTrip<IrradianceRecord>();
    checkRoundTrip<RadianceRecord>();
    checkRoundTrip<RecordPlacement>();
    checkRoundTrip<Persistent<IrradianceRecord>>();
    checkRoundTrip<Persistent<RadianceRecord>>();
    Values v;
    Persistent<RadianceRecord> noEstimate = sample(v, (const Persistent<RadianceRecord> *)nullptr);
    noEstimate.estimate.reset();
    noEstimate.end.reset();
    noEstimate.n = kNever;
    noEstimate.successor = -1;
    checkRoundTrip(noEstimate);
}

TEST_CASE("serialization: followed records' traces round-trip through the records journal, whole and as changes from their predecessor's",
          "[serialization][follow]") {
    // docs/algorithms.md §1.9: record 0 is gathered (its trace whole), record 1 is its update's successor: one stratum
    // traced again (every field new), one re-shaded (radiance L - D + D', written as D' alone), the rest as record 0's.
    Values v;
    TemporalState state;
    state.sequence = std::make_shared<TemporalSequence>();
    Store<RadianceRecord> &store = state.sequence->radiance;
    Persistent<RadianceRecord> p0 = sample(v, (const Persistent<RadianceRecord> *)nullptr);
    p0.moves = false;
    p0.t0 = 2;
    p0.n = 3;
    p0.successor = 1;
    p0.narrowed.clear();
    p0.trace = sampleTrace(v);
    Persistent<RadianceRecord> p1 = p0;
    p1.t0 = 5;
    p1.n = kNever;
    p1.successor = -1;
    p1.end.reset();
    // The update, applied in place to the trace the successor takes (docs/algorithms.md §1.10).
    StratumChange two{2, {}, true}, five{5, {}, false};
    two.now.radiance = v.fixed<Color3f>();
    two.now.distance = v.next<float>();
    two.now.hit = p0.trace.hits[2];
    two.now.hit.p = v.fixed<Point3f>();
    two.now.direct = v.fixed<Color3f>();
    const Color3f now = v.fixed<Color3f>();
    five.now.radiance = reshadedRadiance(p0.trace.strata.radiance[5], p0.trace.direct[5], now);
    five.now.distance = p0.trace.strata.distance[5];
    five.now.hit = p0.trace.hits[5];
    five.now.direct = now;
    UpdatedGather u;
    u.changes = {two, five};
    p1.traceChanges = u.applyTo(p1.trace);
    REQUIRE(p1.traceChanges->size() == 2);
    CHECK((*p1.traceChanges)[0].index == 2);
    CHECK((*p1.traceChanges)[0].fields == (kRadiance | kDistance | kHit | kDirect | kDirectTraced));
    CHECK((*p1.traceChanges)[1].index == 5);
    CHECK((*p1.traceChanges)[1].fields == kReshaded);
    CHECK((p1.trace.directTraced[2] == two.now.direct).all());
    CHECK((p1.trace.directTraced[5] == p0.trace.directTraced[5]).all()); // a re-shaded stratum keeps the direct light it was traced with
    store.add(Persistent<RadianceRecord>(p0));
    store.add(Persistent<RadianceRecord>(p1));
    BinaryWriter whole, chunked;
    writeTemporalJournal(state, 5, whole);
    state.journaled = {};
    std::string parts;
    size_t chunks = 0;
    BinaryWriter sink([&](const std::string &b) { parts += b, ++chunks; }, 64);
    writeTemporalJournal(state, 5, sink);
    sink.flush();
    CHECK(parts == whole.bytes()); // a journal entry handed out 64 bytes at a time is the same entry
    CHECK(chunks > 1);
    // The successor's trace is written as its two changed strata, not whole: the entry is shorter than two whole traces.
    BinaryWriter traces;
    p0.trace.write(traces);
    CHECK(whole.bytes().size() < bytesOf(p0).size() * 2 + traces.bytes().size() + 200);
    TemporalState back;
    BinaryReader in(whole.bytes(), "journal");
    readTemporalJournal(in, kObjects, back);
    REQUIRE(back.sequence->radiance.records.size() == 2);
    // Replaying drops the traces no frame after the entry's needs: record 0's life ended at 5, record 1's goes on.
    CHECK(back.sequence->radiance.records[0].trace.hits.empty());
    checkSame(back.sequence->radiance.records[1].trace, p1.trace);
    checkSame(back.sequence->radiance.records[1], p1);
}

TEST_CASE("serialization: a replayed journal drops the records its run had dropped, and keeps every id", "[serialization][memory]") {
    // docs/algorithms.md §1.10: record 0 lives at frame 0 only, record 1 over frames 0..4; after frame 1 is shaded the
    // run drops record 0, and frame 1's entry says so. The replay holds records 1 and 2 under their ids, and record 1's
    // successor (made at frame 5) keeps pointing at an id, not at a position.
    Values v;
    TemporalState state;
    state.sequence = std::make_shared<TemporalSequence>();
    Store<IrradianceRecord> &store = state.sequence->irradiance;
    for (int n : {1, 5}) {
        Persistent<IrradianceRecord> p = sample(v, (const Persistent<IrradianceRecord> *)nullptr);
        p.moves = false;
        p.t0 = 0;
        p.n = n;
        p.successor = -1;
        p.narrowed.clear();
        store.add(std::move(p));
    }
    BinaryWriter out;
    writeTemporalJournal(state, 0, out);
    state.retired = 1;
    state.sequence->retire(state.retired);
    REQUIRE(store.records.size() == 1);
    Persistent<IrradianceRecord> late = store.records[0];
    late.t0 = 1;
    late.n = 2;
    store.add(std::move(late));
    writeTemporalJournal(state, 1, out);
    TemporalState back;
    BinaryReader in(out.bytes(), "journal");
    readTemporalJournal(in, kObjects, back);
    const Store<IrradianceRecord> &replayed = back.sequence->irradiance;
    REQUIRE(replayed.records.size() == 2);
    CHECK(replayed.records[0].id == 1);
    CHECK(replayed.records[1].id == 2);
    CHECK(replayed.made == 3);
    CHECK(replayed.find(0) == nullptr);
    CHECK(replayed.find(2)->t0 == 1);
    CHECK(back.retired == 1);
    checkSame(replayed.records[0], store.records[0]);
}

TEST_CASE("serialization: reads refuse what would crash a resumed render", "[serialization]") {
    Values v;
    SECTION("an SH order out of range") {
        RadianceRecord r = sample(v, (const RadianceRecord *)nullptr);
        r.order = 31;
        checkRefused(r, "SH order 31 out of range");
    }
    SECTION("coefficients of another order") {
        RadianceRecord r = sample(v, (const RadianceRecord *)nullptr);
        r.gradT.pop_back();
        checkRefused(r, "a radiance record of order 3 with 26 values");
    }
    SECTION("an object the scene does not have") {
        RecordPlacement at = sample(v, (const RecordPlacement *)nullptr);
        at.object = uint32_t(kObjects);
        checkRefused(at, "a record on object 1000 of a scene with 1000");
    }
    SECTION("a lifespan below one frame") {
        Persistent<IrradianceRecord> p = sample(v, (const Persistent<IrradianceRecord> *)nullptr);
        p.n = 0;
        checkRefused(p, "a record with lifespan 0");
    }
    SECTION("radii narrowed at a frame not after the last") {
        Persistent<IrradianceRecord> p = sample(v, (const Persistent<IrradianceRecord> *)nullptr);
        p.narrowed[1].from = p.narrowed[0].from;
        checkRefused(p, "radii narrowed at frame " + std::to_string(p.narrowed[0].from) + " out of order");
    }
}
