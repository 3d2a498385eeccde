// Writing a picture as a PNG file, whole or not at all.
#pragma once

#include <filesystem>

class vtkImageData;

namespace gransph::render {

// Encodes `image` as PNG (zlib level `compression`, 0..9) and writes it to `path` whole or not at
// all (io/atomic_file). Throws std::runtime_error naming the file on failure.
void write_png(vtkImageData* image, const std::filesystem::path& path, int compression);

}  // namespace gransph::render
