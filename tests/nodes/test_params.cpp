// Parameters: defaults < YAML < flags, errors that name the key, and the shipped config files load and
// restate the defaults.
#include <gtest/gtest.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>

#include "localization_params.hpp"
#include "mapping_params.hpp"

namespace dtrrt::runtime {
namespace {

class ParamsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    file_ = std::filesystem::temp_directory_path() / ("dtrrt_params_" + std::to_string(::getpid()) + ".yaml");
  }
  void TearDown() override { std::filesystem::remove(file_); }
  std::string writeYaml(const std::string& text) {
    std::ofstream(file_) << text;
    return file_.string();
  }
  // Parses flags, then applies YAML then flags, as the nodes' main() does. Returns the YAML error.
  template <typename P>
  std::string load(P& params, const std::string& yaml, std::vector<std::string> flags) {
    CLI::App app;
    ParamBinder binder(app);
    bindParams(binder, params);
    flags.insert(flags.begin(), "prog");
    std::vector<const char*> argv;
    for (const auto& f : flags) argv.push_back(f.c_str());
    app.parse(static_cast<int>(argv.size()), argv.data());
    const std::string error = binder.applyYaml(yaml).error();
    binder.applyFlags();
    return error;
  }
  std::filesystem::path file_;
};

using localization::bindParams;
using mapping::bindParams;

TEST_F(ParamsTest, YamlOverridesDefaultsAndFlagsOverrideYaml) {
  mapping::MappingParams p;
  const auto yaml = writeYaml("map: a.yaml\nlayer: {hits_to_mark: 4, max_evidence: 9}\ntopics: {scan: s2}\n");
  ASSERT_EQ(load(p, yaml, {"--layer-hits-to-mark", "2"}), "");
  EXPECT_EQ(p.map_yaml, "a.yaml");
  EXPECT_EQ(p.layer.hits_to_mark, 2);  // flag wins
  EXPECT_EQ(p.layer.max_evidence, 9);  // YAML wins over the default
  EXPECT_EQ(p.scan_topic, "s2");
  EXPECT_EQ(p.odom_topic, "odom");  // untouched default
  EXPECT_TRUE(mapping::validate(p).ok());
}

TEST_F(ParamsTest, FlagsWithoutConfigOverrideDefaults) {
  localization::LocalizationParams p;
  ASSERT_EQ(load(p, "", {"--replay", "x.log", "--rate", "2.5", "--noise-seed", "99"}), "");
  EXPECT_EQ(p.replay_file, "x.log");
  EXPECT_DOUBLE_EQ(p.replay_rate, 2.5);
  EXPECT_EQ(p.noise.seed, 99U);
  EXPECT_TRUE(localization::validate(p).ok());
}

TEST_F(ParamsTest, UnknownKeyAndWrongTypeAreNamed) {
  mapping::MappingParams p;
  std::string error = load(p, writeYaml("layer: {hits_to_mrak: 3}\n"), {});
  EXPECT_NE(error.find("layer.hits_to_mrak"), std::string::npos) << error;
  error = load(p, writeYaml("update_period_s: fast\n"), {});
  EXPECT_NE(error.find("update_period_s"), std::string::npos) << error;
  error = load(p, writeYaml("[1, 2]\n"), {});
  EXPECT_NE(error.find("mapping"), std::string::npos) << error;
  error = load(p, writeYaml("map: [unclosed\n"), {});
  EXPECT_NE(error.find("cannot read config"), std::string::npos) << error;
  EXPECT_NE(load(p, "/no/such/config.yaml", {}), "");
  EXPECT_EQ(load(p, writeYaml(""), {}), "");  // an empty file keeps the defaults
}

TEST_F(ParamsTest, ValidationNamesBadValues) {
  mapping::MappingParams m;
  m.pose_source = "gps";
  m.update_period_s = 0.0;
  const std::string why = mapping::validate(m).error();
  for (const char* key : {"map is required", "pose_source", "update_period_s"}) {
    EXPECT_NE(why.find(key), std::string::npos) << key << " in: " << why;
  }
  localization::LocalizationParams l;
  l.record_file = "a";
  l.replay_file = "b";
  EXPECT_NE(localization::validate(l).error().find("exclude"), std::string::npos);
}

TEST_F(ParamsTest, ShippedConfigFilesLoadAndRestateTheDefaults) {
  mapping::MappingParams m;
  ASSERT_EQ(load(m, DTRRT_MAPPING_CONFIG, {}), "");
  const mapping::MappingParams md;
  EXPECT_EQ(m.layer.hits_to_mark, md.layer.hits_to_mark);
  EXPECT_EQ(m.layer.max_evidence, md.layer.max_evidence);
  EXPECT_EQ(m.update_history, md.update_history);
  EXPECT_EQ(m.layer.max_clear_range, md.layer.max_clear_range);
  EXPECT_EQ(m.regions.merge_slack_cells, md.regions.merge_slack_cells);
  localization::LocalizationParams l;
  ASSERT_EQ(load(l, DTRRT_LOCALIZATION_CONFIG, {}), "");
  const localization::LocalizationParams ld;
  EXPECT_EQ(l.noise.sigma_xy, ld.noise.sigma_xy);
  EXPECT_EQ(l.noise.rate_hz, ld.noise.rate_hz);
  EXPECT_EQ(l.replay_settle_s, ld.replay_settle_s);
  EXPECT_EQ(l.replay_exit_when_done, ld.replay_exit_when_done);
}

}  // namespace
}  // namespace dtrrt::runtime
