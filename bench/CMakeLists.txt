# Benchmarks: programs that print tables and write CSV/JSON; never run as tests.
add_executable(render_bench render_bench.cpp)
target_compile_options(render_bench PRIVATE ${ISOCAST_WARNINGS})
target_link_libraries(render_bench PRIVATE isocast CLI11::CLI11)
set_target_properties(render_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# The GL backend's baseline against two-pass (issue 4); scripts/gpu_bench.sh runs it on a GPU.
if(ISOCAST_WITH_GL)
  add_executable(gl_bench gl_bench.cpp)
  target_compile_options(gl_bench PRIVATE ${ISOCAST_WARNINGS})
  target_link_libraries(gl_bench PRIVATE isocast CLI11::CLI11)
  set_target_properties(gl_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endif()

add_executable(adaptive_bench adaptive_bench.cpp)
target_compile_options(adaptive_bench PRIVATE ${ISOCAST_WARNINGS})
target_link_libraries(adaptive_bench PRIVATE isocast CLI11::CLI11)
set_target_properties(adaptive_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
