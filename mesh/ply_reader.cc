// PLY (Stanford polygon format): ASCII, binary_little_endian and binary_big_endian. Reads the
// x, y, z properties of the `vertex` element and the vertex_indices (or vertex_index) list of
// the `face` element; other properties and elements are skipped. Indices are 0-based.
#include "mesh/shape_reader.h"
#include "mesh/text_scanner.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <sstream>

namespace roche::mesh {

namespace {

enum class Type { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

bool type_from_name(const std::string &s, Type &t) {
  if (s == "char" || s == "int8")
    t = Type::int8;
  else if (s == "uchar" || s == "uint8")
    t = Type::uint8;
  else if (s == "short" || s == "int16")
    t = Type::int16;
  else if (s == "ushort" || s == "uint16")
    t = Type::uint16;
  else if (s == "int" || s == "int32")
    t = Type::int32;
  else if (s == "uint" || s == "uint32")
    t = Type::uint32;
  else if (s == "float" || s == "float32")
    t = Type::float32;
  else if (s == "double" || s == "float64")
    t = Type::float64;
  else
    return false;
  return true;
}

std::size_t type_size(Type t) {
  switch (t) {
  case Type::int8:
  case Type::uint8:
    return 1;
  case Type::int16:
  case Type::uint16:
    return 2;
  case Type::int32:
  case Type::uint32:
  case Type::float32:
    return 4;
  case Type::float64:
    return 8;
  }
  return 0;
}

struct Property {
  std::string name;
  bool is_list = false;
  Type count_type = Type::uint8, type = Type::float32;
};

struct Element {
  std::string name;
  std::size_t count = 0;
  std::vector<Property> properties;
};

/// Binary reader with bounds checks and byte-order handling.
class BinaryCursor {
public:
  BinaryCursor(const std::string &data, std::size_t start, bool big_endian, const std::string &name)
      : data_(data)
      , position_(start)
      , big_endian_(big_endian)
      , name_(name) {}

