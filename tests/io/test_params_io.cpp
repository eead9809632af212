#include "cablelash/io/params_io.hpp"

#include <filesystem>
#include <limits>

#include <gtest/gtest.h>

#include "cablelash/core/error.hpp"
#include "cablelash/io/file_io.hpp"
#include "cablelash/io/provenance_json.hpp"
#include "put_file.hpp"
using testing_files::put_file;
static void put_json(const std::string& path, const nlohmann::json& doc) { put_file(path, cablelash::format_json(doc, path)); }

namespace fs = std::filesystem;
using namespace cablelash;

namespace {
std::string error_of(const std::string& json_text) {
  try {
    (void)params_from_json(nlohmann::json::parse(json_text), "p.json");
  } catch (const DataError& e) {
    return e.what();
  }
  return "(no error)";
}
}  // namespace

TEST(ParamsIo, WrittenFileReadsBackExactly) {
  const fs::path dir = fs::temp_directory_path() / "cablelash_test_params_io";
  fs::create_directories(dir);
  const std::string path = (dir / "params.json").string();
  ParamsFile in{{1.0123456789012345, 2.4200000000000004, -2.41}, "mm", "deg"};
  put_json(path, params_to_json(in));
  const ParamsFile out = read_params_file(path);
  EXPECT_EQ(out.params.m, in.params.m);
  EXPECT_EQ(out.params.c_r, in.params.c_r);
  EXPECT_EQ(out.params.c_l, in.params.c_l);
  EXPECT_EQ(out.input_unit, "mm");
  EXPECT_EQ(out.output_unit, "deg");
  const auto doc = nlohmann::json::parse(read_file(path));
  EXPECT_EQ(doc.at("schema_version"), 1);
  EXPECT_EQ(doc.at("model"), "backlash");
  EXPECT_EQ(doc.at("units").at("m"), "deg/mm");
}

TEST(ParamsIo, EachBadValueGivesAnErrorNamingIt) {
  EXPECT_NE(error_of(R"({"m": 1, "c_r": 1})").find("p.json: c_l: missing"), std::string::npos);
  EXPECT_NE(error_of(R"({"m": "one", "c_r": 1, "c_l": 0})").find("m: must be a number"), std::string::npos);
  EXPECT_NE(error_of(R"({"m": -1, "c_r": 1, "c_l": 0})").find("m: must be > 0"), std::string::npos);
  EXPECT_NE(error_of(R"({"m": 1, "c_r": 0, "c_l": 1})").find("c_l: must be <= c_r"), std::string::npos);
  EXPECT_NE(error_of(R"({"schema_version": 7, "m": 1, "c_r": 1, "c_l": 0})").find("schema_version"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"model": "deadzone", "m": 1, "c_r": 1, "c_l": 0})").find("model"), std::string::npos);
  EXPECT_NE(error_of(R"([1, 2])").find("must be a JSON object"), std::string::npos);
}

TEST(ParamsIo, NonFiniteNumbersNeverReachAFile) {
  nlohmann::json doc = {{"fit", {{"rms", std::numeric_limits<double>::quiet_NaN()}}}};
  try {
    put_json((fs::temp_directory_path() / "cablelash_nan.json").string(), doc);
    FAIL();
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("/fit/rms"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(fs::temp_directory_path() / "cablelash_nan.json"));
}

TEST(ParamsIo, BrokenJsonIsADataErrorNamingTheFile) {
  const fs::path path = fs::temp_directory_path() / "cablelash_broken.json";
  put_file(path.string(), "{\"m\": 1,");
  try {
    (void)read_params_file(path.string());
    FAIL();
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos);
  }
}

namespace {
std::string model_error_of(const std::string& json_text) {
  try {
    (void)model_from_json(nlohmann::json::parse(json_text), "pi.json");
  } catch (const DataError& e) {
    return e.what();
  }
  return "(no error)";
}
}  // namespace

