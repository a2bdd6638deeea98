find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB ISOCAST_TEST_SOURCES CONFIGURE_DEPENDS *_test.cpp)
add_executable(isocast_tests ${ISOCAST_TEST_SOURCES} test_support.cpp)
target_compile_options(isocast_tests PRIVATE ${ISOCAST_WARNINGS})
target_include_directories(isocast_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(isocast_tests PRIVATE isocast GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(isocast_tests PRIVATE
  ISOCAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ISOCAST_CLI="$<TARGET_FILE:isocast_cli>")
gtest_discover_tests(isocast_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
