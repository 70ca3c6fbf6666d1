// With libFuzzer: the target's built-in seeds (fuzz_target.h) go into the first corpus folder
// on the command line, which libFuzzer then reads (and grows) like the rest of the corpus. That
// folder is a temporary one (scripts/test-sanitized, tests/fuzz/CMakeLists.txt): the committed
// corpus is never written to.
#include "tests/fuzz/fuzz_target.h"

#include <fstream>
#include <system_error>

extern "C" int LLVMFuzzerInitialize(int *argc, char ***argv) {
  for (int i = 1; i < *argc; ++i) {
    const std::string a = (*argv)[i];
    if (a.empty() || a[0] == '-')
      continue;
    std::error_code error;
    if (!std::filesystem::is_directory(a, error))
      return 0; // a single input to reproduce: no seeds needed
    std::size_t k = 0;
    for (const auto &seed : roche::fuzz::builtin_seeds()) {
      std::ofstream out(std::filesystem::path(a) / ("builtin-seed-" + std::to_string(k++)),
                        std::ios::binary);
      out.write(seed.data(), static_cast<std::streamsize>(seed.size()));
    }
    return 0;
  }
  return 0;
}
