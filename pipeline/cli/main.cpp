// canyon: predict urban GNSS positioning error and plan drone routes around it.
#include <CLI/CLI.hpp>
#include <iostream>

#include "cli_support.hpp"
#include "command_runner.hpp"
#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"canyon: GNSS urban-canyon error maps and drone route planning", "canyon"};
  app.set_version_flag("--version", std::string("canyon ") + CANYON_VERSION);
  app.require_subcommand(1);
  // Every option's help shows its default (subcommands copy these defaults when made).
  app.option_defaults()->always_capture_default();
  int result = canyon::cli::kExitOk;
  canyon::cli::register_sky(app, result);
  canyon::cli::register_city(app, result);
  canyon::cli::register_probe(app, result);
  canyon::cli::register_envelope(app, result);
  canyon::cli::register_job(app, result);
  canyon::cli::register_map(app, result);
  canyon::cli::register_store(app, result);
  canyon::cli::register_gridbench(app, result);
  canyon::cli::register_plan(app, result);
  canyon::cli::register_sample(app, result);
  canyon::cli::register_report(app, result);
  canyon::cli::register_validate(app, result);
  canyon::cli::register_errormodel(app, result);
  canyon::cli::add_exit_status_help(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return canyon::cli::kExitUsage;
  }
  return result;
}
