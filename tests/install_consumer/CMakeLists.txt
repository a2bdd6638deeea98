# A user's project: builds against the installed isocast package only.
cmake_minimum_required(VERSION 3.22)
project(isocast_consumer CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(isocast REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE isocast::isocast)
