// incise study (issue 16): the error metrics on images with known answers, the Pareto front
// on hand-made rows, and `incise study --quick` end to end on a small phantom scene: every
// output file exists and parses, the front is non-empty and monotone, the recommendation
// names a setting of the CSV and the error columns agree with each other.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "app/study/metrics.h"
#include "app/study/study.h"
#include "io/image_write.h"

namespace incise {
namespace {

namespace fs = std::filesystem;

ImageRGBA ramp(int w, int h) {
  ImageRGBA im;
  im.width = w;
  im.height = h;
  im.rgba.resize(size_t(w) * h * 4);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float* p = im.at(x, y);
      p[0] = float(x) / float(w);
      p[1] = float(y) / float(h);
      p[2] = 0.5f * float((x + y) % 7) / 7.0f;
      p[3] = 1.0f;
    }
  return im;
}

TEST(StudyMetrics, AnImageAgainstItselfHasNoError) {
  const ImageRGBA a = ramp(40, 30);
  const study::ErrorMetrics m = study::compareImages(a, a);
  EXPECT_EQ(m.rmse, 0.0);
  EXPECT_EQ(m.maxError, 0.0);
  EXPECT_EQ(m.p99, 0.0);
  EXPECT_TRUE(std::isinf(m.psnrDb) && m.psnrDb > 0);
  EXPECT_EQ(m.over1of255, 0.0);
  EXPECT_NEAR(m.ssim, 1.0, 1e-12);
  EXPECT_EQ(m.nonFinite, 0);
}

TEST(StudyMetrics, AConstantOffsetGivesItsOwnSize) {
  const ImageRGBA a = ramp(40, 30);
  ImageRGBA b = a;
  for (size_t i = 0; i < b.rgba.size(); ++i)
    if (i % 4 != 3) b.rgba[i] += 0.1f;
  const study::ErrorMetrics m = study::compareImages(b, a);
  EXPECT_NEAR(m.rmse, 0.1, 1e-6);
  EXPECT_NEAR(m.maxError, 0.1, 1e-6);
  EXPECT_NEAR(m.p99, 0.1, 1e-6);
  EXPECT_NEAR(m.psnrDb, 20.0, 1e-4);
  EXPECT_EQ(m.over1of255, 1.0);
  // The luminance moves by 0.1 everywhere: structure and contrast are kept, the mean term drops.
  EXPECT_LT(m.ssim, 1.0);
  EXPECT_GT(m.ssim, 0.8);
}

TEST(StudyMetrics, OnePixelOffMovesMaxButNotThe99thPercentile) {
  const ImageRGBA a = ramp(20, 20);  // 400 pixels: one is 0.25 % of them
  ImageRGBA b = a;
  b.at(3, 4)[1] += 0.5f;
  const study::ErrorMetrics m = study::compareImages(b, a);
  EXPECT_NEAR(m.maxError, 0.5, 1e-6);
  EXPECT_EQ(m.p99, 0.0);
  EXPECT_NEAR(m.rmse, std::sqrt(0.25 / (3.0 * 400.0)), 1e-7);
  EXPECT_NEAR(m.over1of255, 1.0 / 400.0, 1e-12);
}

TEST(StudyMetrics, SizesMustAgree) {
  try {
    study::compareImages(ramp(4, 4), ramp(5, 4));
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "compareImages: sizes differ (4x4 against 5x4)");
  }
}

TEST(StudyMetrics, ResamplingAConstantImageKeepsIt) {
  ImageRGBA c;
  c.width = 8;
  c.height = 6;
  c.rgba.assign(8 * 6 * 4, 0.25f);
  const ImageRGBA up = study::resample(c, 16, 12);
  ASSERT_EQ(up.width, 16);
  ASSERT_EQ(up.height, 12);
  for (float v : up.rgba) EXPECT_FLOAT_EQ(v, 0.25f);
}

study::Row row(double ms, double rmse, bool look = true) {
  study::Row r;
  r.drawn = true;
  r.medianMs = ms;
  r.total.rmse = rmse;
  r.sceneLook = look;
  r.label = "t";
  r.label += std::to_string(ms);
  return r;
}

TEST(StudyPareto, KeepsOnlyRowsNoFasterRowBeats) {
  std::vector<study::Row> rows = {row(10, 0.02),  row(5, 0.05),         row(20, 0.01), row(7, 0.06),
                                  row(30, 0.015), row(1, 0.001, false), row(40, 0.005)};
  rows.push_back(row(2, 0.1));
  rows.back().drawn = false;  // refused rows are never on the front
  const std::vector<size_t> front = study::paretoFront(rows);
  EXPECT_EQ(front, (std::vector<size_t>{1, 0, 2, 6}));
  const std::string rec = study::recommendationLine(rows, 0.012, 25);
  EXPECT_EQ(rec,
            "for RMSE <= 0.012, the fastest setting is t20.000000 (20 ms, RMSE 0.01); within 25 ms, the most accurate "
            "is t20.000000 (20 ms, RMSE 0.01)");
  EXPECT_EQ(study::recommendationLine(rows, 0.001, 3),
            "no setting reaches RMSE <= 0.001 (the most accurate is t40.000000: 40 ms, RMSE 0.005); no setting "
            "renders within 3 ms");
}

