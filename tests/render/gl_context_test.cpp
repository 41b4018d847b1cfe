// GL plumbing: contexts, the function table, handles, render targets and readback.
#include <gtest/gtest.h>

#include <cstdlib>
#include <thread>
#include <type_traits>

#include "render/gl/gl_util.h"
#include "tests/support/gl_test_env.h"

namespace incise {
namespace {

static_assert(!std::is_copy_constructible_v<gl::Texture> && !std::is_copy_assignable_v<gl::Texture>);
static_assert(!std::is_copy_constructible_v<gl::ProgramHandle> && std::is_move_constructible_v<gl::ProgramHandle>);
static_assert(!std::is_copy_constructible_v<gl::Framebuffer> && std::is_nothrow_move_assignable_v<gl::Framebuffer>);

// Clears a w x h RGBA32F target to `c` and its top GL row to `top`, reads it back.
ImageRGBA clearAndRead(int w, int h, const float c[4], const float top[4]) {
  const auto& g = gl::fn();
  gl::ColorTarget t = gl::makeColorTarget(w, h);
  gl::ScopedFramebuffer bind(t.fbo.id());
  g.glClearBufferfv(GL_COLOR, 0, c);
  {
    gl::ScopedEnable scissor(GL_SCISSOR_TEST, true);
    g.glScissor(0, h - 1, w, 1);  // GL's last row is the image's top row
    g.glClearBufferfv(GL_COLOR, 0, top);
  }
  gl::checkGlError("clearing the test target");
  return gl::readColor(t);
}

TEST(GlContext, OsmesaGivesGl45CoreOnLlvmpipe) {
  auto ctx = test::makeTestContext(32, 24);
  EXPECT_EQ(ctx->backend(), gl::Backend::OSMesa);
  EXPECT_NE(ctx->renderer().find("llvmpipe"), std::string::npos) << ctx->renderer();
  EXPECT_NE(ctx->version().find("4.5"), std::string::npos) << ctx->version();
  GLint profile = 0;
  gl::fn().glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
  EXPECT_TRUE(profile & GL_CONTEXT_CORE_PROFILE_BIT);
  EXPECT_EQ(ctx->width(), 32);
  EXPECT_EQ(ctx->height(), 24);
  EXPECT_GT(gl::GlFunctions::count(), 150);
  EXPECT_TRUE(ctx->isCurrent());
}

TEST(GlContext, ClearAndReadbackWithTopRowFirst) {
  auto ctx = test::makeTestContext();
  const float c[4] = {0.25f, 0.5f, 0.75f, 1.0f}, top[4] = {1.0f, 0.0f, 0.003f, 0.5f};
  const ImageRGBA img = clearAndRead(7, 5, c, top);
  ASSERT_EQ(img.width, 7);
  ASSERT_EQ(img.height, 5);
  for (int x = 0; x < 7; ++x)
    for (int k = 0; k < 4; ++k) {
      EXPECT_EQ(img.at(x, 0)[k], top[k]) << "top row, x " << x;  // float target: exact
      for (int y = 1; y < 5; ++y) EXPECT_EQ(img.at(x, y)[k], c[k]) << x << "," << y;
    }
}

TEST(GlContext, SwitchingContextsSwitchesFunctionTables) {
  auto a = test::makeTestContext(8, 8);
  EXPECT_EQ(&gl::fn(), &a->functions());
  auto b = test::makeTestContext(8, 8);  // creation makes b current
  EXPECT_EQ(&gl::fn(), &b->functions());
  EXPECT_FALSE(a->isCurrent());

  const float red[4] = {1, 0, 0, 1}, green[4] = {0, 1, 0, 1};
  const ImageRGBA inB = clearAndRead(4, 4, green, green);
  a->makeCurrent();
  EXPECT_EQ(&gl::fn(), &a->functions());
  EXPECT_TRUE(a->isCurrent());
  const ImageRGBA inA = clearAndRead(4, 4, red, red);
  EXPECT_EQ(inA.at(2, 2)[0], 1.0f);
  EXPECT_EQ(inB.at(2, 2)[1], 1.0f);
  b->makeCurrent();
  EXPECT_EQ(&gl::fn(), &b->functions());
  b.reset();  // destroying the current context leaves none current
  EXPECT_THROW(gl::fn(), std::logic_error);
  a->makeCurrent();
  EXPECT_NO_THROW(gl::checkGlError("after switching back"));
}

TEST(GlContext, NoCurrentContextIsALoudError) {
  auto ctx = test::makeTestContext();
  bool threw = false;
  std::thread([&] {
    try {
      gl::fn();
    } catch (const std::logic_error&) {
      threw = true;
    }
  }).join();
  EXPECT_TRUE(threw) << "the table is per thread: another thread has no current context";
}

TEST(GlContext, HandlesAreMoveOnlyOwners) {
  auto ctx = test::makeTestContext();
  gl::Texture a = gl::Texture::create();
  const GLuint id = a.id();
  ASSERT_NE(id, 0u);
  gl::Texture b = std::move(a);
  EXPECT_EQ(a.id(), 0u);
  EXPECT_EQ(b.id(), id);
  gl::fn().glBindTexture(GL_TEXTURE_2D, b.id());
  gl::fn().glBindTexture(GL_TEXTURE_2D, 0);
  EXPECT_EQ(gl::fn().glIsEnabled(GL_BLEND), GL_FALSE);
  {
    gl::ScopedEnable blend(GL_BLEND, true);
    EXPECT_EQ(gl::fn().glIsEnabled(GL_BLEND), GL_TRUE);
  }
  EXPECT_EQ(gl::fn().glIsEnabled(GL_BLEND), GL_FALSE);
  b.reset();
  EXPECT_NO_THROW(gl::checkGlError("deleting a texture"));
}

TEST(GlContext, GlErrorsNameTheOperation) {
  auto ctx = test::makeTestContext();
  gl::fn().glEnable(GL_TEXTURE_2D);  // not a core-profile capability
  try {
    gl::checkGlError("enabling GL_TEXTURE_2D");
    FAIL() << "expected a GlError";
  } catch (const gl::GlError& e) {
    EXPECT_NE(std::string(e.what()).find("enabling GL_TEXTURE_2D: GL_INVALID_ENUM"), std::string::npos) << e.what();
  }
}

TEST(GlContext, EglHeadlessWhereAvailable) {
  if (!gl::backendAvailable(gl::Backend::Egl)) GTEST_SKIP() << "built without EGL";
  std::unique_ptr<gl::GlContext> ctx;
  try {
    ctx = gl::createContext(gl::Backend::Egl, 8, 8);
  } catch (const std::runtime_error& e) {
    GTEST_SKIP() << "no headless EGL here: " << e.what();
  }
  EXPECT_EQ(&gl::fn(), &ctx->functions());
  const float c[4] = {0.1f, 0.2f, 0.3f, 1.0f};
  const ImageRGBA img = clearAndRead(4, 3, c, c);
  EXPECT_FLOAT_EQ(img.at(3, 2)[2], 0.3f);
}

TEST(GlContext, GlfwWindowWhereADisplayExists) {
  if (!gl::backendAvailable(gl::Backend::Glfw)) GTEST_SKIP() << "built without GLFW";
  if (!std::getenv("DISPLAY")) GTEST_SKIP() << "DISPLAY is not set";
  std::unique_ptr<gl::GlContext> win;
  try {
    win = gl::createContext(gl::Backend::Glfw, 32, 32);
  } catch (const std::runtime_error& e) {
    GTEST_SKIP() << e.what();
  }
  auto off = test::makeTestContext();  // OSMesa beside the window, each with its table
  const float c[4] = {0.5f, 0.25f, 0.125f, 1.0f};
  EXPECT_FLOAT_EQ(clearAndRead(4, 4, c, c).at(0, 0)[1], 0.25f);
  win->makeCurrent();
  EXPECT_EQ(&gl::fn(), &win->functions());
  EXPECT_FLOAT_EQ(clearAndRead(4, 4, c, c).at(1, 1)[2], 0.125f);
  win->swapBuffers();
}

}  // namespace
}  // namespace incise
