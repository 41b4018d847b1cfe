// The decoder process (io/isolated.h) and the DICOM reader on corrupt files: an abort, a
// crash, a hang or a runaway allocation becomes a failure naming the item; the rest loads.
#include <gtest/gtest.h>

#include <csignal>
#include <cstdlib>
#include <iostream>
#include <thread>

#include "io/dicom_series.h"
#include "io/error.h"
#include "io/isolated.h"
#include "io/load.h"
#include "tests/support/io_test_util.h"
#include "tests/support/image_compare.h"

namespace incise {
namespace {

const char* kSeg3d = "seg3d-mr-head-dicom-series/example_dicom";
const char* kTs = "dcm_qa_ts-transfer-syntaxes/In";

std::vector<std::filesystem::path> mutants() {
  std::vector<std::filesystem::path> out;
  for (const auto& e :
       std::filesystem::directory_iterator(std::filesystem::path(INCISE_FUZZ_REGRESSIONS) / "dicom_file"))
    if (e.path().extension() == ".dcm") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(Isolation, AbortAndCrashFailOnlyTheirItemAndTheRestCarriesOn) {
  const auto r = runIsolated(5, [](size_t i) -> std::string {
    if (i == 1) {
      std::cerr << "gdcmCSAHeader.cxx:1136: Assertion `nitems % 6 == 0' failed.\n";
      std::abort();
    }
    if (i == 3) std::raise(SIGSEGV);
    return "item " + std::to_string(i);
  });
  ASSERT_EQ(r.size(), 5u);
  EXPECT_TRUE(r[0].ok);
  EXPECT_EQ(r[0].data, "item 0");
  EXPECT_FALSE(r[1].ok);
  EXPECT_EQ(r[1].problem,
            "the decoder died from SIGABRT (an assertion or abort inside the decoder): "
            "gdcmCSAHeader.cxx:1136: Assertion `nitems % 6 == 0' failed.");
  EXPECT_TRUE(r[2].ok);
  EXPECT_EQ(r[2].data, "item 2");
  EXPECT_FALSE(r[3].ok);
  EXPECT_EQ(r[3].problem, "the decoder died from SIGSEGV (a crash inside the decoder)");
  EXPECT_TRUE(r[4].ok);
}

TEST(Isolation, InputErrorsAndExceptionsKeepTheirFieldAndMessage) {
  const auto r = runIsolated(2, [](size_t i) -> std::string {
    if (i == 0) throw InputError("a.dcm", "PixelData", "cannot decode the pixel data (truncated or corrupt)");
    throw std::runtime_error("codec said no");
  });
  EXPECT_FALSE(r[0].ok);
  EXPECT_EQ(r[0].field, "PixelData");
  EXPECT_EQ(r[0].problem, "cannot decode the pixel data (truncated or corrupt)");
  EXPECT_FALSE(r[1].ok);
  EXPECT_EQ(r[1].field, "");
  EXPECT_EQ(r[1].problem, "codec said no");
}

TEST(Isolation, AHangIsStoppedAtTheTimeBound) {
  IsolationLimits limits;
  limits.secondsPerItem = 0.5;
  const auto r = runIsolated(
      3,
      [](size_t i) -> std::string {
        if (i == 1) std::this_thread::sleep_for(std::chrono::seconds(30));
        return "ok";
      },
      limits);
  EXPECT_TRUE(r[0].ok);
  EXPECT_FALSE(r[1].ok);
  EXPECT_EQ(r[1].problem, "the decoder took longer than 0.5 s and was stopped (corrupt or hostile file?)");
  EXPECT_TRUE(r[2].ok);
}

TEST(Isolation, ARunawayAllocationFailsInsideTheMemoryBound) {
  if (underAddressSanitizer()) GTEST_SKIP() << "no address-space limit under AddressSanitizer";
  IsolationLimits limits;
  limits.extraBytes = uint64_t(1) << 30;
  const auto r = runIsolated(
      2,
      [](size_t i) -> std::string {
        if (i == 0) return std::string(size_t(3) << 30, 'x').substr(0, 1);  // 3 GiB > 1 GiB bound
        return std::string(size_t(64) << 20, 'y').substr(0, 1);             // 64 MiB fits
      },
      limits);
  EXPECT_FALSE(r[0].ok);
  EXPECT_EQ(r[0].problem, "needs more memory than the bound of 1024 MiB (corrupt size fields?)");
  EXPECT_TRUE(r[1].ok);
  EXPECT_EQ(r[1].data, "y");
}

TEST(Isolation, LargeResultsArriveWhole) {
  const auto r = runIsolated(2, [](size_t i) { return std::string((size_t(8) << 20) + i, char('a' + i)); });
  ASSERT_TRUE(r[0].ok && r[1].ok);
  EXPECT_EQ(r[0].data.size(), size_t(8) << 20);
  EXPECT_EQ(r[1].data.size(), (size_t(8) << 20) + 1);
  EXPECT_EQ(r[1].data.back(), 'b');
}

// The mutants of dcm_qa_ts In/5.dcm and In/1.dcm that made `incise info` abort before the
// decoder process existed (scripts/dicom-mutation-test.sh): now refused with a reason.
TEST(DicomIsolation, MutantsThatAbortedGdcmAreRefusedNamingTheFile) {
  const auto files = mutants();
  ASSERT_GE(files.size(), 3u);
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    try {
      const Volume v = loadVolume(f);
      ADD_FAILURE() << "a corrupt mutant loaded as " << v.grid().describe();
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), f.string());
      EXPECT_NE(std::string(e.what()).find("the decoder died from SIGABRT"), std::string::npos) << e.what();
    }
  }
}