// --- the command, end to end ----------------------------------------------------------

struct CommandResult {
  int code;
  std::string output;
};

CommandResult incise(const std::string& args) {
  const std::string cmd = std::string(INCISE_EXE) + " " + args + " 2>&1";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
  std::string out;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe.get())) > 0) out.append(buf.data(), n);
  const int status = pclose(pipe.release());
  return {WEXITSTATUS(status), out};
}

fs::path tempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("incise-study-" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// RFC 4180 subset: commas, double-quoted cells with "" for a quote.
std::vector<std::vector<std::string>> parseCsv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string cell;
  bool quoted = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        cell += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cell += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      row.push_back(cell);
      cell.clear();
    } else if (c == '\n') {
      row.push_back(cell);
      cell.clear();
      rows.push_back(row);
      row.clear();
    } else {
      cell += c;
    }
  }
  EXPECT_FALSE(quoted) << "unterminated quoted cell";
  EXPECT_TRUE(cell.empty() && row.empty()) << "last line has no newline";
  return rows;
}

double toNumber(const std::string& s) {
  if (s == "inf") return INFINITY;
  size_t used = 0;
  const double v = std::stod(s, &used);
  EXPECT_EQ(used, s.size()) << "not a number: '" << s << "'";
  return v;
}

constexpr const char* kPhantomScene = R"({
  "volume": {"phantom": "segmentation", "phantom_size": 32},
  "transfer_function": {"preset": "ct-soft-tissue"},
  "render": {"width": 48, "height": 48, "step_mm": 4.0},
  "clip": {"technique": "ray-depth", "mode": "probe", "objects": [{"labels": [2, 3], "sdf_spacing_mm": 5.0}]}
}
)";

class StudyCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(tempDir("quick"));
    std::ofstream(*dir_ / "phantom.json") << kPhantomScene;
    result_ = new CommandResult(incise("study --quick --no-cache --scene " + (*dir_ / "phantom.json").string() +
                                       " --out " + (*dir_ / "out").string()));
  }
  static void TearDownTestSuite() {
    fs::remove_all(dir_->parent_path());
    delete dir_;
    delete result_;
  }
  static fs::path* dir_;
  static CommandResult* result_;
};
fs::path* StudyCommand::dir_ = nullptr;
CommandResult* StudyCommand::result_ = nullptr;

TEST_F(StudyCommand, QuickRunWritesEveryOutput) {
  ASSERT_EQ(result_->code, 0) << result_->output;
  const fs::path out = *dir_ / "out";
  for (const char* f :
       {"study.csv", "study.md", "recommendation.txt", "error-vs-time.png", "error-vs-time.svg", "front-strip.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  for (const char* png : {"error-vs-time.png", "front-strip.png"}) {
    const ImageRGBA im = readPng(out / png);
    EXPECT_GT(im.width, 40) << png;
    EXPECT_GT(im.height, 40) << png;
  }
  const std::string svg = slurp(out / "error-vs-time.svg");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.rfind("</svg>"), std::string::npos);
  const std::string md = slurp(out / "study.md");
  EXPECT_NE(md.find("## Pareto front"), std::string::npos);
  EXPECT_NE(md.find("## What each effect costs"), std::string::npos);
  // No partial files left behind by the atomic writes.
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
}

