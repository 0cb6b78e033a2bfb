// The paper-reproduction experiments: files, row counts, accuracy trends and the SVG output.
#include "tools/paper_experiments.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "tools/svg_plot.h"

namespace handeye {
namespace {

namespace fs = std::filesystem;

std::string ReadAll(const fs::path& path) {
  std::ifstream file(path, std::ios::binary);
  std::ostringstream out;
  out << file.rdbuf();
  return out.str();
}

std::vector<std::string> Split(const std::string& line, char sep) {
  std::vector<std::string> fields;
  std::stringstream stream(line);
  std::string field;
  while (std::getline(stream, field, sep)) fields.push_back(field);
  return fields;
}

int CountOccurrences(const std::string& text, const std::string& needle) {
  int count = 0;
  for (std::size_t pos = text.find(needle); pos != std::string::npos;
       pos = text.find(needle, pos + needle.size())) {
    ++count;
  }
  return count;
}

// One CSV row, keyed by column name.
using Row = std::map<std::string, std::string>;

std::vector<Row> ReadCsv(const fs::path& path) {
  std::ifstream file(path);
  std::string line;
  std::vector<Row> rows;
  if (!std::getline(file, line)) return rows;
  const std::vector<std::string> header = Split(line, ',');
  while (std::getline(file, line)) {
    const std::vector<std::string> fields = Split(line, ',');
    Row row;
    for (std::size_t k = 0; k < header.size() && k < fields.size(); ++k) row[header[k]] = fields[k];
    rows.push_back(row);
  }
  return rows;
}

class PaperExperimentsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() /
                        ("handeye_paper_test_" + std::to_string(::getpid())));
    fs::remove_all(*dir_);
    PaperExperimentOptions options;
    options.trials = 6;
    options.seed = 7;
    options.out_dir = dir_->string();
    std::ostringstream log;
    status_ = RunPaperExperiments(options, log);
    log_ = new std::string(log.str());
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
    delete log_;
  }
  static fs::path* dir_;
  static std::string* log_;
  static int status_;
};

fs::path* PaperExperimentsTest::dir_ = nullptr;
std::string* PaperExperimentsTest::log_ = nullptr;
int PaperExperimentsTest::status_ = -1;

constexpr const char* kMethodKeys[] = {"idq_linf", "idq_l2", "cdq", "lcm_tsai"};

TEST_F(PaperExperimentsTest, WritesAllFilesWithExpectedRows) {
  ASSERT_EQ(status_, 0) << *log_;
  const std::map<std::string, std::size_t> expected_rows = {
      {"noise_free", 9 * 4}, {"noise_sweep", 10 * 4}, {"count_sweep", 9 * 4}};
  for (const auto& [name, rows] : expected_rows) {
    const std::vector<Row> csv = ReadCsv(*dir_ / (name + ".csv"));
    EXPECT_EQ(csv.size(), rows) << name;
    for (const Row& row : csv) {
      EXPECT_EQ(row.at("experiment"), name);
      EXPECT_EQ(row.at("failures"), "0") << name << " x=" << row.at("x") << " " << row.at("method");
      EXPECT_EQ(row.at("trials"), "6");
    }
    EXPECT_TRUE(fs::exists(*dir_ / (name + "_rotation.svg"))) << name;
    EXPECT_TRUE(fs::exists(*dir_ / (name + "_translation.svg"))) << name;
  }
  EXPECT_NE(log_->find("Noise sweep"), std::string::npos) << *log_;
}

TEST_F(PaperExperimentsTest, NoiseFreeIsExactForEveryMethod) {
  ASSERT_EQ(status_, 0) << *log_;
  for (const Row& row : ReadCsv(*dir_ / "noise_free.csv")) {
    for (const char* column :
         {"rotation_median", "rotation_mean", "translation_median", "translation_mean"}) {
      EXPECT_LT(std::stod(row.at(column)), 1e-8)
          << row.at("method") << " N=" << row.at("x") << " " << column;
    }
  }
}

TEST_F(PaperExperimentsTest, ErrorsGrowWithNoise) {
  ASSERT_EQ(status_, 0) << *log_;
  std::map<std::string, std::map<std::string, Row>> by_method_x;
  for (const Row& row : ReadCsv(*dir_ / "noise_sweep.csv")) {
    by_method_x[row.at("method")][row.at("x")] = row;
  }
  for (const char* method : kMethodKeys) {
    ASSERT_TRUE(by_method_x.count(method)) << method;
    const Row& low = by_method_x[method]["1"];
    const Row& high = by_method_x[method]["10"];
    for (const char* column : {"rotation_median", "translation_median"}) {
      EXPECT_GT(std::stod(high.at(column)), std::stod(low.at(column))) << method << " " << column;
      EXPECT_GT(std::stod(low.at(column)), 1e-7) << method << " " << column;  // noise is present
    }
  }
}

TEST_F(PaperExperimentsTest, SvgHasOnePolylinePerMethod) {
  ASSERT_EQ(status_, 0) << *log_;
  for (const char* file : {"noise_sweep_rotation.svg", "noise_free_translation.svg"}) {
    const std::string svg = ReadAll(*dir_ / file);
    EXPECT_EQ(svg.rfind("<svg", 0), 0u) << file;
    EXPECT_NE(svg.find("</svg>"), std::string::npos) << file;
    EXPECT_EQ(CountOccurrences(svg, "<polyline"), 4) << file;
    EXPECT_NE(svg.find("LCM (Tsai–Lenz)"), std::string::npos) << file;
  }
}

TEST_F(PaperExperimentsTest, DeterministicForASeed) {
  const std::vector<PaperCellStats> a = ComputePaperExperiments(2, 11);
  const std::vector<PaperCellStats> b = ComputePaperExperiments(2, 11);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].rotation_median, b[k].rotation_median);
    EXPECT_EQ(a[k].translation_mean, b[k].translation_mean);
  }
}

TEST(SvgPlotTest, LogAxisClampsAndEscapes) {
  LinePlot plot;
  plot.title = "a < b & c";
  plot.series.push_back({"zero & tiny", {1, 2, 3}, {0.0, 1e-20, 1e-3}, ""});
  plot.series.push_back({"nan point", {1, 2}, {1e-5, std::nan("")}, "#000000"});
  const std::string svg = plot.ToSvg();
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("a &lt; b &amp; c"), std::string::npos);
  EXPECT_NE(svg.find(">1e-17<"), std::string::npos);  // the floor is the lowest tick
  EXPECT_EQ(svg.find("nan"), svg.find("nan point"));  // no NaN coordinates written
  EXPECT_EQ(CountOccurrences(svg, "<polyline"), 2);
}

}  // namespace
}  // namespace handeye
