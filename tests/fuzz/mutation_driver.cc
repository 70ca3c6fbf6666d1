// Roche's seeded mutation driver: the main() of a fuzz target where libFuzzer is not available
// (the GCC build that CTest runs on every CI run). It runs every seed (the text corpus given on
// the command line and the target's built-in seeds), then inputs made from them by stacked
// random mutations (bit and byte flips, insertions, deletions, duplications, truncations,
// splices of two seeds, tokens and numbers that readers trip over, little-endian integers
// written over binary counts), for a time or input budget, from a fixed seed: the same command
// makes the same inputs. An input that breaks the oracle (fuzz_target.h), crashes or runs
// longer than the per-input timeout is written to the artifact folder and the driver fails.
//
//   fuzz_<target> [--seconds S] [--runs N] [--seed K] [--timeout T] [--max-len B]
//                 [--artifacts DIR] [--replay] <corpus files or folders>...
//
// --replay runs the given inputs only (regression inputs), without mutation.
#include "tests/fuzz/fuzz_target.h"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <fcntl.h>
#include <sys/time.h>
#include <unistd.h>

#if defined(__SANITIZE_ADDRESS__)
#define ROCHE_FUZZ_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define ROCHE_FUZZ_ASAN 1
#endif
#endif
#ifdef ROCHE_FUZZ_ASAN
#include <sanitizer/common_interface_defs.h>
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size);

namespace {

// --- the input being run, for the signal handlers -------------------------------------------
const std::string *current = nullptr;
char artifact_prefix[4096] = "./";
char target_name[256] = "fuzz";
unsigned long long input_number = 0;

void write_all(int fd, const char *p, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w <= 0)
      return;
    p += w;
    n -= static_cast<std::size_t>(w);
  }
}
void say(const char *text) {
  write_all(2, text, std::strlen(text));
}

/// Async-signal-safe: writes the current input to <artifacts>/<kind>-<target>-<n>.
void save_current(const char *kind) {
  if (!current)
    return;
  char path[4608];
  char number[32];
  int k = 0;
  unsigned long long n = input_number;
  char digits[32];
  do {
    digits[k++] = static_cast<char>('0' + n % 10);
    n /= 10;
  } while (n > 0);
  for (int i = 0; i < k; ++i)
    number[i] = digits[k - 1 - i];
  number[k] = 0;
  path[0] = 0;
  std::strncat(path, artifact_prefix, sizeof(path) - 1);
  std::strncat(path, kind, sizeof(path) - std::strlen(path) - 1);
  std::strncat(path, "-", sizeof(path) - std::strlen(path) - 1);
  std::strncat(path, target_name, sizeof(path) - std::strlen(path) - 1);
  std::strncat(path, "-", sizeof(path) - std::strlen(path) - 1);
  std::strncat(path, number, sizeof(path) - std::strlen(path) - 1);
  const int fd = ::open(path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd >= 0) {
    write_all(fd, current->data(), current->size());
    ::close(fd);
    say("roche fuzz: the input is in ");
    say(path);
    say("\n");
  }
}

