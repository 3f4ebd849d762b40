#include "canyon/core/reporter.hpp"

namespace canyon {
namespace {
class NullReporter final : public Reporter {
 public:
  void message(Severity, std::string_view) override {}
  bool progress(const ProgressUpdate&) override { return true; }
};
}  // namespace

Reporter& null_reporter() {
  static NullReporter r;
  return r;
}

}  // namespace canyon
