// Reading an .osim file's elements: names, XML paths and numbers.
#include "io/osim/xml.hpp"

#include <bsolid/errors.hpp>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace bsolid::io::osim {

std::string label(const XMLElement* e) {
  const char* n = e->Attribute("name");
  return n ? std::string(e->Name()) + "[" + n + "]" : std::string(e->Name());
}
std::string below(const std::string& where, const XMLElement* e) {
  return where.empty() ? label(e) : where + "/" + label(e);
}
std::string name_of(const XMLElement* e) {
  const char* n = e->Attribute("name");
  return n ? n : "";
}
std::string last_component(const std::string& path) {
  const auto k = path.find_last_of('/');
  return k == std::string::npos ? path : path.substr(k + 1);
}

void Reader::fail(const std::string& where, const std::string& why) const {
  throw DataError(file, where, why);
}
const XMLElement* Reader::need(const XMLElement* e, const char* child,
                               const std::string& where) const {
  const XMLElement* c = e->FirstChildElement(child);
  if (!c) fail(where, std::string("expected a <") + child + "> element");
  return c;
}
std::string Reader::text(const XMLElement* e) const {
  const char* t = e->GetText();
  std::string s = t ? t : "";
  const auto a = s.find_first_not_of(" \t\r\n"), b = s.find_last_not_of(" \t\r\n");
  return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}
std::vector<double> Reader::numbers(const XMLElement* e, const std::string& where) const {
  std::vector<double> out;
  std::istringstream in(text(e));
  std::string token;
  while (in >> token) {
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (end != token.c_str() + token.size() || errno == ERANGE || !std::isfinite(v))
      fail(where, "'" + token + "' is not a finite number");
    out.push_back(v);
  }
  return out;
}
std::vector<double> Reader::numbers(const XMLElement* e, const std::string& where,
                                    std::size_t n) const {
  auto v = numbers(e, where);
  if (v.size() != n)
    fail(where, "expected " + std::to_string(n) + " numbers, found " + std::to_string(v.size()));
  return v;
}
double Reader::number(const XMLElement* parent, const char* child, const std::string& where) const {
  const std::string w = where + "/" + child;
  return numbers(need(parent, child, where), w, 1)[0];
}
double Reader::number_or(const XMLElement* parent, const char* child, const std::string& where,
                         double fallback) const {
  return parent->FirstChildElement(child) ? number(parent, child, where) : fallback;
}
Vector Reader::vec3(const XMLElement* parent, const char* child, const std::string& where) const {
  const auto v = numbers(need(parent, child, where), where + "/" + child, 3);
  return {v[0], v[1], v[2]};
}

}  // namespace bsolid::io::osim
