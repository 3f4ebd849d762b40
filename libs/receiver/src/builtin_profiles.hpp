#pragma once
// datasets/receiver_profiles.toml compiled in (see CMakeLists.txt).
namespace canyon::receiver {
const char* builtin_profiles_toml();
}
