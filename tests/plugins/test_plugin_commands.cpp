// The headless plugin commands through the command registry: plugins (text and JSON),
// import and export-with on a generated sequence, and their exit codes for bad use.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/plugins/plugin_commands.h"
#include "core/commands/command.h"
#include "core/formats/coco_json.h"
#include "plugin_test_env.h"
#include "test_support.h"

namespace s4d::test {
namespace {

int run(const std::string& name, const std::vector<std::string>& args, std::string& out,
        std::string& err) {
  cli::registerBuiltinCommands();
  app::registerPluginCommands();
  const cli::CommandInfo* c = cli::findCommand(name);
  if (!c) return -100;
  std::ostringstream o, e;
  NullJobContext job;
  cli::CommandContext ctx{args, o, e, job};
  const int code = cli::runCommand(*c, ctx);
  out = o.str();
  err = e.str();
  return code;
}

// The commands search <bin>/../lib/sloper4d-studio/plugins, where the build puts the
// example plugins, and S4D_PLUGIN_PATH.
class PluginCommands : public ::testing::Test {
 protected:
  void SetUp() override {
    saved_ = qgetenv("S4D_PLUGIN_PATH");
    qputenv("S4D_PLUGIN_PATH", brokenPluginDir().toUtf8());
  }
  void TearDown() override { qputenv("S4D_PLUGIN_PATH", saved_); }
  QByteArray saved_;
};

TEST_F(PluginCommands, ListsLoadedAndRefusedPlugins) {
  std::string out, err;
  ASSERT_EQ(run("plugins", {"--json"}, out, err), cli::kExitOk) << err;
  const auto j = nlohmann::json::parse(out);
  ASSERT_EQ(j["folders"].size(), 2u);
  EXPECT_EQ(j["folders"][1], brokenPluginDir().toStdString());
  int loaded = 0, refused = 0;
  for (const auto& p : j["plugins"]) {
    if (p["loaded"].get<bool>()) {
      ++loaded;
      if (p["name"] == "openpose")
        EXPECT_EQ(p["provides"]["detection_importers"], nlohmann::json::array({"openpose"}));
      if (p["name"] == "amass")
        EXPECT_EQ(p["provides"]["exporters"], nlohmann::json::array({"amass"}));
    } else {
      ++refused;
      EXPECT_FALSE(p["problem"].get<std::string>().empty());
    }
  }
  EXPECT_EQ(loaded, 2);
  EXPECT_EQ(refused, 6);

  ASSERT_EQ(run("plugins", {}, out, err), cli::kExitOk) << err;
  EXPECT_NE(out.find("loaded   openpose 1.0.0"), std::string::npos) << out;
  EXPECT_NE(out.find("exporters: amass"), std::string::npos) << out;
  EXPECT_NE(out.find("old_version.so: built for plugin interface version 0"), std::string::npos)
      << out;
}

TEST_F(PluginCommands, ImportAndExportWithOnAGeneratedSequence) {
  TempDir dir("plugin_cmds");
  const auto seq = copyOfGeneratedSequence(dir.path());
  const auto input = dir / "op";
  std::filesystem::create_directories(input);
  std::ofstream(input / "v_000000000005_keypoints.json")
      << "{\"version\":1.3,\"people\":[{\"person_id\":[-1],\"pose_keypoints_2d\":[" <<
      [] {
        std::string s;
        for (int k = 0; k < 25; ++k) s += (k ? "," : "") + std::to_string(10 + k) + ",20,0.9";
        return s;
      }()
      << "]}]}";
  std::string out, err;
  const auto target = dir / "dets.json";
  ASSERT_EQ(
      run("import", {"openpose", input.string(), "--seq", seq.string(), "--out", target.string()},
          out, err),
      cli::kExitOk)
      << err;
  EXPECT_NE(out.find("1 detections over 6 frames"), std::string::npos) << out;
  const auto dets = readCocoResults(target);
  ASSERT_EQ(dets.size(), 1u);
  EXPECT_EQ(dets[0].imageId, 5);
  EXPECT_NEAR(dets[0].detection.keypoints[0].x, 10, 1e-9);  // nose is BODY_25 joint 0
  // The output exists now: kept without --force.
  EXPECT_EQ(
      run("import", {"openpose", input.string(), "--seq", seq.string(), "--out", target.string()},
          out, err),
      cli::kExitUsage);
  EXPECT_NE(err.find("--force"), std::string::npos) << err;

  ASSERT_EQ(run("export-with", {"amass", seq.string(), "--out", (dir / "x").string()}, out, err),
            cli::kExitOk)
      << err;
  EXPECT_TRUE(std::filesystem::exists(dir / "x" / (seq.filename().string() + "_amass.npz"))) << out;
}

TEST_F(PluginCommands, BadUseAndBadInputHaveTheirExitCodes) {
  TempDir dir("plugin_cmds_bad");
  std::string out, err;
  EXPECT_EQ(run("import", {"nope", "x", "--seq", dir.path().string()}, out, err), cli::kExitUsage);
  EXPECT_NE(err.find("no loaded plugin provides an importer named 'nope'"), std::string::npos)
      << err;
  EXPECT_EQ(run("export-with", {"broken", dir.path().string(), "--out", "y"}, out, err),
            cli::kExitUsage);
  EXPECT_EQ(run("import", {"openpose", "x"}, out, err), cli::kExitUsage);  // no --seq
  std::ofstream(dir / "bad_000000000001_keypoints.json") << "{\"people\": [";
  EXPECT_EQ(run("import",
                {"openpose", dir.path().string(), "--seq", dir.path().string(), "--out",
                 (dir / "o.json").string()},
                out, err),
            cli::kExitBadInput);
  EXPECT_NE(err.find("bad_000000000001_keypoints.json: not JSON"), std::string::npos) << err;
  // A folder that is no sequence: nothing to export.
  EXPECT_EQ(
      run("export-with", {"amass", dir.path().string(), "--out", (dir / "x").string()}, out, err),
      cli::kExitBadInput);
  EXPECT_NE(err.find("no labels file"), std::string::npos) << err;
}

}  // namespace
}  // namespace s4d::test
