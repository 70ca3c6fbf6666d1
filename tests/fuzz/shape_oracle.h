#pragma once
// The shape targets' oracle on top of fuzz_target.h: what a reader returns keeps the contract of
// mesh/shape_reader.h (indices in range, one face and line per triangle, finite coordinates),
// and a surface that reads is then validated (validate_surface must reject it in one line or
// accept it), as `roche` does with every shape file.
#include "mesh/shape_reader.h"

#include <functional>
#include <string>

namespace roche::fuzz {

/// The largest surface that is also validated (validation of bigger ones costs too much time
/// per input; the readers are fuzzed on any size).
constexpr std::size_t max_validated_triangles = 4000;

void check_shape_reader(const char *reader, const std::function<mesh::RawSurface()> &read);

/// Little helpers for binary seeds.
void append_float_le(std::string &out, float value);
void append_u32_le(std::string &out, std::uint32_t value);

} // namespace roche::fuzz
