#include "radiance/temporal/journal.h"

#include "core/util/binary_io.h"
#include "radiance/temporal/gather_update.h"
#include "radiance/temporal/record_store.h"

namespace trc {

namespace {

/// How a journal entry holds a new record's gather trace.
enum class TraceKind : uint8_t {
    None = 0,    ///< it has none (not followed, or nothing will update it)
    Whole = 1,   ///< every stratum (GatherTrace::write)
    Changes = 2  ///< the strata that differ from its predecessor's trace, field by field (an update's successor)
};

/// The changed strata of b, its fields as `changes` says (radiance/temporal/gather_update.h).
void writeChanges(BinaryWriter &w, const std::vector<TraceChange> &changes, const GatherTrace &b) {
    w.put(uint64_t(changes.size()));
    for (const TraceChange &c : changes) {
        const size_t i = c.index;
        w.put(c.index);
        w.put(c.fields);
        if (c.fields & kRadiance) w.putFixed(b.strata.radiance[i]);
        if (c.fields & kDistance) w.put(b.strata.distance[i]);
        if (c.fields & kHit) writeHit(w, b.hits[i]);
        if (c.fields & kDirect) w.putFixed(b.direct[i]);
        if (c.fields & kDirectTraced) w.putFixed(b.directTraced[i]);
        if (c.fields & kReshaded) w.putFixed(b.direct[i]);
    }
}

void readChanges(BinaryReader &in, GatherTrace &g, size_t objects) {
    for (size_t n = in.count(5); n > 0; --n) {
        const uint32_t i = in.get<uint32_t>();
        const uint8_t mask = in.get<uint8_t>();
        if (i >= g.hits.size()) in.fail("a change of stratum " + std::to_string(i) + " of " + std::to_string(g.hits.size()));
        if (mask & kRadiance) in.getFixed(g.strata.radiance[i]);
        if (mask & kDistance) in.get(g.strata.distance[i]);
        if (mask & kHit) g.hits[i] = readHit(in, objects);
        if (mask & kDirect) in.getFixed(g.direct[i]);
        if (mask & kDirectTraced) in.getFixed(g.directTraced[i]);
        if (mask & kReshaded) {
            Color3f now;
            in.getFixed(now);
            g.strata.radiance[i] = reshadedRadiance(g.strata.radiance[i], g.direct[i], now);
            g.direct[i] = now;
        }
    }
}

/// The record at index i's trace in a journal entry: none, whole, or, for an update's successor (which took its
/// predecessor's trace, at index j), as the strata the update changed.
template <class R> void writeTrace(BinaryWriter &w, const Store<R> &store, size_t i, int64_t j) {
    const Persistent<R> &p = store.records[i];
    if (p.trace.hits.empty()) {
        w.put(TraceKind::None);
        return;
    }
    if (j >= 0 && p.traceChanges) {
        w.put(TraceKind::Changes);
        w.put(int32_t(store.records[size_t(j)].id));
        writeChanges(w, *p.traceChanges, p.trace);
        return;
    }
    w.put(TraceKind::Whole);
    p.trace.write(w);
}

template <class R> void readTrace(BinaryReader &in, Store<R> &store, size_t i, size_t objects) {
    GatherTrace &g = store.records[i].trace;
    const TraceKind kind = in.get<TraceKind>();
    if (kind == TraceKind::None) return;
    if (kind == TraceKind::Whole) {
        g = GatherTrace::read(in, objects);
        return;
    }
    if (kind != TraceKind::Changes) in.fail("a gather trace of kind " + std::to_string(int(kind)));
    const int j = in.get<int32_t>();
    const uint32_t id = store.records[i].id;
    const Persistent<R> *from = store.find(j);
    if (!from || from->trace.hits.empty() || from->successor != int64_t(id))
        in.fail("record " + std::to_string(id) + "'s trace as changes from record " + std::to_string(j) + ", which holds none or is not its predecessor");
    g = from->trace;
    readChanges(in, g, objects);
}

/// The index in store.records of the first record of id `since` or later (those made since the last entry: the last ones).
template <class R> size_t firstMadeSince(const Store<R> &store, size_t since) {
    size_t i = store.records.size();
    while (i > 0 && store.records[i - 1].id >= since) --i;
    return i;
}

/// One store's part of a journal entry after pass 1 of frame t: the records made since the last entry (from
/// id `since`), each with its id, then what frame t changed in the older ones: the radii in force at t of those alive at t
/// (neighbour clamping, from frame t on), the successors of those whose life ended at t, the lifespans and end
/// values change detection gave those alive at t, and the frames of their next updates (followed records); then the
/// new records' gather traces (followed records, docs/algorithms.md §1.9): none, whole, or, for an update's successor,
/// the strata that differ from its predecessor's trace (for a re-shaded hit only its radiance and direct light).
template <class R> void writeStoreEntry(BinaryWriter &w, const Store<R> &store, size_t since, int t) {
    const size_t first = firstMadeSince(store, since);
    w.put(uint64_t(store.records.size() - first));
    for (size_t i = first; i < store.records.size(); ++i) {
        w.put(store.records[i].id);
        store.records[i].write(w);
    }
    std::vector<int64_t> predecessor(store.records.size() - first, -1); // of the new records (by index from `first`), an index
    for (size_t j = 0; j < store.records.size(); ++j)
        if (store.records[j].successor >= int64_t(since))
            predecessor[size_t(store.find(store.records[j].successor) - store.records.data()) - first] = int64_t(j);
    std::vector<uint32_t> touched;
    for (size_t i = 0; i < first; ++i)
        if (store.records[i].aliveAt(t) || store.records[i].endsAt(t)) touched.push_back(uint32_t(i));
    w.put(uint64_t(touched.size()));
    for (uint32_t i : touched) {
        const Persistent<R> &p = store.records[i];
        const typename Persistent<R>::Radii radii = p.radiiAt(t);
        w.put(p.id);
        w.put(radii.radius);
        w.put(radii.unclampedRadius);
        w.put(int32_t(p.successor));
        w.put(int32_t(p.n));
        w.put(int32_t(p.checkAt));
        w.put(uint8_t(p.end.has_value()));
        if (p.end) p.end->write(w);
    }
    // The new records' traces last, once the successors above say whose update each is.
    for (size_t i = first; i < store.records.size(); ++i) writeTrace(w, store, i, predecessor[i - first]);
}

/// Replays one store's part of an entry; refuses ids out of order, updates of records it does not hold and successors
/// not made.
template <class R> void readStoreEntry(BinaryReader &in, Store<R> &store, size_t objects, int t) {
    const size_t first = store.records.size();
    const uint32_t since = store.made;
    for (size_t n = in.count(5); n > 0; --n) {
        const uint32_t id = in.get<uint32_t>();
        if (id < store.made) in.fail("a record of id " + std::to_string(id) + " after one of id " + std::to_string(store.made - 1));
        store.made = id;
        store.add(Persistent<R>::read(in, objects));
        store.records.back().trace = GatherTrace();
    }
    const size_t touched = in.count(20);
    for (size_t k = 0; k < touched; ++k) {
        const uint32_t id = in.get<uint32_t>();
        Persistent<R> *p = id < since ? store.find(id) : nullptr;
        if (!p) in.fail("an update of record " + std::to_string(id) + ", which the records made before it do not hold");
        const float radius = in.get<float>(), unclampedRadius = in.get<float>();
        p->setRadii(t, radius, unclampedRadius);
        p->successor = in.get<int32_t>();
        p->n = in.get<int32_t>();
        if (p->n < 1) in.fail("an update of record " + std::to_string(id) + " to lifespan " + std::to_string(p->n));
        p->checkAt = in.get<int32_t>();
        if (in.get<uint8_t>()) p->end = R::read(in);
    }
    for (const Persistent<R> &p : store.records)
        if (p.successor < -1 || p.successor >= int64_t(store.made))
            in.fail("record " + std::to_string(p.id) + " has successor " + std::to_string(p.successor));
    for (size_t i = first; i < store.records.size(); ++i) readTrace(in, store, i, objects);
}

} // namespace

void writeTemporalJournal(TemporalState &state, int t, BinaryWriter &out) {
    TemporalSequence &seq = *state.sequence;
    out.put(int32_t(t));
    out.put(int32_t(state.retired));
    writeStoreEntry(out, seq.irradiance, state.journaled.irradiance, t);
    writeStoreEntry(out, seq.radiance, state.journaled.radiance, t);
    out.put(uint64_t(state.passOne.size() - state.journaled.passOne));
    for (size_t i = state.journaled.passOne; i < state.passOne.size(); ++i) state.passOne[i].write(out);
    state.journaled = {seq.irradiance.made, seq.radiance.made, state.passOne.size()};
}

void readTemporalJournal(BinaryReader &in, size_t objects, TemporalState &state) {
    state.sequence = std::make_shared<TemporalSequence>();
    while (!in.atEnd()) {
        const int t = in.get<int32_t>(); // the frame whose radii the entry sets
        state.retired = in.get<int32_t>();
        state.sequence->retire(state.retired); // what was dropped before the entry was written
        readStoreEntry(in, state.sequence->irradiance, objects, t);
        readStoreEntry(in, state.sequence->radiance, objects, t);
        state.sequence->dropTraces(t + 1); // what the next entry's changes start from, and the lives that go on
        for (size_t n = in.count(1); n > 0; --n) state.passOne.push_back(TemporalFrameStats::read(in));
    }
    state.journaled = {state.sequence->irradiance.made, state.sequence->radiance.made, state.passOne.size()};
}

} // namespace trc
