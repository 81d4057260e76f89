// Record placement of one cache-mode frame: coarse-to-fine passes over the
// image (an overture, Krivanek et al. 2005; docs/algorithms.md §6.3). Pixels
// on each pass's grid that lack coverage get a record gathered in parallel; the
// records are then inserted in pixel order, skipping those the records inserted
// before them made redundant, so the result does not depend on the thread count.
#pragma once

#include "radiance/modes/cache_frame.h"

#include <vector>

namespace trc {

/// A record a placement pass inserted, with what the temporal cache needs to follow it.
struct PlacedRecord {
    bool radiance = false;         ///< which cache holds it
    uint32_t id = 0;               ///< its index there
    RecordPlacement at;
    uint64_t pixel = 0;            ///< the pixel it was placed at (its random stream)
    GatherTrace trace;             ///< its gathered strata and their hits, where PlacedRecords::traces asks
};

/// The records a frame's placement inserted, for the temporal cache; with `traces`, each with its strata and hits
/// (about 35 kB a record at the default hemisphere: only a sequence whose records are followed over time needs them).
struct PlacedRecords {
    bool traces = false;
    std::vector<PlacedRecord> records;
};

/// The random stream of a record placed at `pixel`: the same in every frame with static noise, so a record
/// regathered at an unchanged place (a temporal replacement) reproduces its predecessor exactly.
PCG32 recordRng(const RenderSettings &rs, int frame, uint64_t pixel);

/// The placement passes of one frame: records where `caches` lack coverage.
/// placed, when given, receives every inserted record (with its strata and hits where it asks for them), in insertion order.
void placeRecords(const FrameContext &c, FrameCaches &caches, CacheFrameStats &stats, PlacedRecords *placed = nullptr);

} // namespace trc
