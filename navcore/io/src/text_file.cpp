// text_file.cpp: whole-file reading for the parsers (C stdio: no exceptions,
// and errno says why an open or a read failed).
#include "text_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

#include <sys/stat.h>

namespace navcore::io::detail {

Status read_text_file(const std::string& path, std::string* out) {
  out->clear();
  struct Closer {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  errno = 0;
  std::unique_ptr<std::FILE, Closer> file(std::fopen(path.c_str(), "rb"));
  if (!file) return Status::invalid(path + ": cannot open (" + std::strerror(errno) + ")");
  // A regular file's size is known up front; pipes and devices are read up to the limit.
  struct stat info {};
  if (::fstat(::fileno(file.get()), &info) == 0 && S_ISREG(info.st_mode)) {
    const auto size = static_cast<std::size_t>(info.st_size);
    if (size > kMaxFileBytes) return Status::invalid(path + ": file too large (over 512 MiB)");
    out->reserve(size);
  }
  char buffer[1 << 16];
  for (;;) {
    const std::size_t got = std::fread(buffer, 1, sizeof buffer, file.get());
    if (got > 0) {
      if (out->size() + got > kMaxFileBytes) {
        out->clear();
        return Status::invalid(path + ": file too large (over 512 MiB)");
      }
      out->append(buffer, got);
    }
    if (got < sizeof buffer) break;
  }
  if (std::ferror(file.get())) {
    const int err = errno;
    out->clear();
    return Status::invalid(path + ": cannot read (" + std::strerror(err) + ")");
  }
  return Status::success();
}

}  // namespace navcore::io::detail
