#pragma once
// Receiver-setting flags, one per field of the receiver configuration's field table
// (canyon/receiver/receiver_settings.hpp: --correlator, --spacing, --mask, ...), and
// --receiver-profile. Flags given override the profile's values.

#include <map>
#include <string>

#include "canyon/receiver/receiver_settings.hpp"

namespace CLI {
class App;
}

namespace canyon::cli {

struct ReceiverFlags {
  std::string profile;                      // --receiver-profile; empty: the paper's receiver
  std::map<std::string, std::string> text;  // field key -> the flag's text
  std::map<std::string, bool> switches;     // field key -> a switch flag
  const CLI::App* command = nullptr;

  // The profile's settings with the flags given applied. Throws InputError ("command line") for
  // a bad value, std::invalid_argument for an unknown profile.
  receiver::ReceiverSettings resolve() const;
};

// `envelope_only`: only the correlator and front-end flags (canyon envelope); `profile`: offer
// --receiver-profile.
void add_receiver_flags(CLI::App& command, ReceiverFlags& flags, bool envelope_only, bool profile);

}  // namespace canyon::cli
