// Stream datasets on the command line (issue 16 item 5): the dataset document's robot_stream /
// camera_stream and their errors at the field, `handeye solve` on them (time_offset and stream in
// the document, the fixed-offset flag), and `handeye simulate stream` round-tripping into solve.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>
#include <string>

#include "api/dataset_json.h"
#include "api/pose_json.h"
#include "test_support.h"
#include "tools/simulate_stream_command.h"
#include "tools/solve_command.h"
#include "tools/suggest_command.h"

namespace handeye {
namespace {

using nlohmann::json;

json Sample(double t, double x) {
  return {{"t", t}, {"pose", {{"translation", {x, 0, 0}}, {"rotation_vector", {0, 0, 0.1 * t}}}}};
}

// Four robot and three camera samples in millimetres and degrees.
json StreamDocument() {
  json robot = json::array(), camera = json::array();
  for (int k = 0; k < 4; ++k) robot.push_back(Sample(10.0 + 0.01 * k, 100.0 * k));
  for (int k = 0; k < 3; ++k) camera.push_back(Sample(5.0 + 0.05 * k, 10.0 * k));
  return {{"configuration", "eye_in_hand"},
          {"units", {{"length", "mm"}, {"angle", "deg"}}},
          {"robot_stream", robot},
          {"camera_stream", camera}};
}

TEST(StreamDataset, ParsesBothStreamsInTheDocumentsUnits) {
  json doc = StreamDocument();
  doc["time_offset_s"] = -0.25;
  doc["stream"] = {{"max_offset_s", 2.5}, {"max_robot_gap_s", 0.02}, {"max_samples", 120}};
  auto dataset = ParseDataset(doc);
  ASSERT_TRUE(dataset.ok()) << dataset.error().ToString();
  EXPECT_TRUE(dataset->has_streams);
  EXPECT_TRUE(dataset->pairs.empty());
  ASSERT_EQ(dataset->robot_stream.size(), 4u);
  ASSERT_EQ(dataset->camera_stream.size(), 3u);
  EXPECT_DOUBLE_EQ(dataset->robot_stream[2].t_s, 10.02);
  EXPECT_DOUBLE_EQ(dataset->robot_stream[2].pose.translation().x(), 0.2);  // mm → m
  EXPECT_NEAR(RadToDeg(Eigen::AngleAxisd(dataset->camera_stream[1].pose.linear()).angle()),
              0.1 * 5.05, 1e-9);  // degrees
  ASSERT_TRUE(dataset->stream.fixed_offset_s.has_value());
  EXPECT_EQ(*dataset->stream.fixed_offset_s, -0.25);
  EXPECT_EQ(dataset->stream.max_offset_s, 2.5);
  EXPECT_EQ(dataset->stream.max_robot_gap_s, 0.02);
  EXPECT_EQ(dataset->stream.max_samples, 120);
}

TEST(StreamDataset, SettingsDefaultToTheSolversWhenAbsent) {
  auto dataset = ParseDataset(StreamDocument());
  ASSERT_TRUE(dataset.ok()) << dataset.error().ToString();
  const StreamOptions defaults;
  EXPECT_FALSE(dataset->stream.fixed_offset_s.has_value());
  EXPECT_EQ(dataset->stream.max_offset_s, defaults.max_offset_s);
  EXPECT_EQ(dataset->stream.max_samples, defaults.max_samples);
}

struct StreamError {
  std::string name;
  std::string pointer;  // field to set; with remove = true, to delete
  json value;
  bool remove;
  std::string path;     // expected error path
  std::string message;  // expected substring
};
void PrintTo(const StreamError& c, std::ostream* os) { *os << c.name; }

class StreamDatasetError : public ::testing::TestWithParam<StreamError> {};

TEST_P(StreamDatasetError, NamesTheField) {
  const StreamError& c = GetParam();
  json doc = StreamDocument();
  const json::json_pointer pointer(c.pointer);
  if (c.remove) {
    doc[pointer.parent_pointer()].erase(pointer.back());
  } else {
    doc[pointer] = c.value;
  }
  auto parsed = ParseDataset(doc);
  ASSERT_FALSE(parsed.ok());
  EXPECT_EQ(parsed.error().code, ErrorCode::kInvalidInput);
  EXPECT_EQ(parsed.error().path, c.path) << parsed.error().message;
  EXPECT_NE(parsed.error().message.find(c.message), std::string::npos) << parsed.error().message;
}

const json kPairs = json::array();

INSTANTIATE_TEST_SUITE_P(
    Stream, StreamDatasetError,
    ::testing::Values(
        StreamError{"t_not_number", "/robot_stream/3/t", "noon", false, "/robot_stream/3/t",
                    "must be a number"},
        StreamError{"t_missing", "/camera_stream/1/t", nullptr, true, "/camera_stream/1/t",
                    "is required"},
        StreamError{"pose_field", "/camera_stream/2/pose/translation/0", "x", false,
                    "/camera_stream/2/pose/translation/0", "must be a finite number"},
        StreamError{"sample_unknown_field", "/robot_stream/0/id", "a", false, "/robot_stream/0/id",
                    "unknown field 'id'"},
        StreamError{"stream_not_array", "/robot_stream", json::object(), false, "/robot_stream",
                    "must be an array"},
        StreamError{"pairs_and_streams", "/pairs", kPairs, false, "/robot_stream", "not both"},
        StreamError{"camera_stream_missing", "/camera_stream", nullptr, true, "/camera_stream",
                    "is required with \"robot_stream\""},
        StreamError{"robot_stream_missing", "/robot_stream", nullptr, true, "/robot_stream",
                    "is required with \"camera_stream\""},
        StreamError{"too_few_samples", "/camera_stream", json::array({Sample(1, 0), Sample(2, 0)}),
                    false, "/camera_stream", "at least 3"},
        StreamError{"offset_beyond_10_s", "/time_offset_s", 10.5, false, "/time_offset_s",
                    "from -10 to 10"},
        StreamError{"offset_not_number", "/time_offset_s", "40 ms", false, "/time_offset_s",
                    "must be a number"},
        StreamError{"stream_not_object", "/stream", 3, false, "/stream", "must be an object"},
        StreamError{"max_offset_too_small", "/stream/max_offset_s", 0.0, false,
                    "/stream/max_offset_s", "from 0.001 to 10"},
        StreamError{"max_robot_gap_too_large", "/stream/max_robot_gap_s", 2, false,
                    "/stream/max_robot_gap_s", "from 0.0001 to 1"},
        StreamError{"max_samples_too_few", "/stream/max_samples", 5, false, "/stream/max_samples",
                    "integer from 10 to 5000"},
        StreamError{"max_samples_not_integer", "/stream/max_samples", 100.5, false,
                    "/stream/max_samples", "integer from 10 to 5000"},
        StreamError{"stream_unknown_field", "/stream/max_speed", 1, false, "/stream/max_speed",
                    "unknown field 'max_speed'"}),
    [](const auto& param_info) { return param_info.param.name; });

TEST(StreamDataset, NeitherPairsNorStreamsAsksForEither) {
  json doc = StreamDocument();
  doc.erase("robot_stream");
  doc.erase("camera_stream");
  auto parsed = ParseDataset(doc);
  ASSERT_FALSE(parsed.ok());
  EXPECT_EQ(parsed.error().path, "/pairs");
  EXPECT_NE(parsed.error().message.find("robot_stream"), std::string::npos);
}

TEST(StreamDataset, StreamSettingsWithPairsAreRefused) {
  for (const char* key : {"time_offset_s", "stream"}) {
    const json doc = {{"configuration", "eye_in_hand"}, {"pairs", json::array()}, {key, 0.1}};
    auto parsed = ParseDataset(doc);
    ASSERT_FALSE(parsed.ok()) << key;
    EXPECT_EQ(parsed.error().path, std::string("/") + key);
    EXPECT_NE(parsed.error().message.find("applies only to a stream dataset"), std::string::npos)
        << parsed.error().message;
  }
}

// A short simulated stream: 20 s, robot 200 Hz, camera 10 Hz.
SimulateStreamOptions ShortStream(double offset_ms, Configuration configuration) {
  SimulateStreamOptions options;
  options.configuration = configuration;
  options.duration_s = 20.0;
  options.robot_rate_hz = 200.0;
  options.camera_rate_hz = 10.0;
  options.time_offset_ms = offset_ms;
  options.seed = 3;
  return options;
}

struct CommandRun {
  int status;
  std::string out, err;
  json document() const { return json::parse(out); }
};

CommandRun Solve(const json& dataset, const SolveCommandOptions& options = {}) {
  std::istringstream in(dataset.dump());
  std::ostringstream out, err;
  const int status = RunSolveCommand(options, in, out, err);
  return {status, out.str(), err.str()};
}

Pose Matrix(const json& j) {
  Pose T = Pose::Identity();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) T(r, c) = j.at("matrix").at(r).at(c).get<double>();
  return T;
}

class StreamSolve : public ::testing::TestWithParam<Configuration> {};

TEST_P(StreamSolve, DocumentHasTheTimeOffsetAndTheStreamCounts) {
  const json dataset = SimulatedStreamDataset(ShortStream(40.0, GetParam()));
  const CommandRun run = Solve(dataset);
  ASSERT_EQ(run.status, kExitOk) << run.err;
  const json doc = run.document();
  ASSERT_TRUE(doc.contains("time_offset")) << doc.dump();
  EXPECT_TRUE(doc["time_offset"]["seconds"].is_number());
  EXPECT_TRUE(doc["time_offset"]["sd"].is_number());
  EXPECT_TRUE(doc["time_offset"]["estimated"].is_boolean());
  EXPECT_EQ(doc["stream"]["robot_samples"], dataset["robot_stream"].size());
  EXPECT_EQ(doc["stream"]["camera_samples"], dataset["camera_stream"].size());
  const int used = doc["stream"]["used"].get<int>();
  EXPECT_GE(used, 3);
  EXPECT_LE(used, static_cast<int>(dataset["camera_stream"].size()));
  EXPECT_EQ(doc["pose_count"], used);
  // Each per-pose row is named by its camera sample's time.
  ASSERT_FALSE(doc["residuals"]["per_pose"].empty());
  for (const json& row : doc["residuals"]["per_pose"]) {
    ASSERT_TRUE(row["id"].is_string()) << row.dump();
    EXPECT_EQ(row["id"].get<std::string>().rfind("t=", 0), 0u) << row.dump();
  }
  EXPECT_TRUE(doc.contains("frames"));
  // Issue 16's bound on δ (2 ms); X at the simulated camera's 0.1° / 0.5 mm noise with hundreds
  // of samples lands within a few hundredths of a degree and a millimetre (stream_alignment_test
  // has the figures): 0.2° / 2 mm leaves room.
  EXPECT_TRUE(doc["time_offset"]["estimated"].get<bool>());
  EXPECT_NEAR(doc["time_offset"]["seconds"].get<double>(), 0.040, 0.002);
  const Pose X = Matrix(doc["X"]);
  const Pose truth = Matrix(dataset["reference_X"]);
  EXPECT_LT(RadToDeg(testing::RotationError(X, truth)), 0.2);
  EXPECT_LT(testing::TranslationError(X, truth), 0.002);
}

TEST_P(StreamSolve, FixedOffsetFlagIsUsedAndNotEstimated) {
  json dataset = SimulatedStreamDataset(ShortStream(40.0, GetParam()));
  dataset["time_offset_s"] = -1.0;  // the flag overrides the document
  SolveCommandOptions options;
  options.time_offset_s = 0.040;
  const CommandRun run = Solve(dataset, options);
  ASSERT_EQ(run.status, kExitOk) << run.err;
  const json doc = run.document();
  EXPECT_EQ(doc["time_offset"]["estimated"], false);
  EXPECT_DOUBLE_EQ(doc["time_offset"]["seconds"].get<double>(), 0.040);
  EXPECT_EQ(doc["time_offset"]["sd"], 0.0);
  // At the true δ the pairs are right to the robot's sampling: X close to the truth.
  const Pose X = Matrix(doc["X"]);
  const Pose truth = Matrix(dataset["reference_X"]);
  EXPECT_LT(RadToDeg(testing::RotationError(X, truth)), 0.5);
  EXPECT_LT(testing::TranslationError(X, truth), 0.005);
}

INSTANTIATE_TEST_SUITE_P(BothConfigurations, StreamSolve,
                         ::testing::Values(Configuration::kEyeInHand, Configuration::kEyeToHand),
                         [](const auto& param_info) {
                           return ConfigurationName(param_info.param);
                         });

TEST(StreamSolveCommand, DocumentsFixedOffsetIsUsed) {
  json dataset = SimulatedStreamDataset(ShortStream(-30.0, Configuration::kEyeInHand));
  dataset["time_offset_s"] = -0.030;
  const CommandRun run = Solve(dataset);
  ASSERT_EQ(run.status, kExitOk) << run.err;
  EXPECT_EQ(run.document()["time_offset"]["estimated"], false);
  EXPECT_DOUBLE_EQ(run.document()["time_offset"]["seconds"].get<double>(), -0.030);
}

TEST(StreamSolveCommand, OffsetFlagsOutOfRangeOrOnPairsExitTwo) {
  const json stream = SimulatedStreamDataset(ShortStream(0.0, Configuration::kEyeInHand));
  SolveCommandOptions far;
  far.time_offset_s = 11.0;
  CommandRun run = Solve(stream, far);
  EXPECT_EQ(run.status, kExitBadInput);
  EXPECT_NE(run.err.find("--time-offset-s"), std::string::npos) << run.err;
  SolveCommandOptions tiny;
  tiny.max_offset_s = 0.0;
  run = Solve(stream, tiny);
  EXPECT_EQ(run.status, kExitBadInput);
  EXPECT_NE(run.err.find("--max-offset-s"), std::string::npos) << run.err;

  std::ifstream file(HANDEYE_EXAMPLES_DIR "/ethz_sr300_eye_in_hand.json");
  const json pairs = json::parse(file);
  SolveCommandOptions fixed;
  fixed.time_offset_s = 0.0;
  run = Solve(pairs, fixed);
  EXPECT_EQ(run.status, kExitBadInput);
  EXPECT_NE(run.err.find("only to a stream dataset"), std::string::npos) << run.err;
}

TEST(StreamSolveCommand, BadSampleExitsTwoNamingIt) {
  json dataset = SimulatedStreamDataset(ShortStream(0.0, Configuration::kEyeInHand));
  dataset["robot_stream"][3]["t"] = "later";
  const CommandRun run = Solve(dataset);
  EXPECT_EQ(run.status, kExitBadInput);
  EXPECT_NE(run.err.find("/robot_stream/3/t"), std::string::npos) << run.err;
}

TEST(StreamSolveCommand, ExportsStillWorkAndTheSummaryGivesTheOffset) {
  const json dataset = SimulatedStreamDataset(ShortStream(40.0, Configuration::kEyeInHand));
  SolveCommandOptions options;
  options.time_offset_s = 0.040;
  options.format = ExportFormat::kSummary;
  CommandRun run = Solve(dataset, options);
  ASSERT_EQ(run.status, kExitOk) << run.err;
  EXPECT_NE(run.out.find("Clock offset (robot time = camera time + offset): 40.000 ms, fixed"),
            std::string::npos)
      << run.out;
  EXPECT_NE(run.out.find("camera samples used"), std::string::npos) << run.out;
  for (const ExportFormat format :
       {ExportFormat::kOpenCv, ExportFormat::kRos, ExportFormat::kUrdf}) {
    options.format = format;
    run = Solve(dataset, options);
    EXPECT_EQ(run.status, kExitOk) << run.err;
    EXPECT_FALSE(run.out.empty());
    EXPECT_EQ(run.out.find("Clock offset"), std::string::npos);  // only the summary says it
  }
}

TEST(StreamSolveCommand, SuggestRefusesAStreamDataset) {
  const json dataset = SimulatedStreamDataset(ShortStream(0.0, Configuration::kEyeInHand));
  std::istringstream in(dataset.dump());
  std::ostringstream out, err;
  EXPECT_EQ(RunSuggestCommand(SuggestCommandOptions{}, in, out, err), kExitBadInput);
  EXPECT_NE(err.str().find("/robot_stream"), std::string::npos) << err.str();
}

TEST(SimulateStream, WritesAValidStreamDatasetWithTheTruth) {
  std::ostringstream out, err;
  const SimulateStreamOptions options = ShortStream(40.0, Configuration::kEyeToHand);
  ASSERT_EQ(RunSimulateStreamCommand(options, out, err), kExitOk) << err.str();
  const json doc = json::parse(out.str());
  EXPECT_EQ(doc["configuration"], "eye_to_hand");
  EXPECT_EQ(doc["units"], json({{"length", "m"}, {"angle", "rad"}}));
  EXPECT_NE(doc["description"].get<std::string>().find("40 ms"), std::string::npos)
      << doc["description"];
  auto reference = ParsePose(doc["reference_X"], Units{}, "/reference_X");
  ASSERT_TRUE(reference.ok()) << reference.error().ToString();

  auto dataset = ParseDatasetText(out.str());
  ASSERT_TRUE(dataset.ok()) << dataset.error().ToString();
  EXPECT_TRUE(dataset->has_streams);
  EXPECT_EQ(dataset->configuration, Configuration::kEyeToHand);
  // 20 s at 200 Hz with both ends; the camera's first frame falls within its first period.
  EXPECT_EQ(dataset->robot_stream.size(), 4001u);
  EXPECT_GE(dataset->camera_stream.size(), 200u);
  EXPECT_LE(dataset->camera_stream.size(), 201u);
  // The camera's clock runs δ behind the robot's: its first frame, within its first 0.1 s period
  // on the robot's clock, is stamped 40 ms earlier (robot stamps jitter by 1 ms).
  const double lead_s = dataset->camera_stream.front().t_s - dataset->robot_stream.front().t_s;
  EXPECT_GT(lead_s, -0.040 - 0.005);
  EXPECT_LT(lead_s, 0.1 - 0.040 + 0.005);
}

TEST(SimulateStream, SameSeedSameDocumentOtherSeedOther) {
  const SimulateStreamOptions options = ShortStream(0.0, Configuration::kEyeInHand);
  SimulateStreamOptions other = options;
  other.seed = options.seed + 1;
  EXPECT_EQ(SimulatedStreamDataset(options), SimulatedStreamDataset(options));
  EXPECT_NE(SimulatedStreamDataset(options), SimulatedStreamDataset(other));
}

TEST(SimulateStream, OptionsOutOfRangeExitTwo) {
  SimulateStreamOptions options = ShortStream(0.0, Configuration::kEyeInHand);
  options.camera_rate_hz = 0.0;
  std::ostringstream out, err;
  EXPECT_EQ(RunSimulateStreamCommand(options, out, err), kExitBadInput);
  EXPECT_NE(err.str().find("--camera-rate-hz"), std::string::npos) << err.str();
  EXPECT_TRUE(out.str().empty());
}

// The binary, as the README's worked example runs it: simulate to a file, solve the file.
int RunBinary(const std::string& arguments, std::string* output) {
  const std::string command =
      std::string(HANDEYE_BINARY_DIR) + "/tools/handeye " + arguments + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return -1;
  char buffer[4096];
  output->clear();
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) *output += buffer;
  const int status = pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

TEST(SimulateStreamBinary, OutputRoundTripsIntoSolve) {
  const std::string path =
      ::testing::TempDir() + "stream_cli_test_" + std::to_string(::getpid()) + ".json";
  std::string output;
  ASSERT_EQ(RunBinary("simulate stream --time-offset-ms 40 --duration-s 20 --camera-rate-hz 10 "
                      "--configuration eye_in_hand --seed 5 --out " +
                          path,
                      &output),
            0)
      << output;
  EXPECT_TRUE(output.empty()) << output;  // the document went to the file
  ASSERT_EQ(RunBinary("solve " + path + " --compact", &output), 0) << output;
  const json doc = json::parse(output);
  EXPECT_TRUE(doc.contains("time_offset"));
  EXPECT_EQ(doc["stream"]["robot_samples"], 4001);
  ASSERT_EQ(RunBinary("solve " + path + " --time-offset-s 0.04 --format summary", &output), 0)
      << output;
  EXPECT_NE(output.find("40.000 ms, fixed"), std::string::npos) << output;
  std::remove(path.c_str());
}

}  // namespace
}  // namespace handeye
