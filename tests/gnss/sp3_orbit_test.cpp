// SP3 as an orbit source: interpolation checked against the file's own samples left out, the
// source order (SP3 > broadcast > extrapolated > almanac), and bad SP3 input (missing positions,
// gaps, predicted samples, another time system).
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <vector>

#include "canyon/core/error.hpp"
#include "canyon/gnss/nav_file.hpp"
#include "canyon/gnss/sp3.hpp"
#include "test_data.hpp"

using namespace canyon;
using namespace canyon::gnss;

namespace {

const std::string& igs_path() {
  static const std::string p = test::shared("gnss/igs15904.sp3");
  return p;
}

// The file's lines, for rewriting.
std::vector<std::string> lines_of(const std::string& path) {
  std::istringstream in(test::read_text(path));
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
}

}  // namespace

// Leave one out: each interior sample is removed from its track and interpolated from the
// others (the window then spans 30 min around it), against the sample itself; and the track
// thinned to 30-min epochs, interpolated at the removed ones. Bounds from the measurement in
// docs/forecast.md with margin: at 15-min spacing (even with the sample at t missing) the
// 9th-degree interpolation is a millimetre-level error, below SP3's own ~2.5 cm.
TEST(Sp3Orbit, InterpolationMatchesLeftOutSamples) {
  const Sp3File f = read_sp3(igs_path());
  EXPECT_DOUBLE_EQ(f.interval_s, 900.0);
  std::vector<double> one_out, thinned;
  for (const auto& [sat, samples] : f.samples) {
    if (samples.size() < 40) continue;
    for (std::size_t k = 6; k + 6 < samples.size(); k += 3) {
      Sp3Track t{sat, f.path, f.interval_s, samples};
      t.samples.erase(t.samples.begin() + static_cast<long>(k));
      ASSERT_FALSE(sp3_gap(t, samples[k].time)) << sat.to_string();
      one_out.push_back((interpolate(t, samples[k].time).position - samples[k].position).norm());
    }
    Sp3Track half{sat, f.path, 2 * f.interval_s, {}};
    for (std::size_t k = 0; k < samples.size(); k += 2) half.samples.push_back(samples[k]);
    for (std::size_t k = 11; k + 11 < samples.size(); k += 2) {
      ASSERT_FALSE(sp3_gap(half, samples[k].time));
      thinned.push_back((interpolate(half, samples[k].time).position - samples[k].position).norm());
    }
  }
  ASSERT_GT(one_out.size(), 500u);
  std::printf(
      "SP3 interpolation at left-out epochs: one left out (15 min) %zu samples, median %.4f m, "
      "max %.4f m; 30-min track %zu samples, median %.4f m, max %.4f m\n",
      one_out.size(), quantile(one_out, 0.5), quantile(one_out, 1.0), thinned.size(),
      quantile(thinned, 0.5), quantile(thinned, 1.0));
  EXPECT_LT(quantile(one_out, 0.5), 0.005);
  EXPECT_LT(quantile(one_out, 1.0), 0.05);
  // 30-min epochs: the 4.5-h window is ~40 % of an orbit, and the error grows to decimetres
  // (measured 0.13 m median, 0.43 m max): fine for canyon's geometry, not for precise work.
  EXPECT_LT(quantile(thinned, 0.5), 0.3);
  EXPECT_LT(quantile(thinned, 1.0), 1.0);
  // The velocity: against the chord between the samples 15 min apart, at its middle (on a
  // circular orbit the chord's mean velocity is short of the instantaneous one by theta^2/24 of
  // 3.9 km/s with theta = n dt = 0.13 rad: 2.8 m/s), so a 10 m/s bound catches any real error.
  const auto& g05 = f.samples.at(SatelliteId{System::GPS, 5});
  const Sp3Track t{SatelliteId{System::GPS, 5}, f.path, f.interval_s, g05};
  const geo::GpsTime mid = g05[40].time + 450.0;
  const Eigen::Vector3d chord = (g05[41].position - g05[40].position) / 900.0;
  EXPECT_LT((interpolate(t, mid).velocity - chord).norm(), 10.0);
}

