# Writes a header with the template and library as raw string literals.
file(READ ${TEMPLATE} tmpl)
file(READ ${LIBRARY} lib)
file(READ ${SLICER} slicer)
file(WRITE ${OUT} "// generated from templates/ and scad_lib/: do not edit\n#pragma once\nnamespace popup90::resources {\n")
file(APPEND ${OUT} "inline constexpr const char* kScadTemplate = R\"p90res(${tmpl})p90res\";\n")
file(APPEND ${OUT} "inline constexpr const char* kScadLibrary = R\"p90res(${lib})p90res\";\n")
file(APPEND ${OUT} "inline constexpr const char* kSlicerConfig = R\"p90res(${slicer})p90res\";\n}\n")
