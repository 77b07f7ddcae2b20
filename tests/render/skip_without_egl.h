#pragma once
// Skip a render test (with EGL's own message) only when no headless context can start at all.
#include <stdexcept>

#include <gtest/gtest.h>

#include "twin/render/egl_context.h"

#define SKIP_WITHOUT_EGL()                                                  \
  do {                                                                      \
    try {                                                                   \
      ::twinpick::render::EglContext::Shared();                             \
    } catch (const std::runtime_error& e) {                                 \
      GTEST_SKIP() << "EGL cannot start here: " << e.what();                \
    }                                                                       \
  } while (0)
