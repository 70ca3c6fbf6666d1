#include "base/binary_archive.h"

#include "base/errors.h"
#include "base/printable.h"

#include <zlib.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <random>

#include <unistd.h>

namespace roche {

namespace {

constexpr char magic[8] = {'R', 'O', 'C', 'H', 'E', 'B', 'I', 'N'};
constexpr std::uint32_t format_version = 1;
constexpr std::size_t prefix_size = sizeof(magic) + sizeof(std::uint32_t) + sizeof(std::uint64_t);
constexpr std::size_t checksum_size = sizeof(std::uint32_t);

template <class T>
void append(std::string &out, const T &value) {
  out.append(reinterpret_cast<const char *>(&value), sizeof(T));
}

void append_string(std::string &out, const std::string &s) {
  append<std::uint64_t>(out, s.size());
  out.append(s);
}

std::uint32_t checksum(const char *data, std::size_t n) {
  uLong crc = crc32(0L, Z_NULL, 0);
  // crc32() takes a uInt length: feed large payloads in pieces.
  while (n > 0) {
    const std::size_t piece = std::min<std::size_t>(n, 1u << 30);
    crc = crc32(crc, reinterpret_cast<const Bytef *>(data), static_cast<uInt>(piece));
    data += piece;
    n -= piece;
  }
  return static_cast<std::uint32_t>(crc);
}

/// Sequential reads of the payload; running past its end means the file lies about itself.
class Cursor {
public:
  Cursor(const std::string &bytes, std::size_t begin, std::size_t end, const ArchiveReader *owner)
      : bytes_(bytes)
      , pos_(begin)
      , end_(end)
      , owner_(owner) {}
  template <class T>
  T get() {
    T value;
    std::memcpy(&value, take(sizeof(T)), sizeof(T));
    return value;
  }
  std::string string() {
    const auto n = get<std::uint64_t>();
    if (n > end_ - pos_)
      owner_->malformed("a string runs past the end");
    return std::string(take(n), n);
  }
  const char *take(std::uint64_t n) {
    if (n > end_ - pos_)
      owner_->malformed("a section runs past the end");
    const char *p = bytes_.data() + pos_;
    pos_ += n;
    return p;
  }
  std::size_t position() const { return pos_; }
  bool at_end() const { return pos_ == end_; }

private:
  const std::string &bytes_;
  std::size_t pos_, end_;
  const ArchiveReader *owner_;
};

std::size_t element_size(std::uint8_t code) {
  return code == archive_detail::string_code ? 1 : (code & 0x0f);
}

} // namespace

ArchiveWriter::ArchiveWriter(ArchiveHeader header) {
  append_string(payload_, header.kind);
  append<std::uint32_t>(payload_, header.kind_version);
  append_string(payload_, header.run_id);
  append_string(payload_, header.input_key);
}

void ArchiveWriter::put_string(const std::string &name, const std::string &value) {
  section(name, archive_detail::string_code, value.size(), value.data(), value.size());
}

void ArchiveWriter::section(const std::string &name, std::uint8_t code, std::uint64_t count,
                            const void *data, std::size_t size) {
  append_string(sections_, name);
  append<std::uint8_t>(sections_, code);
  append<std::uint64_t>(sections_, count);
  sections_.append(static_cast<const char *>(data), size);
  ++n_sections_;
}

std::string ArchiveWriter::bytes() const {
  std::string payload = payload_;
  append<std::uint64_t>(payload, n_sections_);
  payload += sections_;
  std::string out(magic, sizeof(magic));
  append<std::uint32_t>(out, format_version);
  append<std::uint64_t>(out, payload.size());
  out += payload;
  append<std::uint32_t>(out, checksum(payload.data(), payload.size()));
  return out;
}

void ArchiveWriter::write(const std::filesystem::path &file) const {
  // Next to the target (same file system, so the rename is atomic); the pid keeps two writers
  // of one file from sharing a temporary.
  const std::filesystem::path temporary = file.string() + ".tmp" + std::to_string(::getpid());
  {
    const std::string data = bytes();
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out.write(data.data(), static_cast<std::streamsize>(data.size()));
    out.flush();
    if (!out)
      throw ComputationError("cannot write " + temporary.string());
  }
  std::error_code error;
  std::filesystem::rename(temporary, file, error);
  if (error)
    throw ComputationError("cannot rename " + temporary.string() + " to " + file.string() + ": " +
                           error.message());
}

ArchiveReader::ArchiveReader(std::string bytes, std::string source, const std::string &kind,
                             std::uint32_t kind_version)
    : bytes_(std::move(bytes))
    , source_(std::move(source)) {
  if (bytes_.size() < sizeof(magic) || std::memcmp(bytes_.data(), magic, sizeof(magic)) != 0)
    throw InputError(source_ + " is not a Roche " + kind + " file" +
                     (bytes_.size() < sizeof(magic) ? " (it is truncated or empty)" : ""));
  if (bytes_.size() < prefix_size + checksum_size)
    throw InputError(source_ + " is truncated (" + std::to_string(bytes_.size()) + " bytes)");
  std::uint32_t version;
  std::uint64_t length;
  std::memcpy(&version, bytes_.data() + sizeof(magic), sizeof(version));
  std::memcpy(&length, bytes_.data() + sizeof(magic) + sizeof(version), sizeof(length));
  if (version != format_version)
    throw InputError(source_ + " is in Roche binary format " + std::to_string(version) +
                     "; this Roche reads format " + std::to_string(format_version));
  const std::uint64_t expected = prefix_size + length + checksum_size;
  if (bytes_.size() != expected)
    throw InputError(source_ + " is truncated or damaged (" + std::to_string(bytes_.size()) +
                     " bytes, the header says " + std::to_string(expected) + ")");
  std::uint32_t stored;
  std::memcpy(&stored, bytes_.data() + prefix_size + length, sizeof(stored));
  if (stored != checksum(bytes_.data() + prefix_size, length))
    throw InputError(source_ + " is damaged (checksum mismatch)");

  Cursor c(bytes_, prefix_size, prefix_size + length, this);
  header_.kind = c.string();
  header_.kind_version = c.get<std::uint32_t>();
  header_.run_id = c.string();
  header_.input_key = c.string();
  if (header_.kind != kind)
    throw InputError(source_ + " holds a " + printable(header_.kind) + ", not a " + kind);
  if (header_.kind_version != kind_version)
    throw InputError(source_ + " is a " + kind + " of layout version " +
                     std::to_string(header_.kind_version) + "; this Roche reads version " +
                     std::to_string(kind_version) + " (start afresh)");
  const auto n_sections = c.get<std::uint64_t>();
  for (std::uint64_t s = 0; s < n_sections; ++s) {
    std::string name = c.string();
    Section section;
    section.code = c.get<std::uint8_t>();
    section.count = c.get<std::uint64_t>();
    const std::size_t size = element_size(section.code & ~archive_detail::array_flag);
    if (size == 0 || section.count > (length - (c.position() - prefix_size)) / size)
      malformed("section '" + printable(name) + "' runs past the end");
    section.offset = c.position();
    c.take(section.count * size);
    if (!sections_.emplace(name, section).second)
      malformed("section '" + printable(name) + "' appears twice");
  }
  if (!c.at_end())
    malformed("bytes after the last section");
}

ArchiveReader ArchiveReader::read(const std::filesystem::path &file, const std::string &kind,
                                  std::uint32_t kind_version) {
  std::ifstream in(file, std::ios::binary);
  if (!in)
    throw InputError("cannot read " + file.string());
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad())
    throw InputError("cannot read " + file.string());
  return ArchiveReader(std::move(bytes), file.string(), kind, kind_version);
}

