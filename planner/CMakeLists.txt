# twinpick_learning: the networks' torch-free half (interfaces, Eigen MLPs, the noise process, the
# forwarding to the module); twinpick_torch: the LibTorch half, a module opened on first use
# (planner/learning/torch_module.h), so that commands without networks never load LibTorch.
find_package(Torch REQUIRED)
file(GLOB_RECURSE LEARNING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/learning/*.cc)
set(TORCH_MODULE_SOURCES)
foreach(f grasp_networks torch_nets trainer weights_file torch_module_entry)
  list(APPEND TORCH_MODULE_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/learning/${f}.cc)
endforeach()
list(REMOVE_ITEM LEARNING_SOURCES ${TORCH_MODULE_SOURCES})
add_library(twinpick_learning STATIC ${LEARNING_SOURCES})
target_link_libraries(twinpick_learning PUBLIC twinpick_twin)
add_library(twinpick_torch MODULE ${TORCH_MODULE_SOURCES})
target_link_libraries(twinpick_torch PRIVATE twinpick_learning ${TORCH_LIBRARIES})
target_include_directories(twinpick_torch SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})
set_target_properties(twinpick_torch PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${TWINPICK_MODULE_DIR})
target_link_options(twinpick_torch PRIVATE -Wl,--no-undefined)

# twinpick_planner: everything that decides (kinematics, QP, IK, motion, perception, grasps, pick-and-place).
find_package(fcl REQUIRED)
find_package(ompl REQUIRED)
find_package(Threads REQUIRED)
file(GLOB_RECURSE PLANNER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(FILTER PLANNER_SOURCES EXCLUDE REGEX "/planner/learning/")
add_library(twinpick_planner STATIC ${PLANNER_SOURCES})
target_include_directories(twinpick_planner SYSTEM PUBLIC ${OMPL_INCLUDE_DIRS})
target_link_libraries(twinpick_planner PUBLIC twinpick_twin twinpick_learning fcl ${OMPL_LIBRARIES} Threads::Threads)