TEST(ParamsIo, PiFileReadsBackExactlyWithItsUnits) {
  const fs::path dir = fs::temp_directory_path() / "cablelash_test_params_io";
  fs::create_directories(dir);
  const std::string path = (dir / "pi.json").string();
  ModelFile in;
  PiParams p;
  p.thresholds = {0.0, 0.30000000000000004, 1.1};
  p.weights = {0.1, 2.0000000000000004, 0.0};
  p.linear_gain = 0.25;
  p.offset = -3.3;
  in.params = p;
  in.input_unit = "mm";
  in.output_unit = "deg";
  put_json(path, model_to_json(in));
  const ModelFile out = read_model_file(path);
  ASSERT_NE(out.pi(), nullptr);
  EXPECT_EQ(out.kind(), "pi");
  EXPECT_EQ(out.pi()->thresholds, p.thresholds);
  EXPECT_EQ(out.pi()->weights, p.weights);
  EXPECT_EQ(out.pi()->linear_gain, p.linear_gain);
  EXPECT_EQ(out.pi()->offset, p.offset);
  EXPECT_EQ(out.input_unit, "mm");
  EXPECT_EQ(out.output_unit, "deg");
  EXPECT_EQ(out.model()->kind(), "pi");
  const auto doc = nlohmann::json::parse(read_file(path));
  EXPECT_EQ(doc.at("model"), "pi");
  EXPECT_EQ(doc.at("units").at("weights"), "deg/mm");
  EXPECT_EQ(doc.at("units").at("thresholds"), "mm");
  EXPECT_EQ(doc.at("units").at("offset"), "deg");
  // A backlash-only reader refuses it by its kind.
  try {
    (void)read_params_file(path);
    FAIL();
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("model: \"pi\""), std::string::npos) << e.what();
  }
}

TEST(ParamsIo, BacklashFilesReadUnchangedAsAModel) {
  const std::string path = std::string(CABLELASH_SOURCE_DIR) + "/data/params/laprotek.json";
  const ParamsFile old = read_params_file(path);
  const ModelFile f = read_model_file(path);
  ASSERT_NE(f.backlash(), nullptr);
  EXPECT_EQ(f.kind(), "backlash");
  EXPECT_EQ(f.backlash()->m, old.params.m);
  EXPECT_EQ(f.backlash()->c_r, old.params.c_r);
  EXPECT_EQ(f.backlash()->c_l, old.params.c_l);
  EXPECT_EQ(f.model()->kind(), "backlash");
  // Without "model" (files written before the key): a backlash.
  EXPECT_EQ(model_from_json(nlohmann::json::parse(R"({"m": 1, "c_r": 1, "c_l": 0})"), "old.json").kind(), "backlash");
  EXPECT_EQ(model_to_json(f), params_to_json(old));
}

TEST(ParamsIo, BadPiFilesAreRefusedNamingTheKey) {
  const std::string head = R"({"model": "pi", "linear_gain": 0.1, "offset": 0, )";
  EXPECT_NE(model_error_of(head + R"("thresholds": [0, 1], "weights": [1, -0.5]})")
                .find("pi.json: weights[1]: must be >= 0, got -0.5"),
            std::string::npos);
  EXPECT_NE(model_error_of(head + R"("thresholds": [0, 2, 1], "weights": [1, 1, 1]})")
                .find("pi.json: thresholds[2]: must be > thresholds[1]"),
            std::string::npos);
  EXPECT_NE(model_error_of(head + R"("thresholds": [0, 1, 2], "weights": [1, 1]})")
                .find("pi.json: weights: must have one per threshold (3), got 2 values"),
            std::string::npos);
  EXPECT_NE(model_error_of(head + R"("thresholds": [0, "x"], "weights": [1, 1]})").find("pi.json: thresholds[1]: must be a number"),
            std::string::npos);
  EXPECT_NE(model_error_of(R"({"model": "pi", "thresholds": [0], "weights": [1], "offset": 0})").find("pi.json: linear_gain: missing"),
            std::string::npos);
  EXPECT_NE(model_error_of(head + R"("thresholds": [0, 1], "weights": [1, 1], "standard_errors": {"weights": [0.1]}})")
                .find("pi.json: standard_errors.weights: 1 values, must have one per threshold (2)"),
            std::string::npos);
  EXPECT_NE(model_error_of(R"({"model": "bouc-wen"})").find("model: expected \"backlash\" or \"pi\""), std::string::npos);
}

namespace {
std::string rate_error_of(const std::string& json_text, PiVariants accepted = PiVariants::rate) {
  try {
    (void)model_from_json(nlohmann::json::parse(json_text), "rate.json", accepted);
  } catch (const DataError& e) {
    return e.what();
  }
  return "(no error)";
}
}  // namespace

