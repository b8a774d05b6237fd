#pragma once
// Private helpers for reading JSON inputs: every accessor names the file and the JSON pointer of
// what it reads, so a DataError says exactly where the bad value is.
#include <bsolid/errors.hpp>
#include <bsolid/types.hpp>

#include <nlohmann/json.hpp>

#include <climits>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <string>
#include <vector>

namespace bsolid::io::detail {

using nlohmann::json;

/// A JSON value together with where it came from.
struct Node {
  const json& value;
  const std::string& file;
  std::string path;  // JSON pointer, "" for the root

  [[noreturn]] void fail(const std::string& what) const {
    throw DataError(file, path.empty() ? "/" : path, what);
  }
  bool has(const std::string& key) const { return value.is_object() && value.contains(key); }
  Node operator[](const std::string& key) const {
    if (!value.is_object()) fail("expected an object");
    if (!value.contains(key)) fail("missing key \"" + key + "\"");
    return {value.at(key), file, path + "/" + key};
  }
  Node operator[](std::size_t i) const {
    if (!value.is_array()) fail(std::string("expected an array, got ") + value.type_name());
    if (i >= value.size())
      fail("expected at least " + std::to_string(i + 1) + " entries, got " +
           std::to_string(value.size()));
    return {value[i], file, path + "/" + std::to_string(i)};
  }
  std::size_t size() const { return value.size(); }
  /// Fails at the first key of this object that is not one of `known` (a misspelt key would
  /// otherwise be ignored in silence), naming the known ones.
  void only(std::initializer_list<const char*> known, const char* what = "key") const {
    if (!value.is_object()) return;
    for (const auto& [key, v] : value.items()) {
      bool ok = false;
      for (const char* k : known) ok = ok || key == k;
      if (ok) continue;
      std::string list;
      for (const char* k : known) list += (list.empty() ? "" : ", ") + std::string(k);
      Node{v, file, path + "/" + key}.fail("unknown " + std::string(what) + " \"" + key +
                                           "\" (known: " + list + ")");
    }
  }

  const json& array(std::size_t min_size = 0) const {
    if (!value.is_array()) fail(std::string("expected an array, got ") + value.type_name());
    if (value.size() < min_size)
      fail("expected at least " + std::to_string(min_size) + " entries, got " +
           std::to_string(value.size()));
    return value;
  }
  std::string string() const {
    if (!value.is_string()) fail(std::string("expected a string, got ") + value.type_name());
    return value.get<std::string>();
  }
  double number() const {
    if (!value.is_number()) fail(std::string("expected a number, got ") + value.type_name());
    const double x = value.get<double>();
    if (!std::isfinite(x)) fail("not a finite number");
    return x;
  }
  int integer() const {
    if (!value.is_number_integer())
      fail(std::string("expected an integer, got ") + value.type_name());
    // get<int>() wraps 4294967297 round to 1: refuse what an int cannot hold instead.
    if (value.is_number_unsigned()
            ? value.get<std::uint64_t>() > INT_MAX
            : value.get<std::int64_t>() < INT_MIN || value.get<std::int64_t>() > INT_MAX)
      fail("integer " + value.dump() + " is out of range");
    return value.get<int>();
  }
  bool boolean() const {
    if (!value.is_boolean()) fail(std::string("expected true or false, got ") + value.type_name());
    return value.get<bool>();
  }
  Point point() const {
    // NaN and infinity are not JSON; a writer that emits them produces null or bare words, which
    // the parser rejects, or strings. Either way the message points here.
    if (!value.is_array() || value.size() != 3) fail("expected a point [x, y, z]");
    return Point((*this)[0].number(), (*this)[1].number(), (*this)[2].number());
  }
  std::vector<Point> points(std::size_t min_size = 0) const {
    array(min_size);
    std::vector<Point> out;
    out.reserve(value.size());
    for (std::size_t i = 0; i < value.size(); ++i) out.push_back((*this)[i].point());
    return out;
  }
  template <std::size_t N, class F>
  std::array<std::invoke_result_t<F, Node>, N> fixed(F&& each) const {
    if (!value.is_array() || value.size() != N)
      fail("expected an array of " + std::to_string(N) + " entries");
    std::array<std::invoke_result_t<F, Node>, N> out;
    for (std::size_t i = 0; i < N; ++i) out[i] = each((*this)[i]);
    return out;
  }
};

/// Parses a JSON file; a syntax error becomes a DataError with the byte offset.
json parse_json_file(const std::filesystem::path& path);
/// The same for text read from (or standing for) `path`, which the messages name.
json parse_json_text(const std::string& text, const std::filesystem::path& path);

}  // namespace bsolid::io::detail
