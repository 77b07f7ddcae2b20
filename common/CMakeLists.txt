# twinpick_common: the vocabulary every folder shares (input errors, joint trajectories, hashes,
# build information); depends on nothing.
set(BUILD_INFO_CC ${CMAKE_BINARY_DIR}/generated/build_info.cc)
add_custom_target(twinpick_build_info_gen
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${BUILD_INFO_CC} -DVERSION=${PROJECT_VERSION}
          -DBUILD_TYPE=${CMAKE_BUILD_TYPE} "-DCOMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
          -P ${CMAKE_SOURCE_DIR}/cmake/build_info.cmake
  BYPRODUCTS ${BUILD_INFO_CC}
  COMMENT "twinpick build information (git commit)")
file(GLOB COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(twinpick_common STATIC ${COMMON_SOURCES} ${BUILD_INFO_CC})
add_dependencies(twinpick_common twinpick_build_info_gen)
target_include_directories(twinpick_common PUBLIC ${CMAKE_SOURCE_DIR})
