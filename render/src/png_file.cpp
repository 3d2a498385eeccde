#include "png_file.hpp"

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkUnsignedCharArray.h>

#include <fmt/format.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <unistd.h>

namespace fs = std::filesystem;

namespace gransph::render {

void write_png(vtkImageData* image, const fs::path& path, int compression) {
  vtkNew<vtkPNGWriter> writer;
  writer->SetInputData(image);
  writer->SetCompressionLevel(compression);
  writer->WriteToMemoryOn();
  writer->Write();
  vtkUnsignedCharArray* bytes = writer->GetResult();
  if (!bytes || bytes->GetNumberOfTuples() == 0)
    throw std::runtime_error(fmt::format("{}: cannot encode the PNG", path.string()));

  fs::path tmp = path;
  tmp += fmt::format(".tmp{}", ::getpid());
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f)
    throw std::runtime_error(fmt::format("{}: cannot write ({})", tmp.string(), std::strerror(errno)));
  const size_t n = static_cast<size_t>(bytes->GetNumberOfTuples());
  bool ok = std::fwrite(bytes->GetPointer(0), 1, n, f) == n;
  int err = errno;
  if (std::fclose(f) != 0 && ok) ok = false, err = errno;
  if (!ok) {
    std::remove(tmp.c_str());
    throw std::runtime_error(fmt::format("{}: cannot write ({})", path.string(), std::strerror(err)));
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw std::runtime_error(fmt::format("{}: cannot rename into place ({})", path.string(), ec.message()));
  }
}

}  // namespace gransph::render