// SP3 first, where it covers the time; broadcast for the systems and times it does not; the
// clock from the broadcast record where the SP3 has none.
TEST(Sp3Orbit, SourceOrderAndClockFallback) {
  NavigationSet nav;
  const geo::GpsTime t = geo::parse_iso8601("2010-07-01T12:07:30 GPST");
  load_nav_file(nav, igs_path(), t);
  load_nav_file(nav, test::shared("gnss/brdc1820.10n"), t);
  nav.set_extrapolation_hours(30);
  nav.finalize();
  const auto g05 = nav.select(SatelliteId{System::GPS, 5}, t);
  ASSERT_TRUE(g05);
  EXPECT_EQ(g05->source, OrbitSource::Sp3);
  EXPECT_NEAR(g05->age_s, 450.0, 1e-6);  // 12:07:30 - the 12:00 sample
  // SP3 and broadcast agree to the broadcast's metres.
  const auto broadcast = evaluate(*g05->record, t);
  EXPECT_LT((g05->evaluate(t).position - broadcast.position).norm(), 10.0);
  // After the SP3's last epoch (23:45): the broadcast record, then extrapolation.
  const auto late =
      nav.select(SatelliteId{System::GPS, 5}, geo::parse_iso8601("2010-07-01T23:50:00 GPST"));
  ASSERT_TRUE(late);
  EXPECT_EQ(late->source, OrbitSource::Broadcast);
  const auto next =
      nav.select(SatelliteId{System::GPS, 5}, geo::parse_iso8601("2010-07-02T12:00:00 GPST"));
  ASSERT_TRUE(next);
  EXPECT_EQ(next->source, OrbitSource::Extrapolated);
  // A sample without a clock (999999.999999 in the file): the broadcast clock instead.
  const Sp3File f = read_sp3(igs_path());
  for (const auto& [sat, samples] : f.samples) {
    for (std::size_t k = 10; k + 10 < samples.size(); ++k) {
      if (samples[k].clock_s) continue;
      const auto chosen = nav.select(sat, samples[k].time);
      if (!chosen || chosen->source != OrbitSource::Sp3 || !chosen->record) continue;
      EXPECT_DOUBLE_EQ(chosen->evaluate(samples[k].time).clock_s,
                       evaluate(*chosen->record, samples[k].time).clock_s);
      return;
    }
  }
  ADD_FAILURE() << "no clockless SP3 sample with a broadcast record found";
}

// Missing positions (0.000000) are skipped and said; a hole longer than the window leaves no
// position, and says why; predicted samples are labelled; another time system is converted.
TEST(Sp3Orbit, BadInputIsSkippedSaidOrConverted) {
  const test::ScratchDir dir;
  auto lines = lines_of(igs_path());
  // G05 at 12:15 flagged missing; G07 missing from 10:00 to 13:45 (a 4-h hole).
  std::string epoch;
  for (auto& l : lines) {
    if (l.starts_with("*")) epoch = l.substr(14, 5);
    if (l.starts_with("PG05") && epoch == "12 15")
      l = "PG05      0.000000      0.000000      0.000000 999999.999999";
    if (l.starts_with("PG07") && epoch >= "10  0" && epoch <= "13 45")
      l = "PG07      0.000000      0.000000      0.000000 999999.999999";
    // The last two hours predicted (orbit prediction flag in column 80).
    if (l.starts_with("PG09") && epoch >= "22  0") l = l.substr(0, 60) + std::string(19, ' ') + "P";
  }
  NavigationSet nav;
  const std::string bad = dir.write("bad.sp3", joined(lines));
  load_nav_file(nav, bad, geo::parse_iso8601("2010-07-01T12:00:00 GPST"));
  nav.finalize();
  ASSERT_FALSE(nav.notes().empty());
  const std::string& note = nav.notes().front();
  EXPECT_NE(note.find("bad.sp3: SP3: 17 position(s) flagged missing (0.000000) skipped: G07 at "
                      "2010-07-01T10:00:00 GPST"),
            std::string::npos)
      << note;
  const auto g05 =
      nav.select(SatelliteId{System::GPS, 5}, geo::parse_iso8601("2010-07-01T12:15:00 GPST"));
  ASSERT_TRUE(g05);  // one missing sample: interpolated across it
  EXPECT_EQ(g05->source, OrbitSource::Sp3);
  const SatelliteId g07{System::GPS, 7};
  const geo::GpsTime hole = geo::parse_iso8601("2010-07-01T12:00:00 GPST");
  EXPECT_FALSE(nav.select(g07, hole));
  EXPECT_NE(nav.unavailable_reason(g07, hole).find(
                "SP3 gap: its samples around this time are 255 min apart"),
            std::string::npos)
      << nav.unavailable_reason(g07, hole);
  const auto g09 =
      nav.select(SatelliteId{System::GPS, 9}, geo::parse_iso8601("2010-07-01T23:00:00 GPST"));
  ASSERT_TRUE(g09);
  EXPECT_EQ(g09->source, OrbitSource::Sp3Predicted);
  EXPECT_NEAR(g09->age_s, 3600.0 + 900.0, 1e-6);  // since the last observed sample, 21:45

  // UTC epochs: converted (GPST = UTC + 15 s in 2010), and said.
  lines = lines_of(igs_path());
  for (auto& l : lines)
    if (l.starts_with("%c G  cc GPS")) l.replace(9, 3, "UTC");
  NavigationSet utc;
  load_nav_file(utc, dir.write("utc.sp3", joined(lines)),
                geo::parse_iso8601("2010-07-01T12:00:00 GPST"));
  utc.finalize();
  EXPECT_NE(utc.notes().front().find("SP3 time system UTC, converted to GPST"), std::string::npos);
  EXPECT_NEAR(read_sp3(dir.file("utc.sp3")).epochs.front() - read_sp3(igs_path()).epochs.front(),
              15.0, 1e-6);
  // A satellite twice in one epoch: refused, naming the line (the interpolation's nodes must
  // be distinct).
  lines = lines_of(igs_path());
  lines.insert(lines.begin() + 23, lines[23]);  // PG01 of the first epoch (line 24), again
  try {
    read_sp3(dir.write("twice.sp3", joined(lines)));
    ADD_FAILURE() << "a repeated position record accepted";
  } catch (const InputError& e) {
    EXPECT_NE(
        std::string(e.what()).find("twice.sp3:25: second position record for G01 in one epoch"),
        std::string::npos)
        << e.what();
  }
  // Epochs out of order: refused at the epoch line.
  lines = lines_of(igs_path());
  std::size_t first = 0, second = 0;
  for (std::size_t k = 0; k < lines.size() && !second; ++k)
    if (lines[k].starts_with("*")) (first ? second : first) = k;
  lines[second] = lines[first];
  try {
    read_sp3(dir.write("order.sp3", joined(lines)));
    ADD_FAILURE() << "a repeated epoch accepted";
  } catch (const InputError& e) {
    EXPECT_NE(
        std::string(e.what()).find("order.sp3:" + std::to_string(second + 1) +
                                   ": epoch not after the previous one (2010-07-01T00:00:00 GPST)"),
        std::string::npos)
        << e.what();
  }
  for (auto& l : lines)
    if (l.starts_with("%c G  cc GPS")) l.replace(9, 3, "UTC");
  // An unknown one: refused by name.
  for (auto& l : lines)
    if (l.starts_with("%c G  cc UTC")) l.replace(9, 3, "XYZ");
  try {
    read_sp3(dir.write("xyz.sp3", joined(lines)));
    ADD_FAILURE() << "time system XYZ accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("xyz.sp3:13: unknown SP3 time system 'XYZ'"),
              std::string::npos)
        << e.what();
  }
}

