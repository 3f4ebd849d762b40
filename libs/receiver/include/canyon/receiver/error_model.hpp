#pragma once
// A pseudorange error model for integrity: per predicted signal class (los, multipath, nlos),
// elevation bin and predicted C/N0 bin, a Gaussian overbound (receiver/overbound.hpp: sigma and
// the biases below and above) of what a receiver's residuals were in that bin. Fitted from
// `canyon validate --obs` outputs (`canyon errormodel fit`), written and read as TOML with its
// provenance, looked up per signal by protection levels.
//
// Bins with too few residuals to bound take the largest bound among their fitted neighbours
// (the next elevation or C/N0 bin of the same class) and the class's pooled bound: never a
// smaller sigma than the data around them support.

#include <array>
#include <string>
#include <vector>

#include "canyon/core/choices.hpp"
#include "canyon/receiver/protection_level.hpp"

namespace canyon::receiver {

enum class ErrorClass { Los, Multipath, Nlos };
inline constexpr std::array<Choice<ErrorClass>, 3> kErrorClasses{{
    {ErrorClass::Los, "los"},
    {ErrorClass::Multipath, "multipath"},
    {ErrorClass::Nlos, "nlos"},
}};

struct ErrorBin {
  ErrorClass cls = ErrorClass::Los;
  int el_bin = 0, cn0_bin = 0;  // indices into the model's edges
  long n = 0;                   // residuals in the bin
  double sigma_m = 0, bias_lo_m = 0, bias_hi_m = 0;
  // "fit" (its own residuals), "neighbour" (too few: the largest fitted neighbour's or the
  // class's), or "class" (no fitted neighbour: the class's pooled bound).
  std::string source = "fit";
};

struct ErrorModelProvenance {
  std::vector<std::string> recordings;  // the validation folders' observation files
  std::string canyon_version, created_utc, method;
  double confidence = 0.95;
  long min_samples = 30;
};

class ErrorModel {
 public:
  // Bin edges: elevation in degrees (first 0, last 90), predicted C/N0 in dB-Hz (open ends).
  std::vector<double> el_edges_deg = {0, 15, 30, 45, 60, 90};
  std::vector<double> cn0_edges_dbhz = {30, 35, 40, 45};
  std::vector<ErrorBin> bins;  // every (class, el, cn0) once
  ErrorModelProvenance provenance;

  int el_bin(double el_deg) const;
  int cn0_bin(double cn0_dbhz) const;  // NaN or below the first edge: bin 0
  int cn0_bins() const { return static_cast<int>(cn0_edges_dbhz.size()) + 1; }
  int el_bins() const { return static_cast<int>(el_edges_deg.size()) - 1; }
  // The bound for a signal; throws std::out_of_range when the model has no such bin.
  const ErrorBin& bound(ErrorClass cls, double el_deg, double cn0_dbhz) const;

  // TOML. read() throws InputError naming the file and the key.
  static ErrorModel read(const std::string& path);
  std::string to_toml() const;
};

// A signal of a protection level bounded by its bin: the bin's sigma, and the larger of its
// biases (a paired bound's bias below and above enter the projection as one magnitude).
inline IntegritySignal bounded_signal(const ErrorBin& bin, double az_rad, double el_rad,
                                      int system) {
  return {az_rad, el_rad, system, bin.sigma_m,
          bin.bias_lo_m > bin.bias_hi_m ? bin.bias_lo_m : bin.bias_hi_m};
}

struct ResidualSample {
  ErrorClass cls = ErrorClass::Los;
  double el_deg = 0, cn0_dbhz = 0, residual_m = 0;
};

struct ErrorModelFitOptions {
  double confidence = 0.95;
  long min_samples = 30;  // fewer: the bin takes its neighbours' bound
};

ErrorModel fit_error_model(const std::vector<ResidualSample>& samples,
                           const ErrorModelFitOptions& options);

}  // namespace canyon::receiver
