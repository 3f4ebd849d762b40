// canyon envelope: the receiver's code multipath error envelope (the paper's Fig. 3).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "command_runner.hpp"
#include "commands.hpp"
#include "receiver_options.hpp"

namespace canyon::cli {
namespace {

struct EnvelopeOptions {
  ReceiverFlags receiver;
  std::string format = "csv";
  double step_chips = 0.005;
};

int run_envelope(const EnvelopeOptions& o) {
  const receiver::ReceiverSettings rx = as_usage("", [&] { return o.receiver.resolve(); });
  const receiver::MultipathEnvelope env(rx.correlator_config(), 1.5, o.step_chips);
  const auto& in = env.in_phase_chips();
  const auto& out = env.out_of_phase_chips();
  if (o.format == "json") {
    nlohmann::ordered_json j;
    j["correlator"] = receiver::to_string(rx.correlator);
    j["spacing_chips"] = rx.spacing_chips;
    j["attenuation_db"] = rx.attenuation_db;
    j["alpha"] = env.config().alpha();
    j["bandwidth_mhz"] = rx.bandwidth_mhz;
    auto& rows = j["envelope"] = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < in.size(); ++i) {
      rows.push_back(
          {{"delay_m", static_cast<double>(i) * env.step_chips() * receiver::kChipLengthM},
           {"error_inphase_m", in[i] * receiver::kChipLengthM},
           {"error_outphase_m", out[i] * receiver::kChipLengthM}});
    }
    std::cout << j.dump(2) << '\n';
    return kExitOk;
  }
  std::printf("delay_m,error_inphase_m,error_outphase_m\n");
  for (std::size_t i = 0; i < in.size(); ++i) {
    std::printf("%.4f,%.4f,%.4f\n",
                static_cast<double>(i) * env.step_chips() * receiver::kChipLengthM,
                in[i] * receiver::kChipLengthM, out[i] * receiver::kChipLengthM);
  }
  return kExitOk;
}

}  // namespace

void register_envelope(CLI::App& app, int& result) {
  auto o = std::make_shared<EnvelopeOptions>();
  CLI::App* c = app.add_subcommand(
      "envelope",
      "Code multipath error envelope of a DLL (in phase and out of phase), 0-1.5 chips");
  add_receiver_flags(*c, o->receiver, true, false);
  c->add_option("--step", o->step_chips, "Delay step [chips]")
      ->check(finite_number() & CLI::Range(0.0001, 0.1));
  c->add_option("--format", o->format, "Output format")->check(CLI::IsMember({"csv", "json"}));
  on_run(c, "canyon envelope", result, [o] { return run_envelope(*o); });
}

}  // namespace canyon::cli
