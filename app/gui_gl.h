// SPDX-License-Identifier: MIT
#pragma once
// Small OpenGL 3.3 core helpers for the workbench views (GUI thread only): textures from engine
// images, shader programs, an offscreen framebuffer. Functions come from libGL's prototypes.
#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include <cstdint>
#include <filesystem>
#include <vector>

#include "engine/base/result.h"
#include "engine/io/image.h"

namespace seed::gui {

// An RGBA8 texture; (re)allocated when the size changes. Linear filtering unless setNearest.
class Texture {
 public:
  Texture() = default;
  ~Texture();
  Texture(const Texture&) = delete;
  void upload(const Image& image);  // linear rgb clamped to [0,1], alpha 1
  void uploadRgba8(int width, int height, const uint8_t* rgba);
  void clear();  // no texture (id 0) until the next upload
  // Magnification filter: nearest (pixels stay square) or linear.
  void setNearest(bool nearest);
  GLuint id() const { return id_; }
  int width() const { return width_; }
  int height() const { return height_; }
  // Reads the texture back (glGetTexImage) as an engine image: what the view shows.
  Image read() const;

 private:
  GLuint id_ = 0;
  int width_ = 0, height_ = 0;
  bool nearest_ = false;
  std::vector<uint8_t> staging_;
};

// Offscreen colour + depth target.
class Framebuffer {
 public:
  ~Framebuffer();
  void resize(int width, int height);
  void bind() const;  // and sets the viewport
  GLuint colorTexture() const { return color_; }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  GLuint fbo_ = 0, color_ = 0, depth_ = 0;
  int width_ = 0, height_ = 0;
};

// Compiles and links; aborts with the info log on failure (a bug: the sources are ours).
GLuint buildProgram(const char* vertexSource, const char* fragmentSource);

// The default framebuffer's pixels (bottom-up flipped to top-down) as an image file in the
// format of its extension (engine/io/image.h).
Status writeFramebufferImage(int width, int height, const std::filesystem::path& file);

}  // namespace seed::gui