void ArchiveReader::malformed(const std::string &what) const {
  throw InputError(source_ + " is malformed: " + what);
}

const ArchiveReader::Section &ArchiveReader::find(const std::string &name,
                                                  std::uint8_t code) const {
  const auto it = sections_.find(name);
  if (it == sections_.end())
    malformed("no section '" + name + "'");
  if (it->second.code != code)
    malformed("section '" + name + "' has another type");
  return it->second;
}

const char *ArchiveReader::data(const std::string &name, std::uint8_t code, std::uint64_t n) const {
  const Section &s = find(name, code);
  if (s.count != n)
    malformed("section '" + name + "' has " + std::to_string(s.count) + " values, expected " +
              std::to_string(n));
  return bytes_.data() + s.offset;
}

bool ArchiveReader::get_flag(const std::string &name) const {
  const auto b = get<std::uint8_t>(name);
  if (b > 1)
    malformed("section '" + name + "' is not a flag");
  return b == 1;
}

std::string ArchiveReader::get_string(const std::string &name) const {
  const Section &s = find(name, archive_detail::string_code);
  return std::string(bytes_.data() + s.offset, s.count);
}

std::string new_run_id() {
  std::random_device device;
  const auto now =
      static_cast<std::uint64_t>(std::chrono::system_clock::now().time_since_epoch().count());
  std::uint64_t id = now ^ (static_cast<std::uint64_t>(device()) << 32) ^ device() ^
                     (static_cast<std::uint64_t>(::getpid()) << 16);
  char text[17];
  std::snprintf(text, sizeof(text), "%016llx", static_cast<unsigned long long>(id));
  return text;
}

} // namespace roche
