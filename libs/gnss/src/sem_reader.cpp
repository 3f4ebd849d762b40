// SEM almanac (ICD-GPS-240 / NAVCEN): header "count name" and "week toa", then per satellite:
// PRN, SVN, URA, three lines of three values (e, inclination offset from 0.30 semicircles,
// rate of right ascension; sqrt(A), Omega0, omega; M0, af0, af1), health, configuration.
// Angles are in semicircles.
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "canyon/core/error.hpp"
#include "canyon/core/line_reader.hpp"
#include "canyon/core/numbers.hpp"
#include "canyon/geo/ellipsoid.hpp"
#include "canyon/gnss/almanac.hpp"

namespace canyon::gnss {
namespace {

// Next non-blank line split into tokens; expects exactly `count` numbers.
std::vector<double> numbers_line(LineReader& in, std::size_t count, const char* what) {
  std::string line;
  do {
    if (!in.next(line)) {
      throw InputError(
          in.path(), in.line_number(),
          std::string("truncated SEM almanac: file ends where ") + what + " was expected");
    }
  } while (trim(line).empty());
  std::istringstream tokens(line);
  std::vector<double> values;
  std::string token;
  while (tokens >> token) {
    const auto v = parse_double(token);
    if (!v) in.fail(std::string("in ") + what + ": '" + token + "' is not a number");
    values.push_back(*v);
  }
  if (values.size() != count) {
    in.fail(std::string("expected ") + std::to_string(count) + " value(s) for " + what +
            ", found " + std::to_string(values.size()));
  }
  return values;
}

}  // namespace

std::vector<Almanac> read_sem(const std::string& path, geo::GpsTime reference) {
  LineReader in(path);
  std::string line;
  if (!in.next(line)) throw InputError(path, 0, "empty file (expected a SEM almanac header)");
  std::istringstream head(line);
  long count = 0;
  if (!(head >> count) || count < 1 || count > 32) {
    in.fail("SEM header: expected the number of almanac records (1-32) first");
  }
  const auto week_toa = numbers_line(in, 2, "the week and time of applicability");
  const auto week10_int = to_int(week_toa[0]);
  if (!week10_int) in.fail("SEM header: bad week/toa");
  const int week10 = *week10_int;
  const double toa = week_toa[1];
  if (week10 < 0 || toa < 0 || toa >= geo::kSecondsPerWeek) in.fail("SEM header: bad week/toa");

  constexpr double kSemi = geo::kPi;  // semicircles -> radians
  std::vector<Almanac> out;
  for (long k = 0; k < count; ++k) {
    Almanac a;
    const double prn = numbers_line(in, 1, "the PRN")[0];
    a.line = static_cast<int>(in.line_number());
    if (prn < 1 || prn > 32) in.fail("SEM almanac: PRN out of range 1-32");
    a.sat = SatelliteId{System::GPS, static_cast<int>(prn)};
    numbers_line(in, 1, "the SVN");
    numbers_line(in, 1, "the URA index");
    const auto l1 = numbers_line(in, 3, "eccentricity, inclination offset, rate of RA");
    const auto l2 = numbers_line(in, 3, "sqrt(A), Omega0, argument of perigee");
    const auto l3 = numbers_line(in, 3, "mean anomaly, af0, af1");
    const auto health = to_int(numbers_line(in, 1, "the health")[0]);
    if (!health) in.fail("SEM almanac: health out of range");
    a.health = *health;
    numbers_line(in, 1, "the satellite configuration");
    a.e = l1[0];
    a.i0 = (0.30 + l1[1]) * kSemi;
    a.omega_dot = l1[2] * kSemi;
    a.sqrt_a = l2[0];
    a.omega0 = l2[1] * kSemi;
    a.omega = l2[2] * kSemi;
    a.m0 = l3[0] * kSemi;
    a.af0 = l3[1];
    a.af1 = l3[2];
    a.week10 = week10;
    a.week = resolve_week10(week10 % 1024, reference);
    a.toa_sow = toa;
    if (!(a.sqrt_a > 4000 && a.sqrt_a < 6000) || !(a.e >= 0 && a.e < 0.1)) {
      throw InputError(path, a.line,
                       "SEM almanac for " + a.sat.to_string() + ": orbit is not a GPS orbit");
    }
    out.push_back(a);
  }
  while (in.next(line)) {
    if (!trim(line).empty()) in.fail("unexpected data after the last of the header's records");
  }
  return out;
}

}  // namespace canyon::gnss
