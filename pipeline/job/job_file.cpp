#include "job_file.hpp"

#include <fnmatch.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "canyon/city/city_model.hpp"
#include "canyon/core/error.hpp"
#include "canyon/core/numbers.hpp"
#include "canyon/geo/crs.hpp"
#include "canyon/gnss/nav_file.hpp"
#include "canyon/gnss/sky.hpp"
#include "canyon/receiver/error_model.hpp"
#include "canyon/receiver/settings_toml.hpp"
#include "canyon/store/tile_store.hpp"

namespace canyon::job {
namespace {

// Bounds of a job, checked before anything is sized by them (the limits say why).
constexpr double kMinResolutionM = 0.1;   // finer than LoD1/LoD2 models or a phone's position
constexpr double kMaxHeightM = 2000;      // as the building heights' plausibility bound
constexpr double kMaxSlots = 100000;      // > 10 years of hourly slots
constexpr double kMaxCellsPerAxis = 1e6;  // 1,000 km at 1 m
constexpr double kMaxUnits = 1e7;         // tiles x slots x heights

long line_of(const toml::node& n) {
  return static_cast<long>(n.source().begin.line);
}

// Reads one table with a fixed set of keys; every access reports file, line and key on error.
class Table {
 public:
  Table(const std::string& file, const std::string& name, const toml::table& t)
      : file_(file), name_(name), table_(t) {}

  void allow(std::initializer_list<const char*> keys) const {
    std::set<std::string> allowed(keys.begin(), keys.end());
    for (const auto& [key, value] : table_) {
      if (!allowed.count(std::string(key.str()))) {
        std::string list;
        for (const auto& k : allowed) list += (list.empty() ? "" : ", ") + k;
        throw InputError(
            file_, line_of(value),
            "unknown key '" + name_ + "." + std::string(key.str()) + "' (allowed: " + list + ")");
      }
    }
  }
  const toml::node* get(const char* key) const { return table_.get(key); }
  long line() const { return static_cast<long>(table_.source().begin.line); }

  [[noreturn]] void fail(const toml::node* n, const char* key, const std::string& what) const {
    throw InputError(file_, n ? line_of(*n) : line(), "'" + name_ + "." + key + "': " + what);
  }
  const toml::node& required(const char* key) const {
    const toml::node* n = get(key);
    if (!n) fail(nullptr, key, "missing");
    return *n;
  }
  double number(const char* key, std::optional<double> fallback = std::nullopt) const {
    const toml::node* n = get(key);
    if (!n) {
      if (fallback) return *fallback;
      fail(nullptr, key, "missing");
    }
    if (auto v = n->value<double>()) {  // integers convert too
      if (!std::isfinite(*v)) fail(n, key, "must be a finite number (not inf or nan)");
      return *v;
    }
    fail(n, key, "expected a number");
  }
  // number() within [lo, hi].
  double number_in(const char* key, double lo, double hi,
                   std::optional<double> fallback = std::nullopt) const {
    const double v = number(key, fallback);
    if (!(v >= lo && v <= hi)) {
      fail(get(key), key,
           "must be in [" + format_g(lo, 15) + ", " + format_g(hi, 15) + "], not " +
               format_g(v, 15));
    }
    return v;
  }
  std::string text(const char* key, std::optional<std::string> fallback = std::nullopt) const {
    const toml::node* n = get(key);
    if (!n) {
      if (fallback) return *fallback;
      fail(nullptr, key, "missing");
    }
    if (auto v = n->value<std::string>()) return *v;
    fail(n, key, "expected a string");
  }
  // An enumerated key: one of the table's spellings, parsed here once into its enum.
  template <class E, std::size_t N>
  E choice(const char* key, const std::array<Choice<E>, N>& table, E fallback) const {
    const toml::node* n = get(key);
    if (!n) return fallback;
    const auto text = n->value<std::string>();
    if (!text) fail(n, key, "expected a string");
    if (auto v = parse_choice(table, *text)) return *v;
    fail(n, key, expected_choices(table));
  }
  std::vector<double> numbers(const char* key) const {
    const toml::node& n = required(key);
    const toml::array* a = n.as_array();
    if (!a || a->empty()) fail(&n, key, "expected a non-empty array of numbers");
    std::vector<double> out;
    for (const auto& e : *a) {
      auto v = e.value<double>();
      if (!v) fail(&e, key, "expected numbers only");
      if (!std::isfinite(*v)) fail(&e, key, "must be finite numbers (not inf or nan)");
      out.push_back(*v);
    }
    return out;
  }
  std::vector<std::string> strings(const char* key) const {
    const toml::node& n = required(key);
    const toml::array* a = n.as_array();
    if (!a || a->empty()) fail(&n, key, "expected a non-empty array of strings");
    std::vector<std::string> out;
    for (const auto& e : *a) {
      auto v = e.value<std::string>();
      if (!v) fail(&e, key, "expected strings only");
      out.push_back(*v);
    }
    return out;
  }
  geo::GpsTime time(const char* key) const {
    const std::string t = text(key);
    try {
      return geo::parse_iso8601(t);
    } catch (const std::invalid_argument& e) {
      fail(get(key), key, e.what());
    }
  }
  const std::string& file() const { return file_; }

