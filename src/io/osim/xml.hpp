#pragma once
// Reading an .osim file's elements (tinyxml2): each failure a DataError naming the file and the
// element's XML path ("JointSet/CustomJoint[knee_r]/SpatialTransform"), and the names by which
// the file refers to its elements.
#include <bsolid/types.hpp>

#include <tinyxml2.h>

#include <cstddef>
#include <string>
#include <vector>

namespace bsolid::io::osim {

using tinyxml2::XMLElement;

/// "Tag[name]", or "Tag" for an element without a name.
std::string label(const XMLElement* e);
/// The XML path of `e` below the element at `where` (an empty `where`: the model).
std::string below(const std::string& where, const XMLElement* e);
/// The name attribute, or "".
std::string name_of(const XMLElement* e);
/// The last component of a socket's path, "/jointset/knee_r/knee_angle_r" -> "knee_angle_r".
std::string last_component(const std::string& path);

/// Reads elements of one file, each failure a DataError naming the file and the XML path.
struct Reader {
  std::string file;

  [[noreturn]] void fail(const std::string& where, const std::string& why) const;
  /// The first child element `child`; fails when there is none.
  const XMLElement* need(const XMLElement* e, const char* child, const std::string& where) const;
  /// The element's text, without leading and trailing white space.
  std::string text(const XMLElement* e) const;
  /// The white-space separated finite numbers of the element's text.
  std::vector<double> numbers(const XMLElement* e, const std::string& where) const;
  /// Exactly n of them.
  std::vector<double> numbers(const XMLElement* e, const std::string& where, std::size_t n) const;
  /// The one number of the child element `child` (needed).
  double number(const XMLElement* parent, const char* child, const std::string& where) const;
  /// The one number of the child element `child`, or `fallback` when there is no such child.
  double number_or(const XMLElement* parent, const char* child, const std::string& where,
                   double fallback) const;
  /// The three numbers of the child element `child` (needed).
  Vector vec3(const XMLElement* parent, const char* child, const std::string& where) const;
};

}  // namespace bsolid::io::osim
