#pragma once
// SHA-256 digests (OpenSSL) for input checksums, raster checksums and work-unit fingerprints.
// Hex output matches `sha256sum`, so an operator can check a file by hand.

#include <cstddef>
#include <memory>
#include <string>
#include <string_view>

namespace canyon {

class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;

  Sha256& update(const void* data, std::size_t size);
  Sha256& update(std::string_view text) { return update(text.data(), text.size()); }
  // Fixed-width little-endian encodings, so a fingerprint does not depend on text formatting.
  Sha256& update_double(double v);
  Sha256& update_int(long long v);
  // Length-prefixed, so ("ab", "c") and ("a", "bc") differ.
  Sha256& update_field(std::string_view text);

  std::string hex();  // finishes the digest; the object must not be updated afterwards

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

std::string sha256_hex(std::string_view data);
// Digest of a whole file; throws InputError naming the file if it cannot be read.
std::string sha256_file(const std::string& path);

}  // namespace canyon
