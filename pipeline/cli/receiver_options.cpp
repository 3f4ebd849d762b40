#include "receiver_options.hpp"

#include <CLI/CLI.hpp>

namespace canyon::cli {

receiver::ReceiverSettings ReceiverFlags::resolve() const {
  std::vector<receiver::SettingValue> given;
  for (const auto& f : receiver::receiver_fields()) {
    if (f.flag.empty() || !command) continue;
    const CLI::Option* option = command->get_option_no_throw(f.flag);
    if (!option || option->count() == 0) continue;  // not offered by this command, or not given
    receiver::SettingValue v;
    v.key = f.key;
    v.from_text = true;
    if (f.kind == receiver::SettingField::Kind::Switch)
      v.value = switches.at(f.key);
    else
      v.value = text.at(f.key);
    given.push_back(std::move(v));
  }
  const auto label = [](const std::string& key) { return receiver::find_field(key)->flag; };
  return receiver::resolve_settings(profile, nullptr, given, "command line", label);
}

void add_receiver_flags(CLI::App& c, ReceiverFlags& flags, bool envelope_only, bool profile) {
  flags.command = &c;
  const receiver::ReceiverSettings defaults;
  for (const auto& f : receiver::receiver_fields()) {
    if (f.flag.empty() || (envelope_only && !f.envelope)) continue;
    if (f.kind == receiver::SettingField::Kind::Switch) {
      c.add_flag(f.flag, flags.switches[f.key], f.help);
    } else {
      c.add_option(f.flag, flags.text[f.key],
                   f.help + " (" + f.range_text() + "; default " + f.value_text(defaults) + ")");
    }
  }
  if (profile) {
    std::string names;
    for (const auto& p : receiver::builtin_profiles())
      names += (names.empty() ? "" : ", ") + p.name;
    c.add_option("--receiver-profile", flags.profile,
                 "Named receiver profile (" + names +
                     "; datasets/receiver_profiles.toml): every receiver setting; flags given "
                     "override it");
  }
}

}  // namespace canyon::cli
