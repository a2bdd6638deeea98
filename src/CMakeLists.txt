# The library, by layer: core (volume, camera, images, metrics), io (readers, writers), cpu
# (the reference backend). Backends depend on core, never on each other.
file(GLOB ISOCAST_CORE_SOURCES CONFIGURE_DEPENDS core/*.cpp)
file(GLOB ISOCAST_IO_SOURCES CONFIGURE_DEPENDS io/*.cpp)
file(GLOB ISOCAST_CPU_SOURCES CONFIGURE_DEPENDS cpu/*.cpp)

add_library(isocast ${ISOCAST_CORE_SOURCES} ${ISOCAST_IO_SOURCES} ${ISOCAST_CPU_SOURCES})
add_library(isocast::isocast ALIAS isocast)
target_include_directories(isocast
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(isocast PRIVATE ${ISOCAST_WARNINGS})
target_link_libraries(isocast PUBLIC Threads::Threads
  PRIVATE ZLIB::ZLIB PNG::PNG NiftiLib::nifti2 nlohmann_json::nlohmann_json)
install(TARGETS isocast EXPORT isocastTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
