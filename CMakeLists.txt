cmake_minimum_required(VERSION 3.20)
project(lakecast VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Developer convenience: reuse objects across build folders when ccache is installed.
find_program(LAKECAST_CCACHE ccache)
if(LAKECAST_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${LAKECAST_CCACHE}")
endif()

option(LAKECAST_BUILD_TESTS "Build the Catch2 test suite" ON)
option(LAKECAST_BUILD_BENCH "Build the Google Benchmark micro-benchmarks" ON)
option(LAKECAST_BUILD_FUZZ "Build the libFuzzer targets (clang; see scripts/fuzz.sh)" OFF)

# --- Dependencies (all from Debian 12 packages) -------------------------------------
find_package(embree 3.13 REQUIRED)
find_package(CGAL 5.5 REQUIRED)
find_package(glm REQUIRED)
find_package(OpenImageIO 2.4 REQUIRED)
find_package(TBB REQUIRED)
find_package(hwy REQUIRED)
find_package(netCDF REQUIRED)
find_package(GDAL REQUIRED)
find_package(CLI11 REQUIRED)
find_package(toml11 REQUIRED)
find_package(Freetype REQUIRED)
find_package(Fontconfig REQUIRED)
find_package(PNG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)  # vector figures (SVG, PDF)

# Debian's OIIO config names /usr/include/opencv4 as an include directory even when
# OpenCV is not installed; drop it so a machine without libopencv-core-dev configures.
foreach(_prop INTERFACE_INCLUDE_DIRECTORIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES)
  get_target_property(_dirs OpenImageIO::OpenImageIO ${_prop})
  if(_dirs)
    list(FILTER _dirs EXCLUDE REGEX "opencv4")
    set_target_properties(OpenImageIO::OpenImageIO PROPERTIES ${_prop} "${_dirs}")
  endif()
endforeach()

# --- Flags --------------------------------------------------------------------------
add_library(lakecast_warnings INTERFACE)
target_compile_options(lakecast_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow)

# --- Install layout ------------------------------------------------------------------
# bin/lakecast and share/lakecast/ (demo lake, colour-table licences). The binary finds
# its data relative to itself (bin/../share/lakecast), so an installed tree can be moved.
include(GNUInstallDirs)
set(LAKECAST_INSTALL_DATADIR "${CMAKE_INSTALL_DATADIR}/lakecast")
file(RELATIVE_PATH LAKECAST_DATA_FROM_BIN "/${CMAKE_INSTALL_BINDIR}" "/${LAKECAST_INSTALL_DATADIR}")
# The build tree's fallback (used only by executables that live in this build tree).
set(LAKECAST_BUILD_TREE_DATA_DIR "${PROJECT_SOURCE_DIR}/data")
# dlopen'ed modules (the OIIO image codec): lib/lakecast, found relative to the binary.
set(LAKECAST_INSTALL_MODULEDIR "${CMAKE_INSTALL_LIBDIR}/lakecast")
file(RELATIVE_PATH LAKECAST_MODULES_FROM_BIN "/${CMAKE_INSTALL_BINDIR}" "/${LAKECAST_INSTALL_MODULEDIR}")
set(LAKECAST_BUILD_TREE_MODULE_DIR "${PROJECT_BINARY_DIR}/modules")

# The .deb's Depends: the Debian 12 packages of the libraries the binary and its codec
# module link (readelf NEEDED -> dpkg -S; the ctest debian_package checks this list
# against the built files) and the overlay font.
set(LAKECAST_DEB_DEPENDS
    libc6 libgcc-s1 libstdc++6 libembree3-3 libopenimageio2.4 libnetcdf19 libgdal32
    libtbb12 libhwy1 libfreetype6 libfontconfig1 libgmp10 libpng16-16 libcairo2 fonts-dejavu-core)

# The version, in one place: project(VERSION) -> src/version.h (generated).
configure_file(${PROJECT_SOURCE_DIR}/src/version.h.in
               ${PROJECT_BINARY_DIR}/generated/src/version.h @ONLY)

if(LAKECAST_BUILD_TESTS)
  find_package(Catch2 2 REQUIRED)
  enable_testing()
  include(Catch)
endif()

add_subdirectory(geometry)
add_subdirectory(render)
add_subdirectory(src)

if(LAKECAST_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(LAKECAST_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(LAKECAST_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/demo ${PROJECT_SOURCE_DIR}/data/colormaps
        DESTINATION ${LAKECAST_INSTALL_DATADIR})
install(FILES ${PROJECT_SOURCE_DIR}/data/README.md DESTINATION ${LAKECAST_INSTALL_DATADIR})
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

# --- Debian package: cpack -G DEB (in the build folder) -----------------------------
list(JOIN LAKECAST_DEB_DEPENDS ", " CPACK_DEBIAN_PACKAGE_DEPENDS)
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME lakecast)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "volume renderer for 3D lake water-quality model output (CF NetCDF)")
set(CPACK_PACKAGE_CONTACT "lakecast maintainers <lakecast@localhost>")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
include(CPack)
