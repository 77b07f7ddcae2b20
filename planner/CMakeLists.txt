# twinpick_planner: everything that decides (kinematics, QP, IK, motion, grasps, pick-and-place).
find_package(fcl REQUIRED)
find_package(ompl REQUIRED)
file(GLOB_RECURSE PLANNER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(twinpick_planner STATIC ${PLANNER_SOURCES})
target_include_directories(twinpick_planner SYSTEM PUBLIC ${OMPL_INCLUDE_DIRS})
target_link_libraries(twinpick_planner PUBLIC twinpick_twin fcl ${OMPL_LIBRARIES})
