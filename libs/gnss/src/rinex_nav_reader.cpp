// RINEX 2.x / 3.0x navigation message reader.
//
// Layout (RINEX 3.04 tables A4-A16; RINEX 2.11 tables A4, A11, A16): a record is an epoch line
// holding the satellite, the epoch (toc/tb/t0 in the system's time scale) and three values,
// then continuation lines of four D19.12 fields. Empty fields are spares; required ones are
// checked by name.
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "canyon/core/error.hpp"
#include "canyon/core/line_reader.hpp"
#include "canyon/core/numbers.hpp"
#include "canyon/gnss/orbit.hpp"
#include "canyon/gnss/rinex_nav.hpp"

namespace canyon::gnss {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kMaxFields = 3 + 4 * 9;  // GPS CNAV-2 and B-CNAV1/2: nine orbit lines

// Where a field is, for its error: a line of a RINEX 4 record read ahead of the parser (the
// LineReader is past it by then). The same interface as LineReader's.
struct LineAt {
  const LineReader& reader;
  int line;
  LineAt(const LineReader& r, int l) : reader(r), line(l) {}
  [[noreturn]] void fail(const std::string& problem) const {
    throw InputError(reader.path(), line, problem);
  }
  long line_number() const { return line; }
};

struct RawRecord {
  SatelliteId sat;
  geo::CivilTime epoch;
  std::array<double, kMaxFields> v{};
  int first_line = 0;
  int n_lines = 0;
};

int lines_per_record(System system, double version) {
  switch (system) {
    case System::GLONASS:
      return version >= 3.05 ? 5 : 4;
    case System::SBAS:
      return 4;
    default:
      return 8;
  }
}

// Reads `count` fields of width 19 from `line` starting at `start`; blank -> NaN.
template <class Where>
void read_fields(const Where& in, const std::string& line, std::size_t start, int count,
                 double* out) {
  for (int i = 0; i < count; ++i) {
    const std::string_view field = column(line, start + 19 * static_cast<std::size_t>(i), 19);
    if (trim(field).empty()) {
      out[i] = kNaN;
      continue;
    }
    const auto value = parse_double(field);
    if (!value) {
      in.fail("field " + std::to_string(i + 1) + " ('" + std::string(trim(field)) +
              "') is not a number");
    }
    out[i] = *value;
  }
}

template <class Where>
int parse_int_field(const Where& in, std::string_view field, const char* what) {
  const auto value = parse_long(field);
  const auto i = value ? to_int(*value) : std::nullopt;
  if (!i) in.fail(std::string("bad ") + what + " '" + std::string(trim(field)) + "'");
  return *i;
}

template <class Where>
double parse_seconds_field(const Where& in, std::string_view field) {
  const auto value = parse_double(field);
  if (!value) in.fail("bad epoch seconds '" + std::string(trim(field)) + "'");
  return *value;
}

struct Header {
  double version = 0;
  char type = ' ';
  char system = 'G';
  int leap_seconds = -1;
  std::optional<KlobucharCoefficients> gps_klobuchar;
};

// Four D12.4 coefficients from column `at`; nullopt when any is not a number.
std::optional<std::array<double, 4>> four_coefficients(std::string_view line, std::size_t at) {
  std::array<double, 4> c{};
  for (int k = 0; k < 4; ++k) {
    const auto v = parse_double(column(line, at + 12 * static_cast<std::size_t>(k), 12));
    if (!v || !std::isfinite(*v)) return std::nullopt;
    c[k] = *v;
  }
  return c;
}

// The GPS Klobuchar coefficients: RINEX 2 ION ALPHA / ION BETA, RINEX 3 IONOSPHERIC CORR GPSA /
// GPSB (other systems' lines are not used).
void read_ionosphere(Header& h, std::string_view label, std::string_view line) {
  std::optional<std::array<double, 4>> c;
  bool alpha = false;
  if (label == "ION ALPHA" || label == "ION BETA") {
    c = four_coefficients(line, 2);
    alpha = label == "ION ALPHA";
  } else if (label == "IONOSPHERIC CORR" &&
             (column(line, 0, 4) == "GPSA" || column(line, 0, 4) == "GPSB")) {
    c = four_coefficients(line, 5);
    alpha = column(line, 0, 4) == "GPSA";
  }
  if (!c) return;
  if (!h.gps_klobuchar) h.gps_klobuchar = KlobucharCoefficients{};
  (alpha ? h.gps_klobuchar->alpha : h.gps_klobuchar->beta) = *c;
}

Header read_header(LineReader& in) {
  std::string line;
  if (!in.next(line)) in.fail("empty file (expected a RINEX header)");
  if (line.size() < 61 || line.find("RINEX VERSION / TYPE") != 60) {
    in.fail("not a RINEX file: first line lacks 'RINEX VERSION / TYPE' in columns 61-80");
  }
  Header h;
  const auto version = parse_double(column(line, 0, 9));
  if (!version) in.fail("bad RINEX version '" + std::string(trim(column(line, 0, 9))) + "'");
  h.version = *version;
  h.type = line[20];
  if (h.version >= 5.0) in.fail("RINEX navigation above version 4 is not supported");
  if (h.version < 2.0) in.fail("RINEX version below 2 is not supported");
  if (h.version < 3.0) {
    switch (h.type) {
      case 'N':
        h.system = 'G';
        break;
      case 'G':
        h.system = 'R';
        break;
      case 'H':
        h.system = 'S';
        break;
      default:
        in.fail(std::string("not a navigation file: RINEX 2 file type '") + h.type + "'");
    }
  } else {
    if (h.type != 'N') {
      in.fail(std::string("not a navigation file: RINEX file type '") + h.type + "'");
    }
    h.system = line.size() > 40 ? line[40] : 'G';
    if (h.system == ' ') h.system = 'G';  // RINEX 3: blank system means GPS
    if (h.system != 'M' && !system_from_letter(h.system)) {
      in.fail(std::string("unknown satellite system '") + h.system + "' in the header");
    }
  }
  for (;;) {
    if (!in.next(line)) in.fail("truncated header: no 'END OF HEADER' line");
    const std::string_view label = trim(column(line, 60, 20));
    if (label == "END OF HEADER") break;
    read_ionosphere(h, label, line);
    if (label == "LEAP SECONDS") {
      if (const auto leap = parse_long(column(line, 0, 6)))
        h.leap_seconds = to_int(*leap).value_or(-1);
    }
  }
  return h;
}

bool is_blank(std::string_view s) {
  return trim(s).empty();
}

// Parses the epoch line of a record. Returns false for a blank line (tolerated between records).
template <class Where>
bool parse_epoch_line(const Where& in, const std::string& line, const Header& h, RawRecord& rec) {
  if (is_blank(line)) return false;
  std::size_t values_at = 0;
  if (h.version < 3.0) {
    const int prn = parse_int_field(in, column(line, 0, 2), "satellite number");
    const auto sys = *system_from_letter(h.system);
    rec.sat = SatelliteId{sys, prn};
    int yy = parse_int_field(in, column(line, 2, 3), "year");
    rec.epoch.year = yy < 80 ? 2000 + yy : (yy < 100 ? 1900 + yy : yy);
    rec.epoch.month = parse_int_field(in, column(line, 5, 3), "month");
    rec.epoch.day = parse_int_field(in, column(line, 8, 3), "day");
    rec.epoch.hour = parse_int_field(in, column(line, 11, 3), "hour");
    rec.epoch.minute = parse_int_field(in, column(line, 14, 3), "minute");
    rec.epoch.second = parse_seconds_field(in, column(line, 17, 5));
    values_at = 22;
  } else {
    const auto sys = system_from_letter(line[0]);
    if (!sys) {
      in.fail("expected a satellite (e.g. 'G05') at the start of a record, found '" +
              std::string(column(line, 0, 3)) + "'");
    }
    if (h.system != 'M' && line[0] != h.system) {
      in.fail(std::string("record for system '") + line[0] + "' in a '" + h.system + "'-only file");
    }
    const int prn = parse_int_field(in, column(line, 1, 2), "satellite number");
    rec.sat = SatelliteId{*sys, prn};
    rec.epoch.year = parse_int_field(in, column(line, 3, 5), "year");
    rec.epoch.month = parse_int_field(in, column(line, 8, 3), "month");
    rec.epoch.day = parse_int_field(in, column(line, 11, 3), "day");
    rec.epoch.hour = parse_int_field(in, column(line, 14, 3), "hour");
    rec.epoch.minute = parse_int_field(in, column(line, 17, 3), "minute");
    rec.epoch.second = parse_int_field(in, column(line, 20, 3), "second");
    values_at = 23;
  }
  if (rec.sat.prn < 1 || rec.sat.prn > 99) in.fail("satellite number out of range 1-99");
  rec.v.fill(kNaN);
  read_fields(in, line, values_at, 3, rec.v.data());
  rec.first_line = static_cast<int>(in.line_number());
  return true;
}

// Named access to a raw record's fields with a clear error for a missing required one.
class Fields {
 public:
  Fields(const RawRecord& r, const std::string& path) : r_(r), path_(path) {}
  double required(int index, const char* name) const {
    const double v = r_.v[static_cast<std::size_t>(index)];
    if (std::isnan(v)) {
      throw InputError(
          path_, line_of(index),
          "record for " + r_.sat.to_string() + ": missing required field '" + name + "'");
    }
    return v;
  }
  double optional(int index, double fallback = 0.0) const {
    const double v = r_.v[static_cast<std::size_t>(index)];
    return std::isnan(v) ? fallback : v;
  }
  // An integer-valued field (IODE, health, week, ...): a value no int can hold is an error.
  int integer(double v, int index, const char* name) const {
    const auto i = to_int(v);
    if (!i) {
      throw InputError(path_, line_of(index),
                       "record for " + r_.sat.to_string() + ": field '" + name +
                           "' = " + std::to_string(v) + " is out of range");
    }
    return *i;
  }
  int optional_integer(int index, const char* name) const {
    return integer(optional(index), index, name);
  }
  // The file line holding field `index`: three fields on the epoch line, four per line after.
  int line_of(int index) const { return r_.first_line + (index < 3 ? 0 : 1 + (index - 3) / 4); }

