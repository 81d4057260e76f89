// Where a temporal sequence stands, and its records journal: what --resume
// needs to continue a sequence after an interruption, written frame by frame
// as each frame changes it (apps/render/checkpoint.h keeps the file).
#pragma once

#include "radiance/temporal/frame_stats.h"

#include <memory>

namespace trc {

class BinaryReader;
class BinaryWriter;
struct TemporalSequence; ///< the records of both kinds over a sequence (radiance/temporal/record_store.h)

/// Where a sequence stands: everything it needs to continue after an interruption (--resume).
struct TemporalState {
    int recordsNext = -1; ///< the first frame pass 1 (records and their lifespans) has not done; -1: none done
    int shadeNext = -1;   ///< the first frame not yet shaded and given to the sink; -1: none done
    /// The records whose lives ended before this frame are dropped (Store::retire): pass 1 has made it and every frame
    /// before it is shaded; -1: none dropped. Each journal entry says it, so that a replay drops them too.
    int retired = -1;
    std::shared_ptr<TemporalSequence> sequence;  ///< every record of the sequence so far, with its life and chain
    std::vector<TemporalFrameStats> passOne;      ///< interpolated: pass 1's statistics of the frames it has done
    /// What the journal holds already: records of each kind and pass-1 statistics.
    struct Journaled {
        size_t irradiance = 0, radiance = 0, passOne = 0;
    } journaled;
};

/// Appends to `out` one journal entry: what pass 1 of frame t changed in the state since the last entry (the
/// records dropped before it, the records it made, the radii and successors it changed in older ones, its statistics). A checkpoint keeps
/// the entries in an append-only file, so each frame writes only what it changed.
void writeTemporalJournal(TemporalState &state, int t, BinaryWriter &out);
/// Replays journal entries (all of `in`) into a fresh state; refuses (BinaryReader::fail) records that do not
/// fit a scene of `objects` objects. recordsNext and shadeNext are the checkpoint's to set.
void readTemporalJournal(BinaryReader &in, size_t objects, TemporalState &state);

} // namespace trc
