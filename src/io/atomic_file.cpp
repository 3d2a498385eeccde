#include "io/atomic_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <unistd.h>

#include "core/error.hpp"

namespace gransph {

std::filesystem::path temporary_name(const std::filesystem::path& target) {
  return target.parent_path() / ("." + target.filename().string() + ".tmp" + std::to_string(::getpid()));
}

void write_file_atomically(const std::filesystem::path& target, std::string_view content) {
  const auto tmp = temporary_name(target);
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw Error("cannot write " + target.string() + ": " + std::strerror(errno));
  const bool written = std::fwrite(content.data(), 1, content.size(), f) == content.size();
  const int saved = errno;
  const bool closed = std::fclose(f) == 0;
  if (!written || !closed) {
    std::remove(tmp.c_str());
    throw Error("cannot write " + target.string() + ": " + std::strerror(written ? errno : saved));
  }
  commit_file(tmp, target);
}

void commit_file(const std::filesystem::path& temporary, const std::filesystem::path& target) {
  std::error_code ec;
  std::filesystem::rename(temporary, target, ec);
  if (ec) {
    const std::string why = ec.message();  // before the removal overwrites ec
    std::filesystem::remove(temporary, ec);
    throw Error("cannot write " + target.string() + ": rename failed: " + why);
  }
}

}  // namespace gransph
