#pragma once
// An input key: the canonical text of what a file or run was made from, one "name = value" line
// per input (every case parameter after parsing and --set, the mesh, the degree, the process
// count, the code version). Two keys are compared line by line so that a refusal can name the
// first input that differs.
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace roche {

/// Builds a key: add() in a fixed order, then text().
class InputKey {
public:
  void add(const std::string &name, const std::string &value);
  const std::string &text() const { return text_; }

private:
  std::string text_;
};

/// The first input whose value differs between two keys (an input missing in one of them has
/// the value "(absent)").
struct KeyDifference {
  std::string name;
  std::string here;  ///< value in the key of this invocation
  std::string there; ///< value in the key stored in the file
};
std::optional<KeyDifference> first_key_difference(const std::string &here,
                                                  const std::string &there);

/// A number written canonically (shortest text that reads back to the same double), so that
/// "40" and "40.0" agree; any other text is returned unchanged, trimmed.
std::string canonical_value(const std::string &value);

} // namespace roche
