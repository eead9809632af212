#include "cablelash/io/params_io.hpp"

#include <filesystem>
#include <limits>

#include <gtest/gtest.h>

#include "cablelash/core/error.hpp"
#include "cablelash/io/file_io.hpp"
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
