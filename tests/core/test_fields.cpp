#include "cablelash/core/fields.hpp"

#include <gtest/gtest.h>

using namespace cablelash;

namespace {
// A struct of each kind of field the tables hold.
struct Gear {
  double ratio = 2.0;   //!< [-] > 0
  int teeth = 20;       //!< [-] 8..200
  bool greased = true;  //!< [-]
  std::string name = "spur";
};
const FieldTable<Gear>& gear_fields() {
  static const FieldTable<Gear> t{"gear",
                                  {{"ratio", &Gear::ratio, "-", Rule::above(0), "output turns per input turn"},
                                   {"teeth", &Gear::teeth, "-", Rule::integers(8, 200), "teeth of the pinion"},
                                   {"greased", &Gear::greased, "-", Rule::any(), "lubricated"},
                                   {"name", &Gear::name, "-", Rule::any(), "what to call it"}}};
  return t;
}
}  // namespace

TEST(Fields, CheckNamesTheFirstFieldThatBreaksItsRule) {
  Gear g;
  EXPECT_FALSE(check_fields(g, gear_fields(), "gear.").has_value());
  g.ratio = -0.5;
  g.teeth = 3;
  const CheckResult p = check_fields(g, gear_fields(), "gear.");
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->message(), "gear.ratio: must be > 0, got -0.5");
  g.ratio = std::nan("");
  EXPECT_EQ(check_fields(g, gear_fields(), "").value().message(), "ratio: must be > 0, got nan");
  g.ratio = 1.0;
  EXPECT_EQ(check_fields(g, gear_fields(), "").value().message(), "teeth: must be in 8..200, got 3");
}

TEST(Fields, RulesAreIntervalsWithTheirEnds) {
  EXPECT_FALSE(Rule::above(0).holds(0.0));
  EXPECT_TRUE(Rule::at_least(0).holds(0.0));
  EXPECT_FALSE(Rule::at_least(0).holds(std::numeric_limits<double>::infinity()));
  const Rule unit = Rule::interval(0, true, 1, false, "in (0, 1]");
  EXPECT_TRUE(unit.holds(1.0));
  EXPECT_FALSE(unit.holds(0.0));
  EXPECT_TRUE(Rule::integers(2, 5).holds(5.0));
}

TEST(Fields, SetFromTextParsesByTypeAndSaysWhatItWants) {
  Gear g;
  const auto& t = gear_fields();
  EXPECT_FALSE(set_field_text(g, *t.find("ratio"), "0.25", "gear.ratio").has_value());
  EXPECT_EQ(g.ratio, 0.25);
  EXPECT_FALSE(set_field_text(g, *t.find("teeth"), "+40", "gear.teeth").has_value());
  EXPECT_EQ(g.teeth, 40);
  EXPECT_FALSE(set_field_text(g, *t.find("greased"), "false", "gear.greased").has_value());
  EXPECT_FALSE(g.greased);
  EXPECT_EQ(set_field_text(g, *t.find("teeth"), "4.5", "gear.teeth").value().message(),
            "gear.teeth: must be an integer, got \"4.5\"");
  EXPECT_EQ(set_field_text(g, *t.find("greased"), "yes", "gear.greased").value().message(),
            "gear.greased: must be true or false, got \"yes\"");
  EXPECT_FALSE(set_field_text(g, *t.find("name"), "helical", "gear.name").has_value());
  EXPECT_EQ(g.name, "helical");
}

TEST(Fields, MarkdownHasOneRowPerFieldWithDefaults) {
  const std::string md = fields_markdown(gear_fields(), Gear{});
  EXPECT_NE(md.find("| `gear.ratio` | - | 2 | > 0 | output turns per input turn |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `gear.teeth` | - | 20 | in 8..200 | teeth of the pinion |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `gear.greased` | - | true | true or false | lubricated |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `gear.name` | - | \"spur\" | text | what to call it |"), std::string::npos) << md;
  FieldTable<Gear> piped{"", {{"ratio", &Gear::ratio, "-", Rule::above(0), "|out| / |in|"}}};
  EXPECT_NE(fields_markdown(piped, Gear{}).find("| \\|out\\| / \\|in\\| |"), std::string::npos)
      << fields_markdown(piped, Gear{});
}

TEST(Fields, FieldErrorIsADataErrorWithItsProblem) {
  const FieldError e(number_problem("plant.mu", -0.1, "must be >= 0"), "s.json");
  EXPECT_EQ(std::string(e.what()), "s.json: plant.mu: must be >= 0, got -0.1");
  EXPECT_EQ(e.code(), ExitCode::data);
  EXPECT_EQ(e.problem().field, "plant.mu");
}
