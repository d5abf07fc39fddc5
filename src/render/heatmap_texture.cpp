#include "render/heatmap_texture.h"

#include <cmath>
#include <cstdint>
#include <map>
#include <memory>

#include "render/draw_damage.h"
#include "render/frame_driver.h"
#include "render/gl.h"
#include "render/shader.h"

namespace qscope::render {
namespace {

// One program per GL context (programs are not shared between OSMesa contexts). The program
// of a destroyed context is dropped without GL calls (its context freed it).
const ShaderProgram& ColormapProgram() {
  static std::map<uint64_t, std::unique_ptr<ShaderProgram>> programs;
  const uint64_t ctx = CurrentContextId();
  auto& program = programs[ctx];
  if (!program) program = std::make_unique<ShaderProgram>("fullscreen.vert", "colormap.frag");
  return *program;
}

}  // namespace

HeatmapTexture::~HeatmapTexture() {
  if (!values_tex_ || context_id_ != CurrentContextId())
    return;  // other context: nothing to free here
  if (fbo_) glDeleteFramebuffers(1, &fbo_);
  if (vao_) glDeleteVertexArrays(1, &vao_);
  GLuint tex[3] = {values_tex_, lut_tex_, out_tex_};
  glDeleteTextures(3, tex);
}

void HeatmapTexture::Update(const std::vector<float>& values, int nx, int ny, double vmin,
                            double vmax, const ColormapTable& lut, bool log_scale) {
  if (nx <= 0 || ny <= 0 || values.size() != static_cast<size_t>(nx) * ny) {
    throw RenderError("heat map: values must hold nx * ny entries");
  }
  const ShaderProgram& program = ColormapProgram();

  // save the state ImGui's backend does not restore itself
  GLint prev_fbo = 0, prev_viewport[4], prev_program = 0, prev_vao = 0, prev_tex = 0,
        prev_active = 0;
  glGetIntegerv(GL_FRAMEBUFFER_BINDING, &prev_fbo);
  glGetIntegerv(GL_VIEWPORT, prev_viewport);
  glGetIntegerv(GL_CURRENT_PROGRAM, &prev_program);
  glGetIntegerv(GL_VERTEX_ARRAY_BINDING, &prev_vao);
  glGetIntegerv(GL_ACTIVE_TEXTURE, &prev_active);
  const GLboolean blend = glIsEnabled(GL_BLEND), scissor = glIsEnabled(GL_SCISSOR_TEST);

  if (context_id_ != CurrentContextId()) values_tex_ = 0;  // objects of another context
  if (!values_tex_) {
    context_id_ = CurrentContextId();
    glGenTextures(1, &values_tex_);
    glGenTextures(1, &lut_tex_);
    glGenTextures(1, &out_tex_);
    glGenFramebuffers(1, &fbo_);
    glGenVertexArrays(1, &vao_);
  }
  glActiveTexture(GL_TEXTURE0);
  glGetIntegerv(GL_TEXTURE_BINDING_2D, &prev_tex);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);

  glBindTexture(GL_TEXTURE_2D, values_tex_);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_R32F, nx, ny, 0, GL_RED, GL_FLOAT, values.data());

  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_2D, lut_tex_);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, 256, 1, 0, GL_RGBA, GL_UNSIGNED_BYTE, lut.data());

  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, out_tex_);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, nx, ny, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, out_tex_, 0);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    glBindFramebuffer(GL_FRAMEBUFFER, prev_fbo);
    throw RenderError("heat map: framebuffer incomplete");
  }
  glViewport(0, 0, nx, ny);
  glDisable(GL_BLEND);
  glDisable(GL_SCISSOR_TEST);
  glUseProgram(program.id());
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, values_tex_);
  glUniform1i(program.Uniform("u_values"), 0);
  glUniform1i(program.Uniform("u_lut"), 1);
  double lo = vmin, hi = vmax;
  if (log_scale) {
    lo = std::log10(vmin);
    hi = std::log10(vmax);
  }
  glUniform1f(program.Uniform("u_lo"), static_cast<float>(lo));
  glUniform1f(program.Uniform("u_hi"), static_cast<float>(hi));
  glUniform1i(program.Uniform("u_log"), log_scale ? 1 : 0);
  glBindVertexArray(vao_);
  glDrawArrays(GL_TRIANGLES, 0, 3);

  glBindFramebuffer(GL_FRAMEBUFFER, prev_fbo);
  glViewport(prev_viewport[0], prev_viewport[1], prev_viewport[2], prev_viewport[3]);
  glUseProgram(prev_program);
  glBindVertexArray(prev_vao);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, prev_tex);
  glActiveTexture(prev_active);
  if (blend) glEnable(GL_BLEND);
  if (scissor) glEnable(GL_SCISSOR_TEST);
  nx_ = nx;
  ny_ = ny;
  NoteTextureContentChanged(texture_id());  // new pixels under the same texture name
}

void* HeatmapTexture::texture_id() const {
  return reinterpret_cast<void*>(static_cast<intptr_t>(out_tex_));
}

}  // namespace qscope::render