 private:
  const std::string& file_;
  std::string name_;
  const toml::table& table_;
};

Table section(const std::string& file, const toml::table& root, const char* name, bool required) {
  static const toml::table empty;
  const toml::node* n = root.get(name);
  if (!n) {
    if (required) throw InputError(file, 0, "missing table [" + std::string(name) + "]");
    return Table(file, name, empty);
  }
  if (!n->is_table())
    throw InputError(file, line_of(*n), "'" + std::string(name) + "' must be a table");
  return Table(file, name, *n->as_table());
}

std::string resolve(const std::string& job_path, const std::string& p) {
  const std::filesystem::path path(p);
  if (path.is_absolute()) return p;
  return (std::filesystem::path(job_path).parent_path() / path).lexically_normal().string();
}

// A navigation entry: a file, a directory (every regular file in it) or a glob on the file
// name (`dir/BRDM*.rnx.gz`). Sorted, so the same inputs give the same job.
std::vector<std::string> expand_nav(const Table& t, const std::string& job_path,
                                    const std::string& entry) {
  namespace fs = std::filesystem;
  const std::string full = resolve(job_path, entry);
  std::vector<std::string> out;
  std::error_code ec;
  if (full.find_first_of("*?[") == std::string::npos) {
    if (fs::is_directory(full, ec)) {
      for (const auto& e : fs::directory_iterator(full, ec))
        if (e.is_regular_file()) out.push_back(e.path().string());
    } else {
      out.push_back(full);  // a missing file is reported by validate_job with its path
    }
  } else {
    const fs::path p(full);
    const std::string pattern = p.filename().string();
    for (const auto& e : fs::directory_iterator(p.parent_path(), ec)) {
      if (e.is_regular_file() && fnmatch(pattern.c_str(), e.path().filename().c_str(), 0) == 0)
        out.push_back(e.path().string());
    }
  }
  std::sort(out.begin(), out.end());
  if (out.empty()) t.fail(t.get("files"), "files", "'" + entry + "' matches no file");
  return out;
}

// [receiver]: `profile` and `profiles_file` pick the defaults, every other key is a receiver
// setting (one table of fields: canyon/receiver/receiver_settings.hpp) overriding them.
void read_receiver(const toml::table& root, const std::string& path, Job& j) {
  const Table rx = section(path, root, "receiver", false);
  const auto label = [](const std::string& key) { return "'receiver." + key + "'"; };
  j.receiver_profile = rx.text("profile", "");
  const std::string file = rx.text("profiles_file", "");
  if (!file.empty() && j.receiver_profile.empty())
    rx.fail(rx.get("profiles_file"), "profiles_file", "needs a 'profile' to take from it");
  std::vector<receiver::ReceiverProfile> custom;
  if (!file.empty()) custom = receiver::read_profiles_file(resolve(path, file));
  static const toml::table empty;
  const toml::node* node = root.get("receiver");
  const toml::table& table = node && node->is_table() ? *node->as_table() : empty;
  const auto values =
      receiver::settings_from_toml(table, path, label, {"profile", "profiles_file", "error_model"});
  try {
    j.receiver = receiver::resolve_settings(j.receiver_profile, file.empty() ? nullptr : &custom,
                                            values, path, label);
  } catch (const std::invalid_argument& e) {  // an unknown profile name
    rx.fail(rx.get("profile"), "profile", e.what());
  }
  j.error_model = rx.text("error_model", "");
  if (!j.error_model.empty()) {
    j.error_model = resolve(path, j.error_model);
  } else if (!file.empty()) {
    j.error_model = receiver::find_profile(custom, j.receiver_profile).error_model;
  }
  // Diffraction paths and double reflections are traced per point (probe, validate); the grid
  // engine has neither yet. The error names the key, or the profile that set it.
  const auto point_only = [&](bool on, const char* key, const std::string& message) {
    if (!on) return;
    const char* at = rx.get(key) != nullptr ? key : "profile";
    rx.fail(rx.get(at), at, message);
  };
  point_only(j.receiver.diffraction, "diffraction",
             "roof-edge diffraction is traced by 'canyon probe' and 'canyon validate' only: the "
             "map stage does not trace diffraction paths (set diffraction = false)");
  point_only(j.receiver.double_reflection, "double_reflection",
             "double reflections are traced by 'canyon probe' and 'canyon validate' only: the "
             "map stage does not trace them (set double_reflection = false)");
}

// Where in its stratum (a fraction in [0, 1)) epoch k of the slot starting at `start` falls.
double epoch_offset(EpochPlacement placement, const geo::GpsTime& start, long k) {
  switch (placement) {
    case EpochPlacement::Start:
      return 0.0;
    case EpochPlacement::Centred:
      return 0.5;
    case EpochPlacement::Stratified: {
      // SplitMix64 of (slot start in whole seconds, k): the same instants on every run, shard
      // and machine; 53 bits make the fraction.
      std::uint64_t x =
          static_cast<std::uint64_t>(start.ns() / 1000000000) * 0x9E3779B97F4A7C15ull +
          static_cast<std::uint64_t>(k);
      x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
      x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
      x ^= x >> 31;
      return static_cast<double>(x >> 11) * 0x1.0p-53;
    }
  }
  return 0.0;
}

}  // namespace

std::vector<Job::Slot> Job::slots() const {
  std::vector<Slot> out;
  const double slot_s = time.slot_minutes * 60.0;
  for (geo::GpsTime t = time.start; t < time.end; t = t + slot_s) {
    Slot s{t, std::min(t + slot_s, time.end), {}};
    const double span = s.end - s.start;
    // The strata: steps of epoch_step_s from the slot's start (the last one cut by its end),
    // or N equal ones.
    const bool by_step = time.epoch_step_s > 0;
    const double step = by_step ? time.epoch_step_s : span / time.epochs_per_slot;
    for (long k = 0; by_step ? step * static_cast<double>(k) < span : k < time.epochs_per_slot;
         ++k) {
      const double from = step * static_cast<double>(k);
      const double width = std::min(step, span - from);
      s.epochs.push_back(s.start + from + width * epoch_offset(time.placement, s.start, k));
    }
    out.push_back(s);
  }
  return out;
}

namespace {

void read_area(const toml::table& root, const std::string& path, Job& j) {
  const Table area = section(path, root, "area", true);
  area.allow({"bbox", "crs", "working_crs"});
  const auto bbox = area.numbers("bbox");
  if (bbox.size() != 4)
    area.fail(area.get("bbox"), "bbox", "expected [min_x, min_y, max_x, max_y]");
  j.area = {bbox[0],
            bbox[1],
            bbox[2],
            bbox[3],
            area.text("crs", "EPSG:4326"),
            area.text("working_crs", "auto")};
  if (!(j.area.min_x < j.area.max_x && j.area.min_y < j.area.max_y)) {
    area.fail(area.get("bbox"), "bbox", "min must be below max on both axes");
  }
}

void read_grid(const toml::table& root, const std::string& path, Job& j) {
  const Table grid = section(path, root, "grid", true);
  grid.allow({"resolution_m", "tile_size_cells", "heights_m", "heights_reference", "halo_m"});
  j.grid.heights_reference =
      grid.choice("heights_reference", kHeightsReferences, HeightsReference::Ground);
  j.grid.resolution_m = grid.number_in("resolution_m", kMinResolutionM, 1000);
  const double tile = grid.number("tile_size_cells", 256);
  if (!(tile >= 16 && tile <= 8192 && tile == std::floor(tile))) {
    grid.fail(grid.get("tile_size_cells"), "tile_size_cells", "must be a whole number in 16..8192");
  }
  j.grid.tile_size_cells = static_cast<int>(tile);
  j.grid.heights_m = grid.numbers("heights_m");
  for (std::size_t i = 0; i < j.grid.heights_m.size(); ++i) {
    const double h = j.grid.heights_m[i];
    // Altitudes may be below sea level (the Dead Sea's shore).
    const double lowest = j.grid.heights_reference == HeightsReference::Ground ? 0 : -500;
    if (!(h >= lowest && h <= kMaxHeightM + (lowest < 0 ? 7000 : 0))) {
      grid.fail(
          grid.get("heights_m"), "heights_m",
          "heights must be in [0, " + format_g(kMaxHeightM, 15) + "] m, not " + format_g(h, 15));
    }
    if (i > 0 && !(h > j.grid.heights_m[i - 1])) {
      grid.fail(grid.get("heights_m"), "heights_m", "heights must be strictly increasing");
    }
    // Each layer has its own folder in the store: labels must differ.
    if (i > 0 && store::height_label(h) == store::height_label(j.grid.heights_m[i - 1])) {
      grid.fail(grid.get("heights_m"), "heights_m",
                "heights " + format_g(j.grid.heights_m[i - 1], 15) + " and " + format_g(h, 15) +
                    " m share the layer name " + store::height_label(h) +
                    ": give heights at least 1 cm apart");
    }
  }

  if (const toml::node* h = grid.get("halo_m")) {
    if (h->value<std::string>() == std::optional<std::string>("auto")) {
      j.grid.halo_m = -1;
    } else if (auto v = h->value<double>(); v && *v >= 0 && *v <= 1e5) {
      j.grid.halo_m = *v;
    } else {
      grid.fail(h, "halo_m", "expected \"auto\" or a distance in [0, 100000] metres");
    }
  }
}

void read_time(const toml::table& root, const std::string& path, Job& j) {
  const Table time = section(path, root, "time", true);
  time.allow(
      {"start", "end", "slot_minutes", "epochs_per_slot", "epoch_step_s", "epoch_placement"});
  j.time.start = time.time("start");
  j.time.end = time.time("end");
  if (!(j.time.start < j.time.end)) time.fail(time.get("end"), "end", "must be after start");
  j.time.slot_minutes = time.number_in("slot_minutes", 1, 7 * 24 * 60, 60);
  const double epochs = time.number("epochs_per_slot", 4);
  if (!(epochs >= 1 && epochs <= 3600 && epochs == std::floor(epochs))) {
    time.fail(time.get("epochs_per_slot"), "epochs_per_slot", "must be a whole number >= 1");
  }
  j.time.epochs_per_slot = static_cast<int>(epochs);
  // Centred by default: at every count it agrees better with a dense reference than epochs at
  // the steps' starts (docs/benchmarks.md, "Epoch sampling").
  j.time.placement = time.choice("epoch_placement", kEpochPlacements, EpochPlacement::Centred);
  if (time.get("epoch_step_s")) {
    if (time.get("epochs_per_slot"))
      time.fail(time.get("epoch_step_s"), "epoch_step_s",
                "give epochs_per_slot or epoch_step_s, not both");
    j.time.epoch_step_s = time.number_in("epoch_step_s", 1, 86400, 60);
    const double per_slot = std::ceil(j.time.slot_minutes * 60.0 / j.time.epoch_step_s);
    if (per_slot > 3600)
      time.fail(time.get("epoch_step_s"), "epoch_step_s",
                "makes " + format_g(per_slot, 15) + " epochs per slot, more than 3600");
  }
  // Counted before any loop makes them: a job of millions of slots is a typo, not a night.
  const double slots = std::ceil((j.time.end - j.time.start) / (j.time.slot_minutes * 60.0));
  if (slots > kMaxSlots) {
    time.fail(time.get("end"), "end",
              "the window makes " + format_g(slots, 15) + " slots of " +
                  format_g(j.time.slot_minutes, 15) + " min, more than " + format_g(kMaxSlots, 15) +
                  ": split the job");
  }
}

// [buildings] and [navigation]: the input files, resolved against the job file's folder.
void read_inputs(const toml::table& root, const std::string& path, Job& j) {
  const Table buildings = section(path, root, "buildings", true);
  buildings.allow({"files", "height_attribute", "vertical_reference"});
  for (const auto& f : buildings.strings("files")) j.building_files.push_back(resolve(path, f));
  j.height_attribute = buildings.text("height_attribute", "");
  const auto vertical = [](const Table& t, const char* key) {
    try {
      return city::vertical_reference_from_string(t.text(key, "orthometric"));
    } catch (const std::invalid_argument& e) {
      t.fail(t.get(key), key, e.what());
    }
  };
  j.terrain.model_vertical = vertical(buildings, "vertical_reference");
  const Table terrain = section(path, root, "terrain", false);
  terrain.allow({"file", "vertical", "geoid", "step_m", "ground_m"});
  if (terrain.get("file")) j.terrain.dem = resolve(path, terrain.text("file"));
  if (terrain.get("ground_m")) {
    if (terrain.get("file"))
      terrain.fail(terrain.get("ground_m"), "ground_m",
                   "give either a DEM (file) or a constant ground (ground_m), not both");
    j.terrain.ground_m = terrain.number_in("ground_m", -500, 9000, 0);
  }
  j.terrain.dem_vertical = vertical(terrain, "vertical");
  j.terrain.geoid = terrain.text("geoid", "egm96_15.gtx");
  if (j.terrain.geoid.find('/') != std::string::npos)
    j.terrain.geoid = resolve(path, j.terrain.geoid);
  j.terrain.step_m = terrain.number_in("step_m", 0, 1000, 0);

  const Table nav = section(path, root, "navigation", true);
  nav.allow({"files", "extrapolate_hours"});
  j.extrapolate_hours = nav.number_in("extrapolate_hours", 0, 168, 0);
  for (const auto& f : nav.strings("files")) {
    for (auto& file : expand_nav(nav, path, f)) j.navigation_files.push_back(std::move(file));
  }
}

void read_contact_and_output(const toml::table& root, const std::string& path, Job& j) {
  const Table contact = section(path, root, "contact", false);
  contact.allow({"method", "error_stat"});
  j.contact.method =
      contact.choice("method", city::kContactMethods, city::ContactMethod::ExactWalls);
  j.contact.error_stat =
      contact.choice("error_stat", store::kErrorStatistics, store::ErrorStatistic::P95);

  const Table output = section(path, root, "output", true);
  output.allow({"store"});
  j.store = resolve(path, output.text("store"));
}

// [integrity]: the budget of receiver/protection_level.hpp and the alert limit; the error
// model must come from the receiver.
void read_integrity(const toml::table& root, const std::string& path, Job& j) {
  if (!root.get("integrity")) return;
  const Table t = section(path, root, "integrity", true);
  t.allow({"p_hmi", "p_fa", "p_sat", "p_const", "alert_limit_m"});
  Integrity& in = j.integrity;
  in.enabled = true;
  const receiver::IntegrityBudget d;
  in.budget.p_hmi = t.number_in("p_hmi", 1e-12, 0.5, d.p_hmi);
  in.budget.p_fa = t.number_in("p_fa", 1e-12, 0.5, d.p_fa);
  in.budget.p_sat = t.number_in("p_sat", 0, 0.5, d.p_sat);
  in.budget.p_const = t.number_in("p_const", 0, 0.5, d.p_const);
  in.alert_limit_m = t.number_in("alert_limit_m", 0.01, 1e4, in.alert_limit_m);
  if (j.error_model.empty())
    throw InputError(path, t.line(),
                     "[integrity] needs the receiver's error model: set [receiver] error_model = "
                     "\"FILE.toml\" (from 'canyon errormodel fit'), or a profile that names one");
}

void check_tables(const toml::table& root, const std::string& path) {
  for (const auto& [key, value] : root) {
    static const std::set<std::string> tables = {"job",       "area",      "grid",       "time",
                                                 "buildings", "terrain",   "navigation", "receiver",
                                                 "contact",   "integrity", "output"};
    if (!tables.count(std::string(key.str()))) {
      throw InputError(
          path, line_of(value),
          "unknown table '" + std::string(key.str()) +
              "' (allowed: job, area, grid, time, buildings, terrain, navigation, receiver, "
              "contact, integrity, output)");
    }
  }
}

}  // namespace

Job read_job(const std::string& path) {
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw InputError(path, static_cast<long>(e.source().begin.line),
                     std::string("TOML syntax: ") + std::string(e.description()));
  }
  check_tables(root, path);
  Job j;
  j.path = path;
  const Table job = section(path, root, "job", false);
  job.allow({"name"});
  j.name = job.text("name", std::filesystem::path(path).stem().string());
  read_area(root, path, j);
  read_grid(root, path, j);
  read_time(root, path, j);
  read_inputs(root, path, j);
  read_receiver(root, path, j);
  read_integrity(root, path, j);
  read_contact_and_output(root, path, j);
  return j;
}

