// Golden figures: what every example renders to today (native print volume, triangle count,
// bounding box, and the generated .scad text), recorded in tests/golden/, so moving code around
// (issue 14) cannot change an output unnoticed. Volumes agree to 1e-6 relative, the .scad text
// byte for byte. POPUP90_RECORD_GOLDEN=1 writes the files anew (after a change meant to alter them).
#include <cstdlib>

#include <nlohmann/json.hpp>

#include "checks.hpp"

using namespace popup90;
using namespace popup90::test;
namespace fs = std::filesystem;

namespace {

const fs::path golden = fs::path(POPUP90_SOURCE_DIR) / "tests" / "golden";

nlohmann::json figures(const MeshReport& m) {
  return {{"volume", m.volume},
          {"triangles", m.triangles},
          {"bbox", {m.bbox.min.x, m.bbox.min.y, m.bbox.min.z, m.bbox.max.x, m.bbox.max.y, m.bbox.max.z}}};
}

}  // namespace

TEST_CASE("golden: every example renders to its recorded figures and .scad text") {
  const bool record = std::getenv("POPUP90_RECORD_GOLDEN") != nullptr;
  for (const std::string ex : {"single", "siblings", "tree", "torus", "tower", "double-torus", "bunny"}) {
    CAPTURE(ex);
    const fs::path out = fs::absolute("golden_" + ex);
    fs::remove_all(out);
    const Cmd r = run(std::string(POPUP90_BIN) + " render " + example(ex) + " -q -o " + (out / (ex + ".stl")).string());
    INFO(r.out);
    REQUIRE(r.rc == 0);
    const nlohmann::json got = figures(analyze(read_stl((out / (ex + ".stl")).string())));
    const std::string scad = read_text_file((out / (ex + ".scad")).string());
    if (record) {
      write_file_atomic((golden / (ex + ".json")).string(), got.dump(1) + "\n");
      write_file_atomic((golden / (ex + ".scad")).string(), scad);
      continue;
    }
    const auto want = nlohmann::json::parse(read_text_file((golden / (ex + ".json")).string()));
    CHECK(got["volume"].get<double>() == doctest::Approx(want["volume"].get<double>()).epsilon(1e-6));
    CHECK(got["triangles"] == want["triangles"]);
    for (size_t i = 0; i < 6; ++i)
      CHECK(got["bbox"][i].get<double>() == doctest::Approx(want["bbox"][i].get<double>()).epsilon(1e-9));
    CHECK_MESSAGE(scad == read_text_file((golden / (ex + ".scad")).string()),
                  "the .scad of " << ex << " changed: diff " << (out / (ex + ".scad")).string() << " "
                                  << (golden / (ex + ".scad")).string());
  }
}
