// Number checks for the CLI's options: finite numbers only (CLI11's own range checks let "nan"
// through and print the largest double with all 309 of its digits), said in a maker's words.
#pragma once
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

#include <CLI/CLI.hpp>

#include "popup90/base/error.hpp"

namespace popup90::cli {

// A validator for a number option: finite, and above `min` (or at least it, with `inclusive`)
// and at most `max`. The message says the rule and the value given: "must be > 0, got -1".
inline CLI::Validator number(double min, double max, bool inclusive_min, const std::string& rule) {
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        const std::string got = ", got " + (text.size() > 40 ? text.substr(0, 37) + "..." : text);
        if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v))
          return "expected a finite number" + got;
        if (v < min || (!inclusive_min && v == min) || v > max) return "must be " + rule + got;
        return "";
      },
      "", "NUMBER");
}
inline CLI::Validator positive() { return number(0, std::numeric_limits<double>::max(), false, "> 0"); }
inline CLI::Validator non_negative() { return number(0, std::numeric_limits<double>::max(), true, ">= 0"); }
inline CLI::Validator finite() {
  return number(-std::numeric_limits<double>::max(), std::numeric_limits<double>::max(), true, "finite");
}
inline CLI::Validator between(double lo, double hi) {
  return number(lo, hi, true, "between " + fmt_short(lo) + " and " + fmt_short(hi));
}

}  // namespace popup90::cli
