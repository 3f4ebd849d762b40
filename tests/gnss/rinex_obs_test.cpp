// The RINEX observation reader: the shared u-blox recording (RINEX 3.02, mixed, CRLF), RINEX 2.11
// written here column by column from the format description, event records and bad files.
#include "canyon/gnss/rinex_obs.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "canyon/core/error.hpp"
#include "rinex_text.hpp"
#include "test_data.hpp"

using namespace canyon;
using namespace canyon::gnss;

namespace {

const std::string kRecording = "validation/hongkong_tst_2020/2020_06_03_TST_03.obs";

}  // namespace

TEST(RinexObs, SharedRecordingVersion302) {
  RinexObsReader r(test::shared(kRecording));
  const ObsHeader& h = r.header();
  EXPECT_DOUBLE_EQ(h.version, 3.02);
  EXPECT_EQ(h.system, 'M');
  ASSERT_EQ(h.types.at('G').size(), 8u);
  EXPECT_EQ(h.types.at('G')[4], "C2L");
  EXPECT_EQ(h.types.at('C')[0], "C1I");
  EXPECT_EQ(h.beidou_b1i_band, '1');  // RINEX 3.02 numbers B1I band 1
  ASSERT_TRUE(h.approx_position);
  EXPECT_DOUBLE_EQ((*h.approx_position)[0], -2418078.8488);
  ASSERT_TRUE(h.first_obs && h.last_obs);
  EXPECT_EQ(geo::format_iso8601(*h.first_obs, geo::TimeScale::GPST),
            "2020-06-03T03:02:27.004 GPST");
  ObsEpoch e;
  ASSERT_TRUE(r.next(e));
  EXPECT_EQ(e.time, *h.first_obs);
  ASSERT_EQ(e.satellites.size(), 21u);
  const ObsSatellite& e15 = e.satellites[0];
  EXPECT_EQ(e15.sat.to_string(), "E15");
  EXPECT_DOUBLE_EQ(e15.get("C1C")->value, 24130320.902);
  EXPECT_EQ(e15.get("C1C")->ssi, 1);
  EXPECT_DOUBLE_EQ(e15.get("L7Q")->value, 97162828.835);
  EXPECT_EQ(e15.get("L7Q")->lli, 1);
  EXPECT_EQ(e15.get("L7Q")->ssi, 1);
  EXPECT_DOUBLE_EQ(e15.get("S7Q")->value, 46.0);
  // G11 tracks L1 only: its L2 codes are blank, not zero.
  EXPECT_EQ(e.satellites[1].sat.to_string(), "G11");
  EXPECT_EQ(e.satellites[1].get("C2L"), nullptr);
  long epochs = 1;
  geo::GpsTime last = e.time;
  while (r.next(e)) {
    ++epochs;
    EXPECT_GT(e.time, last);
    last = e.time;
  }
  EXPECT_EQ(epochs, 986);  // the README's count, 03:02:27-03:18:52 at 1 Hz
  EXPECT_EQ(last, *h.last_obs);
}

