# The kernels' tests in WebAssembly (kernels_test.cpp), on Debian's GoogleTest source compiled
# with emcc; run under Node by scripts/test_web.sh (fflate_global.cjs gives the module its zlib).
set(GTEST_SOURCE /usr/src/googletest/googletest)
if(NOT EXISTS ${GTEST_SOURCE}/src/gtest-all.cc)
  message(FATAL_ERROR "the web tests need GoogleTest's source in ${GTEST_SOURCE} "
                      "(Debian: libgtest-dev)")
endif()
add_library(gtest_web STATIC ${GTEST_SOURCE}/src/gtest-all.cc ${GTEST_SOURCE}/src/gtest_main.cc)
target_include_directories(gtest_web PRIVATE ${GTEST_SOURCE})
target_include_directories(gtest_web SYSTEM PUBLIC ${GTEST_SOURCE}/include)
target_compile_options(gtest_web PRIVATE -O2 -fwasm-exceptions)

add_executable(web_kernels_test kernels_test.cpp)
set_target_properties(web_kernels_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
target_include_directories(web_kernels_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_options(web_kernels_test PRIVATE ${ISOCAST_WARNINGS})
target_link_libraries(web_kernels_test PRIVATE isocast_web_st gtest_web)
# Synchronous instantiation: this emscripten would fetch() the .wasm under Node 18+, which fails.
target_link_options(web_kernels_test PRIVATE -sENVIRONMENT=node -sEXIT_RUNTIME=1
  -sWASM_ASYNC_COMPILATION=0)
