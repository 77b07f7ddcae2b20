include(GoogleTest)

# One test binary per source folder: tests/<folder>/*.cc -> twinpick_tests_<folder>.
function(twinpick_test_folder folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cc)
  if(sources)
    add_executable(twinpick_tests_${folder} ${sources})
    # OpenCV in full: tests read and write images themselves (the program goes through the media module).
    target_link_libraries(twinpick_tests_${folder} PRIVATE ${ARGN} ${OpenCV_LIBS} GTest::gtest GTest::gtest_main)
    add_dependencies(twinpick_tests_${folder} twinpick_modules)
    if(folder STREQUAL "app" OR folder STREQUAL "validate" OR folder STREQUAL "datagen" OR folder STREQUAL "cluster"
       OR folder STREQUAL "install")
      # The CLI tests run the real program.
      target_compile_definitions(twinpick_tests_${folder} PRIVATE TWINPICK_TWINPICK_EXE="$<TARGET_FILE:twinpick>"
                                 TWINPICK_BINARY_DIR="${CMAKE_BINARY_DIR}" TWINPICK_CMAKE_COMMAND="${CMAKE_COMMAND}")
      add_dependencies(twinpick_tests_${folder} twinpick)
    endif()
    gtest_discover_tests(twinpick_tests_${folder} DISCOVERY_TIMEOUT 60
                         PROPERTIES TIMEOUT 600 LABELS ${folder})
  endif()
endfunction()

twinpick_test_folder(twin twinpick_planner twinpick_render)
twinpick_test_folder(common twinpick_common)
twinpick_test_folder(robot twinpick_twin)
twinpick_test_folder(scene twinpick_twin)
twinpick_test_folder(log twinpick_twin)
twinpick_test_folder(render twinpick_render)
twinpick_test_folder(planner twinpick_planner)
twinpick_test_folder(qp twinpick_planner alglib)
twinpick_test_folder(kinematics twinpick_planner)
twinpick_test_folder(diffik twinpick_planner)
twinpick_test_folder(motion twinpick_planner)
twinpick_test_folder(grasp twinpick_planner)
twinpick_test_folder(perception twinpick_planner)
twinpick_test_folder(learning twinpick_learning twinpick_planner)
twinpick_test_folder(pickplace twinpick_planner)
twinpick_test_folder(validate twinpick_workflows)
twinpick_test_folder(datagen twinpick_workflows)
twinpick_test_folder(app twinpick_workflows)
twinpick_test_folder(cluster twinpick_workflows)
twinpick_test_folder(install twinpick_workflows)

# Benchmarks: Google Benchmark harness, figures in docs/benchmarks.md.
if(TWINPICK_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cc)
  if(bench_sources)
    add_executable(twinpick_bench ${bench_sources})
    target_link_libraries(twinpick_bench PRIVATE twinpick_workflows ${OpenCV_LIBS} benchmark::benchmark)
    add_dependencies(twinpick_bench twinpick_modules)
  endif()
endif()
