#include "apps/render/checkpoint.h"

#include "core/util/atomic_file.h"
#include "core/util/binary_io.h"
#include "core/util/content_hash.h"
#include "core/util/error.h"

#include <filesystem>
#include <fstream>
#include <iterator>

namespace trc {

namespace {

constexpr char kMagic[] = "TRCCKPT\n", kJournalMagic[] = "TRCRECS\n";
/// The format of both files. 2: the records journal has a format; the frame statistics in it are written field by field.
/// 3: records keep their view and end value (change detection), and updates carry lifespans.
constexpr uint32_t kFormat = 3;
constexpr uint64_t kJournalHeader = 20; ///< magic + format + generation

/// A settings key as its CLI option: "rr_depth" -> "--rr-depth".
std::string optionName(std::string key) {
    for (char &c : key) c = c == '_' ? '-' : c;
    return "--" + key;
}

/// Reads a file's magic and format; throws InputError "PATH: not a trc WHAT" or, for another format, the
/// message that says to start again.
void readHeader(BinaryReader &in, const std::string &bytes, const std::string &path, const char *magic, const std::string &what) {
    if (bytes.compare(0, 8, magic) != 0) throw InputError(path + ": not a trc " + what);
    for (int i = 0; i < 8; ++i) in.get<char>();
    const uint32_t format = in.get<uint32_t>();
    if (format != kFormat)
        throw InputError(path + ": " + what + " format " + std::to_string(format) + ", this trc reads format " + std::to_string(kFormat) +
                         "; render without --resume to start again");
}

void writeHeader(BinaryWriter &w, const char *magic) {
    for (const char *p = magic; *p; ++p) w.put(*p);
    w.put(kFormat);
}

std::string fileBytes(const std::string &path) {
    std::ifstream file(path, std::ios::binary);
    if (!file) throw InputError(path + ": cannot read checkpoint");
    return std::string((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
}

} // namespace

std::string checkpointPath(const std::string &outDir) { return (std::filesystem::path(outDir) / "checkpoint.trc").string(); }
std::string recordsJournalPath(const std::string &outDir) { return (std::filesystem::path(outDir) / "checkpoint-records.trc").string(); }

void writeCheckpoint(const std::string &path, const Checkpoint &c) {
    BinaryWriter w;
    writeHeader(w, kMagic);
    w.put(c.header.trcVersion);
    w.put(c.header.sceneHash);
    w.put(c.header.settings.dump());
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
    c.header.trcVersion = in.getString();
    c.header.sceneHash = in.get<uint64_t>();
    c.header.settings = nlohmann::json::parse(in.getString(), nullptr, false);
    if (!c.header.settings.is_object()) in.fail("the settings are not a JSON object");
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
    if (!diffs.empty()) throw InputError(path + ": cannot resume: " + diffs + " (render without --resume to start again)");
}

} // namespace trc