  double read(Type t, const std::string &where) {
    const std::size_t n = type_size(t);
    if (position_ + n > data_.size())
      throw InputError(name_ + ": truncated binary PLY: data ends in " + where);
    unsigned char b[8];
    std::memcpy(b, data_.data() + position_, n);
    position_ += n;
    const bool host_little = [] {
      const std::uint16_t one = 1;
      unsigned char c;
      std::memcpy(&c, &one, 1);
      return c == 1;
    }();
    if (big_endian_ == host_little)
      for (std::size_t i = 0; i < n / 2; ++i)
        std::swap(b[i], b[n - 1 - i]);
    switch (t) {
    case Type::int8: {
      std::int8_t v;
      std::memcpy(&v, b, 1);
      return v;
    }
    case Type::uint8:
      return b[0];
    case Type::int16: {
      std::int16_t v;
      std::memcpy(&v, b, 2);
      return v;
    }
    case Type::uint16: {
      std::uint16_t v;
      std::memcpy(&v, b, 2);
      return v;
    }
    case Type::int32: {
      std::int32_t v;
      std::memcpy(&v, b, 4);
      return v;
    }
    case Type::uint32: {
      std::uint32_t v;
      std::memcpy(&v, b, 4);
      return v;
    }
    case Type::float32: {
      float v;
      std::memcpy(&v, b, 4);
      return v;
    }
    case Type::float64: {
      double v;
      std::memcpy(&v, b, 8);
      return v;
    }
    }
    return 0;
  }

private:
  const std::string &data_;
  std::size_t position_;
  bool big_endian_;
  const std::string &name_;
};

/// A number read from the file, for a message: whole numbers as integers, anything else as %g.
std::string number_text(double v) {
  if (v == std::floor(v) && std::fabs(v) < 1e18)
    return std::to_string(static_cast<long long>(v));
  std::ostringstream s;
  s << v;
  return s.str();
}

} // namespace

RawSurface parse_ply(const std::string &contents, const std::string &name) {
  RawSurface surface;
  surface.source = name;
  surface.index_base = 0;
  // --- header -------------------------------------------------------------------------------
  const std::size_t header_end = contents.find("end_header");
  if (contents.compare(0, 3, "ply") != 0)
    throw InputError(name + ": not a PLY file (no 'ply' magic line)");
  if (header_end == std::string::npos)
    throw InputError(name + ": truncated PLY header (no 'end_header')");
  std::size_t data_start = contents.find('\n', header_end);
  data_start = data_start == std::string::npos ? contents.size() : data_start + 1;
  std::istringstream header(contents.substr(0, header_end));
  std::string line, format;
  std::vector<Element> elements;
  std::size_t header_lines = 1;
  while (std::getline(header, line)) {
    ++header_lines;
    if (!line.empty() && line.back() == '\r')
      line.pop_back();
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    auto bad = [&](const std::string &why) {
      throw InputError(name + ":" + std::to_string(header_lines - 1) + ": " + why);
    };
    if (keyword == "format") {
      words >> format;
      if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
        bad("unknown PLY format '" + printable(format) + "'");
    } else if (keyword == "element") {
      Element e;
      long long count = -1;
      words >> e.name >> count;
      if (!words || count < 0)
        bad("cannot read element count");
      e.count = static_cast<std::size_t>(count);
      elements.push_back(e);
    } else if (keyword == "property") {
      if (elements.empty())
        bad("property before any element");
      Property p;
      std::string type;
      words >> type;
      if (type == "list") {
        std::string count_type, item_type;
        words >> count_type >> item_type >> p.name;
        p.is_list = true;
        if (!type_from_name(count_type, p.count_type) || !type_from_name(item_type, p.type))
          bad("unknown PLY list types '" + printable(count_type) + " " + printable(item_type) +
              "'");
      } else {
        words >> p.name;
        if (!type_from_name(type, p.type))
          bad("unknown PLY property type '" + printable(type) + "'");
      }
      elements.back().properties.push_back(p);
    }
    // comment, obj_info, ply: nothing to do.
  }
  if (format.empty())
    throw InputError(name + ": PLY header has no 'format' line");
  surface.format = format == "ascii" ? "PLY (ASCII)" : "PLY (" + format + ")";

  int vertex_element = -1, face_element = -1;
  for (std::size_t i = 0; i < elements.size(); ++i) {
    if (elements[i].name == "vertex")
      vertex_element = static_cast<int>(i);
    if (elements[i].name == "face")
      face_element = static_cast<int>(i);
  }
  if (vertex_element < 0 || elements[vertex_element].count == 0)
    throw InputError(name + ": PLY file has no vertices (empty surface)");
  if (face_element < 0 || elements[face_element].count == 0)
    throw InputError(name + ": PLY file has no faces (empty surface)");
  int ix = -1, iy = -1, iz = -1, ilist = -1;
  {
    const auto &props = elements[vertex_element].properties;
    for (std::size_t k = 0; k < props.size(); ++k) {
      if (props[k].name == "x")
        ix = static_cast<int>(k);
      if (props[k].name == "y")
        iy = static_cast<int>(k);
      if (props[k].name == "z")
        iz = static_cast<int>(k);
    }
    if (ix < 0 || iy < 0 || iz < 0)
      throw InputError(name + ": PLY vertex element lacks x, y or z");
    const auto &fprops = elements[face_element].properties;
    for (std::size_t k = 0; k < fprops.size(); ++k)
      if (fprops[k].is_list &&
          (fprops[k].name == "vertex_indices" || fprops[k].name == "vertex_index"))
        ilist = static_cast<int>(k);
    if (ilist < 0)
      throw InputError(name + ": PLY face element lacks a vertex_indices list");
  }

  // --- data ---------------------------------------------------------------------------------
  const std::size_t n_vertices = elements[vertex_element].count;
  std::vector<double> values;
  std::size_t face_number = 0;
  auto add_face = [&](const std::vector<double> &indices, std::size_t line) {
    ++face_number;
    auto where = [&] {
      return name + ": face " + std::to_string(face_number) +
             (line > 0 ? " (line " + std::to_string(line) + ")" : std::string());
    };
    if (indices.size() < 3)
      throw InputError(where() + ": " + std::to_string(indices.size()) +
                       " vertices (needs at least 3)");
    for (double v : indices)
      if (!(v >= 0 && v < static_cast<double>(n_vertices)) || v != std::floor(v))
        throw InputError(where() + ": vertex index " + number_text(v) + " out of range (0.." +
                         std::to_string(n_vertices - 1) + ")");
    for (std::size_t k = 1; k + 1 < indices.size(); ++k) {
      surface.triangles.push_back({static_cast<std::size_t>(indices[0]),
                                   static_cast<std::size_t>(indices[k]),
                                   static_cast<std::size_t>(indices[k + 1])});
      surface.triangle_face.push_back(face_number);
      surface.triangle_line.push_back(line);
    }
  };

  if (format == "ascii") {
    const std::string data = contents.substr(data_start); // the scanner keeps a view of it
    detail::TextScanner scanner(data, name);
    // Line numbers continue after the header.
    const std::size_t line_offset = header_lines;
    for (std::size_t e = 0; e < elements.size(); ++e) {
      for (std::size_t item = 0; item < elements[e].count; ++item) {
        do {
          if (!scanner.next_line())
            throw InputError(name + ": truncated PLY: element '" + printable(elements[e].name) +
                             "' " + std::to_string(item + 1) + " of " +
                             std::to_string(elements[e].count) + " missing");
        } while (scanner.at_line_end());
        const std::size_t line = scanner.line_number() + line_offset;
        std::vector<double> list;
        Vec3 p;
        for (std::size_t k = 0; k < elements[e].properties.size(); ++k) {
          const Property &prop = elements[e].properties[k];
          auto number = [&]() {
            const std::string_view t = scanner.token();
            if (t.empty())
              throw InputError(name + ":" + std::to_string(line) + ": truncated line (missing '" +
                               printable(prop.name) + "')");
            double v;
            const auto [end, error] = std::from_chars(t.data(), t.data() + t.size(), v);
            if (error != std::errc() || end != t.data() + t.size())
              throw InputError(name + ":" + std::to_string(line) + ": cannot read '" +
                               printable(prop.name) + "' from '" + printable(t) + "'");
            return v;
          };
          if (prop.is_list) {
            const double n = number();
            // A list cannot hold more numbers than the file has bytes (and a length beyond
            // the range of long would not convert).
            if (!(n >= 0 && n <= static_cast<double>(data.size())) || n != std::floor(n))
              throw InputError(name + ":" + std::to_string(line) + ": bad list length " +
                               number_text(n));
            list.clear();
            for (long i = 0; i < static_cast<long>(n); ++i)
              list.push_back(number());
          } else {
            const double v = number();
            if (static_cast<int>(e) == vertex_element) {
              if (!std::isfinite(v))
                throw InputError(name + ":" + std::to_string(line) + ": non-finite " +
                                 printable(prop.name) + " coordinate");
              if (static_cast<int>(k) == ix)
                p[0] = v;
              if (static_cast<int>(k) == iy)
                p[1] = v;
              if (static_cast<int>(k) == iz)
                p[2] = v;
            }
          }
          if (static_cast<int>(e) == face_element && static_cast<int>(k) == ilist)
            add_face(list, line);
        }
        if (static_cast<int>(e) == vertex_element)
          surface.vertices.push_back(p);
      }
    }
  } else {
    BinaryCursor cursor(contents, data_start, format == "binary_big_endian", name);
    std::vector<double> list;
    for (std::size_t e = 0; e < elements.size(); ++e) {
      // An element without properties takes no bytes, however many items it declares (a
      // count of 10^18 used to loop for ever).
      if (elements[e].properties.empty())
        continue;
      for (std::size_t item = 0; item < elements[e].count; ++item) {
        const std::string where = "element '" + printable(elements[e].name) + "' " +
                                  std::to_string(item + 1) + " of " +
                                  std::to_string(elements[e].count);
        Vec3 p;
        for (std::size_t k = 0; k < elements[e].properties.size(); ++k) {
          const Property &prop = elements[e].properties[k];
          if (prop.is_list) {
            const double n = cursor.read(prop.count_type, where);
            if (!(n >= 0 && n <= static_cast<double>(contents.size())) || n != std::floor(n))
              throw InputError(name + ": " + where + ": bad list length " + number_text(n));
            list.clear();
            for (long i = 0; i < static_cast<long>(n); ++i)
              list.push_back(cursor.read(prop.type, where));
            if (static_cast<int>(e) == face_element && static_cast<int>(k) == ilist)
              add_face(list, 0);
          } else {
            const double v = cursor.read(prop.type, where);
            if (static_cast<int>(e) == vertex_element) {
              if (!std::isfinite(v))
                throw InputError(name + ": vertex " + std::to_string(item) + ": non-finite " +
                                 printable(prop.name) + " coordinate");
              if (static_cast<int>(k) == ix)
                p[0] = v;
              if (static_cast<int>(k) == iy)
                p[1] = v;
              if (static_cast<int>(k) == iz)
                p[2] = v;
            }
          }
        }
        if (static_cast<int>(e) == vertex_element)
          surface.vertices.push_back(p);
      }
    }
  }
  return surface;
}

} // namespace roche::mesh