WorkingArea working_area(const Job& j) {
  WorkingArea w;
  geo::Crs area_crs = geo::Crs::wgs84();
  try {
    area_crs = geo::Crs::from_user_input(j.area.crs);
  } catch (const std::exception& e) {
    throw InputError(j.path, 0, std::string("area.crs: ") + e.what());
  }
  const geo::CoordinateTransform to_wgs(area_crs, geo::Crs::wgs84());
  double lon0 = 1e300, lat0 = 1e300, lon1 = -1e300, lat1 = -1e300;
  for (double x : {j.area.min_x, j.area.max_x}) {
    for (double y : {j.area.min_y, j.area.max_y}) {
      const geo::XY p = to_wgs.apply({x, y});
      lon0 = std::min(lon0, p.x), lat0 = std::min(lat0, p.y);
      lon1 = std::max(lon1, p.x), lat1 = std::max(lat1, p.y);
    }
  }
  geo::Crs working = geo::Crs::wgs84();
  try {
    working = j.area.working_crs == "auto" ? geo::utm_for_area(lon0, lat0, lon1, lat1)
                                           : geo::Crs::from_user_input(j.area.working_crs);
  } catch (const std::exception& e) {
    throw InputError(j.path, 0, std::string("area.working_crs: ") + e.what());
  }
  if (!working.is_projected())
    throw InputError(j.path, 0, "area.working_crs must be projected (metric)");
  w.epsg = working.epsg().value_or(0);
  w.crs = w.epsg ? "EPSG:" + std::to_string(w.epsg) : working.name();
  w.crs_wkt = working.to_wkt();
  const geo::CoordinateTransform to_work(area_crs, working);
  w.min_x = w.min_y = 1e300;
  w.max_x = w.max_y = -1e300;
  for (double x : {j.area.min_x, j.area.max_x}) {
    for (double y : {j.area.min_y, j.area.max_y}) {
      const geo::XY p = to_work.apply({x, y});
      w.min_x = std::min(w.min_x, p.x), w.min_y = std::min(w.min_y, p.y);
      w.max_x = std::max(w.max_x, p.x), w.max_y = std::max(w.max_y, p.y);
    }
  }
  const double res = j.grid.resolution_m;
  w.origin_x = std::floor(w.min_x / res) * res;
  w.origin_y = std::floor(w.min_y / res) * res;
  // Counted in doubles first: a continent at 10 cm must be refused, not overflow a long.
  const double nx = std::ceil((w.max_x - w.origin_x) / res),
               ny = std::ceil((w.max_y - w.origin_y) / res);
  if (!(nx <= kMaxCellsPerAxis && ny <= kMaxCellsPerAxis)) {
    throw InputError(j.path, 0,
                     "the area is " + format_g(nx, 15) + " x " + format_g(ny, 15) + " cells of " +
                         format_g(res, 15) + " m, more than " + format_g(kMaxCellsPerAxis, 15) +
                         " per axis: a smaller area or a coarser grid");
  }
  w.cells_x = std::max(1L, static_cast<long>(std::ceil((w.max_x - w.origin_x) / res)));
  w.cells_y = std::max(1L, static_cast<long>(std::ceil((w.max_y - w.origin_y) / res)));
  w.tiles_x = (w.cells_x + j.grid.tile_size_cells - 1) / j.grid.tile_size_cells;
  w.tiles_y = (w.cells_y + j.grid.tile_size_cells - 1) / j.grid.tile_size_cells;
  const double units = static_cast<double>(w.tiles_x) * static_cast<double>(w.tiles_y) *
                       std::ceil((j.time.end - j.time.start) / (j.time.slot_minutes * 60.0)) *
                       static_cast<double>(j.grid.heights_m.size());
  if (units > kMaxUnits) {
    throw InputError(j.path, 0,
                     "the job makes " + format_g(units, 15) +
                         " work units (tiles x slots x heights), more than " +
                         format_g(kMaxUnits, 15) + ": split it, or use larger tiles");
  }
  w.centre_lon = 0.5 * (lon0 + lon1);
  w.centre_lat = 0.5 * (lat0 + lat1);
  return w;
}

