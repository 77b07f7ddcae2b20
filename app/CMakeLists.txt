# twinpick_app: the command-line layer (one file per subcommand: flags -> one workflow call ->
# exit code); twinpick: the program.
file(GLOB APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(REMOVE_ITEM APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cc)
add_library(twinpick_app STATIC ${APP_SOURCES})
target_link_libraries(twinpick_app PUBLIC twinpick_workflows CLI11::CLI11)
add_executable(twinpick main.cc)
target_link_libraries(twinpick PRIVATE twinpick_app)
add_dependencies(twinpick twinpick_modules)
