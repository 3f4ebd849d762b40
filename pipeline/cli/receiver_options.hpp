#pragma once
// Receiver-model flags shared by `canyon envelope`, `canyon probe` and (later) the map stage.

#include <string>

#include "canyon/receiver/envelope.hpp"

namespace CLI {
class App;
}

namespace canyon::cli {

struct ReceiverFlags {
  std::string correlator = "strobe";
  double spacing_chips = 0.2;
  double attenuation_db = 6.0;
  double bandwidth_mhz = 0.0;
  std::string bound = "inphase";

  receiver::ReceiverConfig to_config() const;
};

void add_receiver_flags(CLI::App& command, ReceiverFlags& flags);

}  // namespace canyon::cli
