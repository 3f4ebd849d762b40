#include "canyon/receiver/receiver_profile.hpp"

#include <toml++/toml.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "builtin_profiles.hpp"

namespace canyon::receiver {

SignalTreatment signal_treatment_from_string(const std::string& name) {
  if (name == "use_all") return SignalTreatment::UseAll;
  if (name == "cn0") return SignalTreatment::Cn0Mask;
  if (name == "raim") return SignalTreatment::Raim;
  throw std::invalid_argument("unknown signal treatment '" + name +
                              "' (expected use_all, cn0 or raim)");
}

const char* to_string(SignalTreatment t) {
  switch (t) {
    case SignalTreatment::UseAll:
      return "use_all";
    case SignalTreatment::Cn0Mask:
      return "cn0";
    case SignalTreatment::Raim:
      return "raim";
  }
  return "?";
}

double signal_cn0_dbhz(const Cn0Model& m, double el, double range_m, bool reflection_only,
                       double attenuation_db) {
  constexpr double kZenithRangeM = 20.2e6;  // GPS orbit altitude: range at zenith
  return m.zenith_dbhz - m.horizon_loss_db * (1.0 - std::sin(std::max(0.0, el))) -
         20.0 * std::log10(range_m / kZenithRangeM) - (reflection_only ? attenuation_db : 0.0);
}

double with_error_floor(double error_m, double floor_m) {
  return std::hypot(error_m, floor_m);
}

namespace {

// Regularised upper incomplete gamma Q(a, x): a series for P = 1 - Q below a + 1, Lentz's
// continued fraction above (both to 1e-15 relative).
double gamma_q(double a, double x) {
  if (x <= 0) return 1.0;
  const double log_prefix = a * std::log(x) - x - std::lgamma(a);
  if (x < a + 1) {
    double term = 1.0 / a, sum = term;
    for (int n = 1; n < 1000 && std::abs(term) > 1e-16 * std::abs(sum); ++n) {
      term *= x / (a + n);
      sum += term;
    }
    return 1.0 - sum * std::exp(log_prefix);
  }
  constexpr double tiny = 1e-300;
  double b = x + 1 - a, c = 1 / tiny, d = 1 / b, f = d;
  for (int i = 1; i < 1000; ++i) {
    const double an = -i * (i - a);
    b += 2;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1 / d;
    const double delta = d * c;
    f *= delta;
    if (std::abs(delta - 1) < 1e-16) break;
  }
  return std::exp(log_prefix) * f;
}

}  // namespace

double chi2_threshold(double p, int dof) {
  if (dof < 1 || !(p > 0 && p < 1)) throw std::invalid_argument("chi2_threshold: bad arguments");
  // P(chi2_k > x) = Q(k/2, x/2), decreasing in x: bisection.
  double lo = 0, hi = 10.0 * dof + 100;
  while (gamma_q(0.5 * dof, 0.5 * hi) > p) hi *= 2;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (gamma_q(0.5 * dof, 0.5 * mid) > p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

namespace {

[[noreturn]] void fail(const std::string& source, const std::string& profile,
                       const toml::node* node, const std::string& key, const std::string& what) {
  std::ostringstream o;
  o << source;
  if (node && node->source().begin.line) o << ":" << node->source().begin.line;
  o << ": profile '" << profile << "': " << key << ": " << what;
  throw std::invalid_argument(o.str());
}

}  // namespace

std::vector<ReceiverProfile> read_profiles(const std::string& text, const std::string& source) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream o;
    o << source << ":" << e.source().begin.line << ": " << e.description();
    throw std::invalid_argument(o.str());
  }
  static const char* kKeys[] = {
      "description",   "correlator",    "spacing_chips",   "bandwidth_mhz",   "attenuation_db",
      "mask_deg",      "error_floor_m", "signals",         "cn0_zenith_dbhz", "cn0_horizon_loss_db",
      "cn0_mask_dbhz", "raim_sigma_m",  "raim_false_alarm"};
  std::vector<ReceiverProfile> out;
  for (const auto& [name_key, node] : root) {
    const std::string name(name_key.str());
    const toml::table* t = node.as_table();
    if (!t) fail(source, name, &node, name, "expected a table [NAME]");
    for (const auto& [k, v] : *t) {
      bool known = false;
      for (const char* kk : kKeys) known = known || k.str() == kk;
      if (!known) fail(source, name, &v, std::string(k.str()), "unknown key");
    }
    const auto number = [&](const char* key, double fallback, double lo, double hi) {
      const toml::node* v = t->get(key);
      if (!v) return fallback;
      const auto d = v->value<double>();
      if (!d) fail(source, name, v, key, "expected a number");
      if (!(*d >= lo && *d <= hi)) {
        fail(source, name, v, key,
             "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
      }
      return *d;
    };
    const auto text_of = [&](const char* key, const std::string& fallback) {
      const toml::node* v = t->get(key);
      if (!v) return fallback;
      const auto s = v->value<std::string>();
      if (!s) fail(source, name, v, key, "expected a string");
      return *s;
    };
    ReceiverProfile p;
    p.name = name;
    p.description = text_of("description", "");
    try {
      p.correlator.correlator = correlator_from_string(text_of("correlator", "strobe"));
    } catch (const std::exception& e) {
      fail(source, name, t->get("correlator"), "correlator", e.what());
    }
    p.correlator.spacing_chips = number("spacing_chips", 0.2, 1e-3, 1.0);
    p.correlator.bandwidth_mhz = number("bandwidth_mhz", 0.0, 0.0, 1000.0);
    p.correlator.attenuation_db = number("attenuation_db", 6.0, 0.0, 60.0);
    p.mask_deg = number("mask_deg", 10.0, 0.0, 89.0);
    p.error_floor_m = number("error_floor_m", 0.0, 0.0, 1000.0);
    try {
      p.signals = signal_treatment_from_string(text_of("signals", "use_all"));
    } catch (const std::exception& e) {
      fail(source, name, t->get("signals"), "signals", e.what());
    }
    p.cn0.zenith_dbhz = number("cn0_zenith_dbhz", 45.0, 0.0, 80.0);
    p.cn0.horizon_loss_db = number("cn0_horizon_loss_db", 10.0, 0.0, 40.0);
    p.cn0.mask_dbhz = number("cn0_mask_dbhz", 0.0, 0.0, 80.0);
    p.raim.sigma_m = number("raim_sigma_m", 3.0, 1e-3, 1000.0);
    p.raim.false_alarm = number("raim_false_alarm", 1e-3, 1e-12, 0.5);
    out.push_back(std::move(p));
  }
  return out;
}

const std::vector<ReceiverProfile>& builtin_profiles() {
  static const std::vector<ReceiverProfile> profiles =
      read_profiles(builtin_profiles_toml(), "datasets/receiver_profiles.toml (built in)");
  return profiles;
}

const ReceiverProfile& find_profile(const std::vector<ReceiverProfile>& profiles,
                                    const std::string& name) {
  std::string known;
  for (const auto& p : profiles) {
    if (p.name == name) return p;
    known += (known.empty() ? "" : ", ") + p.name;
  }
  throw std::invalid_argument("unknown receiver profile '" + name + "' (known: " + known + ")");
}

}  // namespace canyon::receiver
