#include <bsolid/errors.hpp>
#include <bsolid/io/label_table.hpp>
#include <bsolid/io/limits.hpp>

#include "io/json_util.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

namespace bsolid::io {

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The same white space as std::isspace, which splits the tokens: a line of a form feed alone
// once passed as text and gave no token (found by fuzz_labels).
std::string trim(const std::string& s) {
  const char* const space = " \t\r\n\v\f";
  const auto b = s.find_first_not_of(space);
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(space) - b + 1);
}

// A whole number written as one ("86", "+3"), or none.
std::optional<long long> as_index(const std::string& s) {
  if (s.empty() || s.size() > 18) return std::nullopt;
  std::size_t at = (s[0] == '+' || s[0] == '-') ? 1 : 0;
  if (at == s.size()) return std::nullopt;
  for (std::size_t i = at; i < s.size(); ++i)
    if (!std::isdigit(static_cast<unsigned char>(s[i]))) return std::nullopt;
  return std::stoll(s);
}

std::optional<double> as_number(const std::string& s) {
  if (s.empty()) return std::nullopt;
  std::istringstream in(s);
  double x = 0;
  in >> x;
  if (in.fail() || !in.eof() || !std::isfinite(x)) return std::nullopt;
  return x;
}

// Where an entry came from, for messages: "line 7".
struct At {
  const std::string& file;
  std::size_t line;
  [[noreturn]] void fail(const std::string& why) const {
    throw DataError(file, "", "line " + std::to_string(line) + ": " + why);
  }
};

std::array<double, 3> rgb255(const std::array<std::string, 3>& text, const At& at) {
  std::array<double, 3> c{};
  for (int i = 0; i < 3; ++i) {
    const auto x = as_number(text[i]);
    if (!x) at.fail("colour component \"" + text[i] + "\" is not a number");
    if (*x < 0 || *x > 255) at.fail("colour component " + text[i] + " is outside 0-255");
    c[i] = *x / 255.0;
  }
  return c;
}

void add(LabelTable& table, long long index, LabelInfo info, const At& at,
         std::map<long long, std::size_t>& line_of) {
  if (info.name.empty()) at.fail("label " + std::to_string(index) + " has an empty name");
  if (const auto it = line_of.find(index); it != line_of.end())
    at.fail("label " + std::to_string(index) + " is given twice (also on line " +
            std::to_string(it->second) + ")");
  line_of[index] = at.line;
  table[index] = std::move(info);
}

