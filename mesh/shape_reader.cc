#include "mesh/shape_reader.h"
#include "base/errors.h"
#include "base/printable.h"

#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

namespace roche::mesh {

namespace {

std::string inflate_gzip(const std::string &compressed, const std::string &name) {
  std::string out;
  out.reserve(compressed.size() * 4);
  z_stream stream{};
  // 15 + 32: zlib or gzip header, detected automatically.
  if (inflateInit2(&stream, 15 + 32) != Z_OK)
    throw InputError(name + ": cannot initialise zlib");
  stream.next_in = reinterpret_cast<Bytef *>(const_cast<char *>(compressed.data()));
  stream.avail_in = static_cast<uInt>(compressed.size());
  char buffer[1 << 16];
  int status = Z_OK;
  while (true) {
    stream.next_out = reinterpret_cast<Bytef *>(buffer);
    stream.avail_out = sizeof(buffer);
    status = inflate(&stream, Z_NO_FLUSH);
    out.append(buffer, sizeof(buffer) - stream.avail_out);
    if (status == Z_STREAM_END) {
      // Concatenated gzip members are one stream (gzip(1) semantics).
      if (stream.avail_in > 0 && static_cast<unsigned char>(*stream.next_in) == 0x1f) {
        inflateReset(&stream);
        continue;
      }
      break;
    }
    if (status == Z_BUF_ERROR ||
        (status == Z_OK && stream.avail_in == 0 && stream.avail_out != 0)) {
      inflateEnd(&stream);
      throw InputError(name + ": truncated gzip stream (ends after " + std::to_string(out.size()) +
                       " uncompressed bytes)");
    }
    if (status != Z_OK) {
      const std::string why = stream.msg ? stream.msg : "error " + std::to_string(status);
      inflateEnd(&stream);
      throw InputError(name + ": corrupt gzip stream (" + why + ")");
    }
  }
  inflateEnd(&stream);
  return out;
}

} // namespace

std::string read_file_contents(const std::filesystem::path &file) {
  const std::string name = printable(file.string(), 300); // for messages
  std::error_code error;
  if (!std::filesystem::exists(file, error))
    throw InputError(name + ": no such file");
  if (std::filesystem::is_directory(file, error))
    throw InputError(name + ": is a folder, not a shape file");
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    std::string reason = std::strerror(errno);
    if (!reason.empty())
      reason[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(reason[0])));
    throw InputError("cannot read " + name + ": " + reason);
  }
  std::string contents((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad())
    throw InputError(name + ": read error");
  if (contents.empty())
    throw InputError(name + ": empty file");
  if (contents.size() >= 2 && static_cast<unsigned char>(contents[0]) == 0x1f &&
      static_cast<unsigned char>(contents[1]) == 0x8b) {
    contents = inflate_gzip(contents, name);
    if (contents.empty())
      throw InputError(name + ": empty file (after gzip decompression)");
  }
  return contents;
}

std::string shape_format_from_name(const std::filesystem::path &file) {
  std::filesystem::path stem = file;
  std::string extension = stem.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (extension == ".gz") {
    stem = stem.stem();
    extension = stem.extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return std::tolower(c); });
  }
  if (extension == ".obj")
    return "obj";
  if (extension == ".stl")
    return "stl";
  if (extension == ".ply")
    return "ply";
  return "table";
}

RawSurface read_shape_file(const std::filesystem::path &file) {
  const std::string contents = read_file_contents(file);
  const std::string format = shape_format_from_name(file);
  const std::string name = printable(file.string(), 300); // for messages
  if (format == "obj")
    return parse_obj(contents, name);
  if (format == "stl")
    return parse_stl(contents, name);
  if (format == "ply")
    return parse_ply(contents, name);
  return parse_vertex_facet_table(contents, name);
}

std::string RawSurface::face_location(std::size_t triangle) const {
  std::string s = "face " + std::to_string(triangle < triangle_face.size() ? triangle_face[triangle]
                                                                           : triangle + 1);
  if (triangle < triangle_line.size() && triangle_line[triangle] > 0)
    s += " (line " + std::to_string(triangle_line[triangle]) + ")";
  return s;
}

} // namespace roche::mesh
