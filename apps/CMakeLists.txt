# What the CLI and the benchmark programs (bench/) share: opening volumes and renderers by the
# options' names, and the benchmark suite's manifest and its models.
add_library(isocast_cli_support STATIC isocast/volume_source.cpp isocast/bench/manifest.cpp)
target_compile_options(isocast_cli_support PRIVATE ${ISOCAST_CODE_OPTIONS})
target_include_directories(isocast_cli_support PUBLIC isocast isocast/bench)
target_link_libraries(isocast_cli_support PUBLIC isocast PRIVATE nlohmann_json::nlohmann_json)

file(GLOB ISOCAST_CLI_SOURCES CONFIGURE_DEPENDS isocast/*.cpp isocast/bench/*.cpp)
# `isocast render --distributed` over MPI (found at the top): its transport is built when MPI
# is there; without it the option says so.
list(APPEND ISOCAST_CLI_SOURCES isocast/distributed/distributed_render.cpp)
if(MPI_CXX_FOUND)
  list(APPEND ISOCAST_CLI_SOURCES isocast/distributed/mpi_session.cpp
    isocast/distributed/direct_send.cpp)
endif()
list(REMOVE_ITEM ISOCAST_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/isocast/volume_source.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/isocast/bench/manifest.cpp)
add_executable(isocast_cli ${ISOCAST_CLI_SOURCES})
set_target_properties(isocast_cli PROPERTIES OUTPUT_NAME isocast RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_compile_options(isocast_cli PRIVATE ${ISOCAST_CODE_OPTIONS})
target_link_libraries(isocast_cli PRIVATE isocast_cli_support nlohmann_json::nlohmann_json
  CLI11::CLI11)
if(MPI_CXX_FOUND)
  target_link_libraries(isocast_cli PRIVATE MPI::MPI_CXX)
  target_compile_definitions(isocast_cli PRIVATE ISOCAST_HAS_MPI)
endif()
target_include_directories(isocast_cli PRIVATE ${PROJECT_SOURCE_DIR}/src)  # core/stats_json.h
install(TARGETS isocast_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# `isocast view`, the interactive viewer: a GLFW window with Dear ImGui panels, showing
# frames of the library's renderers. Debian: libglfw3-dev, libimgui-dev (its static library
# carries the glfw and opengl3 backends). ON by default when both are found.
find_package(glfw3 3.3 QUIET CONFIG)
find_package(OpenGL QUIET)
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(ISOCAST_IMGUI QUIET IMPORTED_TARGET imgui)
endif()
set(ISOCAST_VIEWER_FOUND OFF)
if(glfw3_FOUND AND ISOCAST_IMGUI_FOUND AND OPENGL_FOUND)
  set(ISOCAST_VIEWER_FOUND ON)
endif()
option(ISOCAST_WITH_VIEWER "Build the interactive viewer `isocast view` (GLFW, Dear ImGui)"
  ${ISOCAST_VIEWER_FOUND})
target_include_directories(isocast_cli PRIVATE isocast)  # view/*.h include the CLI's headers
if(ISOCAST_WITH_VIEWER)
  if(NOT ISOCAST_VIEWER_FOUND)
    message(FATAL_ERROR "ISOCAST_WITH_VIEWER needs GLFW 3.3, Dear ImGui and OpenGL (Debian: "
                        "libglfw3-dev libimgui-dev libgl-dev), or -DISOCAST_WITH_VIEWER=OFF")
  endif()
  file(GLOB ISOCAST_VIEWER_SOURCES CONFIGURE_DEPENDS isocast/view/*.cpp)
  target_sources(isocast_cli PRIVATE ${ISOCAST_VIEWER_SOURCES})
  target_link_libraries(isocast_cli PRIVATE glfw PkgConfig::ISOCAST_IMGUI OpenGL::GL)
  target_compile_definitions(isocast_cli PRIVATE ISOCAST_HAS_VIEWER)
endif()
