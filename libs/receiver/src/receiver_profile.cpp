// Receiver profiles from TOML: each table is a profile whose keys are receiver settings
// (receiver_settings.hpp), applied over the defaults.
#include <toml++/toml.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "builtin_profiles.hpp"
#include "canyon/core/error.hpp"
#include "canyon/receiver/receiver_settings.hpp"
#include "canyon/receiver/settings_toml.hpp"

namespace canyon::receiver {

std::vector<SettingValue> settings_from_toml(
    const toml::table& t, const std::string& file,
    const std::function<std::string(const std::string&)>& label,
    const std::vector<std::string>& skip) {
  std::vector<SettingValue> out;
  for (const auto& [k, node] : t) {
    const std::string key(k.str());
    bool skipped = false;
    for (const auto& s : skip) skipped = skipped || s == key;
    if (skipped) continue;
    SettingValue v;
    v.key = key;
    v.line = static_cast<long>(node.source().begin.line);
    if (auto d = node.value<double>(); d && (node.is_floating_point() || node.is_integer())) {
      v.value = *d;
    } else if (auto b = node.value<bool>(); b && node.is_boolean()) {
      v.value = *b;
    } else if (auto s = node.value<std::string>()) {
      v.value = *s;
    } else {
      throw InputError(file, v.line, label(key) + ": expected a number, a string or a boolean");
    }
    out.push_back(std::move(v));
  }
  return out;
}

toml::table parse_toml(const std::string& text, const std::string& source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw InputError(source, static_cast<long>(e.source().begin.line),
                     std::string(e.description()));
  }
}

std::vector<ReceiverProfile> read_profiles(const std::string& text, const std::string& source) {
  const toml::table root = parse_toml(text, source);
  std::vector<ReceiverProfile> out;
  for (const auto& [name_key, node] : root) {
    ReceiverProfile p;
    p.name = std::string(name_key.str());
    const auto label = [&p](const std::string& key) { return "profile '" + p.name + "': " + key; };
    const toml::table* t = node.as_table();
    if (!t)
      throw InputError(source, static_cast<long>(node.source().begin.line),
                       label(p.name) + ": expected a table [NAME]");
    if (const toml::node* d = t->get("description")) {
      const auto s = d->value<std::string>();
      if (!s)
        throw InputError(source, static_cast<long>(d->source().begin.line),
                         label("description") + ": expected a string");
      p.description = *s;
    }
    if (const toml::node* e = t->get("error_model")) {
      const auto s = e->value<std::string>();
      if (!s || s->empty())
        throw InputError(source, static_cast<long>(e->source().begin.line),
                         label("error_model") + ": expected a file name");
      p.error_model = *s;
    }
    apply_settings(p.settings,
                   settings_from_toml(*t, source, label, {"description", "error_model"}), source,
                   label);
    out.push_back(std::move(p));
  }
  return out;
}

std::vector<ReceiverProfile> read_profiles_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open the receiver profiles file");
  std::stringstream text;
  text << in.rdbuf();
  auto profiles = read_profiles(text.str(), path);
  // An error model is named relative to the profiles file.
  for (auto& p : profiles)
    if (!p.error_model.empty() && std::filesystem::path(p.error_model).is_relative())
      p.error_model = (std::filesystem::path(path).parent_path() / p.error_model).string();
  return profiles;
}

const std::vector<ReceiverProfile>& builtin_profiles() {
  static const std::vector<ReceiverProfile> profiles =
      read_profiles(builtin_profiles_toml(), "datasets/receiver_profiles.toml (built in)");
  return profiles;
}

const ReceiverProfile& find_profile(const std::vector<ReceiverProfile>& profiles,
                                    const std::string& name) {
  std::string known;
  for (const auto& p : profiles) {
    if (p.name == name) return p;
    known += (known.empty() ? "" : ", ") + p.name;
  }
  throw std::invalid_argument("unknown receiver profile '" + name + "' (known: " + known + ")");
}

ReceiverSettings resolve_settings(const std::string& profile,
                                  const std::vector<ReceiverProfile>* profiles,
                                  const std::vector<SettingValue>& overrides,
                                  const std::string& file,
                                  const std::function<std::string(const std::string&)>& label) {
  ReceiverSettings s;
  if (!profile.empty())
    s = find_profile(profiles ? *profiles : builtin_profiles(), profile).settings;
  apply_settings(s, overrides, file, label);
  return s;
}

}  // namespace canyon::receiver
