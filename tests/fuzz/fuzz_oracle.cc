// The oracle shared by every fuzz target (fuzz_target.h).
#include "tests/fuzz/fuzz_target.h"

#include "base/errors.h"

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <system_error>
#include <typeinfo>

#include <unistd.h>

namespace roche::fuzz {

void fail(const std::string &what) {
  std::fprintf(stderr, "\nroche fuzz oracle: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

std::string message_problem(const std::string &message) {
  if (message.empty())
    return "empty message";
  if (message.size() > max_message_length)
    return "message of " + std::to_string(message.size()) + " bytes (at most " +
           std::to_string(max_message_length) + ")";
  for (std::size_t i = 0; i < message.size();) {
    const auto u = static_cast<unsigned char>(message[i]);
    if (u == '\n' || u == '\r')
      return "message of more than one line";
    if ((u < 0x20 && u != '\t') || u == 0x7f)
      return "message holds the control byte " + std::to_string(u);
    // UTF-8 (checked here on its own, not with base/printable.h): a lead byte and its
    // continuation bytes.
    const std::size_t n = u < 0x80         ? 1
                          : (u >> 5) == 6  ? 2
                          : (u >> 4) == 14 ? 3
                          : (u >> 3) == 30 ? 4
                                           : 0;
    if (n == 0 || i + n > message.size())
      return "message is not UTF-8 (byte " + std::to_string(u) + ")";
    for (std::size_t k = 1; k < n; ++k)
      if ((static_cast<unsigned char>(message[i + k]) & 0xc0) != 0x80)
        return "message is not UTF-8 (byte " + std::to_string(u) + ")";
    i += n;
  }
  return "";
}

bool accepts(const char *reader, const std::function<void()> &read, bool computation_error_ok) {
  const auto check = [&](const char *type, const std::string &message) {
    if (const std::string problem = message_problem(message); !problem.empty())
      fail(std::string(reader) + " threw " + type + " with a bad message (" + problem + "): [" +
           message.substr(0, 2000) + "]");
  };
  try {
    read();
    return true;
  } catch (const InputError &error) {
    check("InputError", error.what());
  } catch (const ComputationError &error) {
    if (!computation_error_ok)
      fail(std::string(reader) + " reported bad input as a ComputationError: " + error.what());
    check("ComputationError", error.what());
  } catch (const std::exception &error) {
    fail(std::string(reader) + " let a " + typeid(error).name() + " escape: " + error.what());
  } catch (...) {
    fail(std::string(reader) + " let an exception of unknown type escape");
  }
  return false;
}

namespace {
/// $ROCHE_FUZZ_TMPDIR, else /dev/shm (memory: a target writes a file per input, which on a
/// disk costs milliseconds: 300 instead of 20 000 inputs per second), else $TMPDIR or /tmp.
std::string scratch_base() {
  if (const char *dir = std::getenv("ROCHE_FUZZ_TMPDIR"); dir && *dir)
    return dir;
  if (::access("/dev/shm", W_OK | X_OK) == 0)
    return "/dev/shm";
  if (const char *dir = std::getenv("TMPDIR"); dir && *dir)
    return dir;
  return "/tmp";
}

std::filesystem::path make_scratch_directory() {
  std::string pattern = scratch_base() + "/roche-fuzz-XXXXXX";
  if (!::mkdtemp(pattern.data()))
    fail("cannot make a scratch folder from " + pattern);
  const std::filesystem::path directory = pattern;
  static const std::filesystem::path keep = directory;
  std::atexit([] {
    std::error_code ignored;
    std::filesystem::remove_all(keep, ignored);
  });
  return directory;
}
} // namespace

const std::filesystem::path &scratch_directory() {
  static const std::filesystem::path directory = make_scratch_directory();
  return directory;
}

std::filesystem::path scratch_file(const std::string &name, const void *data, std::size_t size) {
  const std::filesystem::path file = scratch_directory() / name;
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(static_cast<const char *>(data), static_cast<std::streamsize>(size));
  if (!out)
    fail("cannot write the scratch file " + file.string());
  return file;
}

} // namespace roche::fuzz
