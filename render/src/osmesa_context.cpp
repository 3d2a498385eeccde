// The OSMesa context, and the GLX shim that lets Debian's GLX-built GLEW (used by VTK) work on it.
//
// Debian's GLEW looks every GL entry point up through glXGetProcAddressARB and insists on a
// non-null glXGetCurrentDisplay(). With no X server both fail, so this file defines those few
// GLX functions itself; the dynamic linker binds GLEW to them because the executable exports
// them (see render/CMakeLists.txt). They live in this file, not a separate one, so that any
// program that creates a context also links the shim. This takes over GLX for the whole process:
// keep it in the renderer only.
#include "osmesa_context.hpp"

#include <vtkGenericOpenGLRenderWindow.h>

#include <GL/osmesa.h>

#include <cstring>
#include <stdexcept>

namespace {

using GLXProc = void (*)();
int dummy_display = 0;  // a non-null "Display*" for GLEW; never dereferenced

}  // namespace

extern "C" {

void* glXGetCurrentDisplay() { return &dummy_display; }

int glXQueryVersion(void*, int* major, int* minor) {
  if (major) *major = 1;
  if (minor) *minor = 4;
  return 1;
}

const char* glXGetClientString(void*, int) { return ""; }

GLXProc glXGetProcAddressARB(const unsigned char* name) {
  const char* n = reinterpret_cast<const char*>(name);
  if (std::strcmp(n, "glXGetCurrentDisplay") == 0)
    return reinterpret_cast<GLXProc>(&glXGetCurrentDisplay);
  if (std::strcmp(n, "glXQueryVersion") == 0) return reinterpret_cast<GLXProc>(&glXQueryVersion);
  if (std::strcmp(n, "glXGetClientString") == 0)
    return reinterpret_cast<GLXProc>(&glXGetClientString);
  if (std::strncmp(n, "glX", 3) == 0) return nullptr;  // no other GLX here
  return reinterpret_cast<GLXProc>(OSMesaGetProcAddress(n));
}

GLXProc glXGetProcAddress(const unsigned char* name) { return glXGetProcAddressARB(name); }

}  // extern "C"

namespace gransph::render {

OSMesaContext::OSMesaContext(int width, int height)
    : width_(width), height_(height), buffer_(static_cast<size_t>(width) * height * 4) {
  const int attribs[] = {OSMESA_FORMAT,        OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,    24,
                         OSMESA_STENCIL_BITS,  8,
                         OSMESA_PROFILE,       OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION, 3,
                         OSMESA_CONTEXT_MINOR_VERSION, 2,
                         0};
  context_ = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!context_)
    throw std::runtime_error("OSMesa: cannot create an OpenGL 3.2 core context (libOSMesa too old?)");
  make_current();
}

OSMesaContext::~OSMesaContext() {
  if (context_) OSMesaDestroyContext(static_cast<::OSMesaContext>(context_));
}

void OSMesaContext::make_current() {
  if (!OSMesaMakeCurrent(static_cast<::OSMesaContext>(context_), buffer_.data(), GL_UNSIGNED_BYTE,
                         width_, height_))
    throw std::runtime_error("OSMesa: cannot make the context current");
}

std::string OSMesaContext::gl_version() const {
  using GetString = const unsigned char* (*)(unsigned int);
  auto get = reinterpret_cast<GetString>(OSMesaGetProcAddress("glGetString"));
  const unsigned char* v = get ? get(0x1F02 /* GL_VERSION */) : nullptr;
  return v ? reinterpret_cast<const char*>(v) : "unknown";
}

void adopt_current_context(vtkGenericOpenGLRenderWindow& window, int width, int height) {
  window.SetOwnContext(false);
  window.SetSize(width, height);
  window.SetMultiSamples(0);
  window.SetFrameBlitModeToNoBlit();
  window.SetIsCurrent(true);
  window.SetMapped(true);
  window.SetReadyForRendering(true);
}

}  // namespace gransph::render
