#pragma once
// The results an earlier run of the same command left in an output folder: moved aside to
// <folder>/previous-<N>/ before the command writes (the default), replaced (--overwrite), or
// continued (--resume), never mixed with the new ones (docs/run.md#folders).
//
// Which entries are whose: <folder>/roche-history.json lists every command started in the
// folder with its start time (the file's own modification time right after it was written, so
// on the file system's clock). A top-level entry belongs to the last command started at or
// before its newest modification time (of any file below it): to the run that was killed as
// much as to one that finished. Entries older than every record (the user's files, results of
// a Roche without the history) belong to none and are left alone, as are the results of other
// commands (a case folder holds `run`, `surface` and `dem` results side by side for `roche
// compare`), the lock, mesh-cache/ (reused by content), log.txt (a parent's log of this run)
// and the previous-<N> folders.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace roche::app {

class EarlierResults {
public:
  enum class Policy {
    move_aside, ///< into <folder>/previous-<N>, N one more than the largest there
    overwrite,  ///< removed once the command has written something
    keep        ///< left in place (--resume, or a command that adds to them)
  };

  /// Rank 0, with the folder's lock held, before the command writes anything. `command`: the
  /// command's name; `kept`: top-level names the command reuses by content (left in place);
  /// `protect`: files never moved (the parameter file, when it lies in the folder).
  EarlierResults(const std::filesystem::path &folder, const std::string &command, Policy policy,
                 const std::vector<std::string> &kept,
                 const std::vector<std::filesystem::path> &protect);

  /// The command has ended (returned or thrown). If it wrote nothing into the folder, the
  /// earlier results go back where they were and the history file is as it was (a command that
  /// stops on bad input leaves the folder unchanged); else, with --overwrite, they are removed.
  void finish();

  /// Where the earlier results went (move_aside), if there were any.
  const std::optional<std::filesystem::path> &moved_to() const { return moved_to_; }
  /// The top-level names that were moved (or staged for removal).
  const std::vector<std::string> &moved() const { return moved_; }

  static constexpr const char *history_file = "roche-history.json";

private:
  std::filesystem::path folder_;
  std::filesystem::path staging_; ///< previous-<N> or the hidden folder of --overwrite
  Policy policy_;
  std::optional<std::filesystem::path> moved_to_;
  std::vector<std::string> moved_;
  std::vector<std::string> left_; ///< entries left in place (other commands', the user's)
  std::optional<std::string> old_history_;
  std::filesystem::file_time_type old_history_time_{};
  long long started_ = 0; ///< this command's start on the file clock (ns)
  bool finished_ = false;
};

} // namespace roche::app
