// Bad input: each case throws an InputError naming the file, the line and the problem, and
// returns nothing (no partial result).
#include <gtest/gtest.h>

#include <filesystem>
#include <random>
#include <sstream>

#include "canyon/core/error.hpp"
#include "canyon/gnss/almanac.hpp"
#include "canyon/gnss/nav_file.hpp"
#include "canyon/gnss/rinex_nav.hpp"
#include "canyon/gnss/sp3.hpp"
#include "test_data.hpp"

using namespace canyon;
using namespace canyon::gnss;

namespace {

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) out.push_back(line);
  return out;
}

std::string join(const std::vector<std::string>& lines, std::size_t count) {
  std::string out;
  for (std::size_t i = 0; i < count && i < lines.size(); ++i) out += lines[i] + "\n";
  return out;
}

// Runs `load` and checks the InputError's file, line and wording.
template <typename F>
void expect_input_error(F load, const std::string& path, long line, const std::string& words) {
  try {
    load();
    FAIL() << "no error for " << path;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    if (line >= 0) {
      EXPECT_EQ(e.line(), line) << e.what();
    }
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

const geo::GpsTime kRef = geo::parse_iso8601("2010-07-01T00:00:00Z");

}  // namespace

TEST(BadInput, TruncatedRinexRecord) {
  test::ScratchDir dir;
  const auto lines = lines_of(test::read_text(test::shared("gnss/brdc1820.10n")));
  // Header (8 lines) + one full record + 3 lines of the next.
  const std::string path = dir.write("truncated.10n", join(lines, 8 + 8 + 3));
  expect_input_error([&] { read_rinex_nav(path); }, path, 19, "truncated record");
}

TEST(BadInput, TruncatedGzipStream) {
  test::ScratchDir dir;
  const std::string gz =
      test::read_text(test::shared("gnss/BRDM00DLR_S_20261170000_01D_MN.rnx.gz"));
  const std::string path = dir.write("cut.rnx.gz", gz.substr(0, gz.size() / 2));
  expect_input_error([&] { read_rinex_nav(path); }, path, -1, "");
}

TEST(BadInput, GzipCutBeforeItsTrailerIsTruncatedNotShort) {
  // Cut before the CRC/size trailer, the content decompresses completely and parses as a whole
  // file: only zlib's end-of-stream check (as `gzip -t`) tells it is cut short.
  test::ScratchDir dir;
  const std::string gz =
      test::read_text(test::shared("gnss/BRDM00DLR_S_20261170000_01D_MN.rnx.gz"));
  const std::string path = dir.write("cut-trailer.rnx.gz", gz.substr(0, gz.size() - 8));
  expect_input_error([&] { read_rinex_nav(path); }, path, -1, "truncated gzip file");
}

TEST(BadInput, WrongHeader) {
  test::ScratchDir dir;
  auto lines = lines_of(test::read_text(test::shared("gnss/brdc1820.10n")));
  lines[0] = "     2              NAVIGATION DATA                         RINEX VERSION";
  const std::string path = dir.write("header.10n", join(lines, lines.size()));
  expect_input_error([&] { read_rinex_nav(path); }, path, 1, "RINEX VERSION / TYPE");

  auto obs = lines_of(test::read_text(test::shared("gnss/brdc1820.10n")));
  obs[0][20] = 'O';
  const std::string obs_path = dir.write("obs.10o", join(obs, obs.size()));
  expect_input_error([&] { read_rinex_nav(obs_path); }, obs_path, 1, "not a navigation file");

  auto no_end = lines_of(test::read_text(test::shared("gnss/brdc1820.10n")));
  const std::string no_end_path = dir.write("noend.10n", join(no_end, 7));
  expect_input_error([&] { read_rinex_nav(no_end_path); }, no_end_path, 7, "END OF HEADER");
}

TEST(BadInput, GarbageBytes) {
  test::ScratchDir dir;
  std::mt19937 rng(42);
  std::string junk(5000, '\0');
  for (auto& c : junk) c = static_cast<char>(rng() & 0xff);
  const std::string path = dir.write("junk.bin", junk);
  NavigationSet nav;
  expect_input_error([&] { load_nav_file(nav, path, kRef); }, path, -1, "");
  EXPECT_EQ(nav.ephemeris_count(), 0u);
  // Garbage inside a field of an otherwise valid file names the line and the field.
  auto lines = lines_of(test::read_text(test::shared("gnss/brdc1820.10n")));
  lines[10].replace(25, 6, "X#?!@a");
  const std::string field_path = dir.write("field.10n", join(lines, lines.size()));
  expect_input_error([&] { read_rinex_nav(field_path); }, field_path, 11, "is not a number");
}

TEST(BadInput, EmptyFile) {
  test::ScratchDir dir;
  const std::string path = dir.write("empty.rnx", "");
  NavigationSet nav;
  expect_input_error([&] { load_nav_file(nav, path, kRef); }, path, 0, "empty file");
  expect_input_error([&] { read_rinex_nav(path); }, path, 0, "empty file");
  expect_input_error([&] { read_sem(path, kRef); }, path, 0, "empty file");
  expect_input_error([&] { read_sp3(path); }, path, 0, "empty file");
}

TEST(BadInput, YumaMissingField) {
  test::ScratchDir dir;
  auto lines = lines_of(test::read_text(test::shared("gnss/almanac.yuma.week0132.147456.txt")));
  // Drop the Eccentricity line of the second block (block header at line 16).
  ASSERT_EQ(lines[15].rfind("*****", 0), 0u);
  ASSERT_EQ(lines[18].rfind("Eccentricity", 0), 0u);
  lines.erase(lines.begin() + 18);
  const std::string path = dir.write("yuma.txt", join(lines, lines.size()));
  expect_input_error([&] { read_yuma(path, kRef); }, path, 16, "'Eccentricity'");
  // A non-number value names its line.
  auto bad = lines_of(test::read_text(test::shared("gnss/almanac.yuma.week0132.147456.txt")));
  bad[6] = "SQRT(A)  (m 1/2):           51X3.634766";
  const std::string bad_path = dir.write("yuma2.txt", join(bad, bad.size()));
  expect_input_error([&] { read_yuma(bad_path, kRef); }, bad_path, 7, "not a number");
}

TEST(BadInput, SemTruncated) {
  test::ScratchDir dir;
  auto lines = lines_of(test::read_text(test::shared("gnss/almanac.sem.week0387.589824.txt")));
  const std::string path = dir.write("sem.txt", join(lines, 40));
  expect_input_error([&] { read_sem(path, kRef); }, path, -1, "truncated SEM almanac");
}

TEST(BadInput, MissingFile) {
  NavigationSet nav;
  expect_input_error([&] { load_nav_file(nav, "/nonexistent/brdc.rnx", kRef); },
                     "/nonexistent/brdc.rnx", 0, "cannot open");
}

// Inputs libFuzzer found crashing (undefined behaviour) before they were fixed, kept in
// tests/fuzz/regressions/: each must now fail cleanly with an InputError (or load).
TEST(BadInput, FuzzRegressionsFailCleanly) {
  const std::filesystem::path dir =
      std::filesystem::path(CANYON_SOURCE_DIR) / "tests/fuzz/regressions/fuzz_nav";
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    ++files;
    gnss::NavigationSet nav;
    try {
      gnss::load_nav_file(nav, e.path().string(), geo::parse_iso8601("2026-04-27T14:00:00Z"));
    } catch (const InputError& err) {
      EXPECT_NE(std::string(err.what()).find(e.path().filename().string()), std::string::npos);
    }
  }
  EXPECT_GE(files, 1);
}
