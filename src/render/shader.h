// GLSL programs loaded from shaders/ at run time. Errors name the file and carry the
// compiler's log. Needs a current GL context (a FrameDriver).
#pragma once

#include <string>

namespace qscope::render {

// The shader directory: $QSCOPE_SHADER_DIR, else <source tree>/shaders, else shaders/ next to
// the executable. Throws RenderError listing the candidates when none has the file.
std::string FindShaderFile(const std::string& name);

// A linked vertex + fragment program. Throws RenderError ("shaders/x.frag: missing" or
// "shaders/x.frag: does not compile: <log>") on failure.
class ShaderProgram {
 public:
  ShaderProgram() = default;
  ShaderProgram(const std::string& vertex_file, const std::string& fragment_file);
  ~ShaderProgram();
  ShaderProgram(ShaderProgram&& other) noexcept;
  ShaderProgram& operator=(ShaderProgram&& other) noexcept;
  ShaderProgram(const ShaderProgram&) = delete;
  ShaderProgram& operator=(const ShaderProgram&) = delete;

  unsigned id() const { return program_; }
  int Uniform(const char* name) const;

 private:
  unsigned program_ = 0;
};

// Compiles and links from source text; `label` names the sources in errors.
unsigned CompileProgram(const std::string& vertex_source, const std::string& fragment_source,
                        const std::string& label);

}  // namespace qscope::render
