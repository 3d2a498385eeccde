// Joining a PNG sequence into an H.264 mp4 with the ffmpeg program, when there is one.
#pragma once

#include <filesystem>
#include <vector>

namespace gransph::render {

// True if an executable `ffmpeg` is on PATH.
bool ffmpeg_on_path();

// Writes `mp4` (whole or not at all) from `pngs`, in order, at `fps` frames per second.
// Throws std::runtime_error naming the mp4 if ffmpeg fails.
void write_mp4(const std::vector<std::filesystem::path>& pngs, const std::filesystem::path& mp4,
               int fps);

}  // namespace gransph::render
