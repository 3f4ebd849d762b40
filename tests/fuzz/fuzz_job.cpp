// Map job files (TOML, every key validated).
#include "fuzz_input.hpp"
#include "job_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = canyon::fuzz::write_input(data, size, "job.toml");
  canyon::fuzz::expect_clean_failure([&] { canyon::job::read_job(path); });
  return 0;
}
