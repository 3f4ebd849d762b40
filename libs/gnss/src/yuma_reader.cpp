// YUMA almanac: blocks of "Label: value" lines, one block per satellite, each introduced by a
// "******** Week N almanac for PRN-XX ********" line.
#include <array>
#include <cmath>
#include <optional>
#include <string>

#include "canyon/core/error.hpp"
#include "canyon/core/line_reader.hpp"
#include "canyon/core/numbers.hpp"
#include "canyon/gnss/almanac.hpp"

namespace canyon::gnss {
namespace {

enum Field {
  kId,
  kHealth,
  kEcc,
  kToa,
  kInc,
  kRate,
  kSqrtA,
  kRaan,
  kPerigee,
  kMeanAnom,
  kAf0,
  kAf1,
  kWeek,
  kFieldCount
};

struct Label {
  const char* prefix;
  Field field;
};
constexpr std::array<Label, kFieldCount> kLabels{{
    {"ID", kId},
    {"Health", kHealth},
    {"Eccentricity", kEcc},
    {"Time of Applicability", kToa},
    {"Orbital Inclination", kInc},
    {"Rate of Right Ascen", kRate},
    {"SQRT(A)", kSqrtA},
    {"Right Ascen at Week", kRaan},
    {"Argument of Perigee", kPerigee},
    {"Mean Anom", kMeanAnom},
    {"Af0", kAf0},
    {"Af1", kAf1},
    {"week", kWeek},
}};

struct Block {
  std::array<std::optional<double>, kFieldCount> values;
  long first_line = 0;
};

void finish(const Block& b, const std::string& path, geo::GpsTime reference,
            std::vector<Almanac>& out) {
  for (const auto& label : kLabels) {
    if (!b.values[label.field]) {
      throw InputError(path, b.first_line,
                       std::string("YUMA almanac block has no '") + label.prefix + "' field");
    }
  }
  Almanac a;
  const double id = *b.values[kId];
  if (id < 1 || id > 32 || id != std::floor(id)) {
    throw InputError(path, b.first_line, "YUMA almanac: PRN out of range 1-32");
  }
  a.sat = SatelliteId{System::GPS, static_cast<int>(id)};
  const auto health = to_int(*b.values[kHealth]), week10 = to_int(*b.values[kWeek]);
  if (!health || !week10 || *week10 < 0) {
    throw InputError(path, b.first_line, "YUMA almanac: health or week out of range");
  }
  a.health = *health;
  a.e = *b.values[kEcc];
  a.toa_sow = *b.values[kToa];
  a.i0 = *b.values[kInc];
  a.omega_dot = *b.values[kRate];
  a.sqrt_a = *b.values[kSqrtA];
  a.omega0 = *b.values[kRaan];
  a.omega = *b.values[kPerigee];
  a.m0 = *b.values[kMeanAnom];
  a.af0 = *b.values[kAf0];
  a.af1 = *b.values[kAf1];
  a.week10 = *week10;
  a.week = resolve_week10(a.week10 % 1024, reference);
  a.line = static_cast<int>(b.first_line);
  if (!(a.sqrt_a > 4000 && a.sqrt_a < 6000) || !(a.e >= 0 && a.e < 0.1) ||
      !(a.toa_sow >= 0 && a.toa_sow < geo::kSecondsPerWeek)) {
    throw InputError(path, b.first_line,
                     "YUMA almanac for " + a.sat.to_string() +
                         ": sqrt(A), eccentricity or toa is not a GPS orbit");
  }
  out.push_back(a);
}

}  // namespace

std::vector<Almanac> read_yuma(const std::string& path, geo::GpsTime reference) {
  LineReader in(path);
  std::vector<Almanac> out;
  std::optional<Block> block;
  std::string line;
  while (in.next(line)) {
    const std::string_view text = trim(line);
    if (text.empty()) continue;
    if (text.starts_with("***")) {
      if (block) finish(*block, path, reference, out);
      block = Block{};
      block->first_line = in.line_number();
      continue;
    }
    const auto colon = text.find(':');
    if (colon == std::string_view::npos) in.fail("expected 'Label: value' in a YUMA almanac");
    if (!block) in.fail("YUMA field before the first '******** Week ... ********' line");
    const std::string_view label = trim(text.substr(0, colon));
    const std::string_view value = trim(text.substr(colon + 1));
    bool known = false;
    for (const auto& l : kLabels) {
      if (label.starts_with(l.prefix)) {
        const auto v = parse_double(value);
        if (!v)
          in.fail("value of '" + std::string(label) + "' is not a number: '" + std::string(value) +
                  "'");
        if (block->values[l.field]) in.fail("duplicate '" + std::string(label) + "' field");
        block->values[l.field] = *v;
        known = true;
        break;
      }
    }
    if (!known) in.fail("unknown YUMA field '" + std::string(label) + "'");
  }
  if (block) finish(*block, path, reference, out);
  if (out.empty()) throw InputError(path, in.line_number(), "no almanac blocks in a YUMA file");
  return out;
}

}  // namespace canyon::gnss
