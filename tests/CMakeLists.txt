include(GoogleTest)

# One test binary per source folder: tests/<folder>/*.cc -> twinpick_tests_<folder>.
function(twinpick_test_folder folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cc)
  if(sources)
    add_executable(twinpick_tests_${folder} ${sources})
    target_link_libraries(twinpick_tests_${folder} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
    if(folder STREQUAL "app")
      # The CLI tests run the real program.
      target_compile_definitions(twinpick_tests_${folder} PRIVATE TWINPICK_TWINPICK_EXE="$<TARGET_FILE:twinpick>")
      add_dependencies(twinpick_tests_${folder} twinpick)
    endif()
    gtest_discover_tests(twinpick_tests_${folder} DISCOVERY_TIMEOUT 60
                         PROPERTIES TIMEOUT 600 LABELS ${folder})
  endif()
endfunction()

twinpick_test_folder(twin twinpick_planner)
twinpick_test_folder(robot twinpick_twin)
twinpick_test_folder(scene twinpick_twin)
twinpick_test_folder(log twinpick_twin)
twinpick_test_folder(render twinpick_render)
twinpick_test_folder(planner twinpick_planner)
twinpick_test_folder(app twinpick_app)

# Benchmarks: Google Benchmark harness, figures in docs/benchmarks.md.
if(TWINPICK_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cc)
  if(bench_sources)
    add_executable(twinpick_bench ${bench_sources})
    target_link_libraries(twinpick_bench PRIVATE twinpick_app benchmark::benchmark)
  endif()
endif()
