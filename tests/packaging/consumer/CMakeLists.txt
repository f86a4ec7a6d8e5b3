# A user's project. With -DHOTRACK_SOURCE_DIR it builds hotrack from source through
# add_subdirectory; otherwise it finds the installed package.
cmake_minimum_required(VERSION 3.16)
project(hotrack_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)

if(HOTRACK_SOURCE_DIR)
  add_subdirectory(${HOTRACK_SOURCE_DIR} hotrack)
else()
  find_package(hotrack REQUIRED)
endif()

add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE hotrack::hotrack)
