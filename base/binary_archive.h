#pragma once
// The one binary file format of Roche: FE stepper checkpoints, DEM checkpoints and the mesh
// cache. A file is a header (magic, format version, payload length), a payload and the payload's
// CRC-32. The payload names what the file holds (kind and its version), the run that wrote it
// (a run id shared by all files of one checkpoint set) and the inputs it was made from (the
// input key), then named, typed sections: scalars, strings and arrays of plain numbers.
//
// Native byte order: every double read is the double written, so a resumed run continues bit for
// bit. A damaged, truncated or foreign file is refused with one line naming it (InputError).
// Files are written to a temporary file next to the target and renamed, so a kill while writing
// leaves the previous file. Layout and rules: docs/run.md, "Checkpoints and --resume".
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <type_traits>
#include <vector>

namespace roche {

/// What a file holds and where it belongs.
struct ArchiveHeader {
  std::string kind;               ///< e.g. "fe-stepper", "dem-checkpoint", "mesh"
  std::uint32_t kind_version = 1; ///< layout of the sections of this kind
  std::string run_id;             ///< shared by every file of one checkpoint set ("" if none)
  std::string input_key;          ///< canonical text of the inputs the file was made from
};

namespace archive_detail {
/// Type code of a section: class (1 float, 2 signed, 3 unsigned) * 16 + size; strings 0x40;
/// arrays have 0x80 set.
template <class T>
constexpr std::uint8_t type_code() {
  static_assert(std::is_arithmetic_v<T> && !std::is_same_v<T, bool>,
                "plain numbers only (store a bool as std::uint8_t)");
  return static_cast<std::uint8_t>((std::is_floating_point_v<T> ? 1
                                    : std::is_signed_v<T>       ? 2
                                                                : 3) *
                                       16 +
                                   sizeof(T));
}
constexpr std::uint8_t string_code = 0x40;
constexpr std::uint8_t array_flag = 0x80;
} // namespace archive_detail

class ArchiveWriter {
public:
  explicit ArchiveWriter(ArchiveHeader header);

  template <class T>
  void put(const std::string &name, const T &value) {
    section(name, archive_detail::type_code<T>(), 1, &value, sizeof(T));
  }
  void put(const std::string &name, bool value) { put<std::uint8_t>(name, value ? 1 : 0); }
  void put_string(const std::string &name, const std::string &value);
  template <class T>
  void put_array(const std::string &name, const T *data, std::size_t n) {
    section(name, archive_detail::type_code<T>() | archive_detail::array_flag, n, data,
            n * sizeof(T));
  }
  template <class T>
  void put_array(const std::string &name, const std::vector<T> &values) {
    put_array(name, values.data(), values.size());
  }

  /// The whole file: header, payload, checksum.
  std::string bytes() const;
  /// Writes bytes() to `file` atomically (temporary file + rename). Throws ComputationError.
  void write(const std::filesystem::path &file) const;

private:
  void section(const std::string &name, std::uint8_t code, std::uint64_t count, const void *data,
               std::size_t size);
  std::string payload_;
  std::uint64_t n_sections_ = 0;
  std::string sections_;
};

class ArchiveReader {
public:
  /// Checks magic, format version, length, checksum, kind and kind version, then indexes the
  /// sections. `source` names the file in messages. Throws InputError (one line).
  ArchiveReader(std::string bytes, std::string source, const std::string &kind,
                std::uint32_t kind_version);
  /// Reads `file` whole; a missing or unreadable file is an InputError naming it.
  static ArchiveReader read(const std::filesystem::path &file, const std::string &kind,
                            std::uint32_t kind_version);

  const ArchiveHeader &header() const { return header_; }
  const std::string &source() const { return source_; }
  bool has(const std::string &name) const { return sections_.count(name) > 0; }

  template <class T>
  T get(const std::string &name) const {
    T value;
    std::memcpy(&value, data(name, archive_detail::type_code<T>(), 1), sizeof(T));
    return value;
  }
  bool get_flag(const std::string &name) const;
  std::string get_string(const std::string &name) const;
  template <class T>
  std::vector<T> get_array(const std::string &name) const {
    const std::uint8_t code = archive_detail::type_code<T>() | archive_detail::array_flag;
    std::vector<T> values(count(name, code));
    if (!values.empty())
      std::memcpy(values.data(), data(name, code, values.size()), values.size() * sizeof(T));
    return values;
  }
  /// Exactly `n` values into `out` (a different count is malformed).
  template <class T>
  void get_array(const std::string &name, T *out, std::size_t n) const {
    const std::uint8_t code = archive_detail::type_code<T>() | archive_detail::array_flag;
    if (count(name, code) != n)
      malformed("section '" + name + "' has " + std::to_string(count(name, code)) +
                " values, expected " + std::to_string(n));
    if (n > 0)
      std::memcpy(out, data(name, code, n), n * sizeof(T));
  }

  /// Throws InputError "<source> is malformed: <what>".
  [[noreturn]] void malformed(const std::string &what) const;

private:
  struct Section {
    std::uint8_t code;
    std::uint64_t count;
    std::size_t offset; ///< into bytes_
  };
  const Section &find(const std::string &name, std::uint8_t code) const;
  std::uint64_t count(const std::string &name, std::uint8_t code) const {
    return find(name, code).count;
  }
  const char *data(const std::string &name, std::uint8_t code, std::uint64_t n) const;

  std::string bytes_;
  std::string source_;
  ArchiveHeader header_;
  std::map<std::string, Section> sections_;
};

/// A fresh identifier for a run (16 hex digits from the clock and std::random_device).
std::string new_run_id();

} // namespace roche