TEST(ParamsIo, RatePiFileReadsBackExactlyWithItsUnits) {
  const fs::path dir = fs::temp_directory_path() / "cablelash_test_params_io";
  fs::create_directories(dir);
  const std::string path = (dir / "rate_pi.json").string();
  RatePiParams p;
  p.pi.thresholds = {0.0, 0.30000000000000004, 1.1};
  p.pi.weights = {0.1, 2.0000000000000004, 0.0};
  p.pi.linear_gain = 0.25;
  p.pi.offset = -3.3;
  p.rate_gain = 0.2;
  p.rate_scale = 3.0000000000000004;
  p.rate_window_s = 0.048;
  ModelFile in;
  in.params = p;
  in.input_unit = "mm";
  in.output_unit = "deg";
  put_json(path, model_to_json(in));
  const ModelFile out = read_model_file(path, PiVariants::rate);
  ASSERT_NE(out.rate_pi(), nullptr);
  EXPECT_EQ(out.pi(), nullptr);  // never mistaken for the classical PI
  EXPECT_EQ(out.kind(), "pi");
  EXPECT_EQ(out.variant(), "rate");
  EXPECT_EQ(out.rate_pi()->pi.thresholds, p.pi.thresholds);
  EXPECT_EQ(out.rate_pi()->pi.weights, p.pi.weights);
  EXPECT_EQ(out.rate_pi()->pi.linear_gain, p.pi.linear_gain);
  EXPECT_EQ(out.rate_pi()->pi.offset, p.pi.offset);
  EXPECT_EQ(out.rate_pi()->rate_gain, p.rate_gain);
  EXPECT_EQ(out.rate_pi()->rate_scale, p.rate_scale);
  EXPECT_EQ(out.rate_pi()->rate_window_s, p.rate_window_s);
  const auto doc = nlohmann::json::parse(read_file(path));
  EXPECT_EQ(doc.at("model"), "pi");
  EXPECT_EQ(doc.at("variant"), "rate");
  EXPECT_EQ(doc.at("units").at("rate_scale"), "mm/s");
  EXPECT_EQ(doc.at("units").at("rate_window_s"), "s");
  EXPECT_EQ(doc.at("units").at("rate_gain"), "1");
  // The model needs the samples' period: 0.048 s at 2 ms is 24 samples.
  EXPECT_THROW((void)out.model(), DataError);
  const auto model = out.model_at(0.002);
  EXPECT_EQ(model->kind(), "pi");
  ASSERT_NE(dynamic_cast<const RatePiModel*>(model.get()), nullptr);
  EXPECT_EQ(dynamic_cast<const RatePiModel*>(model.get())->window_samples(), 24u);
  // A reader of the classical kinds refuses it by its variant, as the backlash reader does by kind.
  try {
    (void)read_model_file(path);
    FAIL();
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": variant: \"rate\""), std::string::npos) << e.what();
  }
  try {
    (void)read_params_file(path);
    FAIL();
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("model: \"pi\""), std::string::npos) << e.what();
  }
  // A classical PI file reads unchanged by the reader that takes the variant.
  ModelFile classical;
  classical.params = p.pi;
  const ModelFile back = model_from_json(model_to_json(classical), "c.json", PiVariants::rate);
  ASSERT_NE(back.pi(), nullptr);
  EXPECT_EQ(back.variant(), "");
  EXPECT_EQ(back.pi()->weights, p.pi.weights);
  EXPECT_FALSE(model_to_json(classical).contains("variant"));
  // Its hash (provenance) is its own: not the classical PI's of the same weights.
  classical.input_unit = "mm";
  classical.output_unit = "deg";
  EXPECT_NE(params_hash(out), params_hash(classical));
  EXPECT_EQ(params_hash(out), params_hash(read_model_file(path, PiVariants::rate)));
}

TEST(ParamsIo, BadRatePiFilesAreRefusedNamingTheKey) {
  const std::string head =
      R"({"model": "pi", "variant": "rate", "linear_gain": 0.1, "offset": 0, "thresholds": [0, 1], "weights": [1, 1], )";
  EXPECT_NE(rate_error_of(head + R"("rate_gain": -1, "rate_scale": 2, "rate_window_s": 0.05})")
                .find("rate.json: rate_gain: must be >= 0, got -1"),
            std::string::npos);
  EXPECT_NE(rate_error_of(head + R"("rate_gain": 0.2, "rate_scale": 0, "rate_window_s": 0.05})")
                .find("rate.json: rate_scale: must be > 0, got 0"),
            std::string::npos);
  EXPECT_NE(rate_error_of(head + R"("rate_gain": 0.2, "rate_scale": 2})").find("rate.json: rate_window_s: missing"),
            std::string::npos);
  EXPECT_NE(rate_error_of(head + R"("rate_gain": 0.2, "rate_scale": 2, "rate_window_s": "x"})")
                .find("rate.json: rate_window_s: must be a number"),
            std::string::npos);
  EXPECT_NE(rate_error_of(R"({"model": "pi", "variant": "asymmetric", "linear_gain": 0.1, "offset": 0,
                              "thresholds": [0], "weights": [1]})")
                .find("rate.json: variant: expected \"rate\" (or no variant: the classical PI), got \"asymmetric\""),
            std::string::npos);
  EXPECT_NE(rate_error_of(head + R"("rate_gain": 0.2, "rate_scale": 2, "rate_window_s": 0.05})", PiVariants::classical_only)
                .find("rate.json: variant: \"rate\" (a rate-dependent PI) is not taken here"),
            std::string::npos);
}
