// The `opencv` export read by OpenCV's own cv::FileStorage (built only where OpenCV's core module
// is installed; tests/export_readback_test.py reads it with PyYAML everywhere): every node the
// export promises, X and Y equal to the JSON document's to 1e-9, in both configurations.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "api/calibration_export.h"
#include "api/calibration_json.h"
#include "solver/calibrate.h"
#include "solver/simulation.h"
#include "test_support.h"

namespace handeye {
namespace {

using nlohmann::json;

class OpenCvFileStorageTest : public ::testing::TestWithParam<Configuration> {};

TEST_P(OpenCvFileStorageTest, ReadsEveryNodeBack) {
  Rng rng(17);
  const SimulatedRun run = SimulateRun(RealisticCellScenario(GetParam()), rng);
  CalibrationOptions options;
  options.configuration = GetParam();
  const Result<Calibration> calibration = Calibrate(run.pairs, options);
  ASSERT_TRUE(calibration.ok()) << calibration.error().ToString();
  for (LengthUnit unit : {LengthUnit::kMetre, LengthUnit::kMillimetre}) {
    const json document = CalibrationToJson(*calibration, unit);
    const Result<std::string> text = ExportCalibration(document, ExportFormat::kOpenCv);
    ASSERT_TRUE(text.ok()) << text.error().ToString();
    cv::FileStorage fs(*text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
    ASSERT_TRUE(fs.isOpened()) << *text;
    cv::Mat X, Y, R_X, t_X;
    fs["X"] >> X;
    fs["Y"] >> Y;
    fs["R_X"] >> R_X;
    fs["t_X"] >> t_X;
    ASSERT_EQ(X.type(), CV_64F);
    ASSERT_EQ(X.rows, 4);
    ASSERT_EQ(X.cols, 4);
    ASSERT_EQ(R_X.rows, 3);
    ASSERT_EQ(t_X.rows, 3);
    ASSERT_EQ(t_X.cols, 1);
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) {
        EXPECT_NEAR(X.at<double>(r, c), document["X"]["matrix"][r][c].get<double>(), 1e-9);
        EXPECT_NEAR(Y.at<double>(r, c), document["Y"]["matrix"][r][c].get<double>(), 1e-9);
        if (r < 3 && c < 3) {
          EXPECT_EQ(R_X.at<double>(r, c), X.at<double>(r, c));
        }
      }
      if (r < 3) {
        EXPECT_EQ(t_X.at<double>(r, 0), X.at<double>(r, 3));
      }
    }
    EXPECT_EQ(std::string(fs["configuration"]),
              GetParam() == Configuration::kEyeInHand ? "eye_in_hand" : "eye_to_hand");
    EXPECT_EQ(std::string(fs["length_unit"]), LengthUnitName(unit));
    EXPECT_EQ(static_cast<double>(fs["rotation_rms_deg"]),
              document["residuals"]["rotation_deg"]["rms"].get<double>());
    EXPECT_EQ(static_cast<double>(fs["translation_rms"]),
              document["residuals"]["translation"]["rms"].get<double>());
  }
}

INSTANTIATE_TEST_SUITE_P(BothConfigurations, OpenCvFileStorageTest,
                         ::testing::Values(Configuration::kEyeInHand, Configuration::kEyeToHand),
                         testing::ConfigurationName());

}  // namespace
}  // namespace handeye
