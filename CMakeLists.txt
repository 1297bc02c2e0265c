cmake_minimum_required(VERSION 3.22)
project(popup90 VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# Where the paper's reference data lives (never committed): ../shared beside the repository.
set(POPUP90_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "shared/ folder with the prototype's reference data")

# AddressSanitizer + UndefinedBehaviorSanitizer for everything built here (scripts/test.sh --sanitize).
option(POPUP90_SANITIZE "build with -fsanitize=address,undefined" OFF)
if(POPUP90_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  # At -O1 GCC 12 reports CGAL's lazy-kernel converters as maybe-uninitialized: noise.
  add_compile_options(-Wno-maybe-uninitialized)
  add_link_options(-fsanitize=address,undefined)
endif()

# Fuzz targets (libFuzzer, needs clang): tests/fuzz, run by scripts/fuzz.sh.
option(POPUP90_FUZZ "build the libFuzzer targets in fuzz/" OFF)

# Before CGAL: CGAL's package config declares BUILD_TESTING OFF if nobody did.
include(CTest)

find_package(glm REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(CGAL REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(polyclipping REQUIRED IMPORTED_TARGET polyclipping)
pkg_check_modules(libzip REQUIRED IMPORTED_TARGET libzip)
pkg_check_modules(tinyxml2 REQUIRED IMPORTED_TARGET tinyxml2)

add_subdirectory(generator)

if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(POPUP90_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
