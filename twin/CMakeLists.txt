# twinpick_twin: the simulated cell (model loading, objects, scenes, executor, judge, logs).
file(GLOB TWIN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(twinpick_twin STATIC ${TWIN_SOURCES})
target_include_directories(twinpick_twin PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(twinpick_twin PUBLIC twinpick_common mujoco::mujoco Eigen3::Eigen nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS}
                      PRIVATE assimp::assimp)
