// RINEX observation files (2.11 and 3.0x, plain or gzip), read to the end.
#include "canyon/gnss/rinex_obs.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = canyon::fuzz::write_input(data, size, "obs");
  canyon::fuzz::expect_clean_failure([&] {
    canyon::gnss::RinexObsReader reader(path);
    canyon::gnss::ObsEpoch epoch;
    while (reader.next(epoch)) {
    }
  });
  return 0;
}
