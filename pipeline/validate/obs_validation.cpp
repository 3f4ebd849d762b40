#include "obs_validation.hpp"

#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

#include "canyon/core/csv.hpp"
#include "canyon/core/error.hpp"
#include "canyon/core/numbers.hpp"
#include "canyon/core/percentile.hpp"
#include "canyon/geo/geoid.hpp"
#include "canyon/geo/local_frame.hpp"
#include "canyon/gnss/rinex_obs.hpp"
#include "canyon/receiver/position_fix.hpp"
#include "canyon/store/durable_file.hpp"
#include "obs_integrity.hpp"
#include "obs_summary.hpp"
#include "summary_json.hpp"
#include "truth_track.hpp"

namespace canyon::validate {
namespace {

using Json = nlohmann::ordered_json;
namespace fs = std::filesystem;

// The measured fix: canyon's least-squares fix from the recorded pseudoranges, with the
// profile's mask (the residuals are above it), systems, tracking threshold and weights.
receiver::Fix measured_fix(const EpochResiduals& r, const geo::Ecef& truth,
                           const receiver::ReceiverModel& model,
                           const receiver::ReceiverSettings& s) {
  std::vector<receiver::FixMeasurement> m;
  std::map<char, int> system_index;
  for (const SignalResidual& x : r.signals) {
    if (!std::isfinite(x.corrected_m)) continue;
    if (std::isfinite(x.cn0_dbhz) && !model.usable(x.cn0_dbhz)) continue;
    const double el = x.el_deg * geo::kDegToRad;
    double w = 1;
    if (s.cn0_weights && std::isfinite(x.cn0_dbhz))
      w = 1.0 / model.pseudorange_variance_m2(x.signal, x.cn0_dbhz, el);
    else if (s.elevation_weights)
      w = std::sin(el) * std::sin(el);
    const char letter = static_cast<char>(x.sat.system);
    const int idx =
        system_index.emplace(letter, static_cast<int>(system_index.size())).first->second;
    m.push_back({x.satellite, idx, x.corrected_m, w});
  }
  receiver::FixOptions o;
  o.clock = receiver::ClockMode::Estimated;
  receiver::Fix fix = receiver::solve_fix(truth, m, o);
  if (fix.ok && s.max_pdop > 0 && fix.pdop > s.max_pdop) {
    fix.ok = false;
    fix.reason = "PDOP above the mask";
  }
  return fix;
}

// The integrity figures of a run (--error-model): per epoch with a fix, its measured error
// against its HPL.
struct IntegrityTally {
  long epochs = 0, no_fix = 0, unavailable = 0, misleading = 0, hazardous = 0, within_al = 0;
  std::vector<double> hpl, error;
};

// What a run counts beside its rows, for summary.json.
struct Tally {
  std::map<std::string, long> no_orbit;  // satellite -> epochs observed without an orbit
  long observed_unpredicted = 0, inside_building = 0, no_clock_rows = 0;
  std::map<std::string, long> iono_sources;
  std::map<std::string, long> codes;  // "E C1C" -> tracked rows whose pseudorange has that code
  IntegrityTally integrity;
};

// summary.json's "integrity": the budget, the misleading-information counts (error above the
// HPL; hazardous: while the HPL is within the alert limit), availability and the HPL against
// the error it bounds.
Json integrity_json(const ObsValidationOptions& o, const IntegrityTally& t) {
  const double hpl_median = t.hpl.empty() ? NAN : percentile(t.hpl, 0.5);
  const double err_p95 = t.error.empty() ? NAN : percentile(t.error, 0.95);
  return {
      {"error_model", o.error_model_path},
      {"budget",
       {{"p_hmi", o.budget.p_hmi},
        {"p_fa", o.budget.p_fa},
        {"p_sat", o.budget.p_sat},
        {"p_const", o.budget.p_const}}},
      {"alert_limit_m", o.alert_limit_m},
      {"epochs", t.epochs},
      {"epochs_without_fix", t.no_fix},
      {"epochs_unavailable", t.unavailable},
      {"misleading_epochs", t.misleading},
      {"hazardous_misleading_epochs", t.hazardous},
      {"availability",
       t.epochs ? Json(static_cast<double>(t.within_al) / static_cast<double>(t.epochs)) : Json()},
      {"hpl_median_m", finite_or_null(hpl_median)},
      {"error_p95_m", finite_or_null(err_p95)},
      {"hpl_median_over_error_p95", finite_or_null(hpl_median / err_p95)}};
}

std::unique_ptr<TruthTrack> read_truth(const ObsValidationOptions& o, geo::GpsTime start) {
  if (!o.truth_csv.empty())
    return std::make_unique<TruthTrack>(TruthTrack::read(o.truth_csv, start));
  if (o.at) return std::make_unique<TruthTrack>(TruthTrack::fixed(*o.at));
  throw InputError(o.obs, 0, "no truth: give --truth CSV or --at LAT,LON,H");
}

// One predicted satellite of an epoch against what was measured of it (m: nothing when it was
// not observed).
SatelliteRow satellite_row(const probe::ProbeSatellite& s, char system, const SignalResidual* m,
                           geo::GpsTime t) {
  SatelliteRow row;
  row.time_s = t.seconds();
  row.system = system;
  row.cls = s.cls;
  // The model tracks a path over the roof edges (receiver.diffraction) for a blocked ray, or
  // for an NLOS ray when it is stronger than the reflection: such a row is `diffracted`.
  // A blocked signal has a modelled path only then.
  row.diffracted =
      (s.cls == raytrace::SignalClass::BLOCKED || s.cls == raytrace::SignalClass::NLOS) &&
      std::isfinite(s.outcome.diffraction_loss_db);
  const bool modelled = predicted_class(row) != PredictedClass::BLOCKED;
  row.pred_tracked = s.outcome.tracked;
  row.pred_extra_path_m = s.cls == raytrace::SignalClass::LOS ? 0.0
                          : row.diffracted && s.diffraction   ? s.diffraction->excess_m
                          : s.reflection                      ? s.reflection->extra_path_m
                                                              : NAN;
  row.pred_error_m = modelled ? s.outcome.error_m : NAN;
  row.pred_cn0_dbhz = modelled && s.outcome.cn0_dbhz > 0 ? s.outcome.cn0_dbhz : NAN;
  row.tracked = m && m->tracked;
  row.cn0_dbhz = m ? m->cn0_dbhz : NAN;
  row.residual_m = m ? m->residual_m : NAN;
  return row;
}

std::string satellite_csv_line(const std::string& time_text, const probe::ProbeSatellite& s,
                               const SatelliteRow& row, const SignalResidual* m) {
  return csv::join({time_text, s.sat, receiver::to_string(m ? m->signal : s.outcome.signal),
                    csv::number(s.az_deg, 2), csv::number(s.el_deg, 2),
                    class_name(predicted_class(row)), csv::number(row.pred_extra_path_m, 3),
                    csv::number(row.pred_error_m, 3), csv::number(row.pred_cn0_dbhz, 1),
                    row.tracked ? "1" : "0", csv::number(row.cn0_dbhz, 1),
                    csv::number(row.residual_m, 3), m ? m->code : "",
                    m && m->tracked ? to_string(m->iono) : "", row.pred_tracked ? "1" : "0"}) +
         '\n';
}

// The epoch's measured fix and the prediction's, as one epochs.csv row.
EpochRow epoch_row(const EpochResiduals& res, const probe::ProbeResult& p, const geo::Ecef& truth,
                   const probe::ProbeWorld& world, const receiver::ReceiverSettings& rs,
                   geo::GpsTime t) {
  const receiver::Fix fix = measured_fix(res, truth, *world.receiver, rs);
  EpochRow er;
  er.time_s = t.seconds();
  if (fix.ok) {
    er.meas_h_m = std::hypot(fix.error_enu.x(), fix.error_enu.y());
    er.meas_v_m = fix.error_enu.z();
  }
  if (p.prediction.fix) {
    er.pred_h_m = p.prediction.fix_error_h_m;
    er.pred_v_m = p.prediction.error_enu.z();
  }
  return er;
}

// summary.json: the inputs and what was counted, then the comparison (obs_summary).
Json summary_json(const ObsValidationOptions& o, const gnss::RinexObsReader& reader,
                  const ObsValidationOutcome& out, const Tally& tally, long truth_rows,
                  const std::vector<SatelliteRow>& rows, const std::vector<EpochRow>& epochs) {
  const gnss::ObsHeader& header = reader.header();
  Json settings = Json::object();
  for (const auto& field : receiver::receiver_fields())
    settings[field.key] = field.value_text(o.probe.receiver);
  Json skipped = Json::object();
  for (const auto& [sat, n] : tally.no_orbit) skipped[sat] = n;
  Json summary = {
      {"observations",
       {{"file", o.obs},
        {"rinex_version", header.version},
        {"receiver", header.receiver_type},
        {"epochs_read", out.epochs_read},
        {"epochs_used", out.epochs_used},
        {"epochs_outside_window", out.epochs_outside_window},
        {"epochs_without_truth", out.epochs_no_truth},
        {"epochs_inside_a_building", tally.inside_building},
        {"event_records", reader.counts().event_records},
        {"cycle_slip_records", reader.counts().cycle_slip_records},
        {"satellite_epochs_without_orbit", out.no_orbit},
        {"without_orbit_by_satellite", skipped},
        {"tracked_above_mask_not_predicted", tally.observed_unpredicted},
        {"tracked_rows_without_clock", tally.no_clock_rows}}},
      {"truth",
       {{"source", o.truth_csv.empty() ? "--at" : o.truth_csv},
        {"vertical",
         o.truth_vertical == TruthVertical::Ellipsoidal ? "ellipsoidal" : "orthometric"},
        {"rows", truth_rows}}},
      {"inputs",
       {{"buildings", o.probe.buildings},
        {"terrain", o.probe.load.terrain.dem},
        {"ground_m", o.probe.load.terrain.ground_m ? Json(*o.probe.load.terrain.ground_m) : Json()},
        {"navigation", o.probe.navigation},
        {"engine", o.probe.reference_engine ? "reference" : "fast"}}},
      {"residual_chain",
       {{"ionosphere", to_string(o.residuals.iono)},
        {"tracked_rows_by_iono_source", tally.iono_sources},
        {"tracked_rows_by_code", tally.codes},
        {"troposphere", "Saastamoinen, standard atmosphere, DO-229 mapping"},
        {"receiver_clock",
         "per system and epoch: median of the corrected pseudoranges above "
         "the mask (no 3D-model input)"},
        {"min_clock_signals", o.residuals.min_clock_signals}}},
      {"receiver", {{"profile", o.receiver_profile}, {"settings", settings}}}};
  if (o.error_model) summary["integrity"] = integrity_json(o, tally.integrity);
  const Json comparison = obs_summary(rows, epochs, o.window_s);
  for (auto it = comparison.begin(); it != comparison.end(); ++it) summary[it.key()] = *it;
  return summary;
}

// The epoch's predicted satellites against what was measured: one satellites.csv line and row
// each, their classes for the integrity fix, and the counts.
void compare_satellites(const probe::ProbeResult& p, const EpochResiduals& res,
                        const receiver::ReceiverSettings& rs, geo::GpsTime t,
                        const std::string& time_text, std::ostream& sat_file,
                        std::vector<SatelliteRow>& rows,
                        std::map<std::string, PredictedSignal>& predicted, Tally& tally,
                        int& n_tracked, int& n_path) {
  std::map<std::string, const SignalResidual*> measured;
  for (const auto& r : res.signals) measured[r.sat.to_string()] = &r;
  for (const auto& s : p.satellites) {
    const auto sid = gnss::SatelliteId::parse(s.sat);
    if (!sid || s.el_deg < rs.mask_deg || sid->system == gnss::System::SBAS ||
        !rs.uses_satellite(static_cast<char>(sid->system), sid->prn))
      continue;
    // Taken out of `measured`: what is left there was observed but not predicted.
    const auto node = measured.extract(s.sat);
    const SignalResidual* m = node ? node.mapped() : nullptr;
    const SatelliteRow row = satellite_row(s, static_cast<char>(sid->system), m, t);
    if (const auto c = parse_choice(receiver::kErrorClasses, class_name(predicted_class(row))))
      predicted[s.sat] = {*c, row.pred_cn0_dbhz};
    if (row.tracked && !std::isfinite(row.residual_m)) ++tally.no_clock_rows;
    if (row.tracked) {
      ++tally.iono_sources[to_string(m->iono)];
      ++tally.codes[std::string(1, static_cast<char>(sid->system)) + " " + m->code];
    }
    n_tracked += row.tracked;
    n_path += predicted_class(row) != PredictedClass::BLOCKED;
    sat_file << satellite_csv_line(time_text, s, row, m);
    rows.push_back(row);
  }
  for (const auto& [sat, r] : measured) tally.observed_unpredicted += r->tracked;
}

// An epoch's integrity into the tally and its epochs.csv columns (empty where none).
void count_integrity(const EpochIntegrity& in, double alert_limit_m, IntegrityTally& t,
                     std::string& int_error, std::string& hpl, std::string& hpl_ff) {
  if (!in.fix) {
    ++t.no_fix;
    return;
  }
  int_error = csv::number(in.h_error_m, 3);
  if (!in.pl.available) {
    ++t.unavailable;
    return;
  }
  ++t.epochs;
  hpl = csv::number(in.pl.hpl_m, 3);
  hpl_ff = csv::number(in.pl.hpl_ff_m, 3);
  t.hpl.push_back(in.pl.hpl_m);
  t.error.push_back(in.h_error_m);
  const bool within = in.pl.hpl_m <= alert_limit_m;
  t.within_al += within;
  t.misleading += in.h_error_m > in.pl.hpl_m;
  t.hazardous += in.h_error_m > in.pl.hpl_m && within;
}

// The measured C/N0 of a code that names one component (E1-C: RINEX 1C) holds that
// component's power; a link budget counting another part reads it offset by the ICD's share
// (3 dB for E1). Said once per system and code, with the setting that matches.
void warn_cn0_component(const Tally& tally, const receiver::ReceiverSettings& rs,
                        Reporter& reporter) {
  if (rs.cn0_model != receiver::Cn0Source::LinkBudget) return;
  const bool pilot = rs.cn0_component == receiver::Cn0Component::Pilot;
  for (const auto& [key, n] : tally.codes) {
    const auto system = static_cast<gnss::System>(key[0]);
    const std::string code = key.substr(2);
    const CodeComponent c = code_component(system, code);
    if (c == CodeComponent::Single || c == CodeComponent::Data) continue;
    if ((c == CodeComponent::Pilot) == pilot) continue;
    reporter.warn(std::to_string(n) + " tracked " + key.substr(0, 1) + " signals are recorded as " +
                  code + " (" + to_string(c) + ") but the receiver's link budget counts the " +
                  (pilot ? "pilot alone" : "data and pilot power") + " (cn0_component = \"" +
                  (pilot ? "pilot" : "total") +
                  "\"): their predicted C/N0 is offset by the pilot's share; --cn0-component " +
                  (pilot ? "total" : "pilot") + " matches the recording");
  }
}

}  // namespace

ObsValidationOutcome run_obs_validation(const ObsValidationOptions& o, Reporter& reporter) {
  ObsValidationOutcome out;
  gnss::RinexObsReader reader(o.obs);
  const gnss::ObsHeader& header = reader.header();
  const geo::GpsTime start = header.first_obs.value_or(o.from.value_or(geo::GpsTime()));
  const std::unique_ptr<TruthTrack> truth = read_truth(o, start);
  std::optional<geo::Geoid> geoid;
  if (o.truth_vertical == TruthVertical::Orthometric) geoid.emplace(o.probe.load.terrain.geoid);
  const auto ellipsoidal = [&](geo::Geodetic g) {
    if (geoid) g.height_m += geoid->undulation(g.lon_deg(), g.lat_deg());
    return g;
  };

  reporter.info("loading buildings and navigation");
  probe::ProbeRequest q = o.probe;
  q.time = start;
  q.agl = false;
  const probe::ProbeWorld world = probe::load_probe_world(q);
  const receiver::ReceiverSettings& rs = o.probe.receiver;

  fs::create_directories(o.out);
  store::DurableStream sat_file(o.out + "/satellites.csv"), epoch_file(o.out + "/epochs.csv");
  sat_file.stream()
      << "time_gpst,sat,signal,az_deg,el_deg,pred_class,pred_extra_path_m,"
         "pred_error_m,pred_cn0_dbhz,tracked,cn0_dbhz,residual_m,code,iono,pred_tracked\n";
  epoch_file.stream() << "time_gpst,lat,lon,height_m,n_tracked,n_pred_path,meas_h_error_m,"
                         "meas_v_error_m,pred_h_error_m,pred_v_error_m,int_h_error_m,hpl_m,"
                         "hpl_ff_m\n";
  std::vector<SatelliteRow> rows;
  std::vector<EpochRow> epochs;
  Tally tally;
  std::optional<probe::ProbeSite> site;
  std::optional<geo::GpsTime> last_used;
  gnss::ObsEpoch e;
  // The progress total: the header's first and last epochs over its INTERVAL, or (INTERVAL is
  // optional; the shared TST recording has none) over the spacing of the first two epochs;
  // rounded, as time tags carry the receiver's fractions of a second. 0 until known.
  const auto epochs_over = [&](double interval_s) -> long {
    if (!header.first_obs || !header.last_obs || !(interval_s > 0)) return 0;
    return std::lround((*header.last_obs - *header.first_obs) / interval_s) + 1;
  };
  long expected = epochs_over(header.interval_s);
  geo::GpsTime first_epoch;
  while (reader.next(e)) {
    ++out.epochs_read;
    if (out.epochs_read == 1) first_epoch = e.time;
    if (expected == 0 && out.epochs_read == 2) expected = epochs_over(e.time - first_epoch);
    if ((o.from && e.time < *o.from) || (o.to && e.time > *o.to)) {
      ++out.epochs_outside_window;
      continue;
    }
    if (o.step_s > 0 && last_used && e.time - *last_used < o.step_s - 1e-3) continue;
    const auto position = truth->at(e.time, o.max_truth_gap_s);
    if (!position) {
      ++out.epochs_no_truth;
      continue;
    }
    const geo::Geodetic g = ellipsoidal(*position);
    const geo::Ecef truth_ecef = geo::to_ecef(g);
    q.at = g;
    if (!site || !truth->is_static()) {
      site.reset();
      try {
        site.emplace(probe::prepare_site(world, q));
      } catch (const probe::InsideBuilding& ex) {
        if (truth->is_static())
          throw InputError(o.obs, 0, std::string("the antenna position (--at) is ") + ex.what());
        ++tally.inside_building;
        continue;
      }
    }
    last_used = e.time;
    ++out.epochs_used;
    const EpochResiduals res = epoch_residuals(e, header, truth_ecef, world.nav, rs, o.residuals);
    for (const auto& s : res.no_orbit) ++tally.no_orbit[s.to_string()];
    out.no_orbit += static_cast<long>(res.no_orbit.size());
    const probe::ProbeResult p = probe::probe_epoch(world, *site, q, e.time);
    const std::string time_text = geo::format_iso8601(e.time, geo::TimeScale::GPST);
    std::map<std::string, PredictedSignal> predicted;  // for the integrity fix's bins
    int n_tracked = 0, n_path = 0;
    compare_satellites(p, res, rs, e.time, time_text, sat_file.stream(), rows, predicted, tally,
                       n_tracked, n_path);
    const EpochRow er = epoch_row(res, p, truth_ecef, world, rs, e.time);
    std::string int_error, hpl, hpl_ff;
    if (o.error_model)
      count_integrity(
          epoch_integrity(res, predicted, truth_ecef, *o.error_model, o.budget, *world.receiver),
          o.alert_limit_m, tally.integrity, int_error, hpl, hpl_ff);
    epoch_file.stream() << csv::join({time_text, csv::number(g.lat_deg(), 9),
                                      csv::number(g.lon_deg(), 9), csv::number(g.height_m, 3),
                                      std::to_string(n_tracked), std::to_string(n_path),
                                      csv::number(er.meas_h_m, 3), csv::number(er.meas_v_m, 3),
                                      csv::number(er.pred_h_m, 3), csv::number(er.pred_v_m, 3),
                                      int_error, hpl, hpl_ff})
                        << '\n';
    epochs.push_back(er);
    const bool go_on = reporter.progress({"canyon validate", static_cast<double>(out.epochs_read),
                                          static_cast<double>(expected),
                                          std::to_string(out.epochs_used) + " epochs", false});
    if (!go_on) {  // nothing is committed: the temporary files are removed
      out.interrupted = true;
      return out;
    }
  }
  reporter.progress({"canyon validate", static_cast<double>(out.epochs_read),
                     static_cast<double>(expected), std::to_string(out.epochs_used) + " epochs",
                     true});
  if (out.epochs_used == 0)
    throw InputError(o.obs, 0,
                     "no epoch to compare: " + std::to_string(out.epochs_read) + " read, " +
                         std::to_string(out.epochs_outside_window) + " outside --from/--to, " +
                         std::to_string(out.epochs_no_truth) + " without a truth position");
  warn_cn0_component(tally, rs, reporter);
  sat_file.commit();
  epoch_file.commit();
  out.rows = static_cast<long>(rows.size());
  for (const auto& r : rows) out.tracked += r.tracked;
  const Json summary = summary_json(o, reader, out, tally, truth->rows(), rows, epochs);
  store::write_file_durably(o.out + "/summary.json", summary.dump(2) + "\n");
  return out;
}

}  // namespace canyon::validate
