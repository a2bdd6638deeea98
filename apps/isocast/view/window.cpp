#include "window.h"

#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include "isocast/error.h"

namespace isocast::cli {
namespace {

std::string glfw_error;  // the last message GLFW reported

void on_glfw_error(int, const char* message) {
  glfw_error = message;
}

[[noreturn]] void no_display(const std::string& what) {
  throw InputError(
      what + " for `isocast view` (GLFW: " + glfw_error +
      "); without a display, render headless with `isocast render --volume ... --out FILE.png` "
      "or `isocast render --view-file VIEW.json` (a view the viewer saved), or run the viewer "
      "under `xvfb-run -a isocast view ...`");
}

}  // namespace

ViewerWindow::ViewerWindow(int width, int height, const std::string& title) {
  glfwSetErrorCallback(on_glfw_error);
  if (!glfwInit()) no_display("no display (DISPLAY unset or cannot be opened)");
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (!window_) {
    glfwTerminate();
    no_display("no window with an OpenGL 3.3 context");
  }
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(1);
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini left in the working folder
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(window_, true);
  ImGui_ImplOpenGL3_Init("#version 330");
}

ViewerWindow::~ViewerWindow() {
  make_current();
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window_);
  glfwTerminate();
}

bool ViewerWindow::should_close() const {
  return glfwWindowShouldClose(window_);
}
void ViewerWindow::close() {
  glfwSetWindowShouldClose(window_, GLFW_TRUE);
}

void ViewerWindow::begin_frame(double wait_s) {
  if (wait_s > 0)
    glfwWaitEventsTimeout(wait_s);
  else
    glfwPollEvents();
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
}

void ViewerWindow::render() {
  ImGui::Render();
  int w = 0, h = 0;
  framebuffer_size(w, h);
  glViewport(0, 0, w, h);
  glClearColor(0, 0, 0, 1);
  glClear(GL_COLOR_BUFFER_BIT);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

void ViewerWindow::swap() {
  glfwSwapBuffers(window_);
}

Image<Rgba8> ViewerWindow::read_back() const {
  int w = 0, h = 0;
  framebuffer_size(w, h);
  Image<Rgba8> bottom_up(w, h);
  glReadBuffer(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, bottom_up.pixels.data());
  Image<Rgba8> out(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      out.at(x, y) = bottom_up.at(x, h - 1 - y);
      out.at(x, y).a = 255;
    }
  return out;
}

void ViewerWindow::framebuffer_size(int& width, int& height) const {
  glfwGetFramebufferSize(window_, &width, &height);
}

std::string ViewerWindow::gl_renderer() const {
  auto text = [](GLenum name) {
    const GLubyte* s = glGetString(name);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
  };
  return text(GL_RENDERER) + ", OpenGL " + text(GL_VERSION);
}

void ViewerWindow::release() const {
  glfwMakeContextCurrent(nullptr);
}
void ViewerWindow::make_current() const {
  glfwMakeContextCurrent(window_);
}

}  // namespace isocast::cli
