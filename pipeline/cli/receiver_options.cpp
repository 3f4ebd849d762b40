#include "receiver_options.hpp"

#include <CLI/CLI.hpp>

namespace canyon::cli {

receiver::ReceiverConfig ReceiverFlags::to_config() const {
  receiver::ReceiverConfig c;
  c.correlator = receiver::correlator_from_string(correlator);
  c.spacing_chips = spacing_chips;
  c.attenuation_db = attenuation_db;
  c.bandwidth_mhz = bandwidth_mhz;
  c.bound =
      bound == "outphase" ? receiver::EnvelopeBound::OutOfPhase : receiver::EnvelopeBound::InPhase;
  return c;
}

void add_receiver_flags(CLI::App& c, ReceiverFlags& f) {
  c.add_option("--correlator", f.correlator, "DLL discriminator: el (early-minus-late) or strobe")
      ->check(CLI::IsMember({"el", "strobe"}));
  c.add_option("--spacing", f.spacing_chips, "Correlator spacing d [chips] (strobe: d and 2d)")
      ->check(CLI::Range(0.01, 1.0));
  c.add_option("--attenuation-db", f.attenuation_db,
               "Reflection power below the direct signal [dB] (6 dB: amplitude 0.501)")
      ->check(CLI::Range(0.0, 60.0));
  c.add_option("--bandwidth-mhz", f.bandwidth_mhz,
               "Two-sided front-end bandwidth [MHz]; 0 = infinite")
      ->check(CLI::Range(0.0, 1000.0));
  c.add_option("--envelope-bound", f.bound,
               "Envelope used for errors: inphase (upper bound) or outphase")
      ->check(CLI::IsMember({"inphase", "outphase"}));
}

}  // namespace canyon::cli
