#include "io/json_util.hpp"

#include <bsolid/io/limits.hpp>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace bsolid::io::detail {

namespace {

// A SAX pass that keeps the JSON pointer of the value being read, to say where a value the DOM
// parser refused (a number that overflows a double) sits.
class Locator : public nlohmann::json_sax<json> {
 public:
  std::string failed;

  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override { return open(false); }
  bool key(string_t& k) override {
    stack_.back().key = k;
    return true;
  }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override { return open(true); }
  bool end_array() override { return close(); }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override {
    failed = here();
    return false;
  }

 private:
  struct Frame {
    bool array;
    std::size_t next = 0;
    std::string key;
  };
  std::vector<Frame> stack_;

  std::string here() const {
    std::string p;
    for (const Frame& f : stack_) {
      p += '/';
      if (f.array) {
        p += std::to_string(f.next);
        continue;
      }
      for (char c : f.key)
        p += c == '~' ? std::string("~0") : c == '/' ? std::string("~1") : std::string(1, c);
    }
    return p;
  }
  bool value() {
    if (!stack_.empty() && stack_.back().array) ++stack_.back().next;
    return true;
  }
  bool open(bool array) {
    stack_.push_back({array, 0, {}});
    return true;
  }
  bool close() {
    stack_.pop_back();
    return value();
  }
};

std::string locate_parse_failure(const std::string& text) {
  Locator loc;
  json::sax_parse(text, &loc);
  return loc.failed;
}

// The parser's message without its "[json.exception.parse_error.101] parse error at line 1, column
// 7: " prefix (internal names a user cannot act on); the line and column are kept in our words.
std::string parser_words(const json::exception& e) {
  std::string m = e.what();
  if (m.rfind("[json.exception.", 0) == 0) {
    const std::size_t close = m.find("] ");
    if (close != std::string::npos) m.erase(0, close + 2);
  }
  const std::string lead = "parse error at ";
  if (m.rfind(lead, 0) == 0) {
    const std::size_t colon = m.find(": ");
    if (colon != std::string::npos)
      m = m.substr(lead.size(), colon - lead.size()) + ": " + m.substr(colon + 2);
  }
  const std::string syntax = "syntax error while parsing ";
  if (const std::size_t at = m.find(syntax); at != std::string::npos)
    m.replace(at, syntax.size(), "in a JSON ");
  return m;
}

}  // namespace

json parse_json_file(const std::filesystem::path& path) {
  check_input_file(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DataError(path.string(), "", "cannot open the file for reading");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_json_text(ss.str(), path);
}

json parse_json_text(const std::string& text, const std::filesystem::path& path) {
  // The parser takes a NUL byte for the end of the text and would ignore whatever follows it.
  if (const std::size_t nul = text.find('\0'); nul != std::string::npos)
    throw DataError(path.string(), "",
                    "not valid JSON (byte " + std::to_string(nul + 1) +
                        "): a NUL byte, which JSON text cannot contain (is this a binary file?)");
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    throw DataError(path.string(), "",
                    "not valid JSON (byte " + std::to_string(e.byte) + "): " + parser_words(e));
  } catch (const json::exception& e) {
    // e.g. a number too large for a double (1e999): JSON has no infinity. Say where it is.
    const std::string where = locate_parse_failure(text);
    throw DataError(path.string(), where,
                    where.empty() ? "not readable JSON: " + parser_words(e)
                                  : "not a finite number: " + parser_words(e));
  }
}

}  // namespace bsolid::io::detail
