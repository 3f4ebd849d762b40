#include "command_runner.hpp"

#include <cpl_error.h>

#include <cstdio>
#include <new>

#include "canyon/core/error.hpp"
#include "cli_support.hpp"
#include "stderr_reporter.hpp"

namespace canyon::cli {
namespace {

// GDAL calls this from whichever thread hit the problem; library_message() serialises.
void CPL_STDCALL on_gdal_message(CPLErr level, CPLErrorNum number, const char* text) {
  // Debug lines come only with CPL_DEBUG set: the user asked for GDAL's own debugging output.
  std::string line = level == CE_Debug || level == CE_None ? "GDAL debug: "
                     : level == CE_Warning                 ? "GDAL: "
                                           : "GDAL error " + std::to_string(number) + ": ";
  line += text ? text : "";
  // Warnings and failures alike are warnings: a failure that matters also surfaces as canyon's
  // own error. Debug lines are information.
  library_message(level == CE_Debug ? Severity::Info : Severity::Warning, line);
}

// Installs the handler for the body's duration, and restores what was there after.
class GdalMessages {
 public:
  // fallback_ prints them when the body has no reporter of its own (a newer one takes over).
  explicit GdalMessages(const std::string& program) : fallback_(program, false) {
    previous_ = CPLSetErrorHandler(on_gdal_message);
  }
  ~GdalMessages() { CPLSetErrorHandler(previous_); }
  GdalMessages(const GdalMessages&) = delete;
  GdalMessages& operator=(const GdalMessages&) = delete;

 private:
  StderrReporter fallback_;
  CPLErrorHandler previous_ = nullptr;
};

int report(const std::string& program, const char* what, int status) {
  std::fprintf(stderr, "%s: error: %s\n", program.c_str(), what);
  return status;
}

}  // namespace

int run_command(const std::string& program, const std::function<int()>& body) {
  GdalMessages gdal(program);
  try {
    return body();
  } catch (const UsageError& e) {
    return report(program, e.what(), kExitUsage);
  } catch (const Interrupted& e) {
    return report(program, e.what(), kExitInterrupted);
  } catch (const std::bad_alloc&) {
    return report(program, "out of memory", kExitBadInput);
  } catch (const std::exception& e) {
    return report(program, e.what(), kExitBadInput);
  }
}

void on_run(CLI::App* sub, std::string program, int& result, std::function<int()> body) {
  sub->callback([program = std::move(program), body = std::move(body), &result] {
    result = run_command(program, body);
  });
}

void add_exit_status_help(CLI::App& app) {
  static const std::string kTable =
      "Exit status: 0 done; 1 bad input or data (the message names the file and line); "
      "2 bad usage; 130 interrupted (finished work is kept).";
  for (CLI::App* sub : app.get_subcommands({})) {
    // A subcommand that states its own statuses (what 1 and 2 mean for it) keeps them.
    const std::string footer = sub->get_footer();
    if (footer.find("Exit status") == std::string::npos)
      sub->footer(footer.empty() ? kTable : footer + "\n\n" + kTable);
    add_exit_status_help(*sub);
  }
}

}  // namespace canyon::cli