TEST_F(StudyCommand, CsvParsesFrontIsMonotoneAndErrorsAgree) {
  ASSERT_EQ(result_->code, 0) << result_->output;
  const auto rows = parseCsv(slurp(*dir_ / "out" / "study.csv"));
  ASSERT_GE(rows.size(), 3u);
  const std::vector<std::string>& head = rows.front();
  std::map<std::string, size_t> col;
  for (size_t i = 0; i < head.size(); ++i) col[head[i]] = i;
  for (const char* c : {"label", "status", "renderer", "technique", "frame_ms_median", "total_rmse", "impl_rmse",
                        "pareto", "scene_setting", "total_psnr_db", "total_max", "total_p99", "total_ssim"})
    ASSERT_TRUE(col.count(c)) << c;
  struct P {
    double ms, rmse;
  };
  std::vector<P> front;
  int drawn = 0, sceneRows = 0, implNumbers = 0, sliceImplNumbers = 0;
  std::set<std::string> techniques;
  for (size_t r = 1; r < rows.size(); ++r) {
    const auto& v = rows[r];
    ASSERT_EQ(v.size(), head.size()) << "row " << r;
    if (v[col["status"]] != "drawn") {
      EXPECT_EQ(v[col["status"]], "refused");
      EXPECT_FALSE(v.back().empty()) << "a refusal says why: row " << r;
      continue;
    }
    ++drawn;
    techniques.insert(v[col["renderer"]] + " " + v[col["technique"]]);
    sceneRows += v[col["scene_setting"]] == "1";
    const double ms = toNumber(v[col["frame_ms_median"]]);
    const double rmse = toNumber(v[col["total_rmse"]]), mx = toNumber(v[col["total_max"]]);
    const double p99 = toNumber(v[col["total_p99"]]), psnr = toNumber(v[col["total_psnr_db"]]);
    const double ssim = toNumber(v[col["total_ssim"]]);
    EXPECT_GT(ms, 0.0);
    EXPECT_LE(rmse, mx + 1e-12);
    EXPECT_LE(p99, mx + 1e-12);
    EXPECT_LE(ssim, 1.0 + 1e-9);
    if (rmse > 0) {
      EXPECT_NEAR(psnr, 20.0 * std::log10(1.0 / rmse), 0.01 * std::abs(psnr));
    }
    const std::string& impl = v[col["impl_rmse"]];
    if (impl.rfind("n/a", 0) == 0) {
      // Every drawn row has a number, the slice renderer's included
      // (render/reference/same_representation_slice.h).
      ADD_FAILURE() << v[col["label"]] << ": " << impl;
    } else {
      ++implNumbers;
      sliceImplNumbers += v[col["renderer"]] == "slice";
      // GL against the reference evaluating the same mesh / clip texture / gradient texture /
      // slices at the same dx: float rounding (issue 11's bound).
      EXPECT_LT(toNumber(impl), 1e-3) << v[col["label"]];
    }
    if (v[col["pareto"]] == "1") front.push_back({ms, rmse});
  }
  EXPECT_GE(drawn, 6);
  EXPECT_EQ(sceneRows, 1);
  EXPECT_GE(implNumbers, 4);       // ray-depth and voxel-distance at both steps
  EXPECT_GE(sliceImplNumbers, 1);  // slice multipass
  // Both renderers, depth and voxel techniques, asked of the renderers.
  for (const char* t : {"ray ray-depth", "ray voxel-binary", "ray voxel-distance", "slice multipass"})
    EXPECT_TRUE(techniques.count(t)) << t;
  ASSERT_FALSE(front.empty());
  std::sort(front.begin(), front.end(), [](const P& a, const P& b) { return a.ms < b.ms; });
  for (size_t i = 1; i < front.size(); ++i) {
    EXPECT_GE(front[i].ms, front[i - 1].ms);
    EXPECT_LT(front[i].rmse, front[i - 1].rmse);
  }
}

TEST_F(StudyCommand, RecommendationNamesASettingOfTheCsv) {
  ASSERT_EQ(result_->code, 0) << result_->output;
  std::string line = slurp(*dir_ / "out" / "recommendation.txt");
  ASSERT_FALSE(line.empty());
  EXPECT_EQ(line.back(), '\n');
  const auto rows = parseCsv(slurp(*dir_ / "out" / "study.csv"));
  std::set<std::string> labels;
  for (size_t r = 1; r < rows.size(); ++r)
    if (rows[r][2] == "drawn") labels.insert(rows[r][1]);
  auto named = [&](const std::string& before) {
    const size_t a = line.find(before);
    if (a == std::string::npos) return std::string();
    const size_t s = a + before.size();
    return line.substr(s, line.find(" (", s) - s);
  };
  const std::string fastest = named("the fastest setting is ");
  const std::string accurate = named("the most accurate is ");
  EXPECT_TRUE(labels.count(fastest)) << "'" << fastest << "' in: " << line;
  EXPECT_TRUE(labels.count(accurate)) << "'" << accurate << "' in: " << line;
  EXPECT_NE(result_->output.find(line.substr(0, line.size() - 1)), std::string::npos) << "printed too";
}

TEST(StudyCommandErrors, MissingSceneFileIsNamedAndNothingIsWritten) {
  const fs::path d = tempDir("missing");
  const CommandResult r =
      incise("study --quick --scene " + (d / "nope.json").string() + " --out " + (d / "out").string());
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("nope.json"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "out"));
}

TEST(StudyCommandErrors, BadArgumentsAreUsageErrors) {
  CommandResult r = incise("study --out x");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("give either --scene FILE.json or --suite phantoms"), std::string::npos) << r.output;
  r = incise("study --suite animals --out x");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--suite: expected phantoms, got 'animals'"), std::string::npos) << r.output;
  r = incise("study --scene s.json --out x --target-error lots");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--target-error: expected a number, got 'lots'"), std::string::npos) << r.output;
  r = incise("study --scene s.json --out x --fast");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("unknown option --fast"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace incise
