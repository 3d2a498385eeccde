#include "ffmpeg.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace gransph::render {

bool ffmpeg_on_path() {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');)
    if (!dir.empty() && ::access((fs::path(dir) / "ffmpeg").c_str(), X_OK) == 0) return true;
  return false;
}

void write_mp4(const std::vector<fs::path>& pngs, const fs::path& mp4, int fps) {
  auto fail = [&](const std::string& what) {
    throw std::runtime_error(fmt::format("{}: {}", mp4.string(), what));
  };
  // ffmpeg's %06d pattern wants consecutive numbers; --every N leaves gaps, so number links.
  const fs::path links = mp4.parent_path() / fmt::format(".{}.frames{}", mp4.stem().string(), ::getpid());
  const fs::path tmp = mp4.parent_path() / fmt::format(".{}.tmp{}.mp4", mp4.stem().string(), ::getpid());
  std::error_code ec;
  fs::remove_all(links, ec);
  fs::create_directories(links, ec);
  if (ec) fail("cannot make the folder " + links.string() + " (" + ec.message() + ")");
  for (size_t i = 0; i < pngs.size(); ++i) {
    fs::create_symlink(fs::absolute(pngs[i]), links / fmt::format("frame_{:06d}.png", i), ec);
    if (ec) fail("cannot link the frames (" + ec.message() + ")");
  }

  const std::string pattern = (links / "frame_%06d.png").string();
  const std::string rate = std::to_string(fps);
  const std::string out = tmp.string();
  const char* argv[] = {"ffmpeg", "-nostdin", "-hide_banner", "-loglevel", "error", "-y",
                        "-framerate", rate.c_str(), "-i", pattern.c_str(),
                        "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2",  // H.264 4:2:0 wants even sizes
                        "-c:v", "libx264", "-pix_fmt", "yuv420p", "-f", "mp4", out.c_str(), nullptr};
  int status = -1;
  if (pid_t pid = ::fork(); pid == 0) {
    ::execvp("ffmpeg", const_cast<char* const*>(argv));
    ::_exit(127);
  } else if (pid > 0) {
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
  }
  fs::remove_all(links, ec);
  if (!(WIFEXITED(status) && WEXITSTATUS(status) == 0)) {
    fs::remove(tmp, ec);
    fail(fmt::format("ffmpeg failed (exit status {})", WIFEXITED(status) ? WEXITSTATUS(status) : -1));
  }
  fs::rename(tmp, mp4, ec);
  if (ec) fail("cannot rename into place (" + ec.message() + ")");
}

}  // namespace gransph::render
