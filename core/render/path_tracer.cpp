#include "core/render/path_tracer.h"

#include <optional>

namespace trc {

const EnumNames<PathBatching> &pathBatchingNames() {
    static const EnumNames<PathBatching> names("path batching", {{PathBatching::Single, "single"}, {PathBatching::Waves, "waves"}});
    return names;
}

namespace {

/// The BSDF sample that continues a path from sp, and its ray.
struct Continuation {
    Ray ray;
    Color3f weight;
    float pdf;
};

/// Draws the sample that continues the path from sp at `depth`; none where the path ends there: a failed sample, a
/// direction below the geometric surface, or the last vertex without MIS (where it would only look for emitters).
std::optional<Continuation> continuation(const ShadingPoint &sp, const PathTracerSettings &settings, int depth, float sceneScale, PCG32 &rng) {
    const float uLobe = rng.nextFloat();
    const Point2f u(rng.nextFloat(), rng.nextFloat());
    const BsdfSample bs = sp.bsdf->sample(sp.woLocal, u, uLobe);
    if (!bs.valid()) return std::nullopt;
    const Vector3f wi = sp.frame.toWorld(bs.wi);
    if (wi.dot(sp.ng) <= 0.0f) return std::nullopt;
    if (depth >= settings.bounces && !settings.mis) return std::nullopt;
    return Continuation{Ray(sp.spawnOrigin(wi, sceneScale), wi), bs.weight, bs.pdf};
}

/// At the continuation's hit `next` (throughput already multiplied by its weight): an emitter adds its emission,
/// MIS-weighted against light sampling, and ends the path (emitters reflect nothing); the last vertex ends it;
/// from rrDepth on Russian roulette may. True where the path goes on from next.
bool arrive(const Emitters &emitters, const PathTracerSettings &settings, int depth, const Continuation &c, const ShadingPoint &next,
            Color3f &throughput, Color3f &L, PCG32 &rng) {
    if (next.material->isEmitter()) {
        if (settings.mis) {
            const float cosLight = next.hit.ng.dot(-c.ray.d);
            const float pdfLight = areaToSolidAngle(emitters.pdfArea(next.hit.object, next.hit.prim), next.hit.t * next.hit.t, cosLight);
            L += throughput * emitted(next) * powerHeuristic(c.pdf, float(settings.lightSamples) * pdfLight);
        }
        return false;
    }
    if (depth >= settings.bounces) return false;
    if (depth + 1 >= settings.rrDepth) {
        const float q = std::min(0.95f, throughput.maxCoeff());
        if (rng.nextFloat() >= q) return false;
        throughput /= q;
    }
    return true;
}

} // namespace

Color3f radianceAt(const Accel &accel, const Emitters &emitters, const PathTracerSettings &settings, const ShadingPoint &at, bool countEmission,
                   PCG32 &rng, RayCounters &rays, FirstDirect *first) {
    Color3f L = Color3f::Zero(), throughput = Color3f::Ones();
    if (at.material->isEmitter()) {
        // Only the first hit counts emission in full; later vertices add it MIS-weighted (arrive).
        if (countEmission) L += emitted(at);
        return L;
    }
    ShadingPoint sp = at; // the vertex being shaded; at the loop's end the next one
    Hit hit;
    for (int depth = 0;; ++depth) {
        if (depth == 0 && first) {
            first->value = directLight(accel, emitters, sp, settings.mis, settings.lightSamples, first->rng, rays);
            L += first->value; // throughput is 1 at the first hit
        } else {
            L += throughput * directLight(accel, emitters, sp, settings.mis, settings.lightSamples, rng, rays);
        }
        const std::optional<Continuation> c = continuation(sp, settings, depth, accel.sceneScale(), rng);
        if (!c) break;
        throughput *= c->weight;
        ++rays.indirect;
        if (!accel.intersect(c->ray, hit)) break;
        // The next vertex, shaded once: here for its emission, at the loop's top for what it reflects.
        const ShadingPoint next = makeShadingPoint(accel.scene(), hit, -c->ray.d);
        if (!arrive(emitters, settings, depth, *c, next, throughput, L, rng)) break;
        sp = next;
    }
    return L;
}

void radianceBatch(const Accel &accel, const Emitters &emitters, const PathTracerSettings &settings, bool countEmission, SampleBatch &batch, Color3f *L,
                   RayCounters &rays) {
    // Every path of the batch advances one vertex per wave: its light samples and its continuation are drawn as
    // radianceAt draws them, then all the wave's shadow rays and all its continuation rays are traced in packets
    // (docs/algorithms.md §8.6). Each path keeps its own generator, so a path's numbers and sums are radianceAt's.
    // A path's vertex lives in its sample's batch.points entry, overwritten as it moves on.
    std::vector<size_t> paths, next; // the samples whose paths go on
    std::vector<Color3f> throughput(batch.size(), Color3f::Ones());
    for (size_t i = 0; i < batch.size(); ++i) {
        L[i] = Color3f::Zero();
        if (!batch.found[i]) continue;
        if (!batch.points[i].material->isEmitter()) paths.push_back(i);
        else if (countEmission) L[i] += emitted(batch.points[i]);
    }
    std::vector<LightCandidate> candidates;
    std::vector<size_t> candidateEnd;
    std::vector<std::optional<Continuation>> continuations;
    std::vector<Ray> pathRays;
    std::vector<uint8_t> blocked, found;
    std::vector<Hit> hits;
    for (int depth = 0; !paths.empty(); ++depth) {
        candidates.clear();
        candidateEnd.clear();
        continuations.clear();
        const bool firstVertex = depth == 0 && !batch.firsts.empty(); // its light samples come from the FirstDirect streams
        for (size_t s : paths) {
            directLightCandidates(accel, emitters, batch.points[s], settings.mis, settings.lightSamples, firstVertex ? batch.firsts[s].rng : batch.rngs[s],
                                  candidates);
            candidateEnd.push_back(candidates.size());
            continuations.push_back(continuation(batch.points[s], settings, depth, accel.sceneScale(), batch.rngs[s]));
        }
        blocked.assign(candidates.size(), 0);
        if (!candidates.empty()) accel.occluded(&candidates[0].shadow, candidates.size(), sizeof(LightCandidate), blocked.data());
        rays.shadow += candidates.size();
        pathRays.clear();
        for (size_t k = 0, j = 0; k < paths.size(); ++k) {
            const size_t s = paths[k];
            Color3f direct = Color3f::Zero();
            for (; j < candidateEnd[k]; ++j)
                if (!blocked[j]) direct += candidates[j].value;
            if (firstVertex) {
                batch.firsts[s].value = direct;
                L[s] += direct; // throughput is 1 at the first hit
            } else {
                L[s] += throughput[s] * direct;
            }
            if (!continuations[k]) continue;
            throughput[s] *= continuations[k]->weight;
            pathRays.push_back(continuations[k]->ray);
        }
        hits.resize(pathRays.size());
        found.assign(pathRays.size(), 0);
        accel.intersect(pathRays.data(), pathRays.size(), hits.data(), found.data());
        rays.indirect += pathRays.size();
        next.clear();
        for (size_t k = 0, j = 0; k < paths.size(); ++k) {
            if (!continuations[k]) continue;
            const size_t ray = j++, s = paths[k];
            if (!found[ray]) continue;
            batch.points[s] = makeShadingPoint(accel.scene(), hits[ray], -continuations[k]->ray.d);
            if (arrive(emitters, settings, depth, *continuations[k], batch.points[s], throughput[s], L[s], batch.rngs[s])) next.push_back(s);
        }
        paths.swap(next);
    }
}

} // namespace trc
