#pragma once
// Every file gransph writes (the solver, the analysis, the renderer) is complete or absent: write to a temporary name beside it, check
// every write, then rename over the target (atomic on POSIX file systems).
#include <filesystem>
#include <string_view>

namespace gransph {

// A temporary name in the same folder as `target` (same file system, so rename is atomic).
std::filesystem::path temporary_name(const std::filesystem::path& target);

// Writes `content` to `target` atomically; throws Error naming the file on any failure.
void write_file_atomically(const std::filesystem::path& target, std::string_view content);

// Renames a finished temporary file over `target`; throws Error naming both on failure.
void commit_file(const std::filesystem::path& temporary, const std::filesystem::path& target);

}  // namespace gransph
