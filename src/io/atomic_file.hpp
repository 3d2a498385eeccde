#pragma once
// Every file gransph writes is complete or absent: write to a temporary name beside it, check
// every write, then rename over the target (atomic on POSIX file systems).
#include <filesystem>
#include <string>

namespace gransph {

// A temporary name in the same folder as `target` (same file system, so rename is atomic).
std::filesystem::path temporary_name(const std::filesystem::path& target);

// Writes `content` to `target` atomically; throws Error naming the file on any failure.
void write_file_atomically(const std::filesystem::path& target, const std::string& content);

// Renames a finished temporary file over `target`; throws Error naming both on failure.
void commit_file(const std::filesystem::path& temporary, const std::filesystem::path& target);

}  // namespace gransph
