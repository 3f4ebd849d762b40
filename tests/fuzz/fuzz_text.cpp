// In-memory text parsers: building height attributes ("17.5", "17.5 m", sentinels) and
// receiver profile files (TOML).
#include <string>

#include "canyon/city/height_text.hpp"
#include "canyon/receiver/receiver_settings.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto h = canyon::city::parse_height_text(text);
  // A height, when one is returned, is a plausible one.
  if (h && !(*h > 0 && *h <= canyon::city::kMaxPlausibleHeightM)) std::abort();
  canyon::fuzz::expect_clean_failure([&] { canyon::receiver::read_profiles(text, "fuzz.toml"); });
  return 0;
}
