// Job files: the shipped jobs validate; each bad job fails before any work with the file, the
// line and the key.
#include "job_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>

#include "canyon/core/error.hpp"
#include "test_data.hpp"

using namespace canyon;

namespace {

const std::string kRepo = CANYON_SOURCE_DIR;

// The demo job with one line replaced (or removed when `with` is empty), written next to the
// shipped jobs' relative data paths by rewriting them as absolute.
std::string variant(const test::ScratchDir& dir, const std::string& line_starting,
                    const std::string& with) {
  std::ifstream in(kRepo + "/jobs/demo.toml");
  std::string out, line;
  while (std::getline(in, line)) {
    line = std::regex_replace(line, std::regex(R"(\.\./\.\./shared/datasets)"),
                              std::string(CANYON_SHARED_DATASETS));
    if (!line_starting.empty() && line.rfind(line_starting, 0) == 0) {
      if (!with.empty()) out += with + "\n";
      continue;
    }
    out += line + "\n";
  }
  return dir.write("job.toml", out);
}

// `file`: the file the error must name (default: the job file itself).
void expect_error(const std::string& path, bool validate, long line, const std::string& words,
                  const std::string& file = "") {
  try {
    const job::Job j = job::read_job(path);
    if (validate) job::validate_job(j);
    FAIL() << "no error, expected: " << words;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file.empty() ? path : file);
    if (line > 0) {
      EXPECT_EQ(e.line(), line) << e.what();
    }
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(JobFile, ShippedJobsValidate) {
  for (const char* name : {"demo.toml", "kwuntong.toml"}) {
    test::ScratchDir dir;
    std::ifstream in(kRepo + "/jobs/" + name);
    std::string text((std::istreambuf_iterator<char>(in)), {});
    text = std::regex_replace(text, std::regex(R"(\.\./\.\./shared/datasets)"),
                              std::string(CANYON_SHARED_DATASETS));
    const job::Job j = job::read_job(dir.write(name, text));
    const job::JobSummary s = job::validate_job(j);
    EXPECT_GT(s.units, 0u) << name;
    EXPECT_GE(s.min_satellites, 4u) << name;
    EXPECT_EQ(s.units, static_cast<std::size_t>(s.tiles) * s.slots * s.heights);
  }
}

TEST(JobFile, SlotsAndEpochs) {
  test::ScratchDir dir;
  const job::Job j = job::read_job(variant(dir, "end =", "end = \"2026-04-27T16:30:00Z\""));
  const auto slots = j.slots();
  ASSERT_EQ(slots.size(), 3u);  // 14-15, 15-16, 16-16:30
  EXPECT_DOUBLE_EQ(slots[2].end - slots[2].start, 1800.0);
  ASSERT_EQ(slots[0].epochs.size(), 4u);
  EXPECT_DOUBLE_EQ(slots[0].epochs[1] - slots[0].epochs[0], 900.0);  // every 15 min
  EXPECT_EQ(j.contact.error_stat,
            store::ErrorStatistic::P95);  // the default statistic of CP and the planner
}

// Epoch placement within each stratum: the midpoint rule (the default when the job does not
// say: the demo job pins "start"), and stratified jitter that stays in its stratum and is the
// same on every read (a shard must trace the epochs the index records).
TEST(JobFile, EpochPlacement) {
  test::ScratchDir dir;
  const auto start = job::read_job(variant(dir, "", "")).slots();
  EXPECT_DOUBLE_EQ(start[0].epochs[1] - start[0].start, 900.0);
  const auto centred = job::read_job(variant(dir, "epoch_placement", "")).slots();
  ASSERT_EQ(centred[0].epochs.size(), 4u);
  for (int k = 0; k < 4; ++k)
    EXPECT_DOUBLE_EQ(centred[0].epochs[static_cast<std::size_t>(k)] - centred[0].start,
                     450.0 + 900.0 * k);
  const auto read_stratified = [&] {
    // Two lines changed: 30-s steps, stratified.
    const std::string path = variant(dir, "epochs_per_slot", "epoch_step_s = 30");
    std::ifstream in(path);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    in.close();
    text = std::regex_replace(text, std::regex(R"(epoch_placement = "start")"),
                              R"(epoch_placement = "stratified")");
    std::ofstream(path) << text;
    return job::read_job(path).slots();
  };
  const auto a = read_stratified(), b = read_stratified();
  ASSERT_EQ(a[0].epochs.size(), 120u);
  double spread = 0;
  for (std::size_t k = 0; k < 120; ++k) {
    const double t = a[0].epochs[k] - a[0].start;
    EXPECT_GE(t, 30.0 * static_cast<double>(k));
    EXPECT_LT(t, 30.0 * static_cast<double>(k + 1));
    EXPECT_EQ(a[0].epochs[k].ns(), b[0].epochs[k].ns());
    spread += t - 30.0 * static_cast<double>(k);
  }
  // 120 offsets uniform on [0, 30): a mean within 4.5 sigma (sigma = 30 / sqrt(12 * 120)).
  EXPECT_NEAR(spread / 120, 15.0, 4.5 * 30 / std::sqrt(12.0 * 120));
  expect_error(variant(dir, "epoch_placement", "epoch_placement = \"middle\""), false, 21,
               "expected \"start\", \"centred\" or \"stratified\"");
}

TEST(JobFile, EpochStepAndErrorStatistic) {
  test::ScratchDir dir;
  const job::Job j = job::read_job(variant(dir, "epochs_per_slot", "epoch_step_s = 30"));
  const auto slots = j.slots();
  ASSERT_EQ(slots.size(), 1u);
  ASSERT_EQ(slots[0].epochs.size(), 120u);
  EXPECT_DOUBLE_EQ(slots[0].epochs[1] - slots[0].epochs[0], 30.0);
  EXPECT_DOUBLE_EQ(slots[0].epochs.back() - slots[0].start, 3570.0);
  const job::Job m =
      job::read_job(variant(dir, "[output]", "[contact]\nerror_stat = \"max\"\n[output]"));
  EXPECT_EQ(m.contact.error_stat, store::ErrorStatistic::Max);
  // Both ways of giving the epochs, or a bad statistic: refused naming the line.
  expect_error(variant(dir, "epochs_per_slot", "epochs_per_slot = 4\nepoch_step_s = 30"), false, 21,
               "give epochs_per_slot or epoch_step_s, not both");
  expect_error(variant(dir, "epochs_per_slot", "epoch_step_s = 0.5"), false, 20,
               "'time.epoch_step_s': must be in [1, 86400], not 0.5");
  expect_error(variant(dir, "[output]", "[contact]\nerror_stat = \"p99\"\n[output]"), false, 0,
               "expected \"p50\", \"p95\", \"mean\" or \"max\"");
}

TEST(JobFile, BadJobsFailWithFileLineAndKey) {
  test::ScratchDir dir;
  // Line numbers refer to jobs/demo.toml (the replaced line keeps its number).
  struct Case {
    const char* line_starting;
    const char* with;
    long line;
    const char* words;
  };
  const Case cases[] = {
      {"resolution_m", "resolution = 2.0", 12, "unknown key 'grid.resolution'"},
      {"resolution_m", "resolution_m = \"2 m\"", 12, "'grid.resolution_m': expected a number"},
      {"heights_m", "heights_m = [2, 30, 10]", 14, "strictly increasing"},
      {"start =", "start = \"2026-04-27T14:00:00\"", 17, "append 'Z'"},
      {"[output]", "[outputs]", 0, "unknown table 'outputs'"},
      {"store =", "", 0, "'output.store': missing"},
      {"bbox =", "bbox = [-73.96, 40.77, -73.95]", 7, "expected [min_x, min_y, max_x, max_y]"},
      {"correlator =", "correlator = \"rake\"", 31,
       "'receiver.correlator': 'rake': expected one of el, strobe"},
      {"mask_deg =", "mask_deg = nan", 35, "'receiver.mask_deg': must be in [0, 89], not nan"},
      {"attenuation_db =", "attenuation_db = -3", 33,
       "'receiver.attenuation_db': must be in [0, 60], not -3"},
      {"clock_mode =", "clock_mode = \"atomic\"", 36,
       "'receiver.clock_mode': 'atomic': expected one of estimated, synchronized"},
      {"epochs_per_slot", "epochs_per_slot = = 4", 20, "TOML syntax"},
      // Numbers that would size loops or arrays are checked first (finite, in range).
      {"resolution_m", "resolution_m = inf", 12, "'grid.resolution_m': must be a finite number"},
      {"resolution_m", "resolution_m = 0.001", 12,
       "'grid.resolution_m': must be in [0.1, 1000], not 0.001"},
      {"attenuation_db", "attenuation_db = nan", 33,
       "'receiver.attenuation_db': must be in [0, 60], not nan"},
      {"slot_minutes", "slot_minutes = 0.0001", 19,
       "'time.slot_minutes': must be in [1, 10080], not 0.0001"},
      {"heights_m", "heights_m = [2, 2001]", 14, "heights must be in [0, 2000] m, not 2001"},
      {"heights_m", "heights_m = [2, 1e308]", 14, "heights must be in [0, 2000] m, not 1e+308"},
      {"heights_m", "heights_m = [2, inf]", 14, "must be finite numbers"},
      // Diffraction paths are traced per point only: the map refuses them, naming the key.
      {"clock_mode =", "clock_mode = \"estimated\"\ndiffraction = true", 37,
       "'receiver.diffraction': roof-edge diffraction is traced by 'canyon probe' and 'canyon "
       "validate' only"},
      {"clock_mode =", "clock_mode = \"estimated\"\ndouble_reflection = true", 37,
       "'receiver.double_reflection': double reflections are traced by 'canyon probe' and "
       "'canyon validate' only"},
  };
  for (const Case& c : cases)
    expect_error(variant(dir, c.line_starting, c.with), false, c.line, c.words);
  // Against the inputs: area far from the buildings; navigation that does not cover the slot.
  expect_error(variant(dir, "bbox =", "bbox = [-73.90, 40.70, -73.89, 40.71]"), true, 0,
               "does not overlap the buildings' extent");
  expect_error(
      variant(dir, "files = [\"" + std::string(CANYON_SHARED_DATASETS) + "/gnss",
              "files = [\"" + std::string(CANYON_SHARED_DATASETS) + "/gnss/brdc1820.10n\"]"),
      true, 0, "no navigation data for the slot starting 2026-04-27T14:00:00Z");
  expect_error(variant(dir, "files = [\"" + std::string(CANYON_SHARED_DATASETS) + "/city",
                       "files = [\"/nonexistent/city.geojson\"]"),
               true, 0, "/nonexistent/city.geojson: cannot open", "/nonexistent/city.geojson");
}

TEST(JobFile, IntegrityTableAndTheReceiversErrorModel) {
  test::ScratchDir dir;
  // [receiver] error_model resolves against the job's folder; [integrity] takes the budget.
  const job::Job j = job::read_job(
      variant(dir, "clock_mode =",
              "clock_mode = \"estimated\"\nerror_model = \"models/f9p.toml\"\n[integrity]\np_hmi = "
              "1e-6\np_const = 0\nalert_limit_m = 25"));
  EXPECT_TRUE(j.integrity.enabled);
  EXPECT_EQ(j.error_model, dir.file("models/f9p.toml"));
  EXPECT_DOUBLE_EQ(j.integrity.budget.p_hmi, 1e-6);
  EXPECT_DOUBLE_EQ(j.integrity.budget.p_const, 0);
  EXPECT_DOUBLE_EQ(j.integrity.budget.p_sat, receiver::IntegrityBudget{}.p_sat);
  EXPECT_DOUBLE_EQ(j.integrity.alert_limit_m, 25);
  EXPECT_FALSE(job::read_job(variant(dir, "", "")).integrity.enabled);
  // A profiles file's profile names its model relative to that file.
  std::filesystem::create_directories(dir.file("profiles"));
  dir.write("profiles/rx.toml", "[rx]\nmask_deg = 15\nerror_model = \"../m/rx.toml\"\n");
  const job::Job p = job::read_job(variant(
      dir, "clock_mode =",
      "profile = \"rx\"\nprofiles_file = \"profiles/rx.toml\"\n[integrity]\nalert_limit_m = 40"));
  EXPECT_EQ(p.error_model, dir.file("profiles/../m/rx.toml"));
  // Without a model, or with a budget out of range: the file, the line and the key.
  expect_error(variant(dir, "clock_mode =", "[integrity]\nalert_limit_m = 40"), false, 36,
               "[integrity] needs the receiver's error model");
  expect_error(variant(dir, "clock_mode =", "error_model = \"m.toml\"\n[integrity]\np_sat = 0.9"),
               false, 38, "'integrity.p_sat': must be in [0, 0.5], not 0.9");
  expect_error(variant(dir, "clock_mode =", "error_model = \"m.toml\"\n[integrity]\npfa = 1"),
               false, 38, "unknown key 'integrity.pfa'");
}
