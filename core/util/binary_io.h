// Versioned binary files (checkpoints): a writer that appends little-endian
// values to a byte buffer and a reader that checks every read against the end
// of its buffer, so a truncated or corrupt file is one clear InputError naming
// the file and the byte offset, never a crash.
//
// A type that goes into a checkpoint serializes itself, next to its
// definition (Mitsuba 0.6's serialize / constructor-from-stream):
//   void write(BinaryWriter &w) const;     every field, in declaration order
//   static T read(BinaryReader &in);       the same fields in the same order,
//                                          refusing (fail) a value that could crash later
// A new or changed field is a new file format (apps/render/checkpoint.cpp kFormat).
#pragma once

#include "core/util/math.h"

#include <cstdint>
#include <cstring>
#include <functional>
#include <string>
#include <type_traits>
#include <vector>

namespace trc {

class BinaryWriter {
public:
    BinaryWriter() = default;
    /// A writer that hands its bytes to `sink` whenever they reach `chunk` (and at flush()), so that a long output
    /// is never held whole in memory.
    BinaryWriter(std::function<void(const std::string &)> sink, size_t chunk) : sink_(std::move(sink)), chunk_(chunk) {}

    /// Integers, floats and enums, byte for byte (the formats are read back on the same platform family).
    template <class T> void put(T v) {
        static_assert(std::is_arithmetic<T>::value || std::is_enum<T>::value, "put() takes scalars");
        bytes_.append(reinterpret_cast<const char *>(&v), sizeof v);
        spill();
    }
    void put(const std::string &s) {
        put(uint64_t(s.size()));
        bytes_.append(s);
        spill();
    }
    /// A fixed-size Eigen vector, matrix or array, coefficient by coefficient.
    template <class Derived> void putFixed(const Eigen::DenseBase<Derived> &m) {
        for (Eigen::Index i = 0; i < m.size(); ++i) put(m.derived().data()[i]);
    }
    void put(const Quaternionf &q) { putFixed(q.coeffs()); }
    template <class T> void putVector(const std::vector<T> &v) {
        static_assert(std::is_arithmetic<T>::value, "putVector() takes scalars");
        put(uint64_t(v.size()));
        bytes_.append(reinterpret_cast<const char *>(v.data()), v.size() * sizeof(T));
        spill();
    }
    /// The bytes not yet handed to the sink (all of them, without one).
    const std::string &bytes() const { return bytes_; }
    /// Hands the rest to the sink.
    void flush() {
        if (sink_ && !bytes_.empty()) sink_(bytes_);
        bytes_.clear();
    }

private:
    void spill() {
        if (sink_ && bytes_.size() >= chunk_) flush();
    }
    std::string bytes_;
    std::function<void(const std::string &)> sink_;
    size_t chunk_ = 0;
};

class BinaryReader {
public:
    /// Reads `bytes`; `file` names it in messages.
    BinaryReader(const std::string &bytes, std::string file) : bytes_(bytes), file_(std::move(file)) {}

    template <class T> T get() {
        static_assert(std::is_arithmetic<T>::value || std::is_enum<T>::value, "get() takes scalars");
        T v;
        std::memcpy(&v, take(sizeof v), sizeof v);
        return v;
    }
    /// A scalar into v, of v's own type (the reading twin of put(v)).
    template <class T> void get(T &v) { v = get<T>(); }
    std::string getString() {
        const size_t n = count(1);
        return std::string(take(n), n);
    }
    template <class Derived> void getFixed(Eigen::DenseBase<Derived> &m) {
        for (Eigen::Index i = 0; i < m.size(); ++i) m.derived().data()[i] = get<typename Derived::Scalar>();
    }
    void get(Quaternionf &q) { getFixed(q.coeffs()); }
    template <class T> std::vector<T> getVector() {
        const size_t n = count(sizeof(T));
        std::vector<T> v(n);
        std::memcpy(v.data(), take(n * sizeof(T)), n * sizeof(T));
        return v;
    }
    /// A length read before n items of itemSize bytes, checked against the bytes left.
    size_t count(size_t itemSize);
    bool atEnd() const { return pos_ == bytes_.size(); }
    size_t offset() const { return pos_; }
    /// Throws InputError "FILE: corrupt checkpoint at byte N: what".
    [[noreturn]] void fail(const std::string &what) const;

private:
    const char *take(size_t n);

    const std::string &bytes_;
    std::string file_;
    size_t pos_ = 0;
};

} // namespace trc
