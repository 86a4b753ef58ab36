// The registries of the coupling layer's named choices (choices.hpp, drag_law_names()): every name
// reads back as its value and is written as itself, no name is given twice, and the messages of an
// unknown name list exactly the registry's names.
#include <set>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "slagdem/coupling/choices.hpp"
#include "slagdem/coupling/drag.hpp"
#include "slagdem/coupling/interpolation.hpp"
#include "slagdem/coupling/void_fraction.hpp"

using namespace slagdem::coupling;

namespace {

template <class E, std::size_t N, class Parse>
void check_registry(const NamedChoice<E> (&registry)[N], Parse parse) {
  std::set<std::string> seen;
  for (const auto& c : registry) {
    EXPECT_TRUE(seen.insert(c.name).second) << c.name << " is registered twice";
    EXPECT_EQ(parse(c.name), c.value) << c.name;
    EXPECT_STREQ(to_string(c.value), c.name);
  }
  try {
    parse("no-such-name");
    FAIL() << "no error for an unknown name";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("'no-such-name'; valid names: " + joined_names(choice_names(registry))), std::string::npos)
        << msg;
  }
}

}  // namespace

TEST(Choices, VoidFractionModels) {
  check_registry(kVoidFractionModels, parse_void_fraction_model);
  EXPECT_EQ(choice_names(kVoidFractionModels), (std::vector<std::string>{"centre", "divided"}));
}

TEST(Choices, InteractionModels) {
  check_registry(kInteractionModels, parse_interaction_model);
  EXPECT_EQ(choice_names(kInteractionModels), (std::vector<std::string>{"A", "B"}));
}

TEST(Choices, Interpolations) {
  check_registry(kInterpolations, parse_interpolation);
  EXPECT_EQ(choice_names(kInterpolations), (std::vector<std::string>{"cell", "trilinear"}));
}

TEST(Choices, DragLawsOnceEachAndMadeByName) {
  const auto names = drag_law_names();
  std::set<std::string> seen(names.begin(), names.end());
  EXPECT_EQ(seen.size(), names.size());
  for (const auto& n : names) EXPECT_STREQ(make_drag_law(n)->name(), n.c_str());
  try {
    make_drag_law("Stokes");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'Stokes'; valid names: " + joined_names(names)), std::string::npos)
        << e.what();
  }
}
