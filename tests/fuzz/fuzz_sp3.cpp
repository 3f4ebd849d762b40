// SP3 precise orbits (the reference the orbit tests compare against).
#include "canyon/gnss/sp3.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = canyon::fuzz::write_input(data, size, "sp3");
  canyon::fuzz::expect_clean_failure([&] { canyon::gnss::read_sp3(path); });
  return 0;
}