 private:
  const RawRecord& r_;
  const std::string& path_;
};

geo::GpsTime epoch_to_gpst(const RawRecord& r, const std::string& path) {
  try {
    return geo::to_gps_time(r.epoch, time_scale(r.sat.system));
  } catch (const std::exception& e) {
    throw InputError(path, r.first_line, std::string("bad epoch: ") + e.what());
  }
}

// The fields every Keplerian layout shares (legacy and civil): the clock on the epoch line,
// then Crs ... sqrt(A) (4-10) and Cic ... IDOT (12-19); sqrt(A) and e checked.
KeplerEphemeris kepler_common(const RawRecord& r, const std::string& path, const Fields& f) {
  KeplerEphemeris e;
  e.sat = r.sat;
  e.line = r.first_line;
  e.toc = epoch_to_gpst(r, path);
  e.af0 = f.required(0, "clock bias");
  e.af1 = f.required(1, "clock drift");
  e.af2 = f.optional(2);
  e.crs = f.required(4, "Crs");
  e.delta_n = f.required(5, "Delta n");
  e.m0 = f.required(6, "M0");
  e.cuc = f.required(7, "Cuc");
  e.e = f.required(8, "e");
  e.cus = f.required(9, "Cus");
  e.sqrt_a = f.required(10, "sqrt(A)");
  e.cic = f.required(12, "Cic");
  e.omega0 = f.required(13, "OMEGA0");
  e.cis = f.required(14, "Cis");
  e.i0 = f.required(15, "i0");
  e.crc = f.required(16, "Crc");
  e.omega = f.required(17, "omega");
  e.omega_dot = f.required(18, "OMEGA DOT");
  e.idot = f.required(19, "IDOT");
  if (!(e.sqrt_a > 1000.0 && e.sqrt_a < 10000.0)) {
    throw InputError(path, r.first_line + 2,
                     "record for " + r.sat.to_string() + ": sqrt(A) " + std::to_string(e.sqrt_a) +
                         " m^1/2 is not an Earth orbit");
  }
  if (!(e.e >= 0.0 && e.e < 0.5)) {
    throw InputError(path, r.first_line + 2,
                     "record for " + r.sat.to_string() + ": eccentricity out of range");
  }
  return e;
}

KeplerEphemeris make_kepler(const RawRecord& r, const std::string& path) {
  const Fields f(r, path);
  KeplerEphemeris e = kepler_common(r, path, f);
  e.iode = f.optional_integer(3, "IODE");
  e.toe_sow = f.required(11, "Toe");
  const double week = f.required(21, "week");
  e.health = f.optional_integer(24, "health");
  if (r.sat.system == System::Galileo) e.data_source = f.optional_integer(20, "data source");
  e.healthy = usable_signal_health(r.sat.system, e.health, e.data_source);
  e.tgd = f.optional(25);
  if (r.sat.system == System::Galileo || r.sat.system == System::BeiDou) e.tgd2 = f.optional(26);
  const double fit = f.optional(28);

  if (!(e.toe_sow >= 0.0 && e.toe_sow <= geo::kSecondsPerWeek)) {
    throw InputError(path, r.first_line + 3,
                     "record for " + r.sat.to_string() + ": Toe outside the week");
  }
  // Week numbering: GPS/QZSS/IRNSS/Galileo weeks in RINEX are continuous GPS weeks; BeiDou
  // uses BDT weeks. The toe is on the system's own clock.
  geo::GpsTime toe;
  const int w = f.integer(week, 21, "week");
  if (w < 0 || w > 9999) {  // continuous GPS/BDT weeks: 2,400-odd in 2026
    throw InputError(path, f.line_of(21),
                     "record for " + r.sat.to_string() + ": week " + std::to_string(w) +
                         " is out of range 0-9999");
  }
  if (r.sat.system == System::BeiDou) {
    toe = geo::GpsTime::from_week_seconds(w + geo::kBdtWeekOffset, e.toe_sow) - geo::kBdtMinusGpst;
  } else {
    toe = geo::GpsTime::from_week_seconds(w, e.toe_sow);
  }
  // Guard against a week field that belongs to the toc rather than the toe across a rollover.
  const double gap = toe - e.toc;
  if (gap > geo::kSecondsPerWeek / 2) toe = toe - geo::kSecondsPerWeek;
  if (gap < -geo::kSecondsPerWeek / 2) toe = toe + geo::kSecondsPerWeek;
  e.toe = toe;

  // Validity: half the curve-fit interval. GPS: fit in hours (0 = 4 h). QZSS: flag 0 = 2 h.
  // Galileo and BeiDou broadcast no fit interval: 4 h and 2 h, beyond their 10-min / 1-h
  // refresh, so a missed upload does not leave a gap.
  switch (r.sat.system) {
    case System::GPS:
      e.validity_s = 0.5 * 3600.0 * (fit > 0 ? fit : 4.0);
      break;
    case System::QZSS:
      e.validity_s = 0.5 * 3600.0 * (fit > 1.5 ? fit : (fit == 1 ? 4 : 2));
      break;
    case System::Galileo:
      e.validity_s = 4 * 3600.0;
      break;
    default:  // BeiDou, IRNSS
      e.validity_s = 2 * 3600.0;
      break;
  }
  return e;
}

// The civil messages in RINEX 4 (4.00-4.02 tables A8-A9 GPS CNAV/CNAV-2, A13-A14 QZSS, A17-A19
// BeiDou CNV1-3). Their first four orbit lines share the legacy positions, except that
// ADOT takes IODE's place (field 3); then IDOT and Delta n0 dot (19, 20). GPS and QZSS carry no
// toe: it equals toc (IS-GPS-200 30.3.3.1.1: one reference time per CEI data set), and field
// 11 holds t_op, the time of prediction. BeiDou keeps toe in field 11, with SatType (21) and
// t_op (22) after Delta n0 dot.
struct CnavLayout {
  bool beidou;
  int health;  // index of the health field
  int tgd;     // the group delay of the signal the message rides on
  int iode;    // -1: none
};
constexpr CnavLayout kGpsCnav{false, 24, 25, -1};
constexpr CnavLayout kBdsCnv1{true, 32, 29, 38};  // TGD_B1Cp; IODE on the ninth orbit line
constexpr CnavLayout kBdsCnv2{true, 32, 30, 38};  // TGD_B2ap
constexpr CnavLayout kBdsCnv3{true, 28, 30, -1};  // TGD_B2bI

// A B-CNAV record of a GEO satellite (SatType 1): canyon applies the BDS GEO rotation to D2
// records only, and BDS-3 GEOs broadcast B1I/B3I (D2) anyway, so such records are counted, not
// computed.
bool is_beidou_cnav_geo(const RawRecord& r) {
  const double sat_type = r.v[21];
  return sat_type == 1.0 || is_beidou_geo(r.sat);
}

KeplerEphemeris make_cnav(const RawRecord& r, const std::string& path, const CnavLayout& l) {
  const Fields f(r, path);
  KeplerEphemeris e = kepler_common(r, path, f);
  e.a_dot = f.required(3, "ADOT");
  e.delta_n_dot = f.required(20, "Delta n0 dot");
  // The civil health word is one flag per signal (GPS/QZSS: L1, L2, L5; B-CNAV: the
  // satellite): any flag set refuses the record, since canyon's profiles use L1 and L5.
  e.health = f.optional_integer(l.health, "health");
  e.healthy = e.health == 0;
  e.tgd = f.optional(l.tgd);
  if (l.iode >= 0) e.iode = f.optional_integer(l.iode, "IODE");
  // IS-GPS-200 Table 30-I: ADOT is 25 signed bits at 2^-21 m/s, so |ADOT| < 8 m/s (B-CNAV uses
  // the same field). A larger value is not a broadcast one.
  if (!(std::abs(e.a_dot) < 8.0)) {
    throw InputError(path, r.first_line + 1,
                     "record for " + r.sat.to_string() + ": ADOT " + std::to_string(e.a_dot) +
                         " m/s is outside the message's range (|ADOT| < 8 m/s)");
  }
  if (!l.beidou) {
    e.toe = e.toc;
    e.toe_sow = e.toc.seconds_of_week();
    // IS-GPS-200 / IS-GPS-705 section 30.3.3.1.1: a CNAV ephemeris fits a 3-hour interval.
    e.validity_s = 1.5 * 3600.0;
    return e;
  }
  e.toe_sow = f.required(11, "toe");
  if (!(e.toe_sow >= 0.0 && e.toe_sow <= geo::kSecondsPerWeek)) {
    throw InputError(path, f.line_of(11),
                     "record for " + r.sat.to_string() + ": toe outside the week");
  }
  // No week field: toe is the instant of that BDT second of week nearest to toc.
  const geo::GpsTime toc_bdt = e.toc + geo::kBdtMinusGpst;
  geo::GpsTime toe =
      geo::GpsTime::from_week_seconds(toc_bdt.week(), e.toe_sow) - geo::kBdtMinusGpst;
  const double gap = toe - e.toc;
  if (gap > geo::kSecondsPerWeek / 2) toe = toe - geo::kSecondsPerWeek;
  if (gap < -geo::kSecondsPerWeek / 2) toe = toe + geo::kSecondsPerWeek;
  e.toe = toe;
  e.validity_s = 2 * 3600.0;  // as the D1 records: B-CNAV refreshes hourly
  return e;
}

// GLONASS and SBAS records share one layout: X, dX, ddX, health / Y, dY, ddY, ... / Z, ...
// (km, km/s, km/s^2) on the three continuation lines.
struct StateVector {
  Eigen::Vector3d position, velocity, acceleration;
  int health;
};
StateVector state_vector(const Fields& f, bool velocity_required) {
  StateVector v;
  v.position = 1e3 * Eigen::Vector3d(f.required(3, "X"), f.required(7, "Y"), f.required(11, "Z"));
  v.velocity =
      velocity_required
          ? 1e3 * Eigen::Vector3d(f.required(4, "dX"), f.required(8, "dY"), f.required(12, "dZ"))
          : 1e3 * Eigen::Vector3d(f.optional(4), f.optional(8), f.optional(12));
  v.acceleration = 1e3 * Eigen::Vector3d(f.optional(5), f.optional(9), f.optional(13));
  v.health = f.optional_integer(6, "health");
  return v;
}

GlonassEphemeris make_glonass(const RawRecord& r, const std::string& path) {
  const Fields f(r, path);
  GlonassEphemeris e;
  e.sat = r.sat;
  e.line = r.first_line;
  e.tb = epoch_to_gpst(r, path);
  e.minus_tau_n = f.required(0, "-TauN");
  e.gamma_n = f.required(1, "GammaN");
  const StateVector v = state_vector(f, /*velocity_required=*/true);
  e.position = v.position;
  e.velocity = v.velocity;
  e.acceleration = v.acceleration;
  e.health = v.health;
  e.healthy = usable_signal_health(r.sat.system, e.health);
  e.frequency_number = f.optional_integer(10, "frequency number");
  const double radius = e.position.norm();
  if (!(radius > 2.0e7 && radius < 3.0e7)) {
    throw InputError(path, r.first_line + 1,
                     "record for " + r.sat.to_string() + ": position radius " +
                         std::to_string(radius / 1e3) + " km is not a GLONASS orbit");
  }
  return e;
}

SbasEphemeris make_sbas(const RawRecord& r, const std::string& path) {
  const Fields f(r, path);
  SbasEphemeris e;
  e.sat = r.sat;
  e.line = r.first_line;
  e.t0 = epoch_to_gpst(r, path);
  e.af0 = f.required(0, "aGf0");
  e.af1 = f.required(1, "aGf1");
  const StateVector v = state_vector(f, /*velocity_required=*/false);
  e.position = v.position;
  e.velocity = v.velocity;
  e.acceleration = v.acceleration;
  e.health = v.health;
  e.healthy = usable_signal_health(r.sat.system, e.health);
  return e;
}

// The ephemeris of a parsed record, by its system's layout.
Ephemeris make_record(const RawRecord& rec, const std::string& path) {
  switch (rec.sat.system) {
    case System::GLONASS:
      return make_glonass(rec, path);
    case System::SBAS:
      return make_sbas(rec, path);
    default:
      return make_kepler(rec, path);
  }
}

// RINEX 4 (4.00-4.02, section 5.4 and tables A5-A37): every record starts with a line
// "> TYP SVN MSG" ('>' in column 1, record type in 3-5: EPH, STO, EOP or ION; the satellite in
// 7-9; the message type in 11-14), and its data lines follow up to the next '>'. EPH records of
// the legacy messages keep the RINEX 3 layout (make_record); the civil ones have their own
// (make_cnav).
struct V4Message {
  System system;
  const char* message;
  int lines;  // data lines including the epoch line
};
constexpr V4Message kV4Used[] = {
    {System::GPS, "LNAV", 8},     {System::QZSS, "LNAV", 8},    {System::Galileo, "INAV", 8},
    {System::Galileo, "FNAV", 8}, {System::BeiDou, "D1", 8},    {System::BeiDou, "D2", 8},
    {System::IRNSS, "LNAV", 8},   {System::GLONASS, "FDMA", 5}, {System::SBAS, "SBAS", 4},
};
// The civil messages canyon computes (make_cnav), and their line counts.
struct V4CivilMessage {
  System system;
  const char* message;
  int lines;
  const CnavLayout* layout;
};
constexpr V4CivilMessage kV4Civil[] = {
    {System::GPS, "CNAV", 9, &kGpsCnav},     {System::GPS, "CNV2", 10, &kGpsCnav},
    {System::QZSS, "CNAV", 9, &kGpsCnav},    {System::QZSS, "CNV2", 10, &kGpsCnav},
    {System::BeiDou, "CNV1", 10, &kBdsCnv1}, {System::BeiDou, "CNV2", 10, &kBdsCnv2},
    {System::BeiDou, "CNV3", 9, &kBdsCnv3},
};
// Read as records and counted, not computed: NavIC's L1 SPS message (its layout is new in 4.02
// and canyon has no fixture for it; every NavIC satellite still broadcasts LNAV).
constexpr std::pair<System, const char*> kV4Counted[] = {
    {System::IRNSS, "L1NV"},
};

bool v4_record_start(const std::string& line) {
  return !line.empty() && line[0] == '>';
}

RinexNavFile read_rinex4_nav(LineReader& in, const Header& h, RinexNavFile out) {
  const std::string& path = out.path;
  std::string line;
  bool have = in.next(line);
  while (have) {
    if (is_blank(line)) {
      have = in.next(line);
      continue;
    }
    if (!v4_record_start(line))
      in.fail("expected a record line '> EPH|STO|EOP|ION <satellite> <message>', found '" +
              std::string(trim(column(line, 0, 20))) + "'");
    const int start_line = static_cast<int>(in.line_number());
    const std::string type(trim(column(line, 2, 3)));
    const std::string sv(trim(column(line, 6, 3)));
    const std::string message(trim(column(line, 10, 4)));
    // The record's data lines, up to the next record or the end of the file.
    std::vector<std::string> body;
    while ((have = in.next(line)) && !v4_record_start(line)) {
      if (is_blank(line)) continue;
      // Only a record's first data line starts in column 1; a later one that does is a record
      // whose '>' line is missing.
      if (!body.empty() && !is_blank(column(line, 0, 4)))
        in.fail("a record begins here without its '> EPH|STO|EOP|ION' line");
      body.push_back(line);
    }
    if (type == "STO" || type == "EOP" || type == "ION") {
      if (body.empty())
        throw InputError(path, start_line, "> " + type + " record without data lines");
      ++out.skipped[type + " " + message];
      continue;
    }
    if (type != "EPH")
      throw InputError(path, start_line,
                       "unknown record type '" + type + "' (EPH, STO, EOP or ION)");
    const auto sys = sv.empty() ? std::nullopt : system_from_letter(sv[0]);
    if (!sys) throw InputError(path, start_line, "bad satellite '" + sv + "' in '> EPH'");
    if (h.system != 'M' && sv[0] != h.system)
      throw InputError(path, start_line,
                       "record for system '" + std::string(1, sv[0]) + "' in a '" +
                           std::string(1, h.system) + "'-only file");
    const V4Message* used = nullptr;
    for (const V4Message& m : kV4Used)
      if (m.system == *sys && message == m.message) used = &m;
    const V4CivilMessage* civil = nullptr;
    for (const V4CivilMessage& m : kV4Civil)
      if (m.system == *sys && message == m.message) civil = &m;
    if (!used && !civil) {
      bool counted = false;
      for (const auto& [system, name] : kV4Counted) counted |= system == *sys && message == name;
      if (!counted)
        throw InputError(
            path, start_line,
            "unknown navigation message '" + message + "' for " + sv + " (RINEX 4.02 table 5)");
      if (body.empty())
        throw InputError(path, start_line, "> EPH " + sv + " " + message + " without data lines");
      ++out.skipped["EPH " + std::string(1, sv[0]) + " " + message];
      continue;
    }
    const int lines = used ? used->lines : civil->lines;
    if (static_cast<int>(body.size()) != lines)
      throw InputError(path, start_line,
                       "> EPH " + sv + " " + message + " record has " +
                           std::to_string(body.size()) + " data lines, " + message + " has " +
                           std::to_string(lines));
    // The data lines are a RINEX 3 record: parse them as such, with their own line numbers.
    RawRecord rec;
    const LineAt at(in, start_line + 1);
    if (!parse_epoch_line(at, body[0], h, rec))
      throw InputError(path, start_line + 1, "blank epoch line");
    rec.first_line = start_line + 1;
    if (rec.sat.to_string() != sv)
      throw InputError(path, start_line + 1,
                       "epoch line is for " + rec.sat.to_string() + ", the record line for " + sv);
    for (int k = 1; k < lines; ++k) {
      const LineAt cont(in, start_line + 1 + k);
      if (!is_blank(column(body[static_cast<std::size_t>(k)], 0, 4)))
        throw InputError(path, start_line + 1 + k,
                         "record for " + sv + ": continuation line does not start with 4 blanks");
      read_fields(cont, body[static_cast<std::size_t>(k)], 4, 4, rec.v.data() + 3 + 4 * (k - 1));
    }
    const std::string kind = "EPH " + std::string(1, sv[0]) + " " + message;
    if (used) {
      out.records.push_back(make_record(rec, path));
    } else if (civil->layout->beidou && is_beidou_cnav_geo(rec)) {
      ++out.skipped[kind + " GEO"];
      continue;
    } else {
      out.records.push_back(make_cnav(rec, path, *civil->layout));
    }
    ++out.used[kind];
  }
  if (out.records.empty())
    throw InputError(path, in.line_number(), "no navigation records after the header");
  return out;
}

}  // namespace

