#pragma once
// Receiver settings written in a TOML table: a profile, or a map job's [receiver] table. Only
// code that parses TOML itself (toml++) includes this header.

#include <toml++/toml.h>

#include <functional>
#include <string>
#include <vector>

#include "canyon/receiver/receiver_settings.hpp"

namespace canyon::receiver {

// `text` parsed as TOML; a syntax error throws InputError naming `source` and the line.
toml::table parse_toml(const std::string& text, const std::string& source);

// The entries of `table` as setting values (keys in `skip` left out). Throws InputError for a
// value that is neither a number, a string nor a boolean.
std::vector<SettingValue> settings_from_toml(
    const toml::table& table, const std::string& file,
    const std::function<std::string(const std::string&)>& label,
    const std::vector<std::string>& skip);

}  // namespace canyon::receiver
