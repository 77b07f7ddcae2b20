cmake_minimum_required(VERSION 3.22)
project(twinpick VERSION 0.1.0 LANGUAGES CXX)

# Build type and language level: Release with warnings unless told otherwise.
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
add_compile_options(-Wall -Wextra -Wpedantic)
# Link only the shared libraries a binary really uses (keeps LibTorch out of tests that do not need it).
add_link_options(-Wl,--as-needed)

option(TWINPICK_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TWINPICK_BUILD_BENCHMARKS "Build the Google Benchmark harness" ON)

# Third-party packages, all from Debian 12.
find_package(mujoco REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json REQUIRED)
find_package(assimp REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(OpenGL REQUIRED COMPONENTS EGL OpenGL)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# Where the binaries find mjcf/ and assets/ unless TWINPICK_DATA_DIR overrides it, and the
# modules loaded on first use (twin/module_loader.h) unless TWINPICK_MODULE_DIR does.
set(TWINPICK_MODULE_DIR ${CMAKE_BINARY_DIR}/lib)
add_compile_definitions(TWINPICK_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                        TWINPICK_VERSION="${PROJECT_VERSION}"
                        TWINPICK_MODULE_DIR="${TWINPICK_MODULE_DIR}")
# The static libraries are also linked into the modules.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

add_subdirectory(common)
add_subdirectory(twin)
add_subdirectory(twin/render)
add_subdirectory(planner)
add_subdirectory(workflows)
add_subdirectory(app)

# Every binary that may open a module depends on both being built.
add_custom_target(twinpick_modules)
add_dependencies(twinpick_modules twinpick_torch twinpick_media)

if(TWINPICK_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

# Install: <prefix>/bin/twinpick, its modules in <prefix>/lib/twinpick, the cell and the shipped
# assets in <prefix>/share/twinpick (found relative to the executable, twin/data_paths.h), and
# the docs. Relocatable: the tree can be moved after installing.
include(GNUInstallDirs)
# Installing (and cpack) copies what was built and never builds: a package made beside a running
# test suite must not relink the binaries the tests are running.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)
install(TARGETS twinpick RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS twinpick_torch twinpick_media LIBRARY DESTINATION lib/twinpick)
install(DIRECTORY mjcf assets DESTINATION ${CMAKE_INSTALL_DATADIR}/twinpick)
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})

# A Debian package (cpack -G DEB in the build folder, docs/install.md): its dependencies are the
# runtime packages of the libraries the program and its modules link (dpkg-shlibdeps), plus the
# Mesa EGL driver it opens at run time.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME twinpick)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "twinpick developers <twinpick@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Digital twin of a Panda pick-and-place cell and its SE(3)-diffusion planner")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libegl-mesa0, libgl1-mesa-dri, libopenblas0-pthread")
include(CPack)
