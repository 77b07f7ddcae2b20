# twinpick_learning: the networks (LibTorch inside its .cc files only; the headers are torch-free).
find_package(Torch REQUIRED)
file(GLOB_RECURSE LEARNING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/learning/*.cc)
add_library(twinpick_learning STATIC ${LEARNING_SOURCES})
target_link_libraries(twinpick_learning PUBLIC twinpick_twin PRIVATE ${TORCH_LIBRARIES})
target_include_directories(twinpick_learning SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})

# twinpick_planner: everything that decides (kinematics, QP, IK, motion, perception, grasps, pick-and-place).
find_package(fcl REQUIRED)
find_package(ompl REQUIRED)
find_package(Threads REQUIRED)
file(GLOB_RECURSE PLANNER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(FILTER PLANNER_SOURCES EXCLUDE REGEX "/planner/learning/")
add_library(twinpick_planner STATIC ${PLANNER_SOURCES})
target_include_directories(twinpick_planner SYSTEM PUBLIC ${OMPL_INCLUDE_DIRS})
target_link_libraries(twinpick_planner PUBLIC twinpick_twin twinpick_learning fcl ${OMPL_LIBRARIES} Threads::Threads)
