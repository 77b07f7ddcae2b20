# twinpick_render: offscreen EGL rendering, sensors and video; kept apart so planner code never needs GL.
# It links only OpenCV's core and imgproc; image files and video go through the media module.
file(GLOB RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(REMOVE_ITEM RENDER_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/media_module_entry.cc ${CMAKE_CURRENT_SOURCE_DIR}/h264_encoder.cc)
add_library(twinpick_render STATIC ${RENDER_SOURCES})
target_link_libraries(twinpick_render PUBLIC twinpick_twin opencv_core opencv_imgproc OpenGL::EGL OpenGL::OpenGL Threads::Threads)
target_include_directories(twinpick_render PUBLIC ${OpenCV_INCLUDE_DIRS})

# twinpick_media: OpenCV's imgcodecs and videoio behind a table (media_module.h), opened on first use;
# H.264 through FFmpeg's libraries directly (h264_encoder.h; Debian's libopencv-dev brings their headers).
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil libswscale)
add_library(twinpick_media MODULE media_module_entry.cc h264_encoder.cc)
target_link_libraries(twinpick_media PRIVATE opencv_core opencv_imgcodecs opencv_videoio PkgConfig::FFMPEG)
target_include_directories(twinpick_media PRIVATE ${CMAKE_SOURCE_DIR} ${OpenCV_INCLUDE_DIRS})
set_target_properties(twinpick_media PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${TWINPICK_MODULE_DIR})
target_link_options(twinpick_media PRIVATE -Wl,--no-undefined)
