# The WebAssembly module of the page (web/), configured with emcmake by scripts/build_web.sh:
# the core, the CPU backend, and the readers that need no native library (NRRD, MetaImage;
# gzip through inflate_fflate.cpp), in two variants: "st", one thread, for any page, and "mt",
# -pthread, for a cross-origin isolated one. The kernels' tests (tests/web) use "st" under Node.
if(NOT EMSCRIPTEN)
  message(FATAL_ERROR "ISOCAST_WEB builds with emscripten: configure with emcmake cmake")
endif()

# Debian's header-only GLM and nlohmann-json, seen through links so that /usr/include itself,
# whose libc headers are not emscripten's, stays off the include path.
set(ISOCAST_WEB_SYSTEM ${CMAKE_CURRENT_BINARY_DIR}/system)
foreach(dir glm nlohmann)
  if(NOT EXISTS /usr/include/${dir})
    message(FATAL_ERROR "the web build needs /usr/include/${dir} (Debian: libglm-dev, "
                        "nlohmann-json3-dev)")
  endif()
  file(MAKE_DIRECTORY ${ISOCAST_WEB_SYSTEM})
  file(CREATE_LINK /usr/include/${dir} ${ISOCAST_WEB_SYSTEM}/${dir} SYMBOLIC)
endforeach()

set(SRC ${PROJECT_SOURCE_DIR}/src)
file(GLOB ISOCAST_WEB_LIBRARY_SOURCES CONFIGURE_DEPENDS ${SRC}/core/*.cpp ${SRC}/cpu/*.cpp
  ${SRC}/io/*.cpp)
# Out: the readers and writers over niftilib, GDCM, libpng and libjpeg, and the loader that picks
# among all readers (Session::open_file picks among these).
foreach(f nifti_reader dicom_reader png_reader png_writer image_writer volume_loader)
  list(REMOVE_ITEM ISOCAST_WEB_LIBRARY_SOURCES ${SRC}/io/${f}.cpp)
endforeach()
list(APPEND ISOCAST_WEB_LIBRARY_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/inflate_fflate.cpp)

# WebAssembly SIMD, with emscripten's SSE2 headers: the CPU sampler's voxel-cell range
# (src/cpu/sampler.h) takes the same SSE2 lanes as natively (docs/benchmarks.md, "In the
# browser"). Every browser of the last years runs it (Chrome 91, Firefox 89, Safari 16.4).
option(ISOCAST_WEB_SIMD "Compile the web module with WebAssembly SIMD (-msimd128 -msse2)" ON)
set(ISOCAST_WEB_COMPILE -O3 -fwasm-exceptions)
if(ISOCAST_WEB_SIMD)
  list(APPEND ISOCAST_WEB_COMPILE -msimd128 -msse2)
endif()
set(ISOCAST_WEB_LINK -O3 -fwasm-exceptions -sALLOW_MEMORY_GROWTH=1 -sMAXIMUM_MEMORY=2GB
  -sINITIAL_MEMORY=64MB)

function(isocast_web_variant variant)
  set(lib isocast_web_${variant})
  add_library(${lib} STATIC ${ISOCAST_WEB_LIBRARY_SOURCES})
  target_include_directories(${lib} PUBLIC ${PROJECT_SOURCE_DIR}/include ${SRC}
    ${PROJECT_SOURCE_DIR})
  target_include_directories(${lib} SYSTEM PUBLIC ${ISOCAST_WEB_SYSTEM})
  target_compile_options(${lib} PRIVATE ${ISOCAST_WARNINGS} PUBLIC ${ISOCAST_WEB_COMPILE}
    ${ARGN})
  target_link_options(${lib} PUBLIC ${ISOCAST_WEB_LINK} ${ARGN})

  # The page's module: web/src/worker.js loads isocast-st.js or isocast-mt.js.
  add_executable(isocast_module_${variant} bindings.cpp session.cpp session_gpu.cpp
    nifti_volume.cpp)
  set_target_properties(isocast_module_${variant} PROPERTIES OUTPUT_NAME isocast-${variant}
    RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/web)
  target_compile_options(isocast_module_${variant} PRIVATE ${ISOCAST_WARNINGS})
  target_link_libraries(isocast_module_${variant} PRIVATE ${lib})
  target_link_options(isocast_module_${variant} PRIVATE -lembind -sMODULARIZE=1
    -sEXPORT_NAME=createIsocast -sFORCE_FILESYSTEM=1 "-sEXPORTED_RUNTIME_METHODS=[FS]")
endfunction()

# The kernels' GLSL for the page's WebGL2 backend (web/src/webgl2/programs.js), beside the
# module: the page fetches them from its own server (/wasm/shaders/).
file(GLOB ISOCAST_WEB_SHADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/shaders/*.glsl
  ${PROJECT_SOURCE_DIR}/shaders/*.h ${PROJECT_SOURCE_DIR}/shaders/*.frag)
set(ISOCAST_WEB_SHADER_DIR ${PROJECT_BINARY_DIR}/web/shaders)
add_custom_command(OUTPUT ${ISOCAST_WEB_SHADER_DIR}/.stamp
  COMMAND ${CMAKE_COMMAND} -E make_directory ${ISOCAST_WEB_SHADER_DIR}
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${ISOCAST_WEB_SHADERS} ${ISOCAST_WEB_SHADER_DIR}
  COMMAND ${CMAKE_COMMAND} -E touch ${ISOCAST_WEB_SHADER_DIR}/.stamp
  DEPENDS ${ISOCAST_WEB_SHADERS} COMMENT "Copying the kernels' GLSL for the page" VERBATIM)
add_custom_target(isocast_web_shaders ALL DEPENDS ${ISOCAST_WEB_SHADER_DIR}/.stamp)

isocast_web_variant(st)
target_link_options(isocast_module_st PRIVATE -sENVIRONMENT=web,worker,node)
# A worker per hardware thread, made as the module starts (a frame's std::threads then
# start at once; one made later would wait for the worker's event loop, which the frame holds).
isocast_web_variant(mt -pthread)
target_link_options(isocast_module_mt PRIVATE -sENVIRONMENT=web,worker
  -sPTHREAD_POOL_SIZE=navigator.hardwareConcurrency)

if(ISOCAST_BUILD_TESTS)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/web ${CMAKE_CURRENT_BINARY_DIR}/tests)
endif()
