// The headless EGL context: it starts here (Mesa), reports its path, gives desktop GL >= 1.5,
// and a second context coming and going leaves the shared one usable.
#include <gtest/gtest.h>

#include <cstdio>
#include <stdexcept>
#include <string>

#include <GL/gl.h>

#include "twin/cell_model.h"
#include "tests/render/skip_without_egl.h"
#include "twin/render/egl_context.h"
#include "twin/render/offscreen_renderer.h"

namespace twinpick::render {
namespace {

TEST(EglContext, SharedContextIsCurrentWithDesktopGl) {
  SKIP_WITHOUT_EGL();
  EglContext& egl = EglContext::Shared();
  EXPECT_TRUE(egl.IsCurrent());
  const std::string& path = egl.Path();
  const bool known = path.rfind("device ", 0) == 0 || path == "surfaceless" || path == "default";
  EXPECT_TRUE(known) << path;
  // GL_VERSION of the current context: desktop GL (not "OpenGL ES"), >= 1.5.
  const char* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  ASSERT_NE(version, nullptr);
  EXPECT_EQ(std::string(version).find("OpenGL ES"), std::string::npos) << version;
  int major = 0, minor = 0;
  ASSERT_EQ(std::sscanf(version, "%d.%d", &major, &minor), 2) << version;
  EXPECT_GE(major * 10 + minor, 15) << version;
  EXPECT_NE(egl.GlDescription().find(version), std::string::npos);
  std::printf("EGL path: %s; GL: %s\n", path.c_str(), egl.GlDescription().c_str());
}

TEST(EglContext, SecondContextLeavesSharedOneUsable) {
  SKIP_WITHOUT_EGL();
  const twin::ModelPtr model = twin::LoadMjcfString(
      "<mujoco><worldbody><geom type='box' size='1 1 0.1' rgba='1 1 1 1'/>"
      "<camera name='c' pos='0 0 2' xyaxes='1 0 0 0 1 0'/></worldbody></mujoco>");
  twin::DataPtr data = twin::MakeData(*model);
  mj_forward(model.get(), data.get());
  OffscreenRenderer renderer(*model, 64, 48);
  const CameraView view = CameraView::Fixed(*model, "c");
  const double before = cv::mean(renderer.RenderRgb(*data, view))[0];
  {
    // Another context on the same display becomes current, then is destroyed.
    EglContext other;
    EXPECT_TRUE(other.IsCurrent());
    EglContext::Shared();
    EXPECT_FALSE(other.IsCurrent());
    other.MakeCurrent();  // destroyed while current
  }
  // The renderer makes the shared context current again and still draws the white box.
  const double after = cv::mean(renderer.RenderRgb(*data, view))[0];
  EXPECT_GT(before, 50.0);
  EXPECT_NEAR(after, before, 1e-9);
}

}  // namespace
}  // namespace twinpick::render
