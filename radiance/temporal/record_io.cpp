// A record chain's link (Persistent<R>, radiance/temporal/record_store.h): its checkpoints and the bytes it takes.
#include "core/util/binary_io.h"
#include "radiance/temporal/record_store.h"

namespace trc {

template <class R> void Persistent<R>::write(BinaryWriter &w) const {
    born.write(w);
    at.write(w);
    w.put(pixel);
    w.put(uint8_t(moves));
    bornPose.write(w);
    w.put(int32_t(t0));
    w.put(int32_t(n));
    w.put(uint8_t(estimate.has_value()));
    if (estimate) estimate->write(w);
    w.put(int32_t(successor));
    view.write(w);
    w.put(uint8_t(end.has_value()));
    if (end) end->write(w);
    w.put(uint64_t(narrowed.size()));
    for (const Radii &r : narrowed) {
        w.put(int32_t(r.from));
        w.put(r.radius);
        w.put(r.unclampedRadius);
    }
    w.put(uint8_t(followed));
    w.put(int32_t(checkAt));
}

template <class R> Persistent<R> Persistent<R>::read(BinaryReader &in, size_t objects) {
    Persistent p;
    p.born = R::read(in);
    p.at = RecordPlacement::read(in, objects);
    in.get(p.pixel);
    p.moves = in.get<uint8_t>() != 0;
    p.bornPose = Similarity::read(in);
    p.t0 = in.get<int32_t>();
    p.n = in.get<int32_t>();
    if (p.n < 1) in.fail("a record with lifespan " + std::to_string(p.n));
    if (in.get<uint8_t>()) p.estimate = R::read(in);
    p.successor = in.get<int32_t>();
    p.view = RecordView::read(in);
    if (in.get<uint8_t>()) p.end = R::read(in);
    for (size_t k = in.count(12); k > 0; --k) {
        Radii r;
        r.from = in.get<int32_t>();
        in.get(r.radius);
        in.get(r.unclampedRadius);
        if (r.from <= (p.narrowed.empty() ? p.t0 : p.narrowed.back().from)) in.fail("radii narrowed at frame " + std::to_string(r.from) + " out of order");
        p.narrowed.push_back(r);
    }
    p.followed = in.get<uint8_t>() != 0;
    p.checkAt = in.get<int32_t>();
    return p;
}

namespace {

template <class T> size_t heap(const std::vector<T> &v) { return v.capacity() * sizeof(T); }
size_t heap(const IrradianceRecord &) { return 0; }
size_t heap(const RadianceRecord &r) { return heap(r.lambda) + heap(r.gradS) + heap(r.gradT); }
template <class T> size_t heap(const std::optional<T> &r) { return r ? heap(*r) : 0; }
size_t heap(const GatherTrace &g) {
    return heap(g.strata.dirs) + heap(g.strata.radiance) + heap(g.strata.distance) + heap(g.hits) + heap(g.direct) + heap(g.directTraced);
}

} // namespace

template <class R> size_t Persistent<R>::bytes() const {
    return sizeof(Persistent) + heap(born) + heap(estimate) + heap(end) + heap(view.samples) + heap(trace) + heap(narrowed) + heap(traceChanges);
}

template struct Persistent<IrradianceRecord>;
template struct Persistent<RadianceRecord>;

} // namespace trc
