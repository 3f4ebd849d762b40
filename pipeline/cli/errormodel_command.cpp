// canyon errormodel fit: a pseudorange error model for protection levels, overbounding the
// residuals of `canyon validate --obs` recordings per predicted class, elevation and C/N0.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <map>

#include "canyon/receiver/error_model.hpp"
#include "canyon/store/durable_file.hpp"
#include "canyon/store/output_folder.hpp"
#include "canyon/store/store_types.hpp"
#include "cli_support.hpp"
#include "command_runner.hpp"
#include "commands.hpp"
#include "error_model_inputs.hpp"

namespace canyon::cli {
namespace {

struct FitFlags {
  std::vector<std::string> validation;
  std::string out;
  double confidence = 0.95;
  long min_samples = 30;
};

int run_fit(const FitFlags& f) {
  // The model is one file: it must not replace a file it is fitted from.
  std::vector<std::string> inputs;
  for (const std::string& dir : f.validation)
    inputs.insert(inputs.end(), {dir + "/satellites.csv", dir + "/summary.json"});
  store::check_outputs_spare_inputs({f.out}, inputs);
  const validate::ErrorModelInputs in = validate::error_model_inputs(f.validation);
  receiver::ErrorModel m = receiver::fit_error_model(in.samples, {f.confidence, f.min_samples});
  m.provenance.recordings = in.recordings;
  m.provenance.canyon_version = CANYON_VERSION;
  m.provenance.created_utc = store::utc_now_iso8601();
  store::write_file_durably(f.out, m.to_toml());
  std::printf(
      "residuals      %ld tracked signal-epochs with a residual of %ld rows; %ld in no "
      "usable predicted class (blocked, diffracted) left out\n",
      in.tracked, in.rows, in.unmodelled);
  std::printf("%-10s %6s %6s %9s %6s %10s %10s\n", "class", "fit", "neigh.", "class-wide", "n",
              "sigma min", "sigma max");
  for (const auto& c : receiver::kErrorClasses) {
    std::map<std::string, int> by_source;
    long n = 0;
    double lo = 1e300, hi = 0;
    for (const auto& b : m.bins) {
      if (b.cls != c.value) continue;
      ++by_source[b.source];
      n += b.n;
      lo = std::min(lo, b.sigma_m), hi = std::max(hi, b.sigma_m);
    }
    std::printf("%-10s %6d %6d %9d %6ld %8.2f m %8.2f m\n", std::string(c.text).c_str(),
                by_source["fit"], by_source["neighbour"], by_source["class"], n, lo, hi);
  }
  std::printf("written        %s\n", f.out.c_str());
  return kExitOk;
}

}  // namespace

void register_errormodel(CLI::App& app, int& result) {
  CLI::App* em = app.add_subcommand("errormodel", "Pseudorange error models for integrity");
  em->require_subcommand(1);
  auto f = std::make_shared<FitFlags>();
  CLI::App* fit = em->add_subcommand(
      "fit",
      "Gaussian overbounds of measured residuals (canyon validate --obs outputs) per predicted "
      "class, elevation and C/N0 bin, as a TOML error model");
  fit->add_option("--validation", f->validation,
                  "canyon validate --obs output folders (satellites.csv, summary.json)")
      ->required();
  fit->add_option("--out", f->out, "The error model to write (TOML)")->required();
  fit->add_option("--confidence", f->confidence,
                  "Confidence of each tail probability's upper limit (Clopper-Pearson)")
      ->check(finite_number() & CLI::Range(0.5, 0.999999));
  fit->add_option("--min-samples", f->min_samples,
                  "Bins with fewer residuals take their neighbours' (wider) bound")
      ->check(CLI::Range(2L, 1000000L));
  on_run(fit, "canyon errormodel fit", result, [f] { return run_fit(*f); });
}

}  // namespace canyon::cli
