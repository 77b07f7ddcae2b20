# twinpick_workflows: the protocols the commands drive, as libraries the tests call directly:
# evaluation/ (clutter protocol, eval, merge, grasp-eval), datagen/, validation/ (validate,
# preflight, replay, run recording, frames) and report/ (plots and images).
file(GLOB_RECURSE WORKFLOW_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(twinpick_workflows STATIC ${WORKFLOW_SOURCES})
target_link_libraries(twinpick_workflows PUBLIC twinpick_planner twinpick_render)
