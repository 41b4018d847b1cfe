#pragma once
// GLSL programs from embedded .glsl files. The driver sees one generated text per stage:
//
//   #version 450 core            <- source string 0, "<defines>"
//   #define INCISE_CLIP 1 ...    <- the variant's block (render/common/feature_key.cpp makes it)
//   #line 100001 1               <- the stage file, source string 1 (line 1 + 1 * 100000)
//   ...  #include "x.glsl"       -> #line <k*100000+1> k, x.glsl's text, #line <next> <parent>
//   ...  // HOOK: name - contract -> the snippet file that fills the hook, same markers
//
// Line numbers carry the file (k * 100000 + line) because Mesa reports source string 0
// for everything; the driver's log ("0:200017(5): error ...") maps back to "ray/clip_analytic.glsl:17(5): error ...".
// Hooks: every `// HOOK: name` line in a stage must be filled by exactly one snippet, every
// snippet given must fill a hook and a hook may appear once: anything else is an error.
#include <functional>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "render/gl/handles.h"

namespace incise::gl {

// Source lookup by file name; nullptr when there is no such file. Default: the embedded table.
using ShaderLookup = std::function<const char*(const std::string& name)>;
ShaderLookup embeddedShaderLookup();

using HookMap = std::map<std::string, std::string>;  // hook name -> snippet file

struct ShaderError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// One stage's generated text and the file behind each GLSL source-string number.
struct ExpandedSource {
  std::string text;
  std::vector<std::string> files;  // files[0] == "<defines>"
};

struct ProgramDesc {
  std::string vertex = "common/fullscreen.vert";
  std::string fragment;
  std::string defines;  // "#define ..." lines, without #version
  HookMap hooks;
  std::string label;  // the variant name, for messages
};

struct ProgramSources {
  ExpandedSource vertex, fragment;
};
// Expands both stages without GL (tests validate these with glslangValidator).
// Throws ShaderError for a missing file, include cycle, #version in a file, or a
// missing, duplicate or unused hook.
ProgramSources composeProgram(const ProgramDesc& desc, const ShaderLookup& lookup = embeddedShaderLookup());

// Rewrites "S:L..." references of a compiler log (Mesa "0:12(5): error", glslang
// "ERROR: 0:12: ...") to "file:L...".
std::string mapShaderLog(const std::string& log, const std::vector<std::string>& files);

class Program {
 public:
  Program() = default;
  // Compiles and links; throws ShaderError with the mapped log on failure.
  static Program build(const ProgramDesc& desc, const ShaderLookup& lookup = embeddedShaderLookup());
  static Program build(const ProgramSources& sources, const std::string& label);

  GLuint id() const { return handle_.id(); }
  explicit operator bool() const { return bool(handle_); }
  void use() const { fn().glUseProgram(handle_.id()); }
  GLint uniform(const char* name) const { return fn().glGetUniformLocation(handle_.id(), name); }
  const ProgramSources& sources() const { return sources_; }

 private:
  ProgramHandle handle_;
  ProgramSources sources_;
};

}  // namespace incise::gl