void on_deadly_signal(int sig) {
  say("\nroche fuzz: deadly signal ");
  say(sig == SIGSEGV   ? "SIGSEGV"
      : sig == SIGABRT ? "SIGABRT"
      : sig == SIGFPE  ? "SIGFPE"
      : sig == SIGBUS  ? "SIGBUS"
                       : "SIGILL");
  say("\n");
  save_current("crash");
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

void on_timeout(int) {
  say("\nroche fuzz: an input ran longer than the per-input timeout (hang)\n");
  save_current("timeout");
  ::_exit(70);
}

#ifdef ROCHE_FUZZ_ASAN
void on_sanitizer_death() {
  save_current("crash");
}
#endif

// --- deterministic random numbers (splitmix64: the same on every platform) -----------------
struct Random {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  std::size_t below(std::size_t n) { return n == 0 ? 0 : static_cast<std::size_t>(next() % n); }
};

// Numbers readers must survive (also used to replace the numbers of a text).
const char *const numbers[] = {
    "0",
    "-0",
    "1",
    "-1",
    "2",
    "3",
    "255",
    "256",
    "65535",
    "2147483647",
    "-2147483648",
    "4294967295",
    "4294967296",
    "9223372036854775807",
    "-9223372036854775808",
    "18446744073709551615",
    "99999999999999999999999",
    "1e308",
    "-1e308",
    "1e-308",
    "1e999",
    "4.9e-324",
    "nan",
    "-nan",
    "inf",
    "-inf",
    "0x10",
    "1.5",
    "1,5",
    "1e",
    "--1",
};

const char *const tokens[] = {
    "\n",
    "\r\n",
    " ",
    "\t",
    "#",
    "/",
    "//",
    "-",
    "+",
    ".",
    "e",
    "=",
    " = ",
    "\\\n",
    "\xef\xbb\xbf",
    // shape formats
    "v ",
    "f ",
    "vt ",
    "vn ",
    "v 0 0 0\n",
    "f 1 2 3\n",
    "f -1 -2 -3\n",
    "f 1/1/1 2//2 3\n",
    "solid",
    "facet normal 0 0 1\n",
    "outer loop\n",
    "vertex 0 0 0\n",
    "endloop\n",
    "endfacet\n",
    "endsolid\n",
    "ply\n",
    "format ascii 1.0\n",
    "format binary_little_endian 1.0\n",
    "format binary_big_endian 1.0\n",
    "element vertex ",
    "element face ",
    "element other 3\n",
    "property float x\n",
    "property double y\n",
    "property list uchar int vertex_indices\n",
    "property list int float vertex_indices\n",
    "property list float uint vertex_index\n",
    "end_header\n",
    "comment ",
    // parameter files
    "subsection ",
    "subsection Body\n",
    "subsection Mesh\n",
    "end\n",
    "set ",
    "include ",
    "#%set\n",
    "Body/Density (kg m-3)=",
    "Orbit/Start distance=",
    "Mesh/Element size (km)=",
    // text piles and checkpoints
    "roche-dem-pile 1\n",
    "ROCHEBIN",
    "fe-stepper",
    "fe-load-path",
    "dem-checkpoint",
    "mesh",
};

const std::uint64_t integers[] = {0,
                                  1,
                                  2,
                                  3,
                                  4,
                                  7,
                                  8,
                                  16,
                                  50,
                                  84,
                                  127,
                                  128,
                                  255,
                                  256,
                                  0x7fff,
                                  0x8000,
                                  0xffff,
                                  0x10000,
                                  0x7fffffff,
                                  0x80000000ULL,
                                  0xffffffffULL,
                                  0x100000000ULL,
                                  0x7fffffffffffffffULL,
                                  0x8000000000000000ULL,
                                  0xffffffffffffffffULL,
                                  0x3ff0000000000000ULL /* 1.0 */,
                                  0x7ff0000000000000ULL /* inf */,
                                  0x7ff8000000000000ULL /* nan */};

void mutate_once(std::string &s, const std::vector<std::string> &pool, Random &r,
                 std::size_t max_len) {
  const std::size_t n = s.size();
  switch (r.below(12)) {
  case 0: // flip a bit
    if (n)
      s[r.below(n)] ^= static_cast<char>(1u << r.below(8));
    break;
  case 1: // random byte
    if (n)
      s[r.below(n)] = static_cast<char>(r.next());
    break;
  case 2: { // interesting byte
    static const char bytes[] = {0,   '\xff', '\x7f', '\x80', '\n', '\r', ' ',  '#',
                                 '/', '-',    '.',    'e',    '0',  '9',  '\t', '='};
    if (n)
      s[r.below(n)] = bytes[r.below(sizeof(bytes))];
    break;
  }
  case 3: { // insert random bytes
    std::string add(1 + r.below(8), '\0');
    for (auto &c : add)
      c = static_cast<char>(r.next());
    s.insert(r.below(n + 1), add);
    break;
  }
  case 4: { // delete a range
    if (!n)
      break;
    const std::size_t at = r.below(n);
    s.erase(at, 1 + r.below(std::max<std::size_t>(1, std::min<std::size_t>(n - at, 64))));
    break;
  }
  case 5: { // duplicate a range somewhere else
    if (!n)
      break;
    const std::size_t at = r.below(n);
    const std::string piece = s.substr(at, 1 + r.below(std::min<std::size_t>(n - at, 256)));
    s.insert(r.below(n + 1), piece);
    break;
  }
  case 6: // truncate
    s.resize(r.below(n + 1));
    break;
  case 7: { // splice with another seed
    const std::string &other = pool[r.below(pool.size())];
    s = s.substr(0, r.below(n + 1)) + other.substr(r.below(other.size() + 1));
    break;
  }
  case 8:
  case 9: { // insert a token or a number
    s.insert(r.below(n + 1), r.below(3) ? tokens[r.below(sizeof(tokens) / sizeof(tokens[0]))]
                                        : numbers[r.below(sizeof(numbers) / sizeof(numbers[0]))]);
    break;
  }
  case 10: { // replace a number of the text by a token
    if (!n)
      break;
    std::size_t at = r.below(n);
    while (at < n && !(s[at] >= '0' && s[at] <= '9'))
      ++at;
    if (at == n)
      break;
    std::size_t end = at;
    while (end < n && ((s[end] >= '0' && s[end] <= '9') || s[end] == '.' || s[end] == 'e'))
      ++end;
    s.replace(at, end - at, numbers[r.below(sizeof(numbers) / sizeof(numbers[0]))]);
    break;
  }
  case 11: { // overwrite a little-endian integer (binary counts, lengths, floats)
    const std::size_t width = r.below(2) ? 4 : 8;
    if (n < width)
      break;
    std::uint64_t v = integers[r.below(sizeof(integers) / sizeof(integers[0]))];
    if (r.below(4) == 0)
      v += r.below(3) - 1;
    const std::size_t at = r.below(n - width + 1);
    for (std::size_t k = 0; k < width; ++k)
      s[at + k] = static_cast<char>((v >> (8 * k)) & 0xff);
    break;
  }
  }
  if (s.size() > max_len)
    s.resize(max_len);
}

std::string read_whole(const std::filesystem::path &file) {
  std::ifstream in(file, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

[[noreturn]] void usage(const char *why) {
  std::fprintf(stderr,
               "%s\nusage: fuzz_<target> [--seconds S] [--runs N] [--seed K] [--timeout T] "
               "[--max-len B] [--artifacts DIR] [--replay] <corpus files or folders>...\n",
               why);
  std::exit(2);
}

} // namespace

int main(int argc, char **argv) {
  double seconds = 10, timeout = 10;
  unsigned long long runs = 0, seed = 1;
  std::size_t max_len = 1 << 16;
  bool replay = false;
  std::vector<std::filesystem::path> inputs;
  std::strncpy(target_name, std::filesystem::path(argv[0]).filename().c_str(),
               sizeof(target_name) - 1);
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc)
        usage(("missing value after " + a).c_str());
      return argv[++i];
    };
    try {
      if (a == "--seconds")
        seconds = std::stod(value());
      else if (a == "--runs")
        runs = std::stoull(value());
      else if (a == "--seed")
        seed = std::stoull(value());
      else if (a == "--timeout")
        timeout = std::stod(value());
      else if (a == "--max-len")
        max_len = std::stoul(value());
      else if (a == "--artifacts") {
        std::string p = value();
        std::filesystem::create_directories(p);
        if (p.back() != '/')
          p += '/';
        std::strncpy(artifact_prefix, p.c_str(), sizeof(artifact_prefix) - 1);
      } else if (a == "--replay")
        replay = true;
      else if (a.rfind("--", 0) == 0)
        usage(("unknown option " + a).c_str());
      else
        inputs.emplace_back(a);
    } catch (const std::logic_error &) {
      usage(("bad value for " + a).c_str());
    }
  }

  // Seeds: every file named or inside a named folder (sorted: the same order everywhere).
  std::vector<std::string> pool, names;
  for (const auto &p : inputs) {
    std::vector<std::filesystem::path> files;
    if (std::filesystem::is_directory(p)) {
      for (const auto &e : std::filesystem::recursive_directory_iterator(p))
        if (e.is_regular_file())
          files.push_back(e.path());
      std::sort(files.begin(), files.end());
    } else if (std::filesystem::is_regular_file(p)) {
      files.push_back(p);
    } else {
      usage(("no such corpus file or folder: " + p.string()).c_str());
    }
    for (const auto &f : files) {
      pool.push_back(read_whole(f));
      names.push_back(f.string());
    }
  }
  if (!replay)
    for (auto &s : roche::fuzz::builtin_seeds()) {
      names.push_back("built-in seed " + std::to_string(names.size()));
      pool.push_back(std::move(s));
    }
  if (pool.empty())
    usage("no seeds");

  for (int sig : {SIGSEGV, SIGABRT, SIGFPE, SIGBUS, SIGILL})
    std::signal(sig, on_deadly_signal);
  std::signal(SIGALRM, on_timeout);
