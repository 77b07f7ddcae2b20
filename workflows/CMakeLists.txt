# twinpick_workflows: the protocols the commands drive, as libraries the tests call directly:
# evaluation/ (clutter protocol, eval, merge, grasp-eval), datagen/, validation/ (validate,
# preflight, replay, run recording, frames) and report/ (plots, images, the 3D replay).
file(GLOB_RECURSE WORKFLOW_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(FILTER WORKFLOW_SOURCES EXCLUDE REGEX "/node_modules/")

# The 3D replay's script: report/viewer/src (three.js from npm, installed by scripts/setup into
# report/viewer/node_modules) bundled by esbuild into one minified file and compiled in.
set(VIEWER_DIR ${CMAKE_CURRENT_SOURCE_DIR}/report/viewer)
set(ESBUILD ${VIEWER_DIR}/node_modules/.bin/esbuild)
if(NOT EXISTS ${ESBUILD} OR NOT EXISTS ${VIEWER_DIR}/node_modules/three/package.json)
  message(FATAL_ERROR "The 3D replay needs three.js and esbuild from npm in ${VIEWER_DIR}/node_modules: "
                      "run scripts/setup (it runs `npm ci` there; Debian packages nodejs and npm).")
endif()
file(GLOB VIEWER_SOURCES CONFIGURE_DEPENDS ${VIEWER_DIR}/src/*.js)
set(VIEWER_BUNDLE ${CMAKE_CURRENT_BINARY_DIR}/replay_viewer.min.js)
set(VIEWER_EMBED ${CMAKE_CURRENT_BINARY_DIR}/replay_viewer_js.cc)
add_custom_command(
  OUTPUT ${VIEWER_BUNDLE}
  COMMAND ${ESBUILD} ${VIEWER_DIR}/src/replay_viewer.js --bundle --minify --format=iife --target=es2020
          --legal-comments=none --log-level=warning --outfile=${VIEWER_BUNDLE}
  DEPENDS ${VIEWER_SOURCES} ${VIEWER_DIR}/package-lock.json
  COMMENT "Bundling the 3D replay viewer (three.js) with esbuild"
  VERBATIM)
add_custom_command(
  OUTPUT ${VIEWER_EMBED}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${VIEWER_BUNDLE} -DOUTPUT=${VIEWER_EMBED} -DSYMBOL=kReplayViewerJs
          -DNAMESPACE=twinpick::workflows -P ${CMAKE_SOURCE_DIR}/cmake/embed_text.cmake
  DEPENDS ${VIEWER_BUNDLE} ${CMAKE_SOURCE_DIR}/cmake/embed_text.cmake
  COMMENT "Embedding the 3D replay viewer"
  VERBATIM)

add_library(twinpick_workflows STATIC ${WORKFLOW_SOURCES} ${VIEWER_EMBED})
target_link_libraries(twinpick_workflows PUBLIC twinpick_planner twinpick_render)
