// The layout of every JSON file Roche writes (app/json.*): numbers to ten significant digits as
// they always were, null for non-finite numbers, short scalar arrays on one line, keys in
// insertion order; and the readers: first number under a key in file order, collapse brackets.
#include "app/json.h"
#include "base/errors.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

namespace roche::app {
namespace {

TEST(Json, LayoutAndNumberFormatOfTheSummaries) {
  Json j = Json::object();
  j["b"] = 1.0 / 3.0;
  j["a"] = 2.0;
  j["n"] = 12345678901ul; // as a double: ten digits
  j["none"] = std::numeric_limits<double>::quiet_NaN();
  j["flag"] = true;
  j["text"] = "say \"hi\"";
  j["triple"] = std::vector<double>{0.1, -2.5e-7, 3e12};
  j["long"] = std::vector<double>(9, 1.0);
  j["empty"] = Json::object();
  const std::string expected = "{\n"
                               "  \"b\": 0.3333333333,\n"
                               "  \"a\": 2,\n"
                               "  \"n\": 1.23456789e+10,\n"
                               "  \"none\": null,\n"
                               "  \"flag\": true,\n"
                               "  \"text\": \"say \\\"hi\\\"\",\n"
                               "  \"triple\": [0.1, -2.5e-07, 3e+12],\n"
                               "  \"long\": [\n"
                               "    1,\n    1,\n    1,\n    1,\n    1,\n    1,\n    1,\n    1,\n"
                               "    1\n"
                               "  ],\n"
                               "  \"empty\": {}\n"
                               "}\n";
  EXPECT_EQ(to_text(j), expected);
  // What is written parses back to the printed values.
  const Json back = Json::parse(to_text(j));
  EXPECT_DOUBLE_EQ(back["b"].get<double>(), 0.3333333333);
  EXPECT_TRUE(back["none"].is_null());
  EXPECT_EQ(back.begin().key(), "b"); // insertion order kept
}

TEST(Json, FirstNumberUnderAKeyInFileOrder) {
  const Json j = Json::parse(R"({"d_onset_RM": null, "inner": {"d_onset_RM": 2.5, "x": 1},
                                 "d_lift_RM": "n/a", "later": [{"d_lift_RM": 3}],
                                 "d_collapse_RM": [null, 1.75], "other": [1.5, 1.6]})");
  EXPECT_EQ(find_number(j, "d_onset_RM"), 2.5); // the null is skipped, as the table always did
  EXPECT_EQ(find_number(j, "d_lift_RM"), 3.0);
  EXPECT_FALSE(find_number(j, "missing"));
  EXPECT_FALSE(find_number(Json(), "d_onset_RM"));
  const auto bracket = find_bracket(j, "d_collapse_RM");
  ASSERT_TRUE(bracket);
  EXPECT_FALSE(bracket->first);
  EXPECT_EQ(bracket->second, 1.75);
  const auto both = find_bracket(j, "other");
  ASSERT_TRUE(both && both->first);
  EXPECT_EQ(*both->first, 1.5);
  EXPECT_FALSE(find_bracket(j, "d_onset_RM"));
}

TEST(Json, FilesMissingEmptyAndMalformed) {
  const auto dir = std::filesystem::temp_directory_path() / "roche-test-json";
  std::filesystem::create_directories(dir);
  EXPECT_TRUE(read_json_file(dir / "does-not-exist.json").is_null());
  { std::ofstream(dir / "empty.json") << "\n"; }
  EXPECT_TRUE(read_json_file(dir / "empty.json").is_null());
  { std::ofstream(dir / "bad.json") << "{\"a\": 1,"; }
  try {
    read_json_file(dir / "bad.json");
    FAIL() << "a malformed file must be refused";
  } catch (const InputError &e) {
    EXPECT_NE(std::string(e.what()).find("bad.json: not valid JSON"), std::string::npos)
        << e.what();
  }
  Json j = Json::object();
  j["x"] = 0.5;
  write_json_file(dir / "written.json", j);
  EXPECT_EQ(read_json_file(dir / "written.json"), j);
  EXPECT_FALSE(std::filesystem::exists(dir / "written.json.tmp"));
  std::filesystem::remove_all(dir);
}

} // namespace
} // namespace roche::app
