# The library, by layer: core (volume, camera, images, metrics, the frame the kernels read), io
# (readers, writers), cpu (the reference backend), gl (OpenGL 4.5 compute, optional), api (what
# ties the backends together: make_renderer). Backends depend on core, never on each other; both
# compile the kernel contract and the shared kernel source in shaders/ (GLM gives C++ GLSL's
# types).
file(GLOB ISOCAST_CORE_SOURCES CONFIGURE_DEPENDS core/*.cpp)
file(GLOB ISOCAST_IO_SOURCES CONFIGURE_DEPENDS io/*.cpp)
file(GLOB ISOCAST_CPU_SOURCES CONFIGURE_DEPENDS cpu/*.cpp)
file(GLOB ISOCAST_API_SOURCES CONFIGURE_DEPENDS api/*.cpp)

add_library(isocast ${ISOCAST_CORE_SOURCES} ${ISOCAST_IO_SOURCES} ${ISOCAST_CPU_SOURCES}
  ${ISOCAST_API_SOURCES})
add_library(isocast::isocast ALIAS isocast)
target_include_directories(isocast
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR})
target_compile_options(isocast PRIVATE ${ISOCAST_CODE_OPTIONS})
# GDCM (found at the top) reads DICOM and decodes its compressed transfer syntaxes; its config
# defines plain target names (gdcmMSFF, ...) and isocastConfig.cmake finds it again.
target_link_libraries(isocast PUBLIC Threads::Threads
  PRIVATE ZLIB::ZLIB PNG::PNG JPEG::JPEG NiftiLib::nifti2 gdcmMSFF $<BUILD_INTERFACE:glm::glm>
  $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
# The fuzzers (fuzz/) read files only: core and io, without the renderers, compile in a fraction
# of the time under their instrumentation.
if(ISOCAST_BUILD_FUZZERS)
  add_library(isocast_readers STATIC ${ISOCAST_CORE_SOURCES} ${ISOCAST_IO_SOURCES})
  target_include_directories(isocast_readers PUBLIC ${PROJECT_SOURCE_DIR}/include
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR})
  target_compile_options(isocast_readers PRIVATE ${ISOCAST_WARNINGS})
  target_link_libraries(isocast_readers PUBLIC Threads::Threads
    PRIVATE ZLIB::ZLIB PNG::PNG JPEG::JPEG NiftiLib::nifti2 gdcmMSFF glm::glm
      nlohmann_json::nlohmann_json)
endif()
install(TARGETS isocast EXPORT isocastTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

# The GL backend: OpenGL 4.5 compute shaders, headless through EGL, loaded by libepoxy.
# The shaders in shaders/ are embedded into the library by cmake/embed_shaders.cmake.
option(ISOCAST_WITH_GL "Build the OpenGL 4.5 backend (needs libepoxy and EGL)" ON)
if(ISOCAST_WITH_GL)
  find_path(ISOCAST_EPOXY_INCLUDE_DIR epoxy/gl.h)
  find_library(ISOCAST_EPOXY_LIBRARY epoxy)
  find_library(ISOCAST_EGL_LIBRARY EGL)
  if(NOT ISOCAST_EPOXY_INCLUDE_DIR OR NOT ISOCAST_EPOXY_LIBRARY OR NOT ISOCAST_EGL_LIBRARY)
    message(FATAL_ERROR "ISOCAST_WITH_GL needs libepoxy and EGL (Debian: libepoxy-dev "
                        "libegl-dev), or configure with -DISOCAST_WITH_GL=OFF")
  endif()
  file(GLOB ISOCAST_GL_SOURCES CONFIGURE_DEPENDS gl/*.cpp)
  file(GLOB ISOCAST_SHADER_FILES CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/shaders
    ${PROJECT_SOURCE_DIR}/shaders/*.comp ${PROJECT_SOURCE_DIR}/shaders/*.glsl
    ${PROJECT_SOURCE_DIR}/shaders/*.h)
  list(TRANSFORM ISOCAST_SHADER_FILES PREPEND ${PROJECT_SOURCE_DIR}/shaders/ OUTPUT_VARIABLE
    ISOCAST_SHADER_PATHS)
  set(ISOCAST_EMBEDDED_SHADERS ${CMAKE_CURRENT_BINARY_DIR}/gl_embedded_shaders.cpp)
  add_custom_command(OUTPUT ${ISOCAST_EMBEDDED_SHADERS}
    COMMAND ${CMAKE_COMMAND} -DOUTPUT=${ISOCAST_EMBEDDED_SHADERS}
      -DSOURCE_DIR=${PROJECT_SOURCE_DIR}/shaders "-DFILES=${ISOCAST_SHADER_FILES}"
      -P ${PROJECT_SOURCE_DIR}/cmake/embed_shaders.cmake
    DEPENDS ${ISOCAST_SHADER_PATHS} ${PROJECT_SOURCE_DIR}/cmake/embed_shaders.cmake
    COMMENT "Embedding the GL shaders" VERBATIM)
  target_sources(isocast PRIVATE ${ISOCAST_GL_SOURCES} ${ISOCAST_EMBEDDED_SHADERS})
  target_include_directories(isocast PRIVATE ${ISOCAST_EPOXY_INCLUDE_DIR})
  # Full paths rather than imported targets, so the exported package needs no extra finder.
  target_link_libraries(isocast PRIVATE ${ISOCAST_EPOXY_LIBRARY} ${ISOCAST_EGL_LIBRARY})
  # Tells the CLI, tests and users that include/isocast/gl.h is implemented.
  target_compile_definitions(isocast PUBLIC ISOCAST_HAS_GL)
endif()
