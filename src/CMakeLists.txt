include(GenerateExportHeader)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Library modules: one folder each. A module's sources are every .cc file in it,
# so adding a file to a module needs no edit here.
set(HOTRACK_MODULES core io eval model gmm segmentation sim energy optim classify forest tracker)
set(HOTRACK_SOURCES "")
foreach(module IN LISTS HOTRACK_MODULES)
  file(GLOB _module_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cc")
  list(APPEND HOTRACK_SOURCES ${_module_sources})
endforeach()

# Every source is compiled once, position independent, into an object library; the
# shared library (the product) and a static archive (for tests of private code,
# whose symbols the shared library hides) are both linked from those objects.
add_library(hotrack_objects OBJECT ${HOTRACK_SOURCES})
set_target_properties(hotrack_objects PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_compile_definitions(hotrack_objects PRIVATE hotrack_EXPORTS
  # Where the shipped forests are found (src/forest/forest_classifier.cc).
  HOTRACK_INSTALLED_FOREST_DIR="${CMAKE_INSTALL_FULL_DATADIR}/hotrack/forest"
  HOTRACK_SOURCE_FOREST_DIR="${PROJECT_SOURCE_DIR}/models/forest")
target_include_directories(hotrack_objects
  PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  PRIVATE
    ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(hotrack_objects
  PUBLIC Eigen3::Eigen opencv_core
  PRIVATE opencv_imgproc opencv_imgcodecs Threads::Threads hwy::hwy hwy::hwy_contrib
          ZLIB::ZLIB hotrack_warnings)
# tinygltf and its JSON parser, header only and private: nothing of them reaches users.
target_include_directories(hotrack_objects SYSTEM PRIVATE ${TINYGLTF_INCLUDE_DIR})
target_link_libraries(hotrack_objects PRIVATE nlohmann_json::nlohmann_json)
if(HOTRACK_CLANG_TIDY_COMMAND)
  set_target_properties(hotrack_objects PROPERTIES CXX_CLANG_TIDY "${HOTRACK_CLANG_TIDY_COMMAND}")
endif()

# Debug information in the library's objects (not in its code: -g changes no instruction), so
# that the ABI check (scripts/abi-check.sh, ctest packaging/abi_check) can read the public
# types' layout from libhotrack.so. `cmake --install <dir> --strip` leaves it out of an install.
option(HOTRACK_ABI_DEBUG_INFO "Compile the library with -g for the ABI check" ON)
if(HOTRACK_ABI_DEBUG_INFO AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(hotrack_objects PRIVATE -g)
endif()

add_library(hotrack SHARED $<TARGET_OBJECTS:hotrack_objects>)
add_library(hotrack::hotrack ALIAS hotrack)
# The SONAME carries the ABI version (docs/api.md, "Version"): the major version from 1.0 on,
# MAJOR.MINOR before it, when every minor version may break the ABI (libhotrack.so.0.3).
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(HOTRACK_SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
else()
  set(HOTRACK_SOVERSION ${PROJECT_VERSION_MAJOR})
endif()
set_target_properties(hotrack PROPERTIES
  VERSION ${PROJECT_VERSION}
  SOVERSION ${HOTRACK_SOVERSION}
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  EXPORT_NAME hotrack
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
target_include_directories(hotrack PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(hotrack PUBLIC cxx_std_17)
target_link_libraries(hotrack
  PUBLIC Eigen3::Eigen opencv_core
  PRIVATE opencv_imgproc opencv_imgcodecs Threads::Threads hwy::hwy hwy::hwy_contrib
          ZLIB::ZLIB)

generate_export_header(hotrack
  BASE_NAME HOTRACK
  EXPORT_FILE_NAME ${PROJECT_BINARY_DIR}/include/hotrack/export.h)

# The public headers alone (no library), for code that may link either library.
add_library(hotrack_headers INTERFACE)
target_include_directories(hotrack_headers INTERFACE
  ${PROJECT_SOURCE_DIR}/include ${PROJECT_BINARY_DIR}/include)
target_link_libraries(hotrack_headers INTERFACE Eigen3::Eigen opencv_core)

# The static twin: same objects, every symbol reachable. Tests of private code link it.
add_library(hotrack_internal STATIC $<TARGET_OBJECTS:hotrack_objects>)
target_include_directories(hotrack_internal PUBLIC
  ${PROJECT_SOURCE_DIR}/include ${PROJECT_BINARY_DIR}/include ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(hotrack_internal PUBLIC
  Eigen3::Eigen opencv_core opencv_imgproc opencv_imgcodecs Threads::Threads hwy::hwy
  hwy::hwy_contrib ZLIB::ZLIB)

if(HOTRACK_BUILD_TOOLS)
  add_subdirectory(cli)
endif()

# ---- install and package ----
install(TARGETS hotrack EXPORT hotrackTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/hotrack DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/include/hotrack/export.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hotrack)
# The trained forests (docs/forest.md), found at run time next to the library.
if(EXISTS ${PROJECT_SOURCE_DIR}/models/forest)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/models/forest/ DESTINATION ${CMAKE_INSTALL_DATADIR}/hotrack/forest
    FILES_MATCHING PATTERN "*.htf" PATTERN "*.md")
endif()
# The hand meshes (models/meshes/*/README.md), for rendering with hotrack::MeshHand.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/models/meshes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/hotrack/meshes
  FILES_MATCHING PATTERN "*.glb" PATTERN "*.md")
install(EXPORT hotrackTargets
  NAMESPACE hotrack::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hotrack)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/hotrackConfig.cmake.in
  ${PROJECT_BINARY_DIR}/hotrackConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hotrack)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/hotrackConfigVersion.cmake
  VERSION ${PROJECT_VERSION}
  COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/hotrackConfig.cmake ${PROJECT_BINARY_DIR}/hotrackConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hotrack)
# pkg-config (`pkg-config --cflags --libs hotrack`), for builds that do not use CMake.
file(RELATIVE_PATH HOTRACK_PC_TO_PREFIX "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")
string(REGEX REPLACE "/$" "" HOTRACK_PC_TO_PREFIX "${HOTRACK_PC_TO_PREFIX}")
configure_file(${PROJECT_SOURCE_DIR}/cmake/hotrack.pc.in ${PROJECT_BINARY_DIR}/hotrack.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/hotrack.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
# The licence and the user's documentation.
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/CHANGELOG.md
  DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs
  FILES_MATCHING PATTERN "*.md" PATTERN "*.png")
