// The generic model registry and parameter declarations (core/): lookup by name, the error
// that lists the valid names, defaults filled from the declarations, typed values.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "core/Registry.hpp"

namespace {

using namespace dlm::core;

struct Law {
  virtual ~Law() = default;
  virtual double value(double x) const = 0;
};
struct Linear final : Law {
  explicit Linear(const Parameters& p) : a(p.number("slope")), n(p.integer("times")) {}
  double value(double x) const final { return a * x * static_cast<double>(n); }
  double a;
  long n;
};
struct Zero final : Law {
  double value(double) const final { return 0.0; }
};
struct Info {
  bool has_forces = true;
};

using LawRegistry = Registry<Law, Info, double>;

LawRegistry make_registry() {
  return LawRegistry(
      "law", "test.law",
      {{"linear",
        "a x n",
        {positive("slope", 2.0, 10.0, "1/cm", "slope a"), integer("times", 1, 1, 5, "n")},
        [](const Parameters& p, double offset) {
          auto l = std::make_unique<Linear>(p);
          l->a += offset;
          return std::unique_ptr<Law>(std::move(l));
        },
        {}},
       {"zero",
        "no value",
        {},
        [](const Parameters&, double) { return std::unique_ptr<Law>(std::make_unique<Zero>()); },
        Info{false}}});
}

TEST(Registry, MakesByNameWithDeclaredDefaults) {
  const auto r = make_registry();
  const auto l = r.make("linear", Parameters{}, 0.0);  // slope 2, times 1
  EXPECT_DOUBLE_EQ(l->value(3.0), 6.0);
  const auto m = r.make("linear", Parameters{}.set("times", 3), 0.5);  // slope 2.5
  EXPECT_DOUBLE_EQ(m->value(2.0), 15.0);
  EXPECT_DOUBLE_EQ(r.make(ModelChoice{"zero", {}}, 0.0)->value(7.0), 0.0);
  EXPECT_FALSE(r.at("zero").info.has_forces);
  EXPECT_TRUE(r.at("linear").info.has_forces);
}

TEST(Registry, UnknownNameListsTheValidOnes) {
  const auto r = make_registry();
  try {
    r.at("quadratic");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "test.law = \"quadratic\" is unknown; valid laws: \"linear\", \"zero\"");
  }
  EXPECT_EQ(r.find("quadratic"), nullptr);
}

TEST(Registry, ChecksGivenValuesAgainstTheDeclarations) {
  const auto r = make_registry();
  // Out of range, wrong type, undeclared anywhere: refused, naming the key.
  try {
    r.make("linear", Parameters{}.set("slope", 0.0), 0.0);
    FAIL() << "slope 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("test.slope = 0.000000 must be > 0 and <= 10"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(r.make("linear", Parameters{}.set("times", 2.5), 0.0), std::invalid_argument);
  EXPECT_THROW(r.make("linear", Parameters{}.set("times", 9), 0.0), std::invalid_argument);
  EXPECT_THROW(r.make("zero", Parameters{}.set("colour", 1.0), 0.0), std::invalid_argument);
  // A key another entry declares is ignored (the scene reader warns about it).
  EXPECT_DOUBLE_EQ(r.make("zero", Parameters{}.set("slope", 50.0), 0.0)->value(1.0), 0.0);
}

TEST(Parameters, ValidateListsAndChoices) {
  const std::vector<ParameterSpec> specs = {
      choice("mode", "a", {{"a", "first"}, {"b", "second"}}, "m"),
      number_list("xy", 6, -10, 10, "cm", "vertices")};
  EXPECT_NO_THROW(validate(specs, Parameters{}.set("mode", "b"), ""));
  EXPECT_THROW(validate(specs, Parameters{}.set("mode", "c"), ""), std::invalid_argument);
  EXPECT_NO_THROW(validate(specs, Parameters{}.set("xy", std::vector<double>(6, 1.0)), ""));
  EXPECT_THROW(validate(specs, Parameters{}.set("xy", std::vector<double>(5, 1.0)), ""),
               std::invalid_argument);  // too short
  EXPECT_THROW(validate(specs, Parameters{}.set("xy", std::vector<double>(6, 11.0)), ""),
               std::invalid_argument);  // out of range
}

TEST(Registry, RejectsAnEntryNamedTwice) {
  using R = Registry<Law>;
  EXPECT_THROW(R("law", "k",
                 {{"a", "", {}, [](const Parameters&) { return std::unique_ptr<Law>(); }, {}},
                  {"a", "", {}, [](const Parameters&) { return std::unique_ptr<Law>(); }, {}}}),
               std::logic_error);
}

TEST(Parameters, TypedValuesAndDefaults) {
  const std::vector<ParameterSpec> specs = {
      positive("h", 0.1, 1.0, "cm", "size"), integer("k", 10, 1, 100, "count"),
      boolean("flag", false, "switch"), choice("mode", "a", {{"a", "first"}, {"b", "second"}}, "m"),
      number_list("xy", 6, -10, 10, "cm", "vertices")};
  const Parameters p = Parameters::with_defaults(specs, Parameters{}.set("k", 4).set("extra", 1.0));
  EXPECT_DOUBLE_EQ(p.number("h"), 0.1);
  EXPECT_EQ(p.integer("k"), 4);
  EXPECT_DOUBLE_EQ(p.number("k"), 4.0);  // an integer reads as a number
  EXPECT_FALSE(p.boolean("flag"));
  EXPECT_EQ(p.text("mode"), "a");
  EXPECT_TRUE(p.list("xy").empty());
  EXPECT_FALSE(p.has("extra"));  // only declared keys are kept
  EXPECT_THROW(p.number("mode"), std::invalid_argument);
  EXPECT_THROW(p.number("missing"), std::invalid_argument);
  EXPECT_TRUE(specs[0].in_range(1.0));
  EXPECT_FALSE(specs[0].in_range(0.0));  // open lower end
  EXPECT_FALSE(specs[0].in_range(std::nan("")));
}

}  // namespace
