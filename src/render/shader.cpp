#include "render/shader.h"

#include <fstream>
#include <sstream>
#include <utility>

#include "render/frame_driver.h"
#include "render/gl.h"
#include "render/paths.h"

namespace qscope::render {

std::string FindShaderFile(const std::string& name) {
  std::vector<std::string> tried;
  std::string path = FindDataFile("shaders", "QSCOPE_SHADER_DIR", name, &tried);
  if (path.empty()) {
    std::string msg = "shaders/" + name + ": missing (looked at";
    for (const auto& t : tried) msg += " " + t;
    throw RenderError(msg + "; set QSCOPE_SHADER_DIR to the shaders/ directory)");
  }
  return path;
}

static std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw RenderError(path + ": cannot read");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

static unsigned CompileStage(GLenum stage, const std::string& source, const std::string& label) {
  const GLuint shader = glCreateShader(stage);
  const char* text = source.c_str();
  glShaderSource(shader, 1, &text, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096] = {};
    glGetShaderInfoLog(shader, sizeof(log), nullptr, log);
    glDeleteShader(shader);
    throw RenderError(label + ": does not compile: " + log);
  }
  return shader;
}

unsigned CompileProgram(const std::string& vertex_source, const std::string& fragment_source,
                        const std::string& label) {
  const size_t plus = label.find('+');
  const std::string vlabel = plus == std::string::npos ? label : label.substr(0, plus);
  const std::string flabel = plus == std::string::npos ? label : label.substr(plus + 1);
  const GLuint vs = CompileStage(GL_VERTEX_SHADER, vertex_source, vlabel);
  GLuint fs = 0;
  try {
    fs = CompileStage(GL_FRAGMENT_SHADER, fragment_source, flabel);
  } catch (...) {
    glDeleteShader(vs);
    throw;
  }
  const GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096] = {};
    glGetProgramInfoLog(program, sizeof(log), nullptr, log);
    glDeleteProgram(program);
    throw RenderError(label + ": does not link: " + log);
  }
  return program;
}

ShaderProgram::ShaderProgram(const std::string& vertex_file, const std::string& fragment_file) {
  const std::string vpath = FindShaderFile(vertex_file);
  const std::string fpath = FindShaderFile(fragment_file);
  program_ = CompileProgram(ReadText(vpath), ReadText(fpath), vpath + "+" + fpath);
}

ShaderProgram::~ShaderProgram() {
  if (program_) glDeleteProgram(program_);
}

ShaderProgram::ShaderProgram(ShaderProgram&& other) noexcept
    : program_(std::exchange(other.program_, 0)) {}

ShaderProgram& ShaderProgram::operator=(ShaderProgram&& other) noexcept {
  if (this != &other) {
    if (program_) glDeleteProgram(program_);
    program_ = std::exchange(other.program_, 0);
  }
  return *this;
}

int ShaderProgram::Uniform(const char* name) const { return glGetUniformLocation(program_, name); }

}  // namespace qscope::render