// Whitespace-separated tokens; a double-quoted run is one token without its quotes (ITK-SNAP).
std::vector<std::string> tokens(const std::string& line, const At& at, bool& quoted) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < line.size()) {
    if (std::isspace(static_cast<unsigned char>(line[i]))) {
      ++i;
      continue;
    }
    if (line[i] == '"') {
      const auto end = line.find('"', i + 1);
      if (end == std::string::npos) at.fail("a quoted name has no closing quote");
      out.push_back(line.substr(i + 1, end - i - 1));
      quoted = true;
      i = end + 1;
      continue;
    }
    std::size_t j = i;
    while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
    out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

// Slicer (index name r g b a) and ITK-SNAP (index r g b a vis mesh "name") lines.
void read_text_table(std::istream& in, const std::string& file, LabelTable& table) {
  std::map<long long, std::size_t> line_of;
  std::string line;
  for (std::size_t n = 1; std::getline(in, line); ++n) {
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const At at{file, n};
    bool quoted = false;
    const auto tok = tokens(t, at, quoted);
    if (tok.empty()) continue;
    const auto index = as_index(tok[0]);
    if (!index) at.fail("expected a label index (a whole number) first, got \"" + tok[0] + "\"");
    LabelInfo info;
    if (quoted) {  // ITK-SNAP: index r g b a visible mesh "name"
      if (tok.size() != 8)
        at.fail("an ITK-SNAP label line has 8 fields (index r g b a visible mesh \"name\"), got " +
                std::to_string(tok.size()));
      info.name = tok[7];
      info.color = rgb255({tok[1], tok[2], tok[3]}, at);
    } else {  // Slicer: index name r g b a; a name written with spaces keeps them
      std::size_t numbers = 0;
      while (numbers + 1 < tok.size() && as_number(tok[tok.size() - 1 - numbers])) ++numbers;
      if (tok.size() < 2) at.fail("expected \"index name r g b a\" (3D Slicer colour table)");
      std::size_t name_end = tok.size();
      if (numbers >= 3) {
        const std::size_t first = tok.size() - (numbers >= 4 ? 4 : 3);
        info.color = rgb255({tok[first], tok[first + 1], tok[first + 2]}, at);
        name_end = first;
      } else if (numbers > 0) {
        at.fail("expected \"index name r g b a\" (3D Slicer colour table): " +
                std::to_string(numbers) + " colour value(s) after the name");
      }
      if (name_end <= 1) at.fail("label " + std::to_string(*index) + " has no name");
      for (std::size_t i = 1; i < name_end; ++i) info.name += (i > 1 ? " " : "") + tok[i];
    }
    add(table, *index, std::move(info), at, line_of);
  }
}

// One CSV record: commas, double quotes around a field that holds one ("" inside is a quote).
std::vector<std::string> csv_fields(const std::string& line, const At& at) {
  std::vector<std::string> out(1);
  bool in_quotes = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (in_quotes) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"')
        out.back() += '"', ++i;
      else if (c == '"')
        in_quotes = false;
      else
        out.back() += c;
    } else if (c == '"') {
      in_quotes = true;
    } else if (c == ',') {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  if (in_quotes) at.fail("a quoted field has no closing quote");
  for (auto& f : out) f = trim(f);
  return out;
}

void read_csv_table(std::istream& in, const std::string& file, LabelTable& table) {
  std::map<long long, std::size_t> line_of;
  // Columns: index, name, r, g, b; by default in that order, or as a header line names them.
  int index_col = 0, name_col = 1;
  std::array<int, 3> color_col{2, 3, 4};
  bool first = true;
  std::string line;
  for (std::size_t n = 1; std::getline(in, line); ++n) {
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const At at{file, n};
    const auto f = csv_fields(t, at);
    if (first && !as_index(f[0])) {  // a header
      index_col = name_col = -1;
      color_col = {-1, -1, -1};
      for (int c = 0; c < static_cast<int>(f.size()); ++c) {
        const std::string h = lower(f[c]);
        if (h == "index" || h == "label" || h == "labelvalue" || h == "value" || h == "id")
          index_col = c;
        else if (h == "name" || h == "labelname" || h == "label_name" || h == "structure")
          name_col = c;
        else if (h == "r" || h == "red" || h == "color_r")
          color_col[0] = c;
        else if (h == "g" || h == "green" || h == "color_g")
          color_col[1] = c;
        else if (h == "b" || h == "blue" || h == "color_b")
          color_col[2] = c;
      }
      if (index_col < 0 || name_col < 0)
        at.fail(
            "the header names no index column (index, label, LabelValue) or no name column "
            "(name, LabelName)");
      first = false;
      continue;
    }
    first = false;
    const auto field = [&](int c) { return c >= 0 && c < static_cast<int>(f.size()) ? f[c] : ""; };
    const auto index = as_index(field(index_col));
    if (!index)
      at.fail("expected a label index (a whole number), got \"" + field(index_col) + "\"");
    LabelInfo info;
    info.name = field(name_col);
    const bool any_color = !field(color_col[0]).empty() || !field(color_col[1]).empty() ||
                           !field(color_col[2]).empty();
    if (any_color)
      info.color = rgb255({field(color_col[0]), field(color_col[1]), field(color_col[2])}, at);
    add(table, *index, std::move(info), at, line_of);
  }
}

void read_json_table(const std::filesystem::path& path, LabelTable& table) {
  const std::string file = path.string();
  const detail::json doc = detail::parse_json_file(path);
  const detail::Node root{doc, file, ""};
  if (!doc.is_object())
    root.fail("expected an object of label index to name, {\"86\": \"autochthon_left\"}");
  for (const auto& [key, value] : doc.items()) {
    const detail::Node entry = root[key];
    const auto index = as_index(key);
    if (!index) entry.fail("a label index is a whole number, got \"" + key + "\"");
    LabelInfo info;
    if (value.is_string()) {
      info.name = entry.string();
    } else if (value.is_object()) {
      info.name = entry["name"].string();
      if (entry.has("color")) {
        const detail::Node c = entry["color"];
        if (!c.value.is_array() || c.size() != 3) c.fail("expected a colour [r, g, b] in 0-255");
        std::array<double, 3> rgb{};
        for (int i = 0; i < 3; ++i) {
          const double x = c[i].number();
          if (!(x >= 0 && x <= 255)) c[i].fail("a colour component is in 0-255");
          rgb[i] = x / 255.0;
        }
        info.color = rgb;
      }
    } else {
      entry.fail("expected a name or {\"name\": ..., \"color\": [r, g, b]}");
    }
    if (info.name.empty()) entry.fail("label " + key + " has an empty name");
    if (table.count(*index)) entry.fail("label " + std::to_string(*index) + " is given twice");
    table[*index] = std::move(info);
  }
}

}  // namespace

LabelTable read_label_table(const std::filesystem::path& path) {
  const std::string file = path.string();
  const std::string ext = lower(path.extension().string());
  LabelTable table;
  check_input_file(path);
  if (ext == ".json") {
    read_json_table(path, table);
  } else {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw DataError(file, "", "cannot open the label table");
    if (ext == ".csv")
      read_csv_table(in, file, table);
    else
      read_text_table(in, file, table);
  }
  if (table.empty())
    throw DataError(file, "",
                    "no label in the table (expected a 3D Slicer colour table, an ITK-SNAP label "
                    "description, a CSV of index,name or a JSON object; docs/formats/volumes.md)");
  return table;
}

bool name_matches(const std::string& name, const std::string& pattern) {
  // Iterative glob: on a mismatch after '*', let the star take one more character.
  const std::string s = lower(name), p = lower(pattern);
  std::size_t i = 0, j = 0, star = std::string::npos, mark = 0;
  while (i < s.size()) {
    if (j < p.size() && (p[j] == '?' || p[j] == s[i])) {
      ++i, ++j;
    } else if (j < p.size() && p[j] == '*') {
      star = j++, mark = i;
    } else if (star != std::string::npos) {
      j = star + 1, i = ++mark;
    } else {
      return false;
    }
  }
  while (j < p.size() && p[j] == '*') ++j;
  return j == p.size();
}

}  // namespace bsolid::io
