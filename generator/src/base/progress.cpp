#include "popup90/base/progress.hpp"

namespace popup90 {

namespace {
class Silent : public Progress {
 public:
  void say(const std::string&) override {}
  void status(const std::string&, size_t, size_t) override {}
  void finish() override {}
};
}  // namespace

Progress& silent() {
  static Silent s;
  return s;
}

}  // namespace popup90
