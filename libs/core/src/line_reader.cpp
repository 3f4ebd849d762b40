#include "canyon/core/line_reader.hpp"

#include <zlib.h>

#include <cerrno>
#include <cstring>
#include <vector>

#include "canyon/core/error.hpp"

namespace canyon {

struct LineReader::Impl {
  gzFile file = nullptr;
  std::vector<char> buffer = std::vector<char>(64 * 1024);
  int size = 0;
  int pos = 0;
  bool eof = false;
};

LineReader::LineReader(std::string path) : impl_(std::make_unique<Impl>()), path_(std::move(path)) {
  impl_->file = gzopen(path_.c_str(), "rb");
  if (impl_->file == nullptr) {
    throw InputError(path_, 0, std::string("cannot open: ") + std::strerror(errno));
  }
}

LineReader::~LineReader() {
  if (impl_ && impl_->file) gzclose(impl_->file);
}

bool LineReader::next(std::string& line) {
  line.clear();
  bool got_any = false;
  for (;;) {
    if (impl_->pos >= impl_->size) {
      if (impl_->eof) break;
      impl_->size =
          gzread(impl_->file, impl_->buffer.data(), static_cast<unsigned>(impl_->buffer.size()));
      impl_->pos = 0;
      if (impl_->size < 0) {
        int code = 0;
        const char* message = gzerror(impl_->file, &code);
        throw InputError(path_, line_number_ + 1,
                         std::string("read error: ") + (message ? message : "unknown"));
      }
      if (impl_->size == 0) {
        // gzread returns 0 both at a clean end and on a truncated gzip stream; zlib tells them
        // apart by Z_BUF_ERROR ("unexpected end of file"), as `gzip -t` does.
        int code = 0;
        const char* message = gzerror(impl_->file, &code);
        if (code == Z_BUF_ERROR) {
          throw InputError(path_, line_number_ + 1,
                           "truncated gzip file (unexpected end of file): the file was cut short, "
                           "e.g. by an interrupted download");
        }
        if (code != Z_OK) {
          throw InputError(path_, line_number_ + 1,
                           std::string("decompression error: ") + (message ? message : ""));
        }
        impl_->eof = true;
        break;
      }
    }
    got_any = true;
    const char* begin = impl_->buffer.data() + impl_->pos;
    const char* end = impl_->buffer.data() + impl_->size;
    const char* newline = static_cast<const char*>(std::memchr(begin, '\n', end - begin));
    const char* stop = newline ? newline : end;
    line.append(begin, stop);
    impl_->pos = static_cast<int>(stop - impl_->buffer.data()) + (newline ? 1 : 0);
    if (newline) break;
  }
  if (!got_any && line.empty()) return false;
  ++line_number_;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line.find('\0') != std::string::npos) fail("binary data (NUL byte) in a text file");
  return true;
}

void LineReader::fail(const std::string& problem) const {
  throw InputError(path_, line_number_, problem);
}

std::string read_head(const std::string& path, std::size_t max_bytes) {
  gzFile file = gzopen(path.c_str(), "rb");
  if (file == nullptr) {
    throw InputError(path, 0, std::string("cannot open: ") + std::strerror(errno));
  }
  std::string out(max_bytes, '\0');
  int n = gzread(file, out.data(), static_cast<unsigned>(max_bytes));
  gzclose(file);
  if (n < 0) throw InputError(path, 0, "read error");
  out.resize(static_cast<std::size_t>(n));
  return out;
}

}  // namespace canyon
