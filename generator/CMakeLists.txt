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

add_custom_target(popup90_resources_header DEPENDS ${RES_OUT})
add_library(popup90_resources INTERFACE)
target_include_directories(popup90_resources INTERFACE ${CMAKE_CURRENT_BINARY_DIR}/resources)
add_dependencies(popup90_resources popup90_resources_header)

# One static library per layer, each linking only the layers below it (docs/ARCHITECTURE.md;
# tests/layers.cmake fails the build's tests when a header of a higher layer is included):
#   base -> geom -> model -> csg | layout -> native | scad | verify -> build | products -> pipeline -> app
# CGAL headers are slow to compile: only model/target_mesh.cpp, native/native_engine.cpp and
# verify/fold_check.cpp include them.
add_compile_definitions(POPUP90_VERSION="${PROJECT_VERSION}")
find_package(Threads REQUIRED)

function(popup90_layer name)
  cmake_parse_arguments(L "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(popup90_${name} STATIC ${L_SOURCES})
  target_include_directories(popup90_${name} PUBLIC include)
  target_link_libraries(popup90_${name} PUBLIC ${L_PUBLIC} PRIVATE ${L_PRIVATE})
  target_compile_definitions(popup90_${name} PRIVATE POPUP90_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_compile_options(popup90_${name} PRIVATE -Wall -Wextra)
  # GCC 12 reports "literal" + std::string as overlapping memcpy (GCC bug 105329): a false positive.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(popup90_${name} PRIVATE -Wno-restrict)
  endif()
endfunction()

popup90_layer(base
  SOURCES src/base/cleanup.cpp src/base/error.cpp src/base/files.cpp src/base/json_reader.cpp src/base/output_set.cpp
          src/base/process.cpp src/base/progress.cpp
  PUBLIC nlohmann_json::nlohmann_json Threads::Threads)
# Everything that may include CGAL agrees on it (lazy-exact locks cost 12-30 %, bench/).
target_compile_definitions(popup90_base PUBLIC CGAL_HAS_NO_THREADS)
popup90_layer(geom SOURCES src/geom/coverage.cpp src/geom/mesh.cpp src/geom/mesh_3mf.cpp src/geom/projection.cpp
  PUBLIC popup90_base glm::glm PkgConfig::polyclipping PRIVATE PkgConfig::libzip PkgConfig::tinyxml2)
popup90_layer(model
  SOURCES src/model/constraints.cpp src/model/design.cpp src/model/design_edit.cpp src/model/design_json.cpp
          src/model/kinematics.cpp src/model/param_ranges.cpp src/model/plate.cpp src/model/profiles.cpp src/model/prototype_layout.cpp
          src/model/target_mesh.cpp
  PUBLIC popup90_geom PRIVATE CGAL::CGAL)
popup90_layer(csg SOURCES src/csg/csg.cpp src/csg/node_key.cpp PUBLIC popup90_model)
popup90_layer(layout SOURCES src/layout/auto_layout.cpp src/layout/voxel_model.cpp src/layout/staircase_bound.cpp PUBLIC popup90_model)
popup90_layer(native SOURCES src/native/native_engine.cpp PUBLIC popup90_csg PRIVATE CGAL::CGAL PkgConfig::polyclipping)
popup90_layer(scad
  SOURCES src/scad/calibration_scad.cpp src/scad/openscad_runner.cpp src/scad/previews.cpp src/scad/scad_emitter.cpp
  PUBLIC popup90_csg PRIVATE popup90_resources)
popup90_layer(verify SOURCES src/verify/fold_check.cpp src/verify/printability.cpp PUBLIC popup90_model PRIVATE CGAL::CGAL)
popup90_layer(build
  SOURCES src/build/builder.cpp src/build/cutouts.cpp src/build/islands.cpp src/build/relief.cpp src/build/slabs.cpp
          src/build/strips.cpp src/build/trim.cpp
  PUBLIC popup90_csg PRIVATE PkgConfig::polyclipping)
popup90_layer(products
  SOURCES src/products/report.cpp src/products/slicer.cpp src/products/svg.cpp src/products/threemf.cpp
  PUBLIC popup90_csg popup90_verify PRIVATE PkgConfig::libzip popup90_resources)
popup90_layer(pipeline SOURCES src/pipeline/auto_design.cpp src/pipeline/calibrate.cpp src/pipeline/pipeline.cpp
  PUBLIC popup90_build popup90_layout popup90_native popup90_products popup90_scad popup90_verify)
# Everything, for the CLI, the tests and the fuzz targets.
add_library(popup90_core INTERFACE)
target_link_libraries(popup90_core INTERFACE popup90_pipeline)

add_executable(popup90 app/main.cpp app/auto_command.cpp app/common.cpp app/design_commands.cpp app/edit_commands.cpp app/terminal.cpp
                       app/tune_commands.cpp app/watch.cpp)
target_link_libraries(popup90 PRIVATE popup90_core CLI11::CLI11)
target_compile_options(popup90 PRIVATE -Wall -Wextra)
