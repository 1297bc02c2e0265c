#include "popup90/base/json_reader.hpp"

#include <cstdio>
#include <set>
#include <vector>

#include "popup90/base/error.hpp"

namespace popup90 {

using json = nlohmann::json;

std::string json_path_key(const std::string& k) {
  return !k.empty() && k.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") ==
                           std::string::npos
             ? k
             : quote_text(k);
}

std::string describe_json(const json& j) {
  switch (j.type()) {
    case json::value_t::string:
      return quote_text(j.get_ref<const std::string&>());
    case json::value_t::array:
      return "an array of " + std::to_string(j.size()) + (j.size() == 1 ? " value" : " values");
    case json::value_t::object:
      return "an object of " + std::to_string(j.size()) + (j.size() == 1 ? " key" : " keys");
    default:
      return j.dump();  // a number, true, false or null: short
  }
}

namespace {

// Checks every event, then hands it to nlohmann's (linear) DOM builder.
class StrictSax {
 public:
  StrictSax(json& root, const std::string& file, const JsonLimits& limits) : dom_(root), file_(file), limits_(limits) {}

  bool null() { return element() && dom_.null(); }
  bool boolean(bool v) { return element() && dom_.boolean(v); }
  bool number_integer(json::number_integer_t v) { return element() && dom_.number_integer(v); }
  bool number_unsigned(json::number_unsigned_t v) { return element() && dom_.number_unsigned(v); }
  bool number_float(json::number_float_t v, const std::string& s) { return element() && dom_.number_float(v, s); }
  bool string(std::string& s) {
    if (!element()) return false;
    bounded(s);
    return dom_.string(s);
  }
  bool binary(json::binary_t& b) { return element() && dom_.binary(b); }
  bool start_object(std::size_t n) {
    open(false);
    return dom_.start_object(n);
  }
  bool key(std::string& k) {
    bounded(k);
    Frame& f = frames_.back();
    f.key = k;
    if (!f.keys.insert(k).second) fail("duplicate key");
    return dom_.key(k);
  }
  bool end_object() {
    frames_.pop_back();
    return dom_.end_object();
  }
  bool start_array(std::size_t n) {
    open(true);
    return dom_.start_array(n);
  }
  bool end_array() {
    frames_.pop_back();
    return dom_.end_array();
  }
  template <class Exception>  // the concrete type: parse_error or out_of_range
  bool parse_error(std::size_t at, const std::string& token, const Exception& e) {
    return dom_.parse_error(at, token, e);  // throws it
  }

 private:
  static std::string shown(const std::string& k) { return json_path_key(k); }
  struct Frame {
    bool array;
    size_t index = 0;  // elements seen (arrays)
    std::string key;   // the latest key (objects)
    std::set<std::string> keys;
  };

  std::string path() const {
    std::string p;
    for (size_t i = 0; i < frames_.size(); ++i) {
      if (i == 8) return p + "...";  // deep enough to find it
      const Frame& f = frames_[i];
      if (f.array)
        p += "[" + std::to_string(f.index == 0 ? 0 : f.index - 1) + "]";
      else if (!f.key.empty())
        p += (p.empty() ? "" : ".") + shown(f.key);
    }
    return p;
  }
  // The path of the array the innermost frame is (for its limit), without an index.
  std::string array_path() const {
    std::string p;
    for (size_t i = 0; i + 1 < frames_.size(); ++i) {
      const Frame& f = frames_[i];
      if (f.array)
        p += "[" + std::to_string(f.index - 1) + "]";
      else
        p += (p.empty() ? "" : ".") + shown(f.key);
    }
    return p;
  }
  [[noreturn]] void fail(const std::string& msg) const {
    const std::string p = path();
    throw Error(file_ + ": " + (p.empty() ? "" : p + ": ") + msg);
  }
  void bounded(const std::string& s) const {
    if (s.size() > limits_.string)
      fail("a string of " + std::to_string(s.size()) + " bytes, more than the limit of " +
           std::to_string(limits_.string));
  }
  // A value starts: count it in the array it is an element of.
  bool element() {
    if (frames_.empty() || !frames_.back().array) return true;
    Frame& f = frames_.back();
    ++f.index;
    if (!limits_.arrays.empty())
      if (const std::string at = array_path(); limits_.arrays.count(at) && f.index > limits_.arrays.at(at).max) {
        const JsonLimits::Array& a = limits_.arrays.at(at);
        throw Error(file_ + ": " + at + ": more than " + std::to_string(a.max) + " " + a.what + ", popup90's limit");
      }
    return true;
  }
  void open(bool array) {
    element();
    if (frames_.size() >= limits_.depth) fail("nested deeper than " + std::to_string(limits_.depth) + " levels");
    frames_.push_back(Frame{array, 0, {}, {}});
  }

  nlohmann::detail::json_sax_dom_parser<json> dom_;
  const std::string& file_;
  const JsonLimits& limits_;
  std::vector<Frame> frames_;
};

}  // namespace

json parse_json_strict(const std::string& text, const std::string& file, const JsonLimits& limits) {
  json root;
  StrictSax sax(root, file, limits);
  try {
    json::sax_parse(text, &sax);
  } catch (const json::parse_error& e) {
    size_t line = 1, col = 1;
    for (size_t i = 0; i + 1 < e.byte && i < text.size(); ++i) {
      if (text[i] == '\n')
        line++, col = 1;
      else
        col++;
    }
    std::string what = e.what();
    if (auto pos = what.find("syntax error"); pos != std::string::npos) what = what.substr(pos);
    if (what.size() > 200) what = what.substr(0, 197) + "...";
    throw Error(file + ":" + std::to_string(line) + ":" + std::to_string(col) + ": invalid JSON: " + what);
  } catch (const json::exception& e) {
    // e.g. out_of_range 406, a number beyond double ("1e999"): found by fuzzing (tests/bad/number_overflow).
    std::string what = e.what();
    if (auto pos = what.find("] "); pos != std::string::npos) what = what.substr(pos + 2);
    if (what.size() > 120) what = what.substr(0, 117) + "...";
    throw Error(file + ": invalid JSON: " + what);
  }
  return root;
}

}  // namespace popup90
