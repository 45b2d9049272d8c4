// The AMASS exporter on a generated sequence: numpy reads the archive back and its arrays
// equal the labels' performer motion (SMPL body values, zero hands and dmpls).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "app/plugins/plugin_runs.h"
#include "core/base/error.h"
#include "core/labels/labels.h"
#include "core/sequence/sequence_layout.h"
#include "plugin_test_env.h"
#include "test_support.h"

namespace s4d::test {
namespace {

TEST(AmassExport, NumpyReadsTheLabelsMotion) {
  if (!pythonWithNumpyAvailable()) GTEST_SKIP() << "no python3 with numpy";
  TempDir dir("amass");
  const auto m = loadExamplePlugins();
  auto* exporter = m->findExporter("amass");
  ASSERT_NE(exporter, nullptr);
  const auto& seq = generatedSequence();
  const auto out = dir / "export";
  const auto result = app::runExport(*exporter, QString::fromStdString(seq.string()),
                                     QString::fromStdString(out.string()));
  const auto file = out / (seq.filename().string() + "_amass.npz");
  ASSERT_TRUE(std::filesystem::exists(file)) << result.summary.toStdString();

  const auto py = runPython(
      "import json, numpy as np\n"
      "d = np.load(r'" +
      file.string() +
      "')\n"
      "print(json.dumps({'keys': sorted(d.files), 'poses': d['poses'].tolist(), 'trans': "
      "d['trans'].tolist(),\n"
      "  'betas': d['betas'].tolist(), 'gender': str(d['gender']), 'gender_kind': "
      "d['gender'].dtype.kind,\n"
      "  'rate': float(d['mocap_framerate']), 'rate_ndim': d['mocap_framerate'].ndim,\n"
      "  'dmpls': list(d['dmpls'].shape), 'dmpls_max': float(np.abs(d['dmpls']).max()),\n"
      "  'dtypes': [str(d[k].dtype) for k in ('poses', 'trans', 'betas')]}))\n");
  ASSERT_EQ(py.exitCode, 0) << py.output;
  const auto j = nlohmann::json::parse(py.output);
  EXPECT_EQ(j["keys"],
            nlohmann::json({"betas", "dmpls", "gender", "mocap_framerate", "poses", "trans"}));
  EXPECT_EQ(j["dtypes"], nlohmann::json({"float64", "float64", "float64"}));

  const labels::Labels l = labels::readLabels(discoverSequence(seq).labels);
  const SmplMotion& motion = l.secondPerson.motion;
  ASSERT_GT(motion.size(), 10u);
  ASSERT_EQ(j["poses"].size(), motion.size());
  ASSERT_EQ(j["trans"].size(), motion.size());
  for (std::size_t i = 0; i < motion.size(); ++i) {
    const auto& row = j["poses"][i];
    ASSERT_EQ(row.size(), 156u);
    for (int k = 0; k < 156; ++k) {
      ASSERT_DOUBLE_EQ(row[k].get<double>(), k < 66 ? motion.poses[i][k] : 0.0)
          << "frame " << i << " value " << k;
    }
    for (int k = 0; k < 3; ++k)
      ASSERT_DOUBLE_EQ(j["trans"][i][k].get<double>(), motion.trans[i][k]);
  }
  ASSERT_EQ(j["betas"].size(), 16u);
  for (int k = 0; k < 16; ++k)
    EXPECT_DOUBLE_EQ(j["betas"][k].get<double>(), k < 10 ? motion.betas[k] : 0.0);
  EXPECT_EQ(j["gender"], motion.gender);
  EXPECT_EQ(j["gender_kind"], "U");
  EXPECT_EQ(j["rate_ndim"], 0);
  EXPECT_DOUBLE_EQ(j["rate"].get<double>(), motion.framerate > 0 ? motion.framerate : l.framerate);
  EXPECT_EQ(j["dmpls"], nlohmann::json({motion.size(), 8}));
  EXPECT_EQ(j["dmpls_max"], 0.0);
  EXPECT_TRUE(result.summary.contains(QString::number(motion.size()) + " frames"))
      << result.summary.toStdString();
}

TEST(AmassExport, ASequenceWithoutLabelsIsAFormatError) {
  TempDir dir("amass_nolabels");
  const auto seq = copyOfGeneratedSequence(dir.path());
  std::filesystem::remove(discoverSequence(seq).labels);
  const auto m = loadExamplePlugins();
  auto* exporter = m->findExporter("amass");
  ASSERT_NE(exporter, nullptr);
  const auto out = dir / "export";
  try {
    app::runExport(*exporter, QString::fromStdString(seq.string()),
                   QString::fromStdString(out.string()));
    ADD_FAILURE() << "exported without labels";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("no labels file"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(std::filesystem::is_empty(out));
}

TEST(AmassExport, ATruncatedLabelsFileIsAFormatErrorNamingIt) {
  TempDir dir("amass_badlabels");
  const auto seq = copyOfGeneratedSequence(dir.path());
  const auto labelsFile = discoverSequence(seq).labels;
  std::filesystem::resize_file(labelsFile, std::filesystem::file_size(labelsFile) / 2);
  const auto m = loadExamplePlugins();
  auto* exporter = m->findExporter("amass");
  ASSERT_NE(exporter, nullptr);
  try {
    app::runExport(*exporter, QString::fromStdString(seq.string()),
                   QString::fromStdString((dir / "export").string()));
    ADD_FAILURE() << "exported from a truncated labels file";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find(labelsFile.filename().string()), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace s4d::test