RinexNavFile read_rinex_nav(const std::string& path) {
  LineReader in(path);
  const Header h = read_header(in);
  RinexNavFile out;
  out.path = path;
  out.version = h.version;
  out.system = h.system;
  out.leap_seconds = h.leap_seconds;
  out.gps_klobuchar = h.gps_klobuchar;
  if (h.version >= 4.0) return read_rinex4_nav(in, h, std::move(out));

  const std::size_t continuation_indent = h.version < 3.0 ? 3 : 4;
  std::string line;
  while (in.next(line)) {
    RawRecord rec;
    if (!parse_epoch_line(in, line, h, rec)) continue;
    const int n_lines = lines_per_record(rec.sat.system, h.version);
    for (int k = 1; k < n_lines; ++k) {
      if (!in.next(line)) {
        throw InputError(path, in.line_number(),
                         "truncated record for " + rec.sat.to_string() + " starting at line " +
                             std::to_string(rec.first_line) + ": expected " +
                             std::to_string(n_lines) + " lines, file ends after " +
                             std::to_string(k));
      }
      if (!is_blank(column(line, 0, continuation_indent))) {
        in.fail("record for " + rec.sat.to_string() + " starting at line " +
                std::to_string(rec.first_line) + " has only " + std::to_string(k) + " of " +
                std::to_string(n_lines) + " lines (a new record or garbage begins here)");
      }
      read_fields(in, line, continuation_indent, 4, rec.v.data() + 3 + 4 * (k - 1));
    }
    out.records.push_back(make_record(rec, path));
  }
  if (out.records.empty()) {
    throw InputError(path, in.line_number(), "no navigation records after the header");
  }
  return out;
}

}  // namespace canyon::gnss
