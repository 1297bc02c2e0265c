# libFuzzer targets (clang): the design parser (and the checks it feeds), the prototype-layout
# importer, the STL reader, the target loader (popup90's OFF reader and mesh checks), the profiles
# and parameter sets readers.
# Built by scripts/fuzz.sh with -DPOPUP90_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "POPUP90_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()
foreach(t design layout stl off profiles)
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_link_libraries(fuzz_${t} PRIVATE popup90_core)
  target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
endforeach()
