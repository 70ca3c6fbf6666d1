// The earlier results of a command in its output folder (app/earlier_results.*): moved to
// previous-N, put back when the new command writes nothing, removed with --overwrite; the
// results of other commands and files older than the history are left alone.
#include "app/earlier_results.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <string>
#include <thread>
#include <unistd.h>

namespace roche::app {
namespace {

namespace fs = std::filesystem;
using Policy = EarlierResults::Policy;

fs::path fresh_folder(const std::string &name) {
  const auto folder =
      fs::temp_directory_path() / ("roche-test-earlier-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(folder);
  fs::create_directories(folder);
  return folder;
}

void write(const fs::path &file, const std::string &text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text;
}

std::string read(const fs::path &file) {
  std::ifstream in(file);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// A finished command `name` that wrote `files` (each holding its own name).
void earlier_command(const fs::path &folder, const std::string &name,
                     const std::vector<std::string> &files) {
  EarlierResults earlier(folder, name, Policy::move_aside, {}, {});
  for (const auto &f : files)
    write(folder / f, f);
  earlier.finish();
}

TEST(EarlierResults, TheSameCommandsResultsAreMovedAsideOthersStay) {
  const auto folder = fresh_folder("move");
  write(folder / "notes.txt", "the user's"); // older than any record
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  earlier_command(folder, "surface", {"surface.json"});
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  earlier_command(folder, "run", {"steps.csv", "fields/a.h5"});
  write(folder / "log.txt", "a parent's log");

  EarlierResults again(folder, "run", Policy::move_aside, {}, {});
  ASSERT_TRUE(again.moved_to());
  EXPECT_EQ(*again.moved_to(), folder / "previous-1");
  EXPECT_EQ(again.moved(), (std::vector<std::string>{"fields", "steps.csv"}));
  EXPECT_EQ(read(folder / "previous-1" / "steps.csv"), "steps.csv");
  EXPECT_EQ(read(folder / "previous-1" / "fields" / "a.h5"), "fields/a.h5");
  EXPECT_FALSE(fs::exists(folder / "steps.csv"));
  EXPECT_EQ(read(folder / "surface.json"), "surface.json"); // another command's
  EXPECT_EQ(read(folder / "notes.txt"), "the user's");      // nobody's
  EXPECT_EQ(read(folder / "log.txt"), "a parent's log");    // never moved
  write(folder / "steps.csv", "new");
  again.finish();
  EXPECT_TRUE(fs::exists(folder / "previous-1" / "steps.csv"));

  // The next rerun: previous-2, previous-1 left as it is.
  EarlierResults third(folder, "run", Policy::move_aside, {}, {});
  ASSERT_TRUE(third.moved_to());
  EXPECT_EQ(*third.moved_to(), folder / "previous-2");
  EXPECT_EQ(read(folder / "previous-2" / "steps.csv"), "new");
  EXPECT_EQ(read(folder / "previous-1" / "steps.csv"), "steps.csv");
  fs::remove_all(folder);
}

TEST(EarlierResults, ACommandThatWritesNothingLeavesTheFolderAsItWas) {
  const auto folder = fresh_folder("restore");
  earlier_command(folder, "mesh", {"mesh.msh"});
  const auto history = folder / EarlierResults::history_file;
  const std::string text = read(history);
  const auto time = fs::last_write_time(history);
  {
    EarlierResults failing(folder, "mesh", Policy::move_aside, {}, {});
    EXPECT_FALSE(fs::exists(folder / "mesh.msh"));
    failing.finish(); // e.g. bad input: nothing written
  }
  EXPECT_EQ(read(folder / "mesh.msh"), "mesh.msh");
  EXPECT_FALSE(fs::exists(folder / "previous-1"));
  EXPECT_EQ(read(history), text);
  EXPECT_EQ(fs::last_write_time(history), time);
  fs::remove_all(folder);
}

TEST(EarlierResults, OverwriteRemovesThemOnceTheCommandHasWritten) {
  const auto folder = fresh_folder("overwrite");
  earlier_command(folder, "mesh", {"mesh.msh", "mesh.png"});
  EarlierResults over(folder, "mesh", Policy::overwrite, {}, {});
  EXPECT_FALSE(over.moved_to());
  write(folder / "mesh.msh", "new");
  over.finish();
  std::vector<std::string> names;
  for (const auto &e : fs::directory_iterator(folder))
    names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"mesh.msh", EarlierResults::history_file}));
  EXPECT_EQ(read(folder / "mesh.msh"), "new");
  fs::remove_all(folder);
}

TEST(EarlierResults, ResumeAndReusedEntriesAreKept) {
  const auto folder = fresh_folder("keep");
  earlier_command(folder, "critical-cohesion", {"trials/C0kPa/summary.json", "table.csv"});
  {
    EarlierResults resumed(folder, "critical-cohesion", Policy::keep, {}, {});
    EXPECT_TRUE(resumed.moved().empty());
    write(folder / "table.csv", "x");
    resumed.finish();
  }
  EarlierResults rerun(folder, "critical-cohesion", Policy::move_aside, {"trials"}, {});
  EXPECT_EQ(rerun.moved(), (std::vector<std::string>{"table.csv"}));
  EXPECT_TRUE(fs::exists(folder / "trials" / "C0kPa" / "summary.json"));
  fs::remove_all(folder);
}

} // namespace
} // namespace roche::app