city::LoadOptions city_load_options(const Job& job, const WorkingArea& area) {
  city::LoadOptions load;
  load.height_attribute = job.height_attribute;
  load.target_crs = area.crs;
  load.terrain = job.terrain;
  return load;
}

store::GridDefinition store_grid(const Job& job, const WorkingArea& area) {
  store::GridDefinition g;
  g.crs_wkt = area.crs_wkt;
  g.srs_id = area.epsg;
  g.srs_name = area.crs;
  g.origin_x = area.origin_x;
  g.origin_y = area.origin_y;
  g.resolution_m = job.grid.resolution_m;
  g.tile_size = job.grid.tile_size_cells;
  g.cells_x = area.cells_x;
  g.cells_y = area.cells_y;
  return g;
}

store::GridDefinition store_grid(const Job& job) {
  return store_grid(job, working_area(job));
}

JobSummary validate_job(const Job& j) {
  try {
    store::TileStore::check_writable_folder(j.store);
  } catch (const std::runtime_error& e) {
    throw InputError(j.path, 0, std::string("output.store: ") + e.what());
  }
  // The error model of [integrity] reads (InputError naming its file and key), before any work.
  if (j.integrity.enabled) (void)receiver::ErrorModel::read(j.error_model);
  JobSummary s;
  const WorkingArea w = working_area(j);
  s.working_crs = w.crs;
  const double x0 = w.min_x, y0 = w.min_y, x1 = w.max_x, y1 = w.max_y;
  s.width_m = x1 - x0;
  s.height_m = y1 - y0;
  s.cells_x = w.cells_x;
  s.cells_y = w.cells_y;
  s.tiles = w.tiles_x * w.tiles_y;

  // Buildings: they load and the area overlaps them.
  const city::CityModel model = city::load_city(j.building_files, city_load_options(j, w));
  s.buildings = model.buildings.size();
  s.raised = model.report.raised;
  s.ground =
      std::string(city::to_string(model.terrain->source())) + ": " + model.terrain->description();
  s.ground_min_m = model.terrain->min();
  s.ground_max_m = model.terrain->max();
  const auto e = model.extent();
  if (e.max_x < x0 || e.min_x > x1 || e.max_y < y0 || e.min_y > y1) {
    throw InputError(j.path, 0,
                     "the area does not overlap the buildings' extent (" + std::to_string(e.min_x) +
                         ".." + std::to_string(e.max_x) + ", " + std::to_string(e.min_y) + ".." +
                         std::to_string(e.max_y) + " in " + s.working_crs + ")");
  }

  // Navigation: every epoch of every slot has >= 4 satellites above the mask at the centre,
  // and not a thin sky: at least half the MEO satellites the navigation files' constellations
  // put above the mask (gnss::visible_fraction). A sky that misses them has orbits that do not
  // cover the epoch (tomorrow's map from tonight's file, without extrapolation).
  const gnss::NavigationSet nav =
      gnss::load_navigation(j.navigation_files, j.time.start, j.extrapolate_hours);
  const auto slots = j.slots();
  s.slots = slots.size();
  s.heights = j.grid.heights_m.size();
  s.units = static_cast<std::size_t>(s.tiles) * s.slots * s.heights;
  s.min_satellites = static_cast<std::size_t>(-1);
  gnss::SkyQuery q;
  q.observer = geo::Geodetic::from_degrees(w.centre_lat, w.centre_lon, 0);
  q.mask_deg = j.receiver.mask_deg;
  q.explain_unavailable = false;              // asked of nav only for the epoch a failure names
  constexpr double kMeoMaxRadius = 30'000e3;  // GPS, GLONASS, Galileo, BeiDou MEO
  const auto radii = nav.orbit_radii();
  double expected_meo = 0;
  std::size_t meo_satellites = 0;
  for (const auto& [sat, r] : radii) {
    if (r >= kMeoMaxRadius) continue;
    expected_meo += gnss::visible_fraction(r, j.receiver.mask_deg);
    ++meo_satellites;
  }
  const std::string hint =
      j.extrapolate_hours > 0
          ? " (navigation.files cover another time? extrapolate_hours = " +
                format_g(j.extrapolate_hours, 6) + " does not reach it)"
          : " (navigation.files cover another time? for tomorrow's maps from tonight's file set "
            "[navigation] extrapolate_hours)";
  double satellite_epochs = 0;
  for (const auto& slot : slots) {
    for (const auto& t : slot.epochs) {
      q.time = t;
      const gnss::Sky sky = gnss::compute_sky(nav, q);
      const std::size_t n = sky.satellites.size();
      if (n < 4) {
        throw InputError(j.path, 0,
                         "no navigation data for the slot starting " +
                             geo::format_iso8601(slot.start) + ": only " + std::to_string(n) +
                             " satellites above the mask at " + geo::format_iso8601(t) + hint);
      }
      std::size_t meo = 0;
      for (const auto& sat : sky.satellites) {
        const auto r = radii.find(sat.sat);
        meo += r != radii.end() && r->second < kMeoMaxRadius;
      }
      if (expected_meo >= 8 && static_cast<double>(meo) < 0.5 * expected_meo) {
        std::string example;
        for (const auto& [sat, r] : radii) {
          if (r >= kMeoMaxRadius || nav.select(sat, t)) continue;
          example = "; e.g. " + sat.to_string() + ": " + nav.unavailable_reason(sat, t);
          break;
        }
        throw InputError(j.path, 0,
                         "thin sky for the slot starting " + geo::format_iso8601(slot.start) +
                             ": at " + geo::format_iso8601(t) + " " + std::to_string(meo) +
                             " MEO satellites are above the " + format_g(j.receiver.mask_deg, 6) +
                             " deg mask where the navigation files' " +
                             std::to_string(meo_satellites) + " healthy MEO satellites put ~" +
                             format_g(std::round(expected_meo), 6) + example + hint);
      }
      s.min_satellites = std::min(s.min_satellites, n);
      s.max_satellites = std::max(s.max_satellites, n);
      satellite_epochs += static_cast<double>(n);
    }
  }
  s.pairs = static_cast<double>(s.cells_x) * static_cast<double>(s.cells_y) *
            static_cast<double>(s.heights) * satellite_epochs;
  return s;
}

}  // namespace canyon::job
