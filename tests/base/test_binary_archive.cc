#include "base/binary_archive.h"
#include "base/errors.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>

#include <unistd.h>

namespace roche {
namespace {

std::filesystem::path temp_file(const std::string &name) {
  return std::filesystem::temp_directory_path() /
         ("roche-test-" + std::to_string(::getpid()) + "-" + name);
}

ArchiveWriter sample() {
  ArchiveWriter w({"test-kind", 3, "run-42", "A/B = 1\nA/C = x\n"});
  w.put<double>("pi", M_PI);
  w.put<double>("nan", std::numeric_limits<double>::quiet_NaN());
  w.put<std::uint32_t>("count", 7);
  w.put<std::int64_t>("negative", -5);
  w.put("flag", true);
  w.put_string("text", std::string("two\nlines\0with a zero", 21));
  w.put_array("doubles", std::vector<double>{1.0 / 3, -0.0, 1e-300});
  w.put_array("ints", std::vector<std::int32_t>{-1, 0, 2});
  w.put_array("empty", std::vector<double>{});
  return w;
}

std::string message_of(const std::string &bytes, const std::string &kind = "test-kind",
                       std::uint32_t version = 3) {
  try {
    ArchiveReader r(bytes, "file.bin", kind, version);
  } catch (const InputError &e) {
    return e.what();
  }
  return "";
}

// Every value comes back bit for bit, with the header.
TEST(BinaryArchive, RoundTrips) {
  const auto file = temp_file("archive.bin");
  sample().write(file);
  EXPECT_FALSE(std::filesystem::exists(file.string() + ".tmp" + std::to_string(::getpid())));
  const auto r = ArchiveReader::read(file, "test-kind", 3);
  EXPECT_EQ(r.header().run_id, "run-42");
  EXPECT_EQ(r.header().input_key, "A/B = 1\nA/C = x\n");
  EXPECT_EQ(r.get<double>("pi"), M_PI);
  EXPECT_TRUE(std::isnan(r.get<double>("nan")));
  EXPECT_EQ(r.get<std::uint32_t>("count"), 7u);
  EXPECT_EQ(r.get<std::int64_t>("negative"), -5);
  EXPECT_TRUE(r.get_flag("flag"));
  EXPECT_EQ(r.get_string("text"), std::string("two\nlines\0with a zero", 21));
  const auto d = r.get_array<double>("doubles");
  ASSERT_EQ(d.size(), 3u);
  EXPECT_EQ(d[0], 1.0 / 3);
  EXPECT_TRUE(std::signbit(d[1]));
  EXPECT_EQ(d[2], 1e-300);
  EXPECT_EQ(r.get_array<std::int32_t>("ints"), (std::vector<std::int32_t>{-1, 0, 2}));
  EXPECT_TRUE(r.get_array<double>("empty").empty());
  std::filesystem::remove(file);
}

// Every cut of the file is refused, naming the file, on one line.
TEST(BinaryArchive, TruncatedFileIsRefused) {
  const std::string bytes = sample().bytes();
  for (std::size_t cut = 0; cut < bytes.size(); ++cut) {
    const std::string m = message_of(bytes.substr(0, cut));
    ASSERT_NE(m.find("file.bin"), std::string::npos) << "cut at " << cut << ": '" << m << "'";
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
  EXPECT_NE(message_of(bytes.substr(0, bytes.size() / 2)).find("truncated"), std::string::npos);
  EXPECT_NE(message_of(bytes + "x").find("file.bin"), std::string::npos);
}

// A flipped bit anywhere after the magic is caught (checksum, or the header's own checks).
TEST(BinaryArchive, FlippedByteIsRefused) {
  const std::string bytes = sample().bytes();
  for (std::size_t i = 8; i < bytes.size(); ++i) {
    std::string bad = bytes;
    bad[i] = static_cast<char>(bad[i] ^ 0x10);
    ASSERT_NE(message_of(bad).find("file.bin"), std::string::npos) << "byte " << i;
  }
  std::string bad = bytes;
  bad[bytes.size() / 2] = static_cast<char>(bad[bytes.size() / 2] ^ 1);
  EXPECT_NE(message_of(bad).find("checksum"), std::string::npos) << message_of(bad);
}

TEST(BinaryArchive, WrongMagicKindOrVersionIsRefused) {
  std::string bytes = sample().bytes();
  EXPECT_NE(message_of("roche-dem-checkpoint 1\nsomething\n").find("is not a Roche test-kind"),
            std::string::npos);
  bytes[0] = 'X';
  EXPECT_NE(message_of(bytes).find("is not a Roche"), std::string::npos);
  EXPECT_NE(message_of(sample().bytes(), "other-kind").find("holds a test-kind, not a other-kind"),
            std::string::npos);
  EXPECT_NE(message_of(sample().bytes(), "test-kind", 4).find("layout version 3"),
            std::string::npos);
  std::string future = sample().bytes();
  future[8] = 9; // format version
  EXPECT_NE(message_of(future).find("format 9"), std::string::npos) << message_of(future);
}

// Asking for a section that is not there, or with another type, is one line too.
TEST(BinaryArchive, MissingOrMistypedSectionIsMalformed) {
  const ArchiveReader r(sample().bytes(), "file.bin", "test-kind", 3);
  EXPECT_THROW(r.get<double>("absent"), InputError);
  EXPECT_THROW(r.get<float>("pi"), InputError);
  EXPECT_THROW(r.get_array<double>("ints"), InputError);
  double three[2];
  EXPECT_THROW(r.get_array("doubles", three, 2), InputError);
}

TEST(BinaryArchive, MissingFileIsNamed) {
  try {
    ArchiveReader::read(temp_file("absent.bin"), "test-kind", 3);
    FAIL();
  } catch (const InputError &e) {
    EXPECT_NE(std::string(e.what()).find("absent.bin"), std::string::npos);
  }
}

TEST(BinaryArchive, RunIdsDiffer) {
  EXPECT_NE(new_run_id(), new_run_id());
  EXPECT_EQ(new_run_id().size(), 16u);
}

} // namespace
} // namespace roche