// One corrupted SP3 sample (G05 at 12:00 moved to 8.4e8 m, as a flipped digit would) is
// screened against the broadcast orbit and reported with its file; the interpolation then
// spans its neighbours and agrees with broadcast to metres again. Before the screen the
// corrupted sample was preferred (SP3 ranks above broadcast) and put G05 ~840,000 km off.
TEST(Sp3Orbit, CorruptedSampleIsScreenedAgainstBroadcast) {
  const test::ScratchDir dir;
  auto lines = lines_of(igs_path());
  std::string epoch;
  for (auto& l : lines) {
    if (l.starts_with("*")) epoch = l.substr(14, 5);
    if (l.starts_with("PG05") && epoch == "12  0") l.replace(4, 14, "  840000.00000");
  }
  const std::string bad = dir.write("corrupt.sp3", joined(lines));
  const geo::GpsTime t = geo::parse_iso8601("2010-07-01T12:00:00 GPST");
  NavigationSet nav;
  load_nav_file(nav, bad, t);
  load_nav_file(nav, test::shared("gnss/brdc1820.10n"), t);
  nav.finalize();
  const SatelliteId g05{System::GPS, 5};
  std::size_t screened = 0;
  for (const auto& s : nav.screened()) {
    if (!(s.sat == g05)) continue;
    ++screened;
    EXPECT_EQ(s.file, bad);
    EXPECT_EQ(s.epoch, t);
    EXPECT_NE(s.reason.find("SP3 sample disagrees with the broadcast orbit"), std::string::npos);
  }
  EXPECT_EQ(screened, 1u);
  const auto chosen = nav.select(g05, t);
  ASSERT_TRUE(chosen);
  EXPECT_EQ(chosen->source, OrbitSource::Sp3);
  ASSERT_TRUE(chosen->record);
  // Broadcast against precise: metres (the broadcast's own error), not the corruption.
  EXPECT_LT((chosen->evaluate(t).position - evaluate(*chosen->record, t).position).norm(), 10.0);
}
