#pragma once
// Registration of each subcommand on the CLI11 app. Each returns the exit code through `result`.

namespace CLI {
class App;
}

namespace canyon::cli {

void register_sky(CLI::App& app, int& result);
void register_city(CLI::App& app, int& result);
void register_probe(CLI::App& app, int& result);
void register_envelope(CLI::App& app, int& result);
void register_job(CLI::App& app, int& result);
void register_map(CLI::App& app, int& result);
void register_store(CLI::App& app, int& result);
void register_gridbench(CLI::App& app, int& result);
void register_plan(CLI::App& app, int& result);
void register_sample(CLI::App& app, int& result);
void register_report(CLI::App& app, int& result);
void register_validate(CLI::App& app, int& result);
void register_errormodel(CLI::App& app, int& result);

}  // namespace canyon::cli