TEST(DicomIsolation, FolderWithOneCorruptFileLoadsTheGoodSeriesAndNamesTheBadFile) {
  if (!test::hasSharedData(kSeg3d)) GTEST_SKIP() << "no shared data";
  const auto dir = test::scratchDir();
  for (const auto& e : std::filesystem::directory_iterator(test::sharedData(kSeg3d)))
    std::filesystem::create_symlink(e.path(), dir / e.path().filename());
  const auto bad = mutants().front();
  std::filesystem::copy_file(bad, dir / "corrupt.dcm");
  std::vector<std::string> notes;
  LoadOptions o;
  o.notes = &notes;
  EXPECT_EQ(listDicomSeries(dir, o).size(), 1u);
  const Volume v = loadVolume(dir, o);
  EXPECT_EQ(v.grid().dims, glm::ivec3(640, 640, 44));
  ASSERT_EQ(notes.size(), 1u);  // said once though the folder was scanned twice
  EXPECT_EQ(notes[0].rfind((dir / "corrupt.dcm").string() + ": skipped: DICOM: the decoder died from SIGABRT", 0), 0u)
      << notes[0];
}

TEST(DicomIsolation, FileNamedWithoutAFolderIsReadFromTheWorkingDirectory) {
  if (!test::hasSharedData(kTs)) GTEST_SKIP() << "no shared data";
  const auto before = std::filesystem::current_path();
  std::filesystem::current_path(test::sharedData(kTs));
  Volume v;
  EXPECT_NO_THROW(v = loadVolume("5.dcm"));
  std::filesystem::current_path(before);
  EXPECT_EQ(v.grid().dims, glm::ivec3(64, 64, 35));
}

TEST(DicomIsolation, AFolderOfOnlyCorruptFilesSaysSo) {
  // The two whose header already aborts the scan (the third reads, then aborts in decoding).
  const auto dir = test::scratchDir();
  size_t copied = 0;
  for (const auto& f : mutants())
    if (std::filesystem::file_size(f) == 2048) {
      std::filesystem::copy_file(f, dir / f.filename());
      ++copied;
    }
  ASSERT_EQ(copied, 2u);
  try {
    loadVolume(dir);
    ADD_FAILURE() << "loaded";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "DICOM");
    EXPECT_NE(
        std::string(e.what()).find("no readable DICOM image files (" + std::to_string(copied) + " unreadable, first "),
        std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace incise
