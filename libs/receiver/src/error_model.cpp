#include "canyon/receiver/error_model.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "canyon/core/error.hpp"
#include "canyon/receiver/overbound.hpp"
#include "canyon/receiver/settings_toml.hpp"

namespace canyon::receiver {
namespace {

std::string cn0_label(const ErrorModel& m, int b) {
  const auto& e = m.cn0_edges_dbhz;
  std::ostringstream s;
  if (b == 0)
    s << "< " << e.front();
  else if (b == static_cast<int>(e.size()))
    s << ">= " << e.back();
  else
    s << e[static_cast<std::size_t>(b - 1)] << " - " << e[static_cast<std::size_t>(b)];
  return s.str();
}

// The larger of two bounds, component by component (a bin that takes its neighbours' bound).
void widen(ErrorBin& b, const ErrorBin& other) {
  b.sigma_m = std::max(b.sigma_m, other.sigma_m);
  b.bias_lo_m = std::max(b.bias_lo_m, other.bias_lo_m);
  b.bias_hi_m = std::max(b.bias_hi_m, other.bias_hi_m);
}

// Metres in the file: rounded up to the millimetre (never a narrower bound than fitted).
double mm_up(double m) {
  return std::ceil(m * 1000.0 - 1e-9) / 1000.0;
}

ErrorBin from_overbound(ErrorClass cls, int el, int cn0, const Overbound& o) {
  ErrorBin b;
  b.cls = cls, b.el_bin = el, b.cn0_bin = cn0, b.n = o.n;
  b.sigma_m = o.sigma_m, b.bias_lo_m = o.bias_lo_m, b.bias_hi_m = o.bias_hi_m;
  return b;
}

}  // namespace

int ErrorModel::el_bin(double el_deg) const {
  int b = 0;
  while (b + 1 < el_bins() && el_deg >= el_edges_deg[static_cast<std::size_t>(b + 1)]) ++b;
  return b;
}

int ErrorModel::cn0_bin(double cn0_dbhz) const {
  if (!std::isfinite(cn0_dbhz)) return 0;
  int b = 0;
  while (b < static_cast<int>(cn0_edges_dbhz.size()) &&
         cn0_dbhz >= cn0_edges_dbhz[static_cast<std::size_t>(b)])
    ++b;
  return b;
}

const ErrorBin& ErrorModel::bound(ErrorClass cls, double el_deg, double cn0_dbhz) const {
  const int e = el_bin(el_deg), c = cn0_bin(cn0_dbhz);
  // Bins as fit_error_model and read() order them (class, elevation, C/N0): found by index,
  // else by search (a model edited by hand).
  const auto k = static_cast<std::size_t>((static_cast<int>(cls) * el_bins() + e) * cn0_bins() + c);
  if (k < bins.size() && bins[k].cls == cls && bins[k].el_bin == e && bins[k].cn0_bin == c)
    return bins[k];
  for (const ErrorBin& b : bins)
    if (b.cls == cls && b.el_bin == e && b.cn0_bin == c) return b;
  throw std::out_of_range("the error model has no bin for this signal");
}

ErrorModel fit_error_model(const std::vector<ResidualSample>& samples,
                           const ErrorModelFitOptions& o) {
  ErrorModel m;
  m.provenance.confidence = o.confidence;
  m.provenance.min_samples = o.min_samples;
  std::map<std::tuple<int, int, int>, std::vector<double>> by_bin;
  std::map<int, std::vector<double>> by_class;
  for (const ResidualSample& s : samples) {
    if (!std::isfinite(s.residual_m) || !std::isfinite(s.el_deg)) continue;
    const int c = static_cast<int>(s.cls);
    by_bin[{c, m.el_bin(s.el_deg), m.cn0_bin(s.cn0_dbhz)}].push_back(s.residual_m);
    by_class[c].push_back(s.residual_m);
  }
  // Each class's pooled bound; a class with too few residuals takes the widest other class's.
  std::map<int, ErrorBin> pooled;
  ErrorBin widest;
  bool any = false;
  for (const auto& [c, x] : by_class) {
    if (static_cast<long>(x.size()) < o.min_samples) continue;
    const auto cls = static_cast<ErrorClass>(c);
    pooled[c] =
        from_overbound(cls, -1, -1, fit_overbound(x, {o.confidence, cls == ErrorClass::Nlos}));
    if (!any) widest = pooled[c];
    widen(widest, pooled[c]);
    any = true;
  }
  if (!any)
    throw std::invalid_argument(
        "too few residuals to fit an error model: every class has fewer "
        "than " +
        std::to_string(o.min_samples));
  for (const auto& choice : kErrorClasses) {
    const int c = static_cast<int>(choice.value);
    if (!pooled.count(c)) pooled[c] = widest;
  }
  // The bins with enough residuals, then the others from their neighbours.
  std::map<std::tuple<int, int, int>, ErrorBin> fitted;
  for (const auto& [key, x] : by_bin) {
    const auto [c, e, k] = key;
    if (static_cast<long>(x.size()) < o.min_samples) continue;
    const auto cls = static_cast<ErrorClass>(c);
    fitted[key] =
        from_overbound(cls, e, k, fit_overbound(x, {o.confidence, cls == ErrorClass::Nlos}));
  }
  for (const auto& choice : kErrorClasses) {
    const int c = static_cast<int>(choice.value);
    for (int e = 0; e < m.el_bins(); ++e) {
      for (int k = 0; k < m.cn0_bins(); ++k) {
        if (const auto it = fitted.find({c, e, k}); it != fitted.end()) {
          m.bins.push_back(it->second);
          continue;
        }
        ErrorBin b = pooled[c];
        b.cls = choice.value, b.el_bin = e, b.cn0_bin = k;
        const auto own = by_bin.find({c, e, k});
        b.n = own == by_bin.end() ? 0 : static_cast<long>(own->second.size());
        b.source = "class";
        for (const auto& [de, dk] :
             {std::pair{-1, 0}, std::pair{1, 0}, std::pair{0, -1}, std::pair{0, 1}}) {
          if (const auto nb = fitted.find({c, e + de, k + dk}); nb != fitted.end()) {
            widen(b, nb->second);
            b.source = "neighbour";
          }
        }
        // Its own few residuals count too: never a bound narrower than they ask.
        if (b.n >= 2)
          widen(b, from_overbound(choice.value, e, k,
                                  fit_overbound(own->second,
                                                {o.confidence, choice.value == ErrorClass::Nlos})));
        m.bins.push_back(b);
      }
    }
  }
  m.provenance.method =
      "Gaussian CDF overbound (DeCleene 2000) of each tail's 95 % Clopper-Pearson envelope, "
      "paired with a bias (Rife 2004): the median's offset plus the centre's sampling margin; "
      "nlos bins one-sided (bias above only). Bins with fewer than min_samples residuals: the "
      "largest of their own, their fitted neighbours' and their class's pooled bound.";
  return m;
}

std::string ErrorModel::to_toml() const {
  toml::table root;
  toml::array recordings;
  for (const auto& r : provenance.recordings) recordings.push_back(r);
  root.insert("provenance", toml::table{{"recordings", recordings},
                                        {"canyon_version", provenance.canyon_version},
                                        {"created_utc", provenance.created_utc},
                                        {"method", provenance.method},
                                        {"confidence", provenance.confidence},
                                        {"min_samples", provenance.min_samples}});
  toml::array el, cn0;
  for (double v : el_edges_deg) el.push_back(v);
  for (double v : cn0_edges_dbhz) cn0.push_back(v);
  root.insert("edges", toml::table{{"elevation_deg", el}, {"cn0_dbhz", cn0}});
  toml::array list;
  for (const ErrorBin& b : bins) {
    std::ostringstream elev;
    elev << el_edges_deg[static_cast<std::size_t>(b.el_bin)] << " - "
         << el_edges_deg[static_cast<std::size_t>(b.el_bin + 1)];
    list.push_back(toml::table{{"class", std::string(spelling(kErrorClasses, b.cls))},
                               {"el_bin", b.el_bin},
                               {"cn0_bin", b.cn0_bin},
                               {"elevation_deg", elev.str()},
                               {"cn0_dbhz", cn0_label(*this, b.cn0_bin)},
                               {"n", b.n},
                               {"sigma_m", mm_up(b.sigma_m)},
                               {"bias_lo_m", mm_up(b.bias_lo_m)},
                               {"bias_hi_m", mm_up(b.bias_hi_m)},
                               {"source", b.source}});
  }
  root.insert("bin", list);
  std::ostringstream out;
  out << "# canyon error model (canyon errormodel fit): Gaussian overbounds of pseudorange\n"
         "# residuals per predicted class, elevation bin and predicted C/N0 bin.\n"
      << root << '\n';
  return out.str();
}

ErrorModel ErrorModel::read(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot read the error model");
  std::stringstream text;
  text << in.rdbuf();
  const toml::table root = parse_toml(text.str(), path);
  const auto fail = [&](const toml::node* n, const std::string& what) -> void {
    throw InputError(path, n ? static_cast<long>(n->source().begin.line) : 0, what);
  };
  ErrorModel m;
  m.bins.clear();
  const auto numbers = [&](const toml::node* n, const char* key) {
    std::vector<double> v;
    const toml::array* a = n ? n->as_array() : nullptr;
    if (!a) fail(n, std::string("edges.") + key + ": expected an array of numbers");
    for (const auto& e : *a) {
      const auto x = e.value<double>();
      if (!x) fail(&e, std::string("edges.") + key + ": expected numbers");
      if (!v.empty() && !(*x > v.back())) fail(&e, std::string("edges.") + key + ": must increase");
      v.push_back(*x);
    }
    return v;
  };
  m.el_edges_deg = numbers(root.at_path("edges.elevation_deg").node(), "elevation_deg");
  m.cn0_edges_dbhz = numbers(root.at_path("edges.cn0_dbhz").node(), "cn0_dbhz");
  if (m.el_edges_deg.size() < 2) fail(nullptr, "edges.elevation_deg: at least two edges");
  const toml::array* list = root["bin"].as_array();
  if (!list) fail(nullptr, "no [[bin]] tables");
  for (const auto& node : *list) {
    const toml::table* t = node.as_table();
    if (!t) fail(&node, "[[bin]]: expected a table");
    ErrorBin b;
    const auto cls = (*t)["class"].value<std::string>();
    const auto parsed = cls ? parse_choice(kErrorClasses, *cls) : std::nullopt;
    if (!parsed) fail(t, "[[bin]] class: " + expected_choices(kErrorClasses));
    b.cls = *parsed;
    b.el_bin = (*t)["el_bin"].value_or(-1);
    b.cn0_bin = (*t)["cn0_bin"].value_or(-1);
    if (b.el_bin < 0 || b.el_bin >= m.el_bins() || b.cn0_bin < 0 || b.cn0_bin >= m.cn0_bins())
      fail(t, "[[bin]]: el_bin or cn0_bin outside the edges");
    b.n = (*t)["n"].value_or(0L);
    b.sigma_m = (*t)["sigma_m"].value_or(NAN);
    b.bias_lo_m = (*t)["bias_lo_m"].value_or(NAN);
    b.bias_hi_m = (*t)["bias_hi_m"].value_or(NAN);
    b.source = (*t)["source"].value_or(std::string("fit"));
    if (!(b.sigma_m > 0) || !(b.bias_lo_m >= 0) || !(b.bias_hi_m >= 0) ||
        !std::isfinite(b.sigma_m + b.bias_lo_m + b.bias_hi_m))
      fail(t, "[[bin]]: sigma_m must be > 0 and the biases >= 0, all finite");
    m.bins.push_back(b);
  }
  // Every (class, elevation, C/N0) bin once: a lookup never falls through.
  for (const auto& c : kErrorClasses)
    for (int e = 0; e < m.el_bins(); ++e)
      for (int k = 0; k < m.cn0_bins(); ++k) {
        const long count = std::count_if(m.bins.begin(), m.bins.end(), [&](const ErrorBin& b) {
          return b.cls == c.value && b.el_bin == e && b.cn0_bin == k;
        });
        if (count != 1)
          fail(nullptr, "bin " + std::string(c.text) + " el_bin " + std::to_string(e) +
                            " cn0_bin " + std::to_string(k) +
                            (count ? " given twice" : " missing"));
      }
  const toml::table* p = root["provenance"].as_table();
  if (p) {
    if (const toml::array* r = (*p)["recordings"].as_array())
      for (const auto& e : *r) m.provenance.recordings.push_back(e.value_or(std::string()));
    m.provenance.canyon_version = (*p)["canyon_version"].value_or(std::string());
    m.provenance.created_utc = (*p)["created_utc"].value_or(std::string());
    m.provenance.method = (*p)["method"].value_or(std::string());
    m.provenance.confidence = (*p)["confidence"].value_or(0.95);
    m.provenance.min_samples = (*p)["min_samples"].value_or(30L);
  }
  return m;
}

}  // namespace canyon::receiver
