# Benchmarks: programs that print tables and write CSV/JSON; never run as tests.
# The baseline against threads; its models come from the suite's manifest (apps/CMakeLists.txt).
add_executable(render_bench render_bench.cpp)
target_compile_options(render_bench PRIVATE ${ISOCAST_WARNINGS})
target_link_libraries(render_bench PRIVATE isocast_cli_support CLI11::CLI11)
set_target_properties(render_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

add_executable(adaptive_bench adaptive_bench.cpp)
target_compile_options(adaptive_bench PRIVATE ${ISOCAST_WARNINGS})
target_link_libraries(adaptive_bench PRIVATE isocast CLI11::CLI11)
set_target_properties(adaptive_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# Google Benchmark micro-benchmarks of the CPU kernels; they call the backend's
# internal per-tile entry points, hence src/. JSON: --benchmark_format=json --benchmark_out=FILE.
find_package(benchmark REQUIRED)  # Debian libbenchmark-dev
add_executable(micro_bench micro_bench.cpp)
target_compile_options(micro_bench PRIVATE ${ISOCAST_WARNINGS})
target_include_directories(micro_bench PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR})
target_compile_definitions(micro_bench PRIVATE ISOCAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(micro_bench PRIVATE isocast benchmark::benchmark glm::glm)
set_target_properties(micro_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
