# Embed the .scad template and library in the binary, so popup90 is self-contained.
set(RES_IN ${CMAKE_SOURCE_DIR}/templates/popup.scad.mustache ${CMAKE_SOURCE_DIR}/scad_lib/popup90.scad
           ${CMAKE_SOURCE_DIR}/templates/prusaslicer-tpu.ini ${CMAKE_SOURCE_DIR}/templates/calibrate.scad.mustache)
set(RES_OUT ${CMAKE_CURRENT_BINARY_DIR}/resources/resources.hpp)
add_custom_command(
  OUTPUT ${RES_OUT}
  COMMAND ${CMAKE_COMMAND} -DOUT=${RES_OUT} -DTEMPLATE=${CMAKE_SOURCE_DIR}/templates/popup.scad.mustache
          -DLIBRARY=${CMAKE_SOURCE_DIR}/scad_lib/popup90.scad -DSLICER=${CMAKE_SOURCE_DIR}/templates/prusaslicer-tpu.ini
          -DCALIBRATE=${CMAKE_SOURCE_DIR}/templates/calibrate.scad.mustache -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_resources.cmake
  DEPENDS ${RES_IN} ${CMAKE_CURRENT_SOURCE_DIR}/embed_resources.cmake
  COMMENT "Embedding templates/ and scad_lib/")

add_library(popup90_core STATIC
  src/builder.cpp
  src/calibration.cpp
  src/constraints.cpp
  src/cleanup.cpp
  src/csg.cpp
  src/design_edit.cpp
  src/design_json.cpp
  src/error.cpp
  src/files.cpp
  src/json_reader.cpp
  src/output_set.cpp
  src/threemf.cpp
  src/fold_check.cpp
  src/kinematics.cpp
  src/mesh.cpp
  src/native_engine.cpp
  src/openscad_runner.cpp
  src/pipeline.cpp
  src/previews.cpp
  src/printability.cpp
  src/profiles.cpp
  src/process.cpp
  src/projection.cpp
  src/prototype_layout.cpp
  src/report.cpp
  src/scad_emitter.cpp
  src/slicer.cpp
  src/svg.cpp
  src/target_mesh.cpp
  ${RES_OUT})
target_include_directories(popup90_core PUBLIC include PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/resources)
target_link_libraries(popup90_core PUBLIC glm::glm nlohmann_json::nlohmann_json PRIVATE CGAL::CGAL PkgConfig::polyclipping PkgConfig::libzip)
# CGAL headers are slow to compile: only native_engine.cpp, target_mesh.cpp and fold_check.cpp include them.
target_compile_definitions(popup90_core PUBLIC CGAL_HAS_NO_THREADS POPUP90_VERSION="${PROJECT_VERSION}" PRIVATE POPUP90_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_compile_options(popup90_core PRIVATE -Wall -Wextra)
# GCC 12 reports "literal" + std::string as overlapping memcpy (GCC bug 105329): a false positive.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(popup90_core PRIVATE -Wno-restrict)
endif()

add_executable(popup90 app/main.cpp app/edit_commands.cpp app/watch.cpp app/tune_commands.cpp)
target_link_libraries(popup90 PRIVATE popup90_core CLI11::CLI11)
