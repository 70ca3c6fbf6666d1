#pragma once
// One fuzz target per reader. Each target file defines
//   extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size);
//   std::vector<std::string> roche::fuzz::builtin_seeds();
// and is linked either with libFuzzer (clang -fsanitize=fuzzer, the sanitized build) or with
// Roche's own seeded mutation driver (mutation_driver.cc, any compiler). The oracle is the same
// in both: a rejected input throws roche::InputError whose message is one short printable line;
// anything else (another exception type, a crash, a hang, a broken invariant of what was read)
// is reported by fail(), which aborts so that either driver keeps the input.
// docs/developing.md#fuzzing
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace roche::fuzz {

/// Seeds made in code (binary formats, files with a checksum), added to the text corpus in
/// tests/fuzz/corpus/<target>.
std::vector<std::string> builtin_seeds();

/// Report an oracle failure for the current input and abort.
[[noreturn]] void fail(const std::string &what);

/// Run `read`; return true if it returned, false if it threw roche::InputError with a good
/// message (one line, printable, at most max_message_length bytes). Anything else fails.
/// `reader` names the entry point in the failure report. With `computation_error_ok`, a
/// roche::ComputationError with a good message also counts as a rejection (readers whose
/// contract says so, e.g. the mesh cache).
bool accepts(const char *reader, const std::function<void()> &read,
             bool computation_error_ok = false);

/// The one-line rule applied to error messages (empty if the message is good, else why not).
std::string message_problem(const std::string &message);
constexpr std::size_t max_message_length = 600;

/// A private folder for the files a target writes (made once per process, under $TMPDIR).
const std::filesystem::path &scratch_directory();
/// Writes `data` to scratch_directory()/name and returns the path.
std::filesystem::path scratch_file(const std::string &name, const void *data, std::size_t size);

inline std::string as_string(const std::uint8_t *data, std::size_t size) {
  return std::string(reinterpret_cast<const char *>(data), size);
}

} // namespace roche::fuzz
