#include "obs_validation_reader.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>

#include "canyon/core/csv.hpp"
#include "canyon/core/error.hpp"
#include "canyon/core/numbers.hpp"
#include "canyon/geo/time.hpp"
#include "json_document.hpp"

namespace canyon::validate {
namespace {

using Json = nlohmann::ordered_json;

const Json& member(const Json& j, const char* key) {
  static const Json kNull;
  return j.is_object() && j.contains(key) ? j[key] : kNull;
}

// Header column positions of a CSV, checked for the names the section needs.
std::vector<std::size_t> columns_of(const csv::Record& header, const std::string& path,
                                    const std::vector<std::string>& names) {
  std::vector<std::size_t> at;
  for (const auto& name : names) {
    const auto it = std::find(header.fields.begin(), header.fields.end(), name);
    if (it == header.fields.end())
      throw InputError(path, 1, "no '" + name + "' column (write it with canyon validate --obs)");
    at.push_back(static_cast<std::size_t>(it - header.fields.begin()));
  }
  return at;
}

// Reads a CSV row by row; `row` gets a field accessor and the record.
template <class RowFn>
void read_csv(const std::string& path, const std::vector<std::string>& names, RowFn row) {
  csv::Reader reader(path);
  csv::Record header, rec;
  if (!reader.next(header)) throw InputError(path, 1, "empty file");
  const auto at = columns_of(header, path, names);
  while (reader.next(rec)) {
    if (rec.fields.size() != header.fields.size())
      throw InputError(path, rec.line,
                       std::to_string(rec.fields.size()) + " fields, the header has " +
                           std::to_string(header.fields.size()));
    const auto text = [&](std::size_t k) -> const std::string& { return rec.fields[at[k]]; };
    const auto number = [&](std::size_t k) {
      const std::string& t = text(k);
      if (t.empty()) return static_cast<double>(NAN);
      const auto d = parse_double(t);
      if (!d) throw InputError(path, rec.line, names[k] + ": not a number: '" + t + "'");
      return *d;
    };
    const auto time = [&](std::size_t k) {
      try {
        return geo::parse_iso8601(text(k));
      } catch (const std::invalid_argument& e) {
        throw InputError(path, rec.line, names[k] + ": " + e.what());
      }
    };
    row(text, number, time);
  }
}

}  // namespace

bool is_obs_validation_dir(const std::string& dir) {
  std::ifstream in(dir + "/summary.json");
  if (!in) return false;
  try {
    const Json j = planner::parse_json_bounded<Json>(in, dir + "/summary.json");
    return j.is_object() && j.contains("observations") && j["observations"].is_object();
  } catch (const InputError&) {
    return false;  // read_validation() says what is wrong with it
  }
}

ObsValidationSection read_obs_validation(const std::string& dir) {
  ObsValidationSection v;
  v.dir = dir;
  const std::string summary_path = dir + "/summary.json";
  std::ifstream in(summary_path);
  if (!in) throw InputError(summary_path, 0, "cannot open (write it with canyon validate --obs)");
  v.summary = planner::parse_json_bounded<Json>(in, summary_path);
  if (!v.summary.is_object() || !v.summary.contains("satellites"))
    throw InputError(summary_path, 0,
                     "no \"satellites\" object: not a canyon validate --obs summary");
  const Json& settings = member(member(v.summary, "receiver"), "settings");
  if (settings.is_object() && settings.contains("mask_deg")) {
    const Json& m = settings["mask_deg"];
    if (m.is_number()) v.mask_deg = m.get<double>();
    if (m.is_string()) v.mask_deg = parse_double(m.get<std::string>()).value_or(0.0);
  }

  std::optional<geo::GpsTime> t0;
  const auto seconds = [&](geo::GpsTime t) {
    if (!t0) t0 = t;
    return t - *t0;
  };
  read_csv(dir + "/satellites.csv",
           {"time_gpst", "sat", "signal", "az_deg", "el_deg", "pred_class", "pred_error_m",
            "pred_cn0_dbhz", "tracked", "cn0_dbhz", "residual_m"},
           [&](auto text, auto number, auto time) {
             ObsSatelliteRow r;
             if (!t0) v.first_epoch = text(0);
             r.t_s = seconds(time(0));
             r.sat = text(1);
             r.signal = text(2);
             r.az_deg = number(3);
             r.el_deg = number(4);
             r.cls = text(5);
             r.pred_error_m = number(6);
             r.pred_cn0_dbhz = number(7);
             r.tracked = text(8) == "1";
             r.cn0_dbhz = number(9);
             r.residual_m = number(10);
             v.satellites.push_back(std::move(r));
           });
  // The integrity columns exist since issue 40 (empty without --error-model).
  const std::string epochs_path = dir + "/epochs.csv";
  std::vector<std::string> names = {"time_gpst", "meas_h_error_m", "meas_v_error_m",
                                    "pred_h_error_m", "pred_v_error_m"};
  {
    csv::Reader head(epochs_path);
    csv::Record h;
    if (head.next(h) && std::find(h.fields.begin(), h.fields.end(), "hpl_m") != h.fields.end())
      names.insert(names.end(), {"int_h_error_m", "hpl_m"});
  }
  read_csv(epochs_path, names, [&](auto, auto number, auto time) {
    ObsEpochRow e;
    e.t_s = seconds(time(0));
    e.meas_h_m = number(1);
    e.meas_v_m = number(2);
    e.pred_h_m = number(3);
    e.pred_v_m = number(4);
    if (names.size() > 5) e.int_h_m = number(5), e.hpl_m = number(6);
    v.epochs.push_back(e);
  });
  return v;
}

}  // namespace canyon::validate
