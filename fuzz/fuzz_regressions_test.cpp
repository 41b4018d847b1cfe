// Every file kept in fuzz/regressions/<target>/ (crashers the fuzzers found, and corrupt
// inputs that once aborted the program) goes through its target again: it must be read or
// refused with an InputError, under the normal build and under the sanitizers.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "fuzz/fuzz_targets.h"

namespace incise::fuzz {
namespace {

const std::filesystem::path kRegressions = INCISE_FUZZ_REGRESSIONS;

std::vector<uint8_t> bytesOf(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), {});
}

TEST(FuzzRegressions, EveryFolderNamesATarget) {
  ASSERT_TRUE(std::filesystem::is_directory(kRegressions));
  for (const auto& e : std::filesystem::directory_iterator(kRegressions))
    if (e.is_directory()) {
      EXPECT_NE(findTarget(e.path().filename().string()), nullptr) << e.path();
    }
}

class Regression : public ::testing::TestWithParam<std::string> {};

TEST_P(Regression, EveryKeptInputIsReadOrRefusedCleanly) {
  const Target* target = findTarget(GetParam());
  ASSERT_NE(target, nullptr);
  const auto dir = kRegressions / GetParam();
  if (!std::filesystem::is_directory(dir)) GTEST_SKIP() << "no kept inputs for " << GetParam();
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.is_regular_file() && e.path().filename() != "README.md") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    const auto bytes = bytesOf(f);
    EXPECT_NO_THROW(target->run(bytes.data(), bytes.size()));
  }
}

std::vector<std::string> targetNames() {
  std::vector<std::string> names;
  for (const auto& t : targets()) names.push_back(t.name);
  return names;
}

INSTANTIATE_TEST_SUITE_P(Targets, Regression, ::testing::ValuesIn(targetNames()),
                         [](const auto& p) { return p.param; });

}  // namespace
}  // namespace incise::fuzz
