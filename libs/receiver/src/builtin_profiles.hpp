#pragma once
// datasets/receiver_profiles.toml and datasets/antenna_patterns.toml compiled in (see
// CMakeLists.txt).
namespace canyon::receiver {
const char* builtin_profiles_toml();
const char* builtin_antennas_toml();
}  // namespace canyon::receiver
