// Checkpoints of `trc render` (--resume). After every frame (and, for
// interpolated temporal caching, every frame of pass 1) the render rewrites
// OUT/checkpoint.trc atomically: a versioned header that names the trc
// version, the scene's content hash and every setting that affects the result,
// then where the render stands and stats.json so far. The temporal cache's
// records go to OUT/checkpoint-records.trc, an append-only journal (one entry
// per pass-1 frame, radiance/temporal/journal.h) of which the checkpoint vouches
// for the first `recordsLength` bytes, so a frame writes only what it changed
// and a kill in the middle of an append loses nothing. A finished render
// leaves a small checkpoint marked complete and no journal.
//
// checkpoint.trc (format 4, little-endian): "TRCCKPT\n", uint32 format,
// string version, uint64 scene hash, string settings (JSON), uint64
// generation, uint8 complete, int32 next frame, int32 next records frame,
// float64 elapsed seconds, string stats (JSON), uint64 records length.
// checkpoint-records.trc: "TRCRECS\n", uint32 format, uint64 generation,
// entries (radiance/temporal/journal.h; each type in them writes itself field
// by field, core/util/binary_io.h). Strings are uint64 length + bytes. A file of
// another format is refused: "PATH: checkpoint format N, this trc reads format
// 4; render without --resume to start again".
//
// The records file of `trc render --records-out FILE` (pass 1 of interpolated
// temporal caching over a whole sequence, for shading ranges of its frames
// elsewhere with --records-in): "TRCPASS1", uint32 format (kFormat, the same as
// the checkpoint's), string version, uint64 scene hash, string settings (JSON;
// its "frames" are the sequence's), int32 first frame, int32 last frame, uint64
// FNV-1a hash of the entry, string entry: one records-journal entry
// (radiance/temporal/journal.h) holding every record of the sequence as pass 1
// left it and every frame's pass-1 statistics.
#pragma once

#include "radiance/temporal/journal.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstdio>
#include <string>

namespace trc {

/// What must match for a checkpoint to be continued.
struct CheckpointHeader {
    std::string trcVersion;
    uint64_t sceneHash = 0;
    nlohmann::json settings; ///< every setting that affects pixels or stats, by CLI option name
};

struct Checkpoint {
    CheckpointHeader header;
    uint64_t generation = 0;     ///< of the render that made it: its records journal must have the same
    bool complete = false;       ///< every frame is written
    int nextFrame = -1;          ///< the first frame whose images are not written yet (-1: none written)
    int recordsNext = -1;        ///< temporal: the first frame pass 1 has not done (-1: none)
    double elapsedSeconds = 0.0; ///< render time before this checkpoint, over all the runs that made it
    std::string stats;           ///< stats.json so far
    uint64_t recordsLength = 0;  ///< bytes of the records journal this checkpoint vouches for (0: none)
};

/// OUT/checkpoint.trc and OUT/checkpoint-records.trc.
std::string checkpointPath(const std::string &outDir);
std::string recordsJournalPath(const std::string &outDir);

/// Writes the checkpoint atomically.
void writeCheckpoint(const std::string &path, const Checkpoint &c);

/// Reads a checkpoint; throws InputError "PATH: ..." when it is not one, has another format or is truncated.
Checkpoint readCheckpoint(const std::string &path);

/// Throws InputError naming everything that differs between the checkpoint's header and this run's.
void checkSameJob(const std::string &path, const CheckpointHeader &saved, const CheckpointHeader &now);

/// The records file: the job it belongs to, the frames of its sequence and pass 1's state after the last of them.
struct RecordsFile {
    CheckpointHeader header;
    int firstFrame = 0, lastFrame = 0;
    TemporalState state;
};

/// Writes the records file atomically.
void writeRecordsFile(const std::string &path, const RecordsFile &file);
/// Reads a records file; throws InputError "PATH: ..." when it is not one, has another format, is truncated or
/// corrupt (its checksum), or holds records that do not fit a scene of `objects` objects.
RecordsFile readRecordsFile(const std::string &path, size_t objects);
/// Throws InputError "PATH: records of another job: ..." naming everything that differs.
void checkRecordsJob(const std::string &path, const CheckpointHeader &saved, const CheckpointHeader &now);

/// The append-only records journal of one render.
class RecordsJournal {
public:
    /// A new journal of a render (generation), replacing any file at path.
    RecordsJournal(const std::string &path, uint64_t generation);
    /// The journal of a checkpoint to continue: cut back to the `length` bytes it vouches for.
    RecordsJournal(const std::string &path, uint64_t generation, uint64_t length);
    ~RecordsJournal();
    RecordsJournal(const RecordsJournal &) = delete;
    RecordsJournal &operator=(const RecordsJournal &) = delete;

    /// Appends bytes and flushes them to the file; returns the journal's length.
    uint64_t append(const std::string &bytes);
    /// The bytes after the header of the first `length` bytes of the journal at path, whose generation must be `generation`.
    static std::string entries(const std::string &path, uint64_t generation, uint64_t length);

private:
    std::string path_;
    std::FILE *file_ = nullptr;
    uint64_t length_ = 0;
};

} // namespace trc
