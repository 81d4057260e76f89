#include "radiance/temporal/journal.h"

#include "core/util/binary_io.h"
#include "radiance/temporal/record_store.h"

namespace trc {

namespace {

/// One store's part of a journal entry after pass 1 of frame t: the records made since the last entry (from
/// index `since`), then what frame t changed in the older ones: the radii in force at t of those alive at t
/// (neighbour clamping, from frame t on), the successors of those whose life ended at t, the lifespans and end
/// values change detection gave those alive at t, and the frames of their next updates (followed records).
template <class R> void writeStoreEntry(BinaryWriter &w, const Store<R> &store, size_t since, int t) {
    w.put(uint64_t(store.records.size() - since));
    for (size_t i = since; i < store.records.size(); ++i) store.records[i].write(w);
    std::vector<uint32_t> touched;
    for (size_t i = 0; i < since; ++i) {
        const Persistent<R> &p = store.records[i];
        if (p.aliveAt(t) || p.endsAt(t)) touched.push_back(uint32_t(i));
    }
    w.put(uint64_t(touched.size()));
    for (uint32_t i : touched) {
        const Persistent<R> &p = store.records[i];
        const typename Persistent<R>::Radii radii = p.radiiAt(t);
        w.put(i);
        w.put(radii.radius);
        w.put(radii.unclampedRadius);
        w.put(int32_t(p.successor));
        w.put(int32_t(p.n));
        w.put(int32_t(p.checkAt));
        w.put(uint8_t(p.end.has_value()));
        if (p.end) p.end->write(w);
    }
}

/// Replays one store's part of an entry; refuses updates of records it does not hold and successors outside the store.
template <class R> void readStoreEntry(BinaryReader &in, Store<R> &store, size_t objects, int t) {
    const size_t since = store.records.size();
    for (size_t n = in.count(1); n > 0; --n) store.records.push_back(Persistent<R>::read(in, objects));
    const size_t touched = in.count(20);
    for (size_t k = 0; k < touched; ++k) {
        const uint32_t i = in.get<uint32_t>();
        if (i >= since) in.fail("an update of record " + std::to_string(i) + " of " + std::to_string(since));
        Persistent<R> &p = store.records[i];
        const float radius = in.get<float>(), unclampedRadius = in.get<float>();
        p.setRadii(t, radius, unclampedRadius);
        p.successor = in.get<int32_t>();
        p.n = in.get<int32_t>();
        if (p.n < 1) in.fail("an update of record " + std::to_string(i) + " to lifespan " + std::to_string(p.n));
        p.checkAt = in.get<int32_t>();
        if (in.get<uint8_t>()) p.end = R::read(in);
    }
    for (size_t i = 0; i < store.records.size(); ++i)
        if (store.records[i].successor < -1 || store.records[i].successor >= int64_t(store.records.size()))
            in.fail("record " + std::to_string(i) + " has successor " + std::to_string(store.records[i].successor));
}

} // namespace

void writeTemporalJournal(TemporalState &state, int t, BinaryWriter &out) {
    TemporalSequence &seq = *state.sequence;
    out.put(int32_t(t));
    writeStoreEntry(out, seq.irradiance, state.journaled.irradiance, t);
    writeStoreEntry(out, seq.radiance, state.journaled.radiance, t);
    out.put(uint64_t(state.passOne.size() - state.journaled.passOne));
    for (size_t i = state.journaled.passOne; i < state.passOne.size(); ++i) state.passOne[i].write(out);
    state.journaled = {seq.irradiance.records.size(), seq.radiance.records.size(), state.passOne.size()};
}

void readTemporalJournal(BinaryReader &in, size_t objects, TemporalState &state) {
    state.sequence = std::make_shared<TemporalSequence>();
    while (!in.atEnd()) {
        const int t = in.get<int32_t>(); // the frame whose radii the entry sets
        readStoreEntry(in, state.sequence->irradiance, objects, t);
        readStoreEntry(in, state.sequence->radiance, objects, t);
        for (size_t n = in.count(1); n > 0; --n) state.passOne.push_back(TemporalFrameStats::read(in));
    }
    state.journaled = {state.sequence->irradiance.records.size(), state.sequence->radiance.records.size(), state.passOne.size()};
}

} // namespace trc
