// The viewer's window: GLFW with an OpenGL 3.3 core context, and Dear ImGui on it through the
// glfw and opengl3 backends that Debian's libimgui-dev ships.
#pragma once

#include <string>

#include "isocast/image.h"

struct GLFWwindow;

namespace isocast::cli {

class ViewerWindow {
 public:
  // Throws InputError when there is no display (or no GL context for a window), with a message
  // that points to the headless commands.
  ViewerWindow(int width, int height, const std::string& title);
  ~ViewerWindow();
  ViewerWindow(const ViewerWindow&) = delete;
  ViewerWindow& operator=(const ViewerWindow&) = delete;

  bool should_close() const;
  void close();
  // Polls events (or waits up to `wait_s` for one, when the viewer is idle) and starts an ImGui
  // frame.
  void begin_frame(double wait_s);
  // Draws ImGui's frame (the image is in its background draw list) to the back buffer.
  void render();
  void swap();
  // The back buffer as drawn by render(), row 0 at the top, alpha 255.
  Image<Rgba8> read_back() const;
  void framebuffer_size(int& width, int& height) const;
  std::string gl_renderer() const;  // the window context's GL_RENDERER and GL_VERSION

  // The headless renderer's EGL context must not meet this one on the same thread (libglvnd
  // refuses a second API's context): release() before rendering, make_current() after.
  void release() const;
  void make_current() const;

 private:
  GLFWwindow* window_ = nullptr;
};

}  // namespace isocast::cli
