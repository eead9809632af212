// Scenario files: strict keys, named range errors, bundled scenarios, overrides.
#include "cablelash/plant/scenario.hpp"

#include <gtest/gtest.h>

#include "cablelash/core/error.hpp"
#include "cablelash/io/file_io.hpp"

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
  EXPECT_EQ(error_of({{"plant", {{"muu", 0.1}}}}).rfind("s.json: plant.muu: unknown key; keys are: J_m, b_m, ", 0), 0u);
  EXPECT_EQ(error_of({{"colour", "red"}}),
            "s.json: colour: unknown key; keys are: name, description, schema_version, plant, command, log, sensors, "
            "solver");
  EXPECT_EQ(error_of({{"solver", {{"rtol", 1e-6}, {"order", 2}}}}),
            "s.json: solver.order: unknown key; keys are: rtol, atol, max_order, max_step, max_steps, "
            "stability_limit_detection, nonlin_conv_coef, lsetup_frequency, jac_eval_frequency, max_nonlin_iters");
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
  EXPECT_THROW((void)load_scenario("laprotek", {"plant.mu"}), FieldError);
  EXPECT_THROW((void)load_scenario("laprotek", {"plant.nu=1"}), DataError);
  EXPECT_THROW((void)load_scenario("/nonexistent/scenario.json"), InputError);
}


// The docs table is generated from the field tables; a change to either without the other
// fails here. Regenerate with `cmake --build build --target update-scenario-keys`.
TEST(ScenarioKeys, DocsMatchTheFieldTables) {
  const std::string path = std::string(CABLELASH_SOURCE_DIR) + "/docs/scenario-keys.md";
  EXPECT_EQ(read_file(path), scenario_keys_markdown())
      << path << " is out of date: run `cmake --build build --target update-scenario-keys`";
}

TEST(ScenarioKeys, EveryKeyCanBeSetAndReadsBack) {
  // Each key set to its own default through --set reads back unchanged, and the list
  // covers every key scenario_to_json writes.
  const Scenario base = load_scenario("laprotek");
  const nlohmann::json doc = scenario_to_json(base);
  std::size_t written = 0;
  for (const auto& [section, value] : doc.items()) written += value.is_object() ? value.size() : 1;
  EXPECT_EQ(scenario_keys().size() + 1, written) << "scenario_keys() and scenario_to_json() differ (+1: schema_version)";
  for (const std::string& key : scenario_keys()) {
    const auto dot = key.find('.');
    const nlohmann::json& v = dot == std::string::npos ? doc.at(key) : doc.at(key.substr(0, dot)).at(key.substr(dot + 1));
    const std::string text = v.is_string() ? v.get<std::string>() : v.dump();
    const Scenario s = load_scenario("laprotek", {key + "=" + text});
    EXPECT_EQ(scenario_to_json(s), doc) << key;
  }
}

TEST(ScenarioKeys, SetReachesTheSensorsAndTheCommand) {
  const Scenario s = load_scenario("laprotek", {"sensors.seed=7", "command.trajectory=sine:amp=2,freq=1",
                                                "log.rate_hz=250", "name=2"});
  EXPECT_EQ(s.sensors.seed, 7u);
  EXPECT_EQ(s.command, "sine:amp=2,freq=1");
  EXPECT_EQ(s.log_rate_hz, 250.0);
  EXPECT_EQ(s.name, "2");
  try {
    (void)load_scenario("laprotek", {"sensors.seed=-3"});
    FAIL() << "expected a FieldError";
  } catch (const FieldError& e) {
    EXPECT_EQ(std::string(e.what()), "scenario laprotek: sensors.seed: must be >= 0, got -3");
  }
}

}  // namespace
}  // namespace cablelash
