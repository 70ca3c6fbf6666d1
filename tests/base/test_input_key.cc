#include "base/input_key.h"

#include <gtest/gtest.h>

namespace roche {
namespace {

std::string key(const std::vector<std::pair<std::string, std::string>> &entries) {
  InputKey k;
  for (const auto &[n, v] : entries)
    k.add(n, v);
  return k.text();
}

TEST(InputKey, NamesTheFirstDifference) {
  const auto here = key({{"Body/Name", "Phobos"},
                         {"Material/Cohesion (kPa)", "40"},
                         {"Material/Friction angle (deg)", "35"}});
  const auto there = key({{"Body/Name", "Phobos"},
                          {"Material/Cohesion (kPa)", "0"},
                          {"Material/Friction angle (deg)", "30"}});
  EXPECT_FALSE(first_key_difference(here, here));
  const auto d = first_key_difference(here, there);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->name, "Material/Cohesion (kPa)");
  EXPECT_EQ(d->here, "40");
  EXPECT_EQ(d->there, "0");
}

TEST(InputKey, AnInputPresentOnOneSideOnlyIsNamed) {
  const auto a = key({{"A/x", "1"}, {"A/y", "2"}, {"A/z", "3"}});
  const auto b = key({{"A/x", "1"}, {"A/z", "3"}});
  auto d = first_key_difference(a, b);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->name, "A/y");
  EXPECT_EQ(d->there, "(absent)");
  d = first_key_difference(b, a);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->name, "A/y");
  EXPECT_EQ(d->here, "(absent)");
}

TEST(InputKey, NumbersAreCanonical) {
  EXPECT_EQ(canonical_value("40"), canonical_value("40.0"));
  EXPECT_EQ(canonical_value(" 4e1 "), "40");
  EXPECT_EQ(canonical_value("0.1"), "0.1");
  EXPECT_EQ(std::stod(canonical_value("0.30000000000000004")), 0.30000000000000004);
  EXPECT_EQ(canonical_value("rescale density"), "rescale density");
  EXPECT_EQ(canonical_value("6, 5, 4"), "6, 5, 4");
}

} // namespace
} // namespace roche