#ifdef ROCHE_FUZZ_ASAN
  __sanitizer_set_death_callback(on_sanitizer_death);
#endif
  itimerval limit{};
  limit.it_value.tv_sec = static_cast<time_t>(timeout);
  limit.it_value.tv_usec =
      static_cast<suseconds_t>((timeout - static_cast<double>(limit.it_value.tv_sec)) * 1e6);
  const itimerval off{};

  auto run_one = [&](const std::string &input) {
    current = &input;
    ++input_number;
    setitimer(ITIMER_REAL, &limit, nullptr);
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t *>(input.data()), input.size());
    setitimer(ITIMER_REAL, &off, nullptr);
    current = nullptr;
  };

  const auto start = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < pool.size(); ++i) {
    if (replay)
      std::fprintf(stderr, "%s: %s\n", target_name, names[i].c_str());
    run_one(pool[i]);
  }
  const unsigned long long n_seeds = pool.size();
  unsigned long long n_mutated = 0;
  Random random{seed};
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  if (!replay)
    while ((runs == 0 || n_mutated < runs) && (seconds <= 0 ? runs > 0 : elapsed() < seconds)) {
      std::string input = pool[random.below(pool.size())];
      for (std::size_t k = 1 + random.below(4); k > 0; --k)
        mutate_once(input, pool, random, max_len);
      run_one(input);
      ++n_mutated;
    }
  const double t = elapsed();
  std::printf("%s: %llu seeds and %llu mutated inputs in %.1f s (%.0f inputs/s), mutation seed "
              "%llu: no crash, no hang, every rejection one line\n",
              target_name, n_seeds, n_mutated, t, t > 0 ? double(n_seeds + n_mutated) / t : 0.0,
              seed);
  return 0;
}
