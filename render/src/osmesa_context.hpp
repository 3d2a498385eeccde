// An OSMesa (software, off-screen) OpenGL context, current on this thread while it lives.
// VTK draws into it through a vtkGenericOpenGLRenderWindow (see scene.cpp).
#pragma once

#include <memory>
#include <string>
#include <vector>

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

}  // namespace gransph::render
