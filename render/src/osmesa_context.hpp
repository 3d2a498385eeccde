// An OSMesa (software, off-screen) OpenGL context, current on this thread while it lives.
// VTK draws into it through a vtkGenericOpenGLRenderWindow (see scene.cpp).
#pragma once

#include <memory>
#include <string>
#include <vector>

class vtkGenericOpenGLRenderWindow;

namespace gransph::render {

class OSMesaContext {
 public:
  OSMesaContext(int width, int height);  // throws std::runtime_error
  ~OSMesaContext();
  OSMesaContext(const OSMesaContext&) = delete;
  OSMesaContext& operator=(const OSMesaContext&) = delete;

  void make_current();
  std::string gl_version() const;  // e.g. "4.5 (Core Profile) Mesa 22.3.6"

 private:
  void* context_ = nullptr;  // OSMesaContext
  int width_, height_;
  std::vector<unsigned char> buffer_;  // the default framebuffer (RGBA8)
};

// Makes `window` draw into the current OSMesa context: VTK neither creates nor owns it (no X
// anywhere), no multisampling, no frame blit.
void adopt_current_context(vtkGenericOpenGLRenderWindow& window, int width, int height);

}  // namespace gransph::render
