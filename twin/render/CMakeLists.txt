# twinpick_render: offscreen EGL rendering, sensors and video; kept apart so planner code never needs GL.
file(GLOB RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(twinpick_render STATIC ${RENDER_SOURCES})
target_link_libraries(twinpick_render PUBLIC twinpick_twin ${OpenCV_LIBS} OpenGL::EGL OpenGL::OpenGL)
target_include_directories(twinpick_render PUBLIC ${OpenCV_INCLUDE_DIRS})
