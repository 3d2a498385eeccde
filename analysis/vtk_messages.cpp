#include "analysis/vtk_messages.hpp"

#include <vtkLogger.h>
#include <vtkObjectFactory.h>
#include <vtkOutputWindow.h>
#include <vtkSmartPointer.h>

namespace gransph::analysis {
namespace {

class CapturingWindow : public vtkOutputWindow {
 public:
  static CapturingWindow* New();
  vtkTypeMacro(CapturingWindow, vtkOutputWindow)
  void DisplayText(const char*) override {}
  void DisplayErrorText(const char* text) override {
    if (first_error.empty() && text) first_error = text;
  }
  void DisplayWarningText(const char*) override {}
  void DisplayGenericWarningText(const char*) override {}
  std::string first_error;
};
vtkStandardNewMacro(CapturingWindow);

// VTK errors read "ERROR: In /path/file.cxx, line 123\nvtkXMLReader (0x...): message\n\n".
std::string one_line(std::string text) {
  if (auto nl = text.find('\n'); text.rfind("ERROR: In ", 0) == 0 && nl != std::string::npos)
    text.erase(0, nl + 1);
  if (auto colon = text.find("): "); colon != std::string::npos && colon < 60)
    text.erase(0, colon + 3);
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

}  // namespace

struct VtkMessages::Impl {
  vtkSmartPointer<CapturingWindow> window = vtkSmartPointer<CapturingWindow>::New();
  vtkSmartPointer<vtkOutputWindow> previous = vtkOutputWindow::GetInstance();
  vtkLogger::Verbosity previous_stderr = vtkLogger::GetCurrentVerbosityCutoff();
};

// VTK 9 also logs every error to stderr through vtkLogger: silenced while captured.
VtkMessages::VtkMessages() : impl_(new Impl) {
  vtkOutputWindow::SetInstance(impl_->window);
  vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
}

VtkMessages::~VtkMessages() {
  vtkLogger::SetStderrVerbosity(impl_->previous_stderr);
  vtkOutputWindow::SetInstance(impl_->previous);
  delete impl_;
}

void VtkMessages::clear() { impl_->window->first_error.clear(); }

std::string VtkMessages::first_error() const { return one_line(impl_->window->first_error); }

}  // namespace gransph::analysis
