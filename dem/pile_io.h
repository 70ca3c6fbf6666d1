#pragma once
// A built rubble pile on disk, so that runs which differ only after construction (timing,
// gravity refresh interval, start distance) do not settle the same pile again: settling is the
// most expensive part of a short run. Plain text, every number with 17 significant digits, so a
// pile read back is bit-for-bit the pile written.
#include "dem/rubble_pile.h"

#include <filesystem>
#include <optional>
#include <string>

namespace roche::dem {

/// `key` (one line) names what the pile was built from, so a reader can tell whether the file
/// belongs to its case (see pile_key()).
void write_pile(const std::filesystem::path &file, const RubblePile &pile,
                const std::string &key = "");
/// Throws InputError if the file is missing or malformed; `key`, if not null, receives the key.
RubblePile read_pile(const std::filesystem::path &file, std::string *key = nullptr);

/// One line naming everything construction depends on: the builder settings (sizes, density,
/// seed, contact law, settling) and a description of the shape (e.g. its file and volume).
std::string pile_key(const RubblePileSettings &s, const std::string &shape);

/// The pile in `file` if it exists and its key is `key`, else nothing.
std::optional<RubblePile> read_matching_pile(const std::filesystem::path &file,
                                             const std::string &key);

} // namespace roche::dem
