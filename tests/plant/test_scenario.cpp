// Scenario files: strict keys, named range errors, bundled scenarios, overrides.
#include "cablelash/plant/scenario.hpp"

#include <gtest/gtest.h>

#include "cablelash/core/error.hpp"

namespace cablelash {
namespace {

std::string error_of(const nlohmann::json& doc) {
  try {
    (void)scenario_from_json(doc, "s.json");
  } catch (const DataError& e) {
    return e.what();
  }
  return "";
}

TEST(Scenario, UnknownKeysAreErrorsNamingTheKey) {
  EXPECT_EQ(error_of({{"plant", {{"muu", 0.1}}}}), "s.json: plant.muu: unknown key");
  EXPECT_EQ(error_of({{"colour", "red"}}), "s.json: colour: unknown key");
  EXPECT_EQ(error_of({{"solver", {{"rtol", 1e-6}, {"order", 2}}}}), "s.json: solver.order: unknown key");
}

TEST(Scenario, OutOfRangeValuesAreErrorsNamingTheKey) {
  EXPECT_EQ(error_of({{"plant", {{"mu", -0.1}}}}), "s.json: plant.mu: must be >= 0, got -0.1");
  EXPECT_EQ(error_of({{"plant", {{"N", 1}}}}), "s.json: plant.N: must be in 2..10000, got 1");
  EXPECT_EQ(error_of({{"plant", {{"EA", "stiff"}}}}), "s.json: plant.EA: must be a number");
  EXPECT_EQ(error_of({{"solver", {{"max_steps", 0}}}}), "s.json: solver.max_steps: must be >= 1, got 0");
  EXPECT_EQ(error_of({{"log", {{"rate_hz", 0}}}}), "s.json: log.rate_hz: must be > 0, got 0");
  EXPECT_EQ(error_of({{"sensors", {{"noise_std_deg", -1}}}}),
            "s.json: sensors.noise_std_deg: must be >= 0, got -1");
  EXPECT_NE(error_of({{"command", {{"trajectory", "sine:amp=1,frq=2"}}}}).find("command.trajectory"),
            std::string::npos);
  EXPECT_NE(error_of({{"plant", {{"friction", "viscous"}}}}).find("plant.friction"), std::string::npos);
}

TEST(Scenario, BundledScenariosLoadAndRoundTrip) {
  for (const std::string& name : bundled_scenario_names()) {
    const Scenario s = load_scenario(name);
    EXPECT_EQ(s.name, name);
    const Scenario back = scenario_from_json(scenario_to_json(s), "round trip");
    EXPECT_EQ(scenario_to_json(back), scenario_to_json(s));
  }
  const Scenario lap = load_scenario("laprotek");
  EXPECT_DOUBLE_EQ(lap.sensors.motor_resolution_deg, 0.18);  // the paper's encoders
  EXPECT_DOUBLE_EQ(lap.sensors.output_resolution_deg, 0.025);
  const Scenario poly = load_scenario("polymer");
  EXPECT_TRUE(poly.plant.viscoelastic());
  EXPECT_GT(poly.plant.k_L, 0.0);
}

TEST(Scenario, OverridesSetDottedKeys) {
  const Scenario s = load_scenario("laprotek", {"plant.mu=0.2", "solver.max_steps=10",
                                                "plant.friction=lugre", "solver.stability_limit_detection=true"});
  EXPECT_DOUBLE_EQ(s.plant.mu, 0.2);
  EXPECT_EQ(s.solver.max_steps, 10);
  EXPECT_EQ(s.plant.friction, FrictionLaw::lugre);
  EXPECT_TRUE(s.solver.stability_limit_detection);
  EXPECT_THROW((void)load_scenario("laprotek", {"plant.mu"}), UsageError);
  EXPECT_THROW((void)load_scenario("laprotek", {"plant.nu=1"}), DataError);
  EXPECT_THROW((void)load_scenario("/nonexistent/scenario.json"), InputError);
}

}  // namespace
}  // namespace cablelash
