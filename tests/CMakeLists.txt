find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB ISOCAST_TEST_SOURCES CONFIGURE_DEPENDS *_test.cpp)
add_executable(isocast_tests ${ISOCAST_TEST_SOURCES} test_support.cpp)
target_compile_options(isocast_tests PRIVATE ${ISOCAST_WARNINGS})
target_include_directories(isocast_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src
  ${PROJECT_SOURCE_DIR})
# The I/O tests write their fixtures with niftilib, zlib and GDCM and read PNGs and JPEGs back
# with libpng and libjpeg.
target_link_libraries(isocast_tests PRIVATE isocast GTest::gtest_main nlohmann_json::nlohmann_json
  NiftiLib::nifti2 PNG::PNG JPEG::JPEG ZLIB::ZLIB gdcmMSFF glm::glm)
target_compile_definitions(isocast_tests PRIVATE
  ISOCAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ISOCAST_CLI="$<TARGET_FILE:isocast_cli>")
add_dependencies(isocast_tests isocast_cli)  # the CLI tests run the built binary
if(ISOCAST_SANITIZE)  # the harness is not instrumented (CMakeLists.txt), the CLI it runs is
  target_compile_definitions(isocast_tests PRIVATE ISOCAST_SANITIZED_CLI)
endif()
if(MPI_CXX_FOUND)  # cli_distributed_test.cpp runs `isocast render --distributed` under mpiexec
  target_compile_definitions(isocast_tests PRIVATE ISOCAST_HAS_MPI
    ISOCAST_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
if(ISOCAST_WITH_VIEWER)  # cli_view_test.cpp runs `isocast view` under xvfb-run
  target_compile_definitions(isocast_tests PRIVATE ISOCAST_HAS_VIEWER)
endif()
gtest_discover_tests(isocast_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# `cmake --install` gives a package that a user's project can build against.
add_test(NAME install.find_package_consumer
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/install_consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_test -P ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer/run.cmake)

# The VTK peer of the benchmark suite (scripts/vtk_peer.py), with Debian's python3 where
# python3-vtk9 lives: bad arguments always; rendering a sphere only where VTK imports and a
# display (or xvfb-run) is there, reported as skipped otherwise.
if(EXISTS /usr/bin/python3)
  foreach(_isocast_peer_check bad-args render)
    add_test(NAME peer.vtk_${_isocast_peer_check}
      COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/vtk_peer_test.py ${_isocast_peer_check}
        ${PROJECT_SOURCE_DIR}/scripts/vtk_peer.py ${CMAKE_CURRENT_BINARY_DIR}/vtk_peer_${_isocast_peer_check})
  endforeach()
  set_tests_properties(peer.vtk_render PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()

# The documented commands (README.md, docs/python_example.py, docs/benchmarks.md), read from the
# documents and run on the fetched data as a user would; skipped (77) without data/. Not in a
# sanitizer build (scripts/test_sanitizers.sh): minutes of renders there, and no Python module.
if(EXISTS /usr/bin/python3 AND NOT ISOCAST_SANITIZE)
  add_test(NAME docs.commands
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs_commands_test.py ${PROJECT_SOURCE_DIR}
      ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/docs_commands)
  set_tests_properties(docs.commands PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
endif()

# The GPU bundle made from this build (scripts/gpu_bundle.sh) runs from a clean environment,
# away from the build, on this machine's GL; skipped (77) without the GL backend.
add_test(NAME gpu_bundle.clean_env COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/gpu_bundle_check.sh
  ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/gpu_bundle_check)
# RUN_SERIAL: run.sh --smoke gives its GL tests 40 s, and a GL test beside it on llvmpipe draws
# on the same two cores (it failed once here under ctest -j2, and passed alone and after).
set_tests_properties(gpu_bundle.clean_env PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 RUN_SERIAL ON)