// RINEX 2.11: 7 types (two lines per satellite), 13 satellites (a continuation of the list),
// an event record (flag 4 with two header lines) and a cycle-slip record (flag 6: observation
// layout, not observations) between the epochs, blank system = GPS.
TEST(RinexObs, Version211WithContinuationsAndEvents) {
  std::string t = test::rinex_header_line("     2.11           OBSERVATION DATA    M (MIXED)",
                                          "RINEX VERSION / TYPE");
  t += test::rinex_header_line("     7    C1    P2    L1    L2    S1    S2    D1",
                               "# / TYPES OF OBSERV");
  t += test::rinex_header_line("  2020     6     3     3     2   27.0000000     GPS",
                               "TIME OF FIRST OBS");
  t += test::rinex_header_line("", "END OF HEADER");
  const auto epoch_line = [](int second, int flag, int n, const std::string& ids) {
    char buf[128];
    std::snprintf(buf, sizeof buf, " 20  6  3  3  2%11.7f  %d%3d%-36s\n",
                  static_cast<double>(second), flag, n, ids.c_str());
    return std::string(buf);
  };
  std::string ids;
  for (int k = 1; k <= 12; ++k)
    ids += (k == 5 ? "R" : k == 7 ? " " : "G") + std::string(k < 10 ? "0" : "") + std::to_string(k);
  t += epoch_line(27, 0, 13, ids);
  t += std::string(32, ' ') + "E11\n";
  for (int k = 1; k <= 13; ++k) {
    t += test::rinex_obs_field(2.0e7 + k, 0, 7) + test::rinex_obs_field(2.0e7 + k + 0.5, 0, 0) +
         test::rinex_obs_field(1.0e8 + k, 1, 7) + test::rinex_obs_field(7.0e7 + k, 0, 0) +
         test::rinex_obs_field(40 + k, 0, 0) + "\n";
    t += test::rinex_obs_field(30, 0, 0) + test::rinex_obs_field(-100.25, 0, 0) + "\n";
  }
  t += epoch_line(28, 4, 2, "");
  t += test::rinex_header_line("an event", "COMMENT");
  t += test::rinex_header_line("another line", "COMMENT");
  t += epoch_line(28, 6, 1, "G04");
  t += test::rinex_obs_field(9.9e6, 1, 0) + "\n" + std::string(32, ' ') + "\n";
  t += epoch_line(28, 0, 1, "G03");
  t += test::rinex_obs_field(2.1e7, 0, 0) + std::string(16 * 4, ' ') + "\n" + std::string(32, ' ') +
       "\n";
  test::ScratchDir dir;
  const std::string path = dir.write("v211.obs", t);
  ASSERT_TRUE(is_rinex_obs(path));
  RinexObsReader r(path);
  EXPECT_EQ(r.header().types.at('G')[0], "C1C");
  EXPECT_EQ(r.header().types.at('G')[1], "C2W");
  EXPECT_EQ(r.header().types.at('R')[1], "C2P");
  EXPECT_EQ(r.header().types.at('E')[0], "C1X");
  ObsEpoch e;
  ASSERT_TRUE(r.next(e));
  ASSERT_EQ(e.satellites.size(), 13u);
  EXPECT_EQ(e.satellites[4].sat.to_string(), "R05");
  EXPECT_EQ(e.satellites[6].sat.to_string(), "G07");  // blank system letter
  EXPECT_EQ(e.satellites[12].sat.to_string(), "E11");
  EXPECT_DOUBLE_EQ(e.satellites[12].get("C1X")->value, 2.0e7 + 13);
  EXPECT_DOUBLE_EQ(e.satellites[2].get("C1C")->value, 2.0e7 + 3);
  EXPECT_EQ(e.satellites[2].get("C1C")->ssi, 7);
  EXPECT_EQ(e.satellites[2].get("L1C")->lli, 1);
  EXPECT_DOUBLE_EQ(e.satellites[2].get("D1C")->value, -100.25);
  ASSERT_TRUE(r.next(e));
  EXPECT_EQ(r.counts().event_records, 1);
  EXPECT_EQ(r.counts().cycle_slip_records, 1);
  ASSERT_EQ(e.satellites.size(), 1u);
  EXPECT_EQ(e.satellites[0].sat.to_string(), "G03");
  EXPECT_DOUBLE_EQ(e.satellites[0].get("C1C")->value, 2.1e7);
  EXPECT_EQ(e.satellites[0].get("C2W"), nullptr);
  EXPECT_FALSE(r.next(e));
}

TEST(RinexObs, BadFilesNameTheLine) {
  test::ScratchDir dir;
  std::string head =
      test::rinex_header_line("     3.04           OBSERVATION DATA    M", "RINEX VERSION / TYPE");
  head += test::rinex_header_line("G    4 C1C L1C D1C S1C", "SYS / # / OBS TYPES");
  head += test::rinex_header_line("", "END OF HEADER");
  const std::string epoch = "> 2020 06 03 03 02 27.0000000  0  2\n";
  const std::string sat = "G01" + test::rinex_obs_field(2.0e7, 0, 0) + "\n";
  const auto error_of = [&](const std::string& name, const std::string& text) {
    try {
      RinexObsReader r(dir.write(name, text));
      ObsEpoch e;
      while (r.next(e)) {
      }
    } catch (const InputError& e) {
      return std::to_string(e.line()) + ": " + e.problem();
    }
    return std::string("no error");
  };
  // Two satellites announced, one given before the next epoch.
  EXPECT_EQ(error_of("short", head + epoch + sat + epoch + sat + sat),
            "6: epoch record ends early: 2 satellites announced, 1 read");
  EXPECT_EQ(error_of("number", head + epoch + sat + "G02  2000000x.000\n"),
            "6: observation at column 4 ('2000000x.000') is not a number");
  EXPECT_EQ(error_of("month", head + "> 2020 13 03 03 02 27.0000000  0  1\n" + sat).substr(0, 18),
            "4: bad epoch time:");
  EXPECT_EQ(error_of("system", head + epoch + sat + "E01" + test::rinex_obs_field(1, 0, 0) + "\n"),
            "6: satellite E01 of a system without observation types in the header");
  EXPECT_EQ(error_of("nav", test::rinex_header_line("     3.04           N: GNSS NAV DATA    M",
                                                    "RINEX VERSION / TYPE")),
            "1: not an observation file: RINEX file type 'N'");
  EXPECT_EQ(error_of("header", head.substr(0, head.size() - 81)),
            "2: truncated header: no 'END OF HEADER' line");
  EXPECT_EQ(error_of("v4", test::rinex_header_line("     4.00           OBSERVATION DATA    M",
                                                   "RINEX VERSION / TYPE")),
            "1: RINEX observation version 4.00 is not supported (2.10-2.11, 3.00-3.05)");
}
