#pragma once
// The GL function table. Every GL entry point the project calls is listed once below and
// loaded through the current context's GetProcAddress, never linked: an OSMesa context and
// a GLX/EGL context can live in one executable only if no gl* symbol is called directly.
//
//   const auto& g = gl::fn();   // the table of the current context (set by makeCurrent)
//   g.glClear(GL_COLOR_BUFFER_BIT);
//
// <GL/glcorearb.h> gives the PFN typedefs; GL_GLEXT_PROTOTYPES stays undefined so no
// prototype can be called by accident.
#include <functional>
#include <string>
#include <vector>

#ifdef GL_GLEXT_PROTOTYPES
#error "GL_GLEXT_PROTOTYPES must not be defined: call GL through incise::gl::fn()"
#endif
#include <GL/glcorearb.h>

namespace incise::gl {

// X(name, PFN type) for every entry point used (GL 4.5 core).
#define INCISE_GL_FUNCTIONS(X)                                     \
  X(glGetError, PFNGLGETERRORPROC)                                 \
  X(glGetString, PFNGLGETSTRINGPROC)                               \
  X(glGetStringi, PFNGLGETSTRINGIPROC)                             \
  X(glGetIntegerv, PFNGLGETINTEGERVPROC)                           \
  X(glGetFloatv, PFNGLGETFLOATVPROC)                               \
  X(glGetBooleanv, PFNGLGETBOOLEANVPROC)                           \
  X(glGetInteger64v, PFNGLGETINTEGER64VPROC)                       \
  X(glFinish, PFNGLFINISHPROC)                                     \
  X(glFlush, PFNGLFLUSHPROC)                                       \
  X(glEnable, PFNGLENABLEPROC)                                     \
  X(glDisable, PFNGLDISABLEPROC)                                   \
  X(glIsEnabled, PFNGLISENABLEDPROC)                               \
  X(glEnablei, PFNGLENABLEIPROC)                                   \
  X(glDisablei, PFNGLDISABLEIPROC)                                 \
  X(glViewport, PFNGLVIEWPORTPROC)                                 \
  X(glScissor, PFNGLSCISSORPROC)                                   \
  X(glClearColor, PFNGLCLEARCOLORPROC)                             \
  X(glClearDepth, PFNGLCLEARDEPTHPROC)                             \
  X(glClearDepthf, PFNGLCLEARDEPTHFPROC)                           \
  X(glClearStencil, PFNGLCLEARSTENCILPROC)                         \
  X(glClear, PFNGLCLEARPROC)                                       \
  X(glClearBufferfv, PFNGLCLEARBUFFERFVPROC)                       \
  X(glClearBufferiv, PFNGLCLEARBUFFERIVPROC)                       \
  X(glClearBufferuiv, PFNGLCLEARBUFFERUIVPROC)                     \
  X(glClearBufferfi, PFNGLCLEARBUFFERFIPROC)                       \
  X(glColorMask, PFNGLCOLORMASKPROC)                               \
  X(glDepthMask, PFNGLDEPTHMASKPROC)                               \
  X(glStencilMask, PFNGLSTENCILMASKPROC)                           \
  X(glBlendFunc, PFNGLBLENDFUNCPROC)                               \
  X(glBlendFuncSeparate, PFNGLBLENDFUNCSEPARATEPROC)               \
  X(glBlendEquation, PFNGLBLENDEQUATIONPROC)                       \
  X(glBlendEquationSeparate, PFNGLBLENDEQUATIONSEPARATEPROC)       \
  X(glBlendColor, PFNGLBLENDCOLORPROC)                             \
  X(glBlendFunci, PFNGLBLENDFUNCIPROC)                             \
  X(glDepthFunc, PFNGLDEPTHFUNCPROC)                               \
  X(glDepthRange, PFNGLDEPTHRANGEPROC)                             \
  X(glDepthRangef, PFNGLDEPTHRANGEFPROC)                           \
  X(glClipControl, PFNGLCLIPCONTROLPROC)                           \
  X(glPolygonOffset, PFNGLPOLYGONOFFSETPROC)                       \
  X(glPolygonMode, PFNGLPOLYGONMODEPROC)                           \
  X(glCullFace, PFNGLCULLFACEPROC)                                 \
  X(glFrontFace, PFNGLFRONTFACEPROC)                               \
  X(glStencilFunc, PFNGLSTENCILFUNCPROC)                           \
  X(glStencilOp, PFNGLSTENCILOPPROC)                               \
  X(glStencilFuncSeparate, PFNGLSTENCILFUNCSEPARATEPROC)           \
  X(glStencilOpSeparate, PFNGLSTENCILOPSEPARATEPROC)               \
  X(glPixelStorei, PFNGLPIXELSTOREIPROC)                           \
  X(glReadPixels, PFNGLREADPIXELSPROC)                             \
  X(glReadBuffer, PFNGLREADBUFFERPROC)                             \
  X(glDrawBuffer, PFNGLDRAWBUFFERPROC)                             \
  X(glDrawBuffers, PFNGLDRAWBUFFERSPROC)                           \
  X(glGenTextures, PFNGLGENTEXTURESPROC)                           \
  X(glDeleteTextures, PFNGLDELETETEXTURESPROC)                     \
  X(glBindTexture, PFNGLBINDTEXTUREPROC)                           \
  X(glActiveTexture, PFNGLACTIVETEXTUREPROC)                       \
  X(glTexImage1D, PFNGLTEXIMAGE1DPROC)                             \
  X(glTexImage2D, PFNGLTEXIMAGE2DPROC)                             \
  X(glTexImage3D, PFNGLTEXIMAGE3DPROC)                             \
  X(glTexSubImage1D, PFNGLTEXSUBIMAGE1DPROC)                       \
  X(glTexSubImage2D, PFNGLTEXSUBIMAGE2DPROC)                       \
  X(glTexSubImage3D, PFNGLTEXSUBIMAGE3DPROC)                       \
  X(glTexParameteri, PFNGLTEXPARAMETERIPROC)                       \
  X(glTexParameterf, PFNGLTEXPARAMETERFPROC)                       \
  X(glTexParameterfv, PFNGLTEXPARAMETERFVPROC)                     \
  X(glTexStorage1D, PFNGLTEXSTORAGE1DPROC)                         \
  X(glTexStorage2D, PFNGLTEXSTORAGE2DPROC)                         \
  X(glTexStorage3D, PFNGLTEXSTORAGE3DPROC)                         \
  X(glGenerateMipmap, PFNGLGENERATEMIPMAPPROC)                     \
  X(glGetTexImage, PFNGLGETTEXIMAGEPROC)                           \
  X(glGetTexLevelParameteriv, PFNGLGETTEXLEVELPARAMETERIVPROC)     \
  X(glBindImageTexture, PFNGLBINDIMAGETEXTUREPROC)                 \
  X(glCopyTexSubImage2D, PFNGLCOPYTEXSUBIMAGE2DPROC)               \
  X(glGenSamplers, PFNGLGENSAMPLERSPROC)                           \
  X(glDeleteSamplers, PFNGLDELETESAMPLERSPROC)                     \
  X(glBindSampler, PFNGLBINDSAMPLERPROC)                           \
  X(glSamplerParameteri, PFNGLSAMPLERPARAMETERIPROC)               \
  X(glSamplerParameterf, PFNGLSAMPLERPARAMETERFPROC)               \
  X(glGenFramebuffers, PFNGLGENFRAMEBUFFERSPROC)                   \
  X(glDeleteFramebuffers, PFNGLDELETEFRAMEBUFFERSPROC)             \
  X(glBindFramebuffer, PFNGLBINDFRAMEBUFFERPROC)                   \
  X(glFramebufferTexture, PFNGLFRAMEBUFFERTEXTUREPROC)             \
  X(glFramebufferTexture2D, PFNGLFRAMEBUFFERTEXTURE2DPROC)         \
  X(glFramebufferTextureLayer, PFNGLFRAMEBUFFERTEXTURELAYERPROC)   \
  X(glFramebufferRenderbuffer, PFNGLFRAMEBUFFERRENDERBUFFERPROC)   \
  X(glCheckFramebufferStatus, PFNGLCHECKFRAMEBUFFERSTATUSPROC)     \
  X(glBlitFramebuffer, PFNGLBLITFRAMEBUFFERPROC)                   \
  X(glGenRenderbuffers, PFNGLGENRENDERBUFFERSPROC)                 \
  X(glDeleteRenderbuffers, PFNGLDELETERENDERBUFFERSPROC)           \
  X(glBindRenderbuffer, PFNGLBINDRENDERBUFFERPROC)                 \
  X(glRenderbufferStorage, PFNGLRENDERBUFFERSTORAGEPROC)           \
  X(glGenBuffers, PFNGLGENBUFFERSPROC)                             \
  X(glDeleteBuffers, PFNGLDELETEBUFFERSPROC)                       \
  X(glBindBuffer, PFNGLBINDBUFFERPROC)                             \
  X(glBindBufferBase, PFNGLBINDBUFFERBASEPROC)                     \
  X(glBindBufferRange, PFNGLBINDBUFFERRANGEPROC)                   \
  X(glBufferData, PFNGLBUFFERDATAPROC)                             \
  X(glBufferSubData, PFNGLBUFFERSUBDATAPROC)                       \
  X(glGetBufferSubData, PFNGLGETBUFFERSUBDATAPROC)                 \
  X(glMapBufferRange, PFNGLMAPBUFFERRANGEPROC)                     \
  X(glUnmapBuffer, PFNGLUNMAPBUFFERPROC)                           \
  X(glGenVertexArrays, PFNGLGENVERTEXARRAYSPROC)                   \
  X(glDeleteVertexArrays, PFNGLDELETEVERTEXARRAYSPROC)             \
  X(glBindVertexArray, PFNGLBINDVERTEXARRAYPROC)                   \
  X(glEnableVertexAttribArray, PFNGLENABLEVERTEXATTRIBARRAYPROC)   \
  X(glDisableVertexAttribArray, PFNGLDISABLEVERTEXATTRIBARRAYPROC) \
  X(glVertexAttribPointer, PFNGLVERTEXATTRIBPOINTERPROC)           \
  X(glVertexAttribIPointer, PFNGLVERTEXATTRIBIPOINTERPROC)         \
  X(glCreateShader, PFNGLCREATESHADERPROC)                         \
  X(glDeleteShader, PFNGLDELETESHADERPROC)                         \
  X(glShaderSource, PFNGLSHADERSOURCEPROC)                         \
  X(glCompileShader, PFNGLCOMPILESHADERPROC)                       \
  X(glGetShaderiv, PFNGLGETSHADERIVPROC)                           \
  X(glGetShaderInfoLog, PFNGLGETSHADERINFOLOGPROC)                 \
  X(glCreateProgram, PFNGLCREATEPROGRAMPROC)                       \
  X(glDeleteProgram, PFNGLDELETEPROGRAMPROC)                       \
  X(glAttachShader, PFNGLATTACHSHADERPROC)                         \
  X(glDetachShader, PFNGLDETACHSHADERPROC)                         \
  X(glLinkProgram, PFNGLLINKPROGRAMPROC)                           \
  X(glUseProgram, PFNGLUSEPROGRAMPROC)                             \
  X(glGetProgramiv, PFNGLGETPROGRAMIVPROC)                         \
  X(glGetProgramInfoLog, PFNGLGETPROGRAMINFOLOGPROC)               \
  X(glValidateProgram, PFNGLVALIDATEPROGRAMPROC)                   \
  X(glGetUniformLocation, PFNGLGETUNIFORMLOCATIONPROC)             \
  X(glGetUniformBlockIndex, PFNGLGETUNIFORMBLOCKINDEXPROC)         \
  X(glUniformBlockBinding, PFNGLUNIFORMBLOCKBINDINGPROC)           \
  X(glGetAttribLocation, PFNGLGETATTRIBLOCATIONPROC)               \
  X(glBindAttribLocation, PFNGLBINDATTRIBLOCATIONPROC)             \
  X(glUniform1i, PFNGLUNIFORM1IPROC)                               \
  X(glUniform2i, PFNGLUNIFORM2IPROC)                               \
  X(glUniform3i, PFNGLUNIFORM3IPROC)                               \
  X(glUniform4i, PFNGLUNIFORM4IPROC)                               \
  X(glUniform1f, PFNGLUNIFORM1FPROC)                               \
  X(glUniform2f, PFNGLUNIFORM2FPROC)                               \
  X(glUniform3f, PFNGLUNIFORM3FPROC)                               \
  X(glUniform4f, PFNGLUNIFORM4FPROC)                               \
  X(glUniform1iv, PFNGLUNIFORM1IVPROC)                             \
  X(glUniform1fv, PFNGLUNIFORM1FVPROC)                             \
  X(glUniform2fv, PFNGLUNIFORM2FVPROC)                             \
  X(glUniform3fv, PFNGLUNIFORM3FVPROC)                             \
  X(glUniform4fv, PFNGLUNIFORM4FVPROC)                             \
  X(glUniformMatrix3fv, PFNGLUNIFORMMATRIX3FVPROC)                 \
  X(glUniformMatrix4fv, PFNGLUNIFORMMATRIX4FVPROC)                 \
  X(glDrawArrays, PFNGLDRAWARRAYSPROC)                             \
  X(glDrawElements, PFNGLDRAWELEMENTSPROC)                         \
  X(glDrawArraysInstanced, PFNGLDRAWARRAYSINSTANCEDPROC)           \
  X(glDrawElementsInstanced, PFNGLDRAWELEMENTSINSTANCEDPROC)       \
  X(glDispatchCompute, PFNGLDISPATCHCOMPUTEPROC)                   \
  X(glMemoryBarrier, PFNGLMEMORYBARRIERPROC)                       \
  X(glGenQueries, PFNGLGENQUERIESPROC)                             \
  X(glDeleteQueries, PFNGLDELETEQUERIESPROC)                       \
  X(glBeginQuery, PFNGLBEGINQUERYPROC)                             \
  X(glEndQuery, PFNGLENDQUERYPROC)                                 \
  X(glQueryCounter, PFNGLQUERYCOUNTERPROC)                         \
  X(glGetQueryObjectiv, PFNGLGETQUERYOBJECTIVPROC)                 \
  X(glGetQueryObjectuiv, PFNGLGETQUERYOBJECTUIVPROC)               \
  X(glGetQueryObjecti64v, PFNGLGETQUERYOBJECTI64VPROC)             \
  X(glGetQueryObjectui64v, PFNGLGETQUERYOBJECTUI64VPROC)           \
  X(glFenceSync, PFNGLFENCESYNCPROC)                               \
  X(glDeleteSync, PFNGLDELETESYNCPROC)                             \
  X(glClientWaitSync, PFNGLCLIENTWAITSYNCPROC)

struct GlFunctions {
#define INCISE_GL_DECLARE(name, type) type name = nullptr;
  INCISE_GL_FUNCTIONS(INCISE_GL_DECLARE)
#undef INCISE_GL_DECLARE

  using ProcLoader = std::function<void*(const char* name)>;
  // Loads every entry point; throws std::runtime_error naming the ones the context lacks.
  void load(const ProcLoader& getProcAddress);
  // Number of entry points in the list (for tests and diagnostics).
  static int count();
};

// The table of the context current on this thread; throws std::logic_error when no
// context made itself current through GlContext::makeCurrent.
const GlFunctions& fn();
// Set by GlContext::makeCurrent / release (nullptr: none current).
void setCurrentFunctions(const GlFunctions* table);
const GlFunctions* currentFunctions();

}  // namespace incise::gl
