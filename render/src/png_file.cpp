#include "png_file.hpp"

#include "io/atomic_file.hpp"

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkUnsignedCharArray.h>

#include <fmt/format.h>

#include <stdexcept>
#include <string_view>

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
  write_file_atomically(path, std::string_view(reinterpret_cast<const char*>(bytes->GetPointer(0)),
                                               static_cast<std::size_t>(bytes->GetNumberOfTuples())));
}

}  // namespace gransph::render
