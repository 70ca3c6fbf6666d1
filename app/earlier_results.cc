#include "app/earlier_results.h"

#include "app/json.h"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <iostream>
#include <sstream>
#include <unistd.h>

namespace roche::app {

namespace fs = std::filesystem;

namespace {

constexpr const char *previous_prefix = "previous-";
constexpr const char *overwrite_staging = ".overwritten";

long long nanoseconds(fs::file_time_type t) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
}

/// The newest modification time of `entry` and everything below it (symbolic links not
/// followed), in ns on the file clock.
long long newest_change(const fs::path &entry) {
  std::error_code error;
  long long newest = nanoseconds(fs::symlink_status(entry, error).type() == fs::file_type::symlink
                                     ? fs::file_time_type::min()
                                     : fs::last_write_time(entry, error));
  if (fs::symlink_status(entry, error).type() != fs::file_type::directory)
    return newest;
  for (fs::recursive_directory_iterator
           it(entry, fs::directory_options::skip_permission_denied, error),
       end;
       !error && it != end; it.increment(error)) {
    if (it->is_symlink(error))
      continue;
    const auto t = fs::last_write_time(it->path(), error);
    if (!error)
      newest = std::max(newest, nanoseconds(t));
    error.clear();
  }
  return newest;
}

/// Names that are no command's results: the lock, the history, the mesh cache, a parent's log
/// of this run, the folders of earlier results.
bool never_moved(const std::string &name) {
  return name == "roche.lock" || name == EarlierResults::history_file || name == "mesh-cache" ||
         name == "log.txt" || name.rfind(previous_prefix, 0) == 0 ||
         name.rfind(overwrite_staging, 0) == 0;
}

std::string read_text(const fs::path &file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return text;
}

} // namespace

EarlierResults::EarlierResults(const fs::path &folder, const std::string &command, Policy policy,
                               const std::vector<std::string> &kept,
                               const std::vector<fs::path> &protect)
    : folder_(folder)
    , policy_(policy) {
  const fs::path history = folder / history_file;
  Json records = Json::array();
  if (fs::exists(history)) {
    old_history_ = read_text(history);
    old_history_time_ = fs::last_write_time(history);
    try {
      const Json document = Json::parse(*old_history_);
      if (document.is_object() && document.contains("commands") && document["commands"].is_array())
        records = document["commands"];
    } catch (const std::exception &) {
      // A damaged history attributes nothing: every entry is left alone.
    }
  }
  // Start times and commands, in the order they were started.
  std::vector<std::pair<long long, std::string>> starts;
  for (const auto &r : records)
    if (r.is_object() && r.contains("start_ns") && r["start_ns"].is_string() &&
        r.contains("command") && r["command"].is_string())
      try {
        // A string: the JSON writer keeps 10 significant digits of a number.
        starts.emplace_back(std::stoll(r["start_ns"].get<std::string>()),
                            r["command"].get<std::string>());
      } catch (const std::exception &) {
      }
  std::stable_sort(starts.begin(), starts.end(),
                   [](const auto &a, const auto &b) { return a.first < b.first; });

  std::vector<std::string> mine;
  std::vector<fs::path> leftover_staging;
  for (const auto &entry : fs::directory_iterator(folder)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(overwrite_staging, 0) == 0) {
      leftover_staging.push_back(entry.path()); // of an --overwrite that was killed
      continue;
    }
    bool protected_entry =
        never_moved(name) || std::find(kept.begin(), kept.end(), name) != kept.end();
    for (const auto &p : protect) {
      std::error_code error;
      protected_entry = protected_entry || fs::equivalent(entry.path(), p, error);
    }
    if (protected_entry) {
      if (!never_moved(name))
        left_.push_back(name);
      continue;
    }
    const long long changed = newest_change(entry.path());
    const std::string *owner = nullptr;
    for (const auto &[start, name_of_command] : starts)
      if (start <= changed)
        owner = &name_of_command;
    if (owner && *owner == command && policy != Policy::keep)
      mine.push_back(name);
    else
      left_.push_back(name);
  }
  for (const auto &p : leftover_staging)
    fs::remove_all(p);
  std::sort(mine.begin(), mine.end());

  if (!mine.empty()) {
    if (policy == Policy::move_aside) {
      unsigned n = 0;
      for (const auto &entry : fs::directory_iterator(folder)) {
        const std::string name = entry.path().filename().string();
        if (name.rfind(previous_prefix, 0) == 0)
          try {
            n = std::max(n, static_cast<unsigned>(std::stoul(name.substr(9))));
          } catch (const std::exception &) {
          }
      }
      staging_ = folder / (previous_prefix + std::to_string(n + 1));
      moved_to_ = staging_;
    } else {
      staging_ = folder / (std::string(overwrite_staging) + "-" + std::to_string(::getpid()));
    }
    fs::create_directory(staging_);
    for (const auto &name : mine) {
      fs::rename(folder / name, staging_ / name);
      moved_.push_back(name);
    }
  }

  Json record = Json::object();
  record["command"] = command;
  record["started_utc"] = utc_now();
  record["pid"] = static_cast<long long>(::getpid());
  record["start_ns"] = "0"; // replaced below by the file's own time (ns, file clock)
  records.push_back(record);
  Json document = Json::object();
  document["commands"] = records;
  write_file_atomically(history, to_text(document));
  started_ = nanoseconds(fs::last_write_time(history));
  document["commands"].back()["start_ns"] = std::to_string(started_);
  write_file_atomically(history, to_text(document));
  fs::last_write_time(history,
                      fs::file_time_type(std::chrono::duration_cast<fs::file_time_type::duration>(
                          std::chrono::nanoseconds(started_))));
}

void EarlierResults::finish() {
  if (finished_)
    return;
  finished_ = true;
  std::error_code error;
  bool wrote = false;
  for (const auto &entry : fs::directory_iterator(folder_, error)) {
    const std::string name = entry.path().filename().string();
    if (never_moved(name))
      continue;
    const bool was_here = std::find(left_.begin(), left_.end(), name) != left_.end();
    if (!was_here || newest_change(entry.path()) >= started_) {
      wrote = true;
      break;
    }
  }
  if (!wrote) {
    // As it was: the earlier results back, the history without this command.
    for (const auto &name : moved_)
      fs::rename(staging_ / name, folder_ / name, error);
    if (!staging_.empty())
      fs::remove(staging_, error);
    const fs::path history = folder_ / history_file;
    if (old_history_) {
      write_file_atomically(history, *old_history_);
      fs::last_write_time(history, old_history_time_, error);
    } else {
      fs::remove(history, error);
    }
    if (!moved_.empty())
      std::cout << "note: nothing was written; the earlier results are back in '"
                << folder_.string() << "'" << std::endl;
    moved_.clear();
    moved_to_.reset();
    return;
  }
  if (policy_ == Policy::overwrite && !staging_.empty())
    fs::remove_all(staging_, error);
}

} // namespace roche::app
