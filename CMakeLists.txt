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

# Before CGAL: CGAL's package config declares BUILD_TESTING OFF if nobody did.
include(CTest)

find_package(glm REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(CGAL REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(polyclipping REQUIRED IMPORTED_TARGET polyclipping)
pkg_check_modules(libzip REQUIRED IMPORTED_TARGET libzip)

add_subdirectory(generator)

if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
