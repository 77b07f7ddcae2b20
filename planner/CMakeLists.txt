# twinpick_planner: everything that decides (kinematics, IK, motion, pick-and-place planners).
file(GLOB_RECURSE PLANNER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(twinpick_planner STATIC ${PLANNER_SOURCES})
target_link_libraries(twinpick_planner PUBLIC twinpick_twin)
