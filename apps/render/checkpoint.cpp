#include "apps/render/checkpoint.h"

#include "core/util/atomic_file.h"
#include "core/util/binary_io.h"
#include "core/util/content_hash.h"
#include "core/util/error.h"
#include "radiance/temporal/journal.h"

#include <filesystem>
#include <fstream>
#include <iterator>

namespace trc {

namespace {

constexpr char kMagic[] = "TRCCKPT\n", kJournalMagic[] = "TRCRECS\n", kRecordsMagic[] = "TRCPASS1";
/// The format of both files. 2: the records journal has a format; the frame statistics in it are written field by field.
/// 3: records keep their view and end value (change detection), and updates carry lifespans. 4: followed records'
/// gather traces. 5: records by id, and each journal entry says which records were dropped before it. 6: gather hits keep
/// their texture coordinates.
constexpr uint32_t kFormat = 6;
constexpr uint64_t kJournalHeader = 20; ///< magic + format + generation

/// A settings key as its CLI option: "rr_depth" -> "--rr-depth".
std::string optionName(std::string key) {
    for (char &c : key) c = c == '_' ? '-' : c;
    return "--" + key;
}

constexpr char kStartAgain[] = "render without --resume to start again", kPassOneAgain[] = "run pass 1 again (trc render --records-out)";

/// Reads a file's magic and format; throws InputError "PATH: not a trc WHAT" or, for another format, the
/// message that says what to do instead (again).
void readHeader(BinaryReader &in, const std::string &bytes, const std::string &path, const char *magic, const std::string &what,
                const char *again = kStartAgain) {
    if (bytes.compare(0, 8, magic) != 0) throw InputError(path + ": not a trc " + what);
    for (int i = 0; i < 8; ++i) in.get<char>();
    const uint32_t format = in.get<uint32_t>();
    if (format != kFormat)
        throw InputError(path + ": " + what + " format " + std::to_string(format) + ", this trc reads format " + std::to_string(kFormat) + "; " + again);
}

void writeHeader(BinaryWriter &w, const char *magic) {
    for (const char *p = magic; *p; ++p) w.put(*p);
    w.put(kFormat);
}

std::string fileBytes(const std::string &path, const std::string &what = "checkpoint") {
    std::ifstream file(path, std::ios::binary);
    if (!file) throw InputError(path + ": cannot read " + what);
    return std::string((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
}


void writeJobHeader(BinaryWriter &w, const CheckpointHeader &h) {
    w.put(h.trcVersion);
    w.put(h.sceneHash);
    w.put(h.settings.dump());
}

CheckpointHeader readJobHeader(BinaryReader &in) {
    CheckpointHeader h;
    h.trcVersion = in.getString();
    h.sceneHash = in.get<uint64_t>();
    h.settings = nlohmann::json::parse(in.getString(), nullptr, false);
    if (!h.settings.is_object()) in.fail("the settings are not a JSON object");
    return h;
}

/// Everything that differs between a file's header and this run's, "; "-separated; empty when nothing does.
std::string jobDifferences(const CheckpointHeader &saved, const CheckpointHeader &now) {
    std::string diffs;
    auto differs = [&](const std::string &what) { diffs += (diffs.empty() ? "" : "; ") + what; };
    if (saved.trcVersion != now.trcVersion) differs("made by trc " + saved.trcVersion + ", this is trc " + now.trcVersion);
    if (saved.sceneHash != now.sceneHash)
        differs("the scene or its meshes changed (content hash " + hashHex(saved.sceneHash) + ", now " + hashHex(now.sceneHash) + ")");
    for (auto it = now.settings.begin(); it != now.settings.end(); ++it) {
        const auto s = saved.settings.find(it.key());
        if (s == saved.settings.end()) differs(optionName(it.key()) + " not recorded");
        else if (*s != it.value()) differs(optionName(it.key()) + " was " + s->dump() + ", now " + it.value().dump());
    }
    for (auto it = saved.settings.begin(); it != saved.settings.end(); ++it)
        if (!now.settings.contains(it.key())) differs(optionName(it.key()) + " is no longer a setting");
    return diffs;
}

} // namespace

std::string checkpointPath(const std::string &outDir) { return (std::filesystem::path(outDir) / "checkpoint.trc").string(); }
std::string recordsJournalPath(const std::string &outDir) { return (std::filesystem::path(outDir) / "checkpoint-records.trc").string(); }

void writeCheckpoint(const std::string &path, const Checkpoint &c) {
    BinaryWriter w;
    writeHeader(w, kMagic);
    writeJobHeader(w, c.header);
    w.put(c.generation);
    w.put(uint8_t(c.complete));
    w.put(int32_t(c.nextFrame));
    w.put(int32_t(c.recordsNext));
    w.put(c.elapsedSeconds);
    w.put(c.stats);
    w.put(c.recordsLength);
    writeTextAtomically(path, w.bytes());
}

Checkpoint readCheckpoint(const std::string &path) {
    const std::string bytes = fileBytes(path);
    BinaryReader in(bytes, path);
    readHeader(in, bytes, path, kMagic, "checkpoint");
    Checkpoint c;
    c.header = readJobHeader(in);
    c.generation = in.get<uint64_t>();
    c.complete = in.get<uint8_t>() != 0;
    c.nextFrame = in.get<int32_t>();
    c.recordsNext = in.get<int32_t>();
    c.elapsedSeconds = in.get<double>();
    c.stats = in.getString();
    c.recordsLength = in.get<uint64_t>();
    if (!in.atEnd()) in.fail("unexpected bytes after the end");
    return c;
}

RecordsJournal::RecordsJournal(const std::string &path, uint64_t generation) : path_(path) {
    file_ = std::fopen(path.c_str(), "wb");
    if (!file_) throw std::runtime_error("cannot write " + path);
    BinaryWriter w;
    writeHeader(w, kJournalMagic);
    w.put(generation);
    append(w.bytes());
}

RecordsJournal::RecordsJournal(const std::string &path, uint64_t generation, uint64_t length) : path_(path), length_(length) {
    entries(path, generation, length); // checks the header and the length
    std::filesystem::resize_file(path, length);
    file_ = std::fopen(path.c_str(), "ab");
    if (!file_) throw std::runtime_error("cannot write " + path);
}

RecordsJournal::~RecordsJournal() {
    if (file_) std::fclose(file_);
}

uint64_t RecordsJournal::append(const std::string &bytes) {
    if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size() || std::fflush(file_) != 0) throw std::runtime_error("cannot write " + path_);
    return length_ += bytes.size();
}

std::string RecordsJournal::entries(const std::string &path, uint64_t generation, uint64_t length) {
    const std::string bytes = fileBytes(path);
    BinaryReader in(bytes, path);
    readHeader(in, bytes, path, kJournalMagic, "records journal");
    if (in.get<uint64_t>() != generation) in.fail("the records journal of another render than its checkpoint's");
    if (length < kJournalHeader || bytes.size() < length)
        in.fail("the checkpoint vouches for " + std::to_string(length) + " bytes of a journal of " + std::to_string(bytes.size()));
    return bytes.substr(kJournalHeader, length - kJournalHeader);
}

void checkSameJob(const std::string &path, const CheckpointHeader &saved, const CheckpointHeader &now) {
    const std::string diffs = jobDifferences(saved, now);
    if (!diffs.empty()) throw InputError(path + ": cannot resume: " + diffs + " (" + kStartAgain + ")");
}

void writeRecordsFile(const std::string &path, const RecordsFile &file) {
    TemporalState whole = file.state; // one journal entry of every record as it stands, and every frame's pass-1 statistics
    whole.journaled = {};
    BinaryWriter entry;
    writeTemporalJournal(whole, file.lastFrame, entry);
    BinaryWriter w;
    writeHeader(w, kRecordsMagic);
    writeJobHeader(w, file.header);
    w.put(int32_t(file.firstFrame));
    w.put(int32_t(file.lastFrame));
    w.put(hashString(entry.bytes()));
    w.put(entry.bytes());
    writeTextAtomically(path, w.bytes());
}

RecordsFile readRecordsFile(const std::string &path, size_t objects) {
    const std::string bytes = fileBytes(path, "records file");
    BinaryReader in(bytes, path);
    readHeader(in, bytes, path, kRecordsMagic, "records file", kPassOneAgain);
    RecordsFile file;
    file.header = readJobHeader(in);
    file.firstFrame = in.get<int32_t>();
    file.lastFrame = in.get<int32_t>();
    const uint64_t hash = in.get<uint64_t>();
    const std::string entry = in.getString();
    if (!in.atEnd()) in.fail("unexpected bytes after the end");
    if (file.lastFrame < file.firstFrame) in.fail("frames " + std::to_string(file.firstFrame) + ":" + std::to_string(file.lastFrame));
    if (hashString(entry) != hash) in.fail("corrupt: the records' checksum does not match");
    BinaryReader records(entry, path);
    readTemporalJournal(records, objects, file.state);
    if (file.state.passOne.size() != size_t(file.lastFrame - file.firstFrame + 1))
        records.fail("pass-1 statistics of " + std::to_string(file.state.passOne.size()) + " frames for frames " + std::to_string(file.firstFrame) + ":" +
                     std::to_string(file.lastFrame));
    return file;
}

void checkRecordsJob(const std::string &path, const CheckpointHeader &saved, const CheckpointHeader &now) {
    const std::string diffs = jobDifferences(saved, now);
    if (!diffs.empty()) throw InputError(path + ": records of another job: " + diffs + " (" + kPassOneAgain + ")");
}

} // namespace trc
