// .osim models through tinyxml2, and OpenSim 4's kinematics rebuilt from the file: each joint
// places its child body as X_G,child = X_G,parent * X_parent,F * X_FM(q) * X_child,M^-1, F and M
// its two offset frames, X_FM the joint's own motion (a CustomJoint's SpatialTransform: three
// rotations in sequence, each about its axis in the frame the previous ones left, and a
// translation along three axes of F).
#include <bsolid/centroid_curve.hpp>
#include <bsolid/errors.hpp>
#include <bsolid/io/atomic_write.hpp>
#include <bsolid/io/limits.hpp>
#include <bsolid/io/osim.hpp>

#include <tinyxml2.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <set>
#include <sstream>

namespace bsolid::io {

namespace {

using tinyxml2::XMLElement;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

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

// Reads elements of one file, each failure a DataError naming the file and the XML path.
struct Reader {
  std::string file;

  [[noreturn]] void fail(const std::string& where, const std::string& why) const {
    throw DataError(file, where, why);
  }
  const XMLElement* need(const XMLElement* e, const char* child, const std::string& where) const {
    const XMLElement* c = e->FirstChildElement(child);
    if (!c) fail(where, std::string("expected a <") + child + "> element");
    return c;
  }
  std::string text(const XMLElement* e) const {
    const char* t = e->GetText();
    std::string s = t ? t : "";
    const auto a = s.find_first_not_of(" \t\r\n"), b = s.find_last_not_of(" \t\r\n");
    return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
  }
  std::vector<double> numbers(const XMLElement* e, const std::string& where) const {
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
  std::vector<double> numbers(const XMLElement* e, const std::string& where, std::size_t n) const {
    auto v = numbers(e, where);
    if (v.size() != n)
      fail(where, "expected " + std::to_string(n) + " numbers, found " + std::to_string(v.size()));
    return v;
  }
  double number(const XMLElement* parent, const char* child, const std::string& where) const {
    const std::string w = where + "/" + child;
    return numbers(need(parent, child, where), w, 1)[0];
  }
  double number_or(const XMLElement* parent, const char* child, const std::string& where,
                   double fallback) const {
    return parent->FirstChildElement(child) ? number(parent, child, where) : fallback;
  }
  Vector vec3(const XMLElement* parent, const char* child, const std::string& where) const {
    const auto v = numbers(need(parent, child, where), where + "/" + child, 3);
    return {v[0], v[1], v[2]};
  }
};

// One-argument functions of OpenSim's Common library that joints and path points use.
struct Function {
  enum class Kind { Constant, Linear, Polynomial, PiecewiseLinear, Spline, Multiplier };
  Kind kind = Kind::Constant;
  std::vector<double> coef;  // constant {v}; linear {slope, intercept}; polynomial highest first
  std::vector<double> x, y, b, c, d;  // knots, values and the cubic pieces' coefficients
  double scale = 1;
  std::shared_ptr<const Function> inner;

  /// d f / dq (one-sided at a knot, where the spline's pieces agree to rounding).
  double slope(double q) const {
    switch (kind) {
      case Kind::Constant:
        return 0;
      case Kind::Linear:
        return coef[0];
      case Kind::Polynomial: {
        double v = 0, dv = 0;
        for (double k : coef) dv = dv * q + v, v = v * q + k;
        return dv;
      }
      case Kind::Multiplier:
        return scale * inner->slope(q);
      case Kind::PiecewiseLinear:
      case Kind::Spline:
        break;
    }
    const std::size_t n = x.size();
    if (q <= x[0]) return b[0];
    if (q >= x[n - 1]) return b[n - 1];
    const std::size_t k =
        std::min<std::size_t>(std::upper_bound(x.begin(), x.end(), q) - x.begin() - 1, n - 2);
    const double t = q - x[k];
    return b[k] + t * (2 * c[k] + 3 * t * d[k]);
  }

  double operator()(double q) const {
    switch (kind) {
      case Kind::Constant:
        return coef[0];
      case Kind::Linear:
        return coef[0] * q + coef[1];
      case Kind::Polynomial: {
        double v = 0;
        for (double k : coef) v = v * q + k;
        return v;
      }
      case Kind::Multiplier:
        return scale * (*inner)(q);
      case Kind::PiecewiseLinear:
      case Kind::Spline:
        break;
    }
    const std::size_t n = x.size();
    // Outside the knots both continue along the end slope (as OpenSim does, quietly).
    if (q <= x[0]) return y[0] + (q - x[0]) * b[0];
    if (q >= x[n - 1]) return y[n - 1] + (q - x[n - 1]) * b[n - 1];
    const std::size_t k =
        std::min<std::size_t>(std::upper_bound(x.begin(), x.end(), q) - x.begin() - 1, n - 2);
    const double t = q - x[k];
    return y[k] + t * (b[k] + t * (c[k] + t * d[k]));
  }
};

// SimmSpline is the cubic spline of Forsythe, Malcolm & Moler (Computer Methods for Mathematical
// Computations, 1977, SPLINE): second derivatives s_i = 6 sigma_i from a tridiagonal system whose
// end rows match the third derivative of the cubic through the four end points (zero third
// derivative for three points; a straight line for two).
void fit_fmm_spline(Function& f) {
  const std::size_t n = f.x.size();
  const auto& x = f.x;
  const auto& y = f.y;
  f.b.assign(n, 0);
  f.c.assign(n, 0);
  f.d.assign(n, 0);
  if (n == 2) {
    f.b[0] = f.b[1] = (y[1] - y[0]) / (x[1] - x[0]);
    return;
  }
  std::vector<double> h(n - 1), slope(n - 1), diag(n), rhs(n, 0.0), sigma(n);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    h[i] = x[i + 1] - x[i];
    slope[i] = (y[i + 1] - y[i]) / h[i];
  }
  diag[0] = -h[0];
  diag[n - 1] = -h[n - 2];
  for (std::size_t i = 1; i + 1 < n; ++i) {
    diag[i] = 2 * (h[i - 1] + h[i]);
    rhs[i] = slope[i] - slope[i - 1];
  }
  if (n > 3) {
    rhs[0] = h[0] * h[0] * (rhs[2] / (x[3] - x[1]) - rhs[1] / (x[2] - x[0])) / (x[3] - x[0]);
    rhs[n - 1] = -h[n - 2] * h[n - 2] *
                 (rhs[n - 2] / (x[n - 1] - x[n - 3]) - rhs[n - 3] / (x[n - 2] - x[n - 4])) /
                 (x[n - 1] - x[n - 4]);
  }
  // Symmetric tridiagonal, off-diagonal h: elimination without pivoting, as the method states.
  for (std::size_t i = 1; i < n; ++i) {
    const double m = h[i - 1] / diag[i - 1];
    diag[i] -= m * h[i - 1];
    rhs[i] -= m * rhs[i - 1];
  }
  sigma[n - 1] = rhs[n - 1] / diag[n - 1];
  for (std::size_t i = n - 1; i-- > 0;) sigma[i] = (rhs[i] - h[i] * sigma[i + 1]) / diag[i];
  for (std::size_t i = 0; i + 1 < n; ++i) {
    f.b[i] = slope[i] - h[i] * (sigma[i + 1] + 2 * sigma[i]);
    f.d[i] = (sigma[i + 1] - sigma[i]) / h[i];
    f.c[i] = 3 * sigma[i];
  }
  f.b[n - 1] = slope[n - 2] + h[n - 2] * (sigma[n - 2] + 2 * sigma[n - 1]);
  f.c[n - 1] = 3 * sigma[n - 1];
  f.d[n - 1] = f.d[n - 2];
}

const std::set<std::string> kFunctionTypes = {"Constant",           "LinearFunction",
                                              "PolynomialFunction", "PiecewiseLinearFunction",
                                              "SimmSpline",         "MultiplierFunction"};

bool looks_like_function(const XMLElement* e) {
  const std::string n = e->Name();
  auto ends = [&](const std::string& s) {
    return n.size() >= s.size() && n.compare(n.size() - s.size(), s.size(), s) == 0;
  };
  return kFunctionTypes.count(n) || ends("Function") || ends("Spline") || name_of(e) == "function";
}

Function read_function(const Reader& r, const XMLElement* e, const std::string& where);

// The function held by `parent` (directly, or in a <function> wrapper as older files write it).
Function function_in(const Reader& r, const XMLElement* parent, const std::string& where) {
  for (const XMLElement* e = parent->FirstChildElement(); e; e = e->NextSiblingElement()) {
    if (std::string(e->Name()) == "function" && !e->Attribute("name"))
      return function_in(r, e, where + "/function");
    if (looks_like_function(e)) return read_function(r, e, below(where, e));
  }
  r.fail(where, "expected a function (Constant, LinearFunction, SimmSpline, ...)");
}

Function read_function(const Reader& r, const XMLElement* e, const std::string& where) {
  const std::string type = e->Name();
  Function f;
  if (type == "Constant") {
    f.coef = {r.number(e, "value", where)};
  } else if (type == "LinearFunction") {
    f.kind = Function::Kind::Linear;
    f.coef = r.numbers(r.need(e, "coefficients", where), where + "/coefficients", 2);
  } else if (type == "PolynomialFunction") {
    f.kind = Function::Kind::Polynomial;
    f.coef = r.numbers(r.need(e, "coefficients", where), where + "/coefficients");
    if (f.coef.empty()) r.fail(where + "/coefficients", "expected at least one coefficient");
  } else if (type == "SimmSpline" || type == "PiecewiseLinearFunction") {
    f.x = r.numbers(r.need(e, "x", where), where + "/x");
    f.y = r.numbers(r.need(e, "y", where), where + "/y");
    if (f.x.size() != f.y.size())
      r.fail(where,
             "x has " + std::to_string(f.x.size()) + " values and y " + std::to_string(f.y.size()));
    if (f.x.size() < 2) r.fail(where + "/x", "expected at least two points");
    for (std::size_t i = 1; i < f.x.size(); ++i)
      if (!(f.x[i] > f.x[i - 1]))
        r.fail(where + "/x", "x must increase (x[" + std::to_string(i) +
                                 "] = " + std::to_string(f.x[i]) + " after " +
                                 std::to_string(f.x[i - 1]) + ")");
    if (type == "SimmSpline") {
      f.kind = Function::Kind::Spline;
      fit_fmm_spline(f);
    } else {
      f.kind = Function::Kind::PiecewiseLinear;
      const std::size_t n = f.x.size();
      f.b.assign(n, 0);
      f.c.assign(n, 0);
      f.d.assign(n, 0);
      for (std::size_t i = 0; i + 1 < n; ++i)
        f.b[i] = (f.y[i + 1] - f.y[i]) / (f.x[i + 1] - f.x[i]);
      f.b[n - 1] = f.b[n - 2];
    }
  } else if (type == "MultiplierFunction") {
    f.kind = Function::Kind::Multiplier;
    f.scale = r.number_or(e, "scale", where, 1.0);
    const XMLElement* holder = e->FirstChildElement("function");
    f.inner = std::make_shared<Function>(
        function_in(r, holder ? holder : e, holder ? where + "/function" : where));
  } else {
    r.fail(where, "function type " + type +
                      " is not supported (supported: Constant, LinearFunction, "
                      "PolynomialFunction, PiecewiseLinearFunction, SimmSpline, "
                      "MultiplierFunction)");
  }
  return f;
}

// Rotation by angle about a unit axis (Rodrigues).
glm::dmat3 axis_rotation(const Vector& u, double angle) {
  const double c = std::cos(angle), s = std::sin(angle), t = 1 - c;
  glm::dmat3 m;  // column-major: m[col][row]
  m[0] = {t * u.x * u.x + c, t * u.x * u.y + s * u.z, t * u.x * u.z - s * u.y};
  m[1] = {t * u.x * u.y - s * u.z, t * u.y * u.y + c, t * u.y * u.z + s * u.x};
  m[2] = {t * u.x * u.z + s * u.y, t * u.y * u.z - s * u.x, t * u.z * u.z + c};
  return m;
}

// An offset frame's orientation: body-fixed X-Y-Z angles.
glm::dmat3 xyz_body_fixed(const Vector& a) {
  return axis_rotation({1, 0, 0}, a.x) * axis_rotation({0, 1, 0}, a.y) *
         axis_rotation({0, 0, 1}, a.z);
}

std::string last_component(const std::string& path) {
  const auto k = path.find_last_of('/');
  return k == std::string::npos ? path : path.substr(k + 1);
}

}  // namespace

struct OsimModel::Impl {
  struct Axis {
    Vector axis{0.0};
    std::string coordinate;  // empty: the function is a constant
    Function f;
  };
  struct Joint {
    enum class Kind { Custom, Pin, Slider, Weld } kind = Kind::Weld;
    std::string parent, child;
    RigidTransform parent_offset, child_offset;  // X_parent,F and X_child,M
    std::array<Axis, 6> axes;                    // Custom: rotation1-3, translation1-3
    std::string coordinate;                      // Pin, Slider
  };
  struct PointKinematics {
    RigidTransform frame;              // the point's frame in its body
    std::array<Function, 3> location;  // MovingPathPoint only
  };

  std::string name;
  std::filesystem::path file;
  std::vector<OsimBody> bodies;
  std::vector<OsimJoint> joints;
  std::vector<OsimCoordinate> coordinates;
  std::vector<OsimMuscle> muscles;
  std::vector<Joint> kinematics;  // parallel to joints, in an order where parents come first
  std::vector<std::vector<PointKinematics>> points;  // parallel to muscles[i].path

  const OsimMuscle& muscle(const std::string& n, std::size_t* index = nullptr) const {
    for (std::size_t i = 0; i < muscles.size(); ++i)
      if (muscles[i].name == n) {
        if (index) *index = i;
        return muscles[i];
      }
    throw Error(file.string() + ": no muscle named '" + n + "'");
  }

  double value(const OsimCoordinates& q, const std::string& c) const { return q.at(c); }

  RigidTransform motion(const Joint& j, const OsimCoordinates& q) const {
    RigidTransform x;
    switch (j.kind) {
      case Joint::Kind::Weld:
        break;
      case Joint::Kind::Pin:
        x.rotation = axis_rotation({0, 0, 1}, value(q, j.coordinate));
        break;
      case Joint::Kind::Slider:
        x.translation = {value(q, j.coordinate), 0, 0};
        break;
      case Joint::Kind::Custom:
        for (int i = 0; i < 6; ++i) {
          const Axis& a = j.axes[i];
          const double v = a.f(a.coordinate.empty() ? 0.0 : value(q, a.coordinate));
          if (i < 3)
            x.rotation = x.rotation * axis_rotation(a.axis, v);
          else
            x.translation += v * a.axis;
        }
        break;
    }
    return x;
  }
};

const std::string& OsimModel::name() const {
  return impl_->name;
}
const std::filesystem::path& OsimModel::file() const {
  return impl_->file;
}
const std::vector<OsimBody>& OsimModel::bodies() const {
  return impl_->bodies;
}
const std::vector<OsimJoint>& OsimModel::joints() const {
  return impl_->joints;
}
const std::vector<OsimCoordinate>& OsimModel::coordinates() const {
  return impl_->coordinates;
}
const std::vector<OsimMuscle>& OsimModel::muscles() const {
  return impl_->muscles;
}

const OsimBody& OsimModel::body(const std::string& n) const {
  for (const auto& b : impl_->bodies)
    if (b.name == n) return b;
  throw Error(impl_->file.string() + ": no body named '" + n + "'");
}
const OsimMuscle& OsimModel::muscle(const std::string& n) const {
  return impl_->muscle(n);
}
const OsimCoordinate& OsimModel::coordinate(const std::string& n) const {
  for (const auto& c : impl_->coordinates)
    if (c.name == n) return c;
  throw Error(impl_->file.string() + ": no coordinate named '" + n + "'");
}

OsimCoordinates OsimModel::values(const OsimCoordinates& given) const {
  OsimCoordinates q;
  for (const auto& c : impl_->coordinates) q[c.name] = c.default_value;
  for (const auto& [n, v] : given) {
    if (!q.count(n)) coordinate(n);  // throws, naming it
    q[n] = v;
  }
  return q;
}

std::map<std::string, RigidTransform> OsimModel::pose(const OsimCoordinates& given) const {
  const OsimCoordinates q = values(given);
  std::map<std::string, RigidTransform> x;
  x[impl_->bodies.front().name] = RigidTransform{};
  for (const auto& j : impl_->kinematics)
    x[j.child] = x.at(j.parent) * j.parent_offset * impl_->motion(j, q) * j.child_offset.inverse();
  return x;
}

std::vector<OsimPosedPoint> OsimModel::path_in_ground(const std::string& name,
                                                      const OsimCoordinates& given) const {
  std::size_t m = 0;
  const OsimMuscle& muscle = impl_->muscle(name, &m);
  const OsimCoordinates q = values(given);
  const auto x = pose(q);
  std::vector<OsimPosedPoint> out;
  for (std::size_t i = 0; i < muscle.path.size(); ++i) {
    const OsimPathPoint& p = muscle.path[i];
    const auto& k = impl_->points[m][i];
    Point local = p.location;
    if (p.type == "MovingPathPoint")
      local = k.frame.apply({k.location[0](q.at(p.moving[0])), k.location[1](q.at(p.moving[1])),
                             k.location[2](q.at(p.moving[2]))});
    OsimPosedPoint posed{x.at(p.body).apply(local), true};
    if (p.type == "ConditionalPathPoint") {
      const double v = q.at(p.coordinate);
      posed.active = v >= p.range[0] && v <= p.range[1];
    }
    out.push_back(posed);
  }
  return out;
}

double OsimModel::path_length(const std::string& muscle, const OsimCoordinates& given) const {
  double length = 0;
  const Point* last = nullptr;
  const auto points = path_in_ground(muscle, given);
  for (const auto& p : points) {
    if (!p.active) continue;
    if (last) length += glm::distance(*last, p.position);
    last = &p.position;
  }
  return length;
}

double OsimModel::moment_arm(const std::string& muscle, const std::string& coordinate_name,
                             const OsimCoordinates& given, double h) const {
  OsimCoordinates q = values(given);
  coordinate(coordinate_name);  // throws for an unknown one
  const double q0 = q.at(coordinate_name);
  q[coordinate_name] = q0 + h;
  const double up = path_length(muscle, q);
  q[coordinate_name] = q0 - h;
  const double down = path_length(muscle, q);
  return -(up - down) / (2 * h);
}

namespace {
void check_new_muscle(const OsimModel& model, const OsimMuscle& m) {
  const std::string where = model.file().string() + ": muscle '" + m.name + "'";
  if (m.name.empty()) throw Error(model.file().string() + ": a muscle needs a name");
  if (m.type.empty()) throw Error(where + ": no type (e.g. Millard2012EquilibriumMuscle)");
  if (m.path.size() < 2) throw Error(where + ": a path needs at least two points");
  for (const auto& p : m.path) {
    if (p.type != "PathPoint")
      throw Error(where + ": point '" + p.name + "' is a " + p.type +
                  ", only PathPoint is written");
    model.body(p.body);  // throws for an unknown body
    if (!std::isfinite(p.location.x) || !std::isfinite(p.location.y) ||
        !std::isfinite(p.location.z))
      throw Error(where + ": point '" + p.name + "' is not finite");
  }
}
}  // namespace

double OsimModel::geometric_moment_arm(const std::string& name, const std::string& coordinate_name,
                                       const OsimCoordinates& given) const {
  const OsimCoordinate& co = coordinate(coordinate_name);
  std::size_t m = 0;
  const OsimMuscle& muscle = impl_->muscle(name, &m);
  const OsimCoordinates q = values(given);
  const auto x = pose(q);
  const std::string why = "geometric moment arm about " + co.name + ": ";
  // The joint the coordinate drives, its axis in ground and the rate f'(q).
  const Impl::Joint* joint = nullptr;
  for (const auto& j : impl_->kinematics)
    if (j.coordinate == co.name ||
        std::any_of(j.axes.begin(), j.axes.end(),
                    [&](const Impl::Axis& a) { return a.coordinate == co.name; }))
      joint = &j;
  if (!joint) throw Error(why + "no joint moves with it");
  const RigidTransform frame = x.at(joint->parent) * joint->parent_offset;  // F in ground
  Vector k{0, 0, 1};
  double rate = 1;
  if (joint->kind == Impl::Joint::Kind::Custom) {
    int driven = -1;
    glm::dmat3 before(1.0);  // the rotations ahead of the driven one, F -> that axis's frame
    for (int i = 0; i < 6; ++i) {
      const Impl::Axis& a = joint->axes[i];
      if (a.coordinate == co.name) {
        if (i >= 3 || driven >= 0)
          throw Error(why + "it drives more than one rotation or a translation of joint " +
                      co.joint + " (use -dL/dq)");
        driven = i;
        k = before * a.axis;
        rate = a.f.slope(q.at(co.name));
      }
      if (i < 3 && driven < 0)
        before =
            before * axis_rotation(a.axis, a.f(a.coordinate.empty() ? 0.0 : q.at(a.coordinate)));
    }
  } else if (joint->kind != Impl::Joint::Kind::Pin) {
    throw Error(why + "joint " + co.joint + " does not turn");
  }
  // The axis passes through the joint's translation p_FM (constant in this coordinate).
  Vector p_fm(0.0);
  if (joint->kind == Impl::Joint::Kind::Custom)
    for (int i = 3; i < 6; ++i) {
      const Impl::Axis& a = joint->axes[i];
      p_fm += a.f(a.coordinate.empty() ? 0.0 : q.at(a.coordinate)) * a.axis;
    }
  k = frame.rotation * k;
  const Point o = frame.apply(p_fm);
  // Bodies moving with the joint's child.
  std::set<std::string> moving = {joint->child};
  for (const auto& j : impl_->kinematics)
    if (moving.count(j.parent)) moving.insert(j.child);
  const auto posed = path_in_ground(name, q);
  double arm = 0;
  const OsimPathPoint* last = nullptr;
  Point last_at{0.0};
  for (std::size_t i = 0; i < posed.size(); ++i) {
    const OsimPathPoint& p = muscle.path[i];
    if (p.type == "MovingPathPoint" &&
        std::find(p.moving.begin(), p.moving.end(), co.name) != p.moving.end())
      throw Error(why + "point " + p.name + " of " + name + " moves with it (use -dL/dq)");
    if (!posed[i].active) continue;
    if (last && moving.count(last->body) != moving.count(p.body)) {
      const bool here = moving.count(p.body) > 0;
      const Point child = here ? posed[i].position : last_at,
                  other = here ? last_at : posed[i].position;
      const Vector u = glm::normalize(other - child);
      arm += glm::dot(glm::cross(child - o, u), k) * rate;
    }
    last = &p;
    last_at = posed[i].position;
  }
  return arm;
}

OsimModel OsimModel::with_muscle(const OsimMuscle& muscle) const {
  check_new_muscle(*this, muscle);
  auto impl = std::make_shared<Impl>(*impl_);
  std::vector<Impl::PointKinematics> kin(muscle.path.size());
  std::size_t at = impl->muscles.size();
  for (std::size_t i = 0; i < impl->muscles.size(); ++i)
    if (impl->muscles[i].name == muscle.name) at = i;
  if (at == impl->muscles.size()) {
    impl->muscles.push_back(muscle);
    impl->points.push_back(kin);
  } else {
    impl->muscles[at] = muscle;
    impl->points[at] = kin;
  }
  OsimModel out;
  out.impl_ = impl;
  return out;
}

void write_osim_with_muscle(const OsimModel& model, const OsimMuscle& muscle,
                            const std::filesystem::path& out) {
  check_new_muscle(model, muscle);
  const Reader r{model.file().string()};
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(model.file().string().c_str()) != tinyxml2::XML_SUCCESS)
    r.fail("", std::string("not readable XML: ") + doc.ErrorStr());
  XMLElement* m = doc.RootElement()->FirstChildElement("Model");
  XMLElement* forces = m->FirstChildElement("ForceSet");
  if (!forces) {
    forces = doc.NewElement("ForceSet");
    m->InsertEndChild(forces);
  }
  XMLElement* objects = forces->FirstChildElement("objects");
  if (!objects) {
    objects = doc.NewElement("objects");
    forces->InsertFirstChild(objects);
  }
  XMLElement* old = nullptr;
  for (XMLElement* e = objects->FirstChildElement(); e; e = e->NextSiblingElement())
    if (name_of(e) == muscle.name) old = e;
  XMLElement* e = doc.NewElement(muscle.type.c_str());
  e->SetAttribute("name", muscle.name.c_str());
  const auto text = [&](XMLElement* parent, const char* tag, const std::string& value) {
    XMLElement* c = doc.NewElement(tag);
    c->SetText(value.c_str());
    parent->InsertEndChild(c);
  };
  const auto number = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return std::string(buf);
  };
  const std::pair<const char*, double> values[] = {
      {"max_isometric_force", muscle.max_isometric_force},
      {"optimal_fiber_length", muscle.optimal_fiber_length},
      {"tendon_slack_length", muscle.tendon_slack_length},
      {"pennation_angle_at_optimal", muscle.pennation_angle_at_optimal},
      {"max_contraction_velocity", muscle.max_contraction_velocity}};
  for (const auto& [tag, v] : values)
    if (std::isfinite(v)) text(e, tag, number(v));
  if (muscle.ignore_tendon_compliance) text(e, "ignore_tendon_compliance", "true");
  XMLElement* path = doc.NewElement("GeometryPath");
  path->SetAttribute("name", "path");
  XMLElement* set = doc.NewElement("PathPointSet");
  XMLElement* points = doc.NewElement("objects");
  const std::string ground = model.bodies().front().name;
  for (const auto& p : muscle.path) {
    XMLElement* pe = doc.NewElement("PathPoint");
    pe->SetAttribute("name", p.name.c_str());
    text(pe, "socket_parent_frame", p.body == ground ? "/ground" : "/bodyset/" + p.body);
    text(pe, "location",
         number(p.location.x) + " " + number(p.location.y) + " " + number(p.location.z));
    points->InsertEndChild(pe);
  }
  set->InsertEndChild(points);
  path->InsertEndChild(set);
  e->InsertEndChild(path);
  if (old) {
    objects->InsertAfterChild(old, e);
    objects->DeleteChild(old);
  } else {
    objects->InsertEndChild(e);
  }
  write_atomically(out, [&](const std::filesystem::path& tmp) {
    if (doc.SaveFile(tmp.string().c_str()) != tinyxml2::XML_SUCCESS)
      throw Error(out.string() + ": cannot write: " + doc.ErrorStr());
  });
}

std::vector<BoneMesh> posed_bone_meshes(const OsimModel& model,
                                        const std::vector<std::string>& bodies,
                                        const OsimCoordinates& values, double units_per_metre) {
  const std::string file = model.file().string();
  const auto pose = model.pose(values);
  std::vector<BoneMesh> out;
  for (const std::string& name : bodies) {
    const auto it = std::find_if(model.bodies().begin(), model.bodies().end(),
                                 [&](const OsimBody& b) { return b.name == name; });
    if (it == model.bodies().end()) {
      std::string known;
      for (const OsimBody& b : model.bodies())
        if (b.name != "ground") known += (known.empty() ? "" : ", ") + b.name;
      throw DataError(file, "", "no body \"" + name + "\" in the model (bodies: " + known + ")");
    }
    if (it->meshes.empty())
      throw DataError(file, "", "body \"" + name + "\" has no mesh geometry to place");
    const RigidTransform& to_ground = pose.at(name);
    for (const OsimMesh& m : it->meshes) {
      if (m.found.empty())
        throw DataError(file, "",
                        "body \"" + name + "\": mesh file \"" + m.file +
                            "\" was found neither beside the model nor in its Geometry folder");
      BoneMesh mesh = read_bone_mesh(m.found);
      for (Point& p : mesh.vertices)
        p = units_per_metre *
            to_ground.apply(Point(p.x * m.scale.x, p.y * m.scale.y, p.z * m.scale.z));
      // A mirroring scale turns the triangles inside out; keep their outward order.
      if (m.scale.x * m.scale.y * m.scale.z < 0)
        for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
      mesh.name = name + "/" + m.file;
      out.push_back(std::move(mesh));
    }
  }
  return out;
}

std::vector<Point> path_points_in_ground(const OsimModel& model, const std::string& muscle,
                                         const OsimCoordinates& values, double units_per_metre) {
  std::vector<Point> out;
  for (const OsimPosedPoint& p : model.path_in_ground(muscle, values))
    if (p.active) out.push_back(units_per_metre * p.position);
  return out;
}

OsimMuscle centroid_path(const OsimModel& model, const OsimCoordinates& reference,
                         const Regions& solid, const SolidMuscleOptions& o) {
  for (const auto& b : o.bodies) model.body(b);  // throws for an unknown body
  const std::string frame = o.frame.empty() ? o.bodies[0] : o.frame;
  model.body(frame);
  if (o.sections < 2) throw Error("muscle from a solid: need at least 2 sections");
  if (solid.empty()) throw Error("muscle from a solid: no solid");
  const auto pose = model.pose(reference);
  const RigidTransform solid_in_ground = pose.at(frame);
  OsimMuscle m;
  m.name = o.name;
  m.type = o.type;
  for (int i = 0; i < o.sections; ++i) {
    const double w = static_cast<double>(i) / (o.sections - 1);
    Point first(0.0);
    double area = 0;
    for (const auto& r : solid) {
      const KnotVector& k = r.solid.knots(2);
      const SectionCentroid c = section_centroid(r.solid, k.lower() + (k.upper() - k.lower()) * w);
      first += c.area * c.centroid;
      area += c.area;
    }
    const Point ground = solid_in_ground.apply(first / area * o.metres_per_unit);
    OsimPathPoint p;
    p.name = o.name + "-P" + std::to_string(i + 1);
    p.type = "PathPoint";
    p.body = w < o.split ? o.bodies[0] : o.bodies[1];
    p.location = pose.at(p.body).inverse().apply(ground);
    m.path.push_back(p);
  }
  return m;
}

std::pair<std::string, double> parse_coordinate_value(const OsimModel& model,
                                                      const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw OptionError("", "", "coordinate value '" + text + "': expected NAME=VALUE");
  const std::string name = text.substr(0, eq), value = text.substr(eq + 1);
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(value.c_str(), &end);
  if (value.empty() || end != value.c_str() + value.size() || errno == ERANGE || !std::isfinite(v))
    throw OptionError("", "", "coordinate value '" + text + "': '" + value + "' is not a number");
  const OsimCoordinate& c = model.coordinate(name);  // throws for an unknown name
  return {name, c.rotational ? v * std::numbers::pi / 180 : v};
}

namespace {

// The path of `o.path_from`, renamed for the new muscle; points that move or switch with a
// coordinate would need their functions copied too, which with_muscle does not take.
OsimMuscle copied_path(const OsimModel& model, const SolidMuscleOptions& o,
                       std::vector<std::string>& notes) {
  const OsimMuscle& from = model.muscle(o.path_from);  // throws for an unknown muscle
  OsimMuscle m;
  m.name = o.name;
  m.type = o.type;
  for (std::size_t i = 0; i < from.path.size(); ++i) {
    const OsimPathPoint& p = from.path[i];
    if (p.type != "PathPoint")
      throw Error("muscle from a solid: " + o.path_from + "'s path point " + p.name + " is a " +
                  p.type + "; only plain PathPoints can be copied");
    OsimPathPoint c = p;
    c.name = o.name + "-P" + std::to_string(i + 1);
    m.path.push_back(c);
  }
  if (from.wrap_objects > 0)
    notes.push_back(o.path_from + "'s " + std::to_string(from.wrap_objects) +
                    " wrap object(s) are not copied: the new path is straight between its points");
  return m;
}

}  // namespace

SolidPlacement place_on_path(const OsimModel& model, const OsimCoordinates& reference,
                             const Regions& solid, const std::string& muscle,
                             double metres_per_unit, const Vector& line_of_action,
                             const Point& centroid) {
  if (solid.empty()) throw Error("placing a solid on a path: no solid");
  const auto posed = model.path_in_ground(muscle, reference);
  std::vector<Point> active;
  for (const auto& p : posed)
    if (p.active) active.push_back(p.position / metres_per_unit);
  if (active.size() < 2)
    throw Error("placing a solid on " + muscle + "'s path: fewer than two active points");
  SolidPlacement out;
  const Vector span = active.back() - active.front();
  out.path_span = glm::length(span);
  if (!(out.path_span > 0))
    throw Error("placing a solid on " + muscle + "'s path: its first and last points coincide");
  out.path_direction = span / out.path_span;
  const Vector a = glm::normalize(line_of_action), d = out.path_direction;
  out.line_of_action = a;
  // The smallest rotation taking a to d (Rodrigues); half a turn about any normal when opposite.
  const Vector axis = glm::cross(a, d);
  const double s = glm::length(axis), c = glm::dot(a, d);
  glm::dmat3 R(1.0);
  if (s > 1e-12) {
    const Vector k = axis / s;
    const glm::dmat3 K(0, k.z, -k.y, -k.z, 0, k.x, k.y, -k.x, 0);  // columns: K v = k x v
    R = glm::dmat3(1.0) + s * K + (1 - c) * (K * K);
  } else if (c < 0) {
    const Vector t = std::abs(a.x) < 0.9 ? Vector(1, 0, 0) : Vector(0, 1, 0);
    const Vector k = glm::normalize(glm::cross(a, t));
    R = 2.0 * glm::outerProduct(k, k) - glm::dmat3(1.0);
  }
  // Along the axis the least control point goes to the origin point; across it, the centroid.
  double least = std::numeric_limits<double>::infinity(), most = -least;
  for (const auto& r : solid)
    for (const Point& q : r.solid.control_points()) {
      least = std::min(least, glm::dot(q, a));
      most = std::max(most, glm::dot(q, a));
    }
  out.solid_extent = most - least;
  const Point moved = R * (centroid - a * (glm::dot(centroid, a) - least));  // on the least plane
  out.transform = {R, active.front() - moved};
  return out;
}

SolidMuscle muscle_from_solid(const OsimModel& model, const OsimCoordinates& reference,
                              const Regions& solid, const SolidMuscleOptions& o) {
  SolidMuscle out;
  out.muscle = o.path_from.empty() ? centroid_path(model, reference, solid, o)
                                   : copied_path(model, o, out.notes);
  std::vector<const BSplineSolid*> solids;
  for (const auto& r : solid) solids.push_back(&r.solid);
  FibreSampling fs;
  fs.count = o.fibres;
  fs.samples = 16;  // the measures use the exact curves; the samples are only for display
  const MuscleFibres sampled = sample_muscle_fibres(solids, fs);
  out.line_of_action = sampled.line_of_action;
  out.centroid = sampled.whole.centroid;
  ArchitectureParameters ap;
  const double cm = o.metres_per_unit * 100;
  ap.specific_tension = o.specific_tension * cm * cm;  // N per unit^2
  ap.sarcomere_length = o.sarcomere_length;
  out.architecture = architectures(sampled, ap).back();
  OsimMuscle& m = out.muscle;
  const Architecture& a = out.architecture;
  m.optimal_fiber_length = a.optimal_fibre_length.value_or(a.length.mean) * o.metres_per_unit;
  m.pennation_angle_at_optimal = a.pennation_at_optimal;
  m.max_isometric_force = a.max_isometric_force;
  m.max_contraction_velocity = 10;  // OpenSim's default, optimal fibre lengths per second
  if (o.path_from.empty())
    for (int i = 0; i < o.sections; ++i)
      out.section_w.push_back(static_cast<double>(i) / (o.sections - 1));
  out.reference_length = model.with_muscle(m).path_length(o.name, reference);
  m.tendon_slack_length =
      out.reference_length - m.optimal_fiber_length * std::cos(m.pennation_angle_at_optimal);
  if (!(m.tendon_slack_length > 0))
    throw Error("muscle from a solid: the path is " + std::to_string(out.reference_length) +
                " m at the reference pose, no longer than the fibres along it (" +
                std::to_string(m.optimal_fiber_length) + " m): no tendon");
  m.ignore_tendon_compliance = m.tendon_slack_length < m.optimal_fiber_length;
  return out;
}

OsimModel read_osim(const std::filesystem::path& path) {
  const Reader r{path.string()};
  tinyxml2::XMLDocument doc;
  check_input_file(path);
  if (doc.LoadFile(path.string().c_str()) != tinyxml2::XML_SUCCESS)
    r.fail("", std::string("not readable XML: ") + doc.ErrorStr());
  const XMLElement* root = doc.RootElement();
  const XMLElement* model = root && std::string(root->Name()) == "OpenSimDocument"
                                ? root->FirstChildElement("Model")
                                : nullptr;
  if (!model) r.fail("", "expected <OpenSimDocument> with a <Model> (an OpenSim 4 .osim file)");
  auto impl = std::make_shared<OsimModel::Impl>();
  impl->file = path;
  impl->name = name_of(model);
  const std::filesystem::path dir = path.parent_path();

  const auto meshes_of = [&](const XMLElement* frame, const std::string& where) {
    std::vector<OsimMesh> out;
    const XMLElement* g = frame->FirstChildElement("attached_geometry");
    if (!g) return out;
    for (const XMLElement* m = g->FirstChildElement("Mesh"); m; m = m->NextSiblingElement("Mesh")) {
      const std::string w = below(where + "/attached_geometry", m);
      OsimMesh mesh;
      mesh.file = r.text(r.need(m, "mesh_file", w));
      if (m->FirstChildElement("scale_factors")) mesh.scale = r.vec3(m, "scale_factors", w);
      for (const auto& candidate : {dir / mesh.file, dir / "Geometry" / mesh.file,
                                    dir.parent_path() / "Geometry" / mesh.file})
        if (std::filesystem::is_regular_file(candidate)) {
          mesh.found = candidate;
          break;
        }
      out.push_back(mesh);
    }
    return out;
  };

  // Bodies, the ground first.
  const XMLElement* ground = model->FirstChildElement("Ground");
  impl->bodies.push_back({ground ? name_of(ground) : "ground", 0,
                          ground ? meshes_of(ground, "Ground") : std::vector<OsimMesh>{}});
  if (impl->bodies[0].name.empty()) impl->bodies[0].name = "ground";
  std::set<std::string> body_names = {impl->bodies[0].name};
  if (const XMLElement* set = model->FirstChildElement("BodySet"))
    if (const XMLElement* objects = set->FirstChildElement("objects"))
      for (const XMLElement* b = objects->FirstChildElement("Body"); b;
           b = b->NextSiblingElement("Body")) {
        const std::string w = below("BodySet", b);
        OsimBody body{name_of(b), r.number_or(b, "mass", w, 0.0), meshes_of(b, w)};
        if (body.name.empty()) r.fail(w, "a Body without a name");
        if (!body_names.insert(body.name).second) r.fail(w, "a second body named " + body.name);
        impl->bodies.push_back(body);
      }

  // A frame path as sockets write it: "/bodyset/tibia_r", "/ground", a joint's own offset frame
  // ("tibia_r_offset" inside that joint, "/jointset/knee_r/tibia_r_offset" elsewhere).
  struct Frame {
    std::string body;
    RigidTransform in_body;
  };
  std::map<std::string, std::map<std::string, Frame>> joint_frames;  // joint -> name -> frame
  const auto body_frame = [&](const std::string& p, const std::string& where) -> Frame {
    std::string n = p;
    if (n.rfind("/bodyset/", 0) == 0)
      n = n.substr(9);
    else if (n.rfind("../", 0) == 0)
      n = n.substr(3);
    else if (!n.empty() && n[0] == '/')
      n = n.substr(1);
    if (!body_names.count(n)) r.fail(where, "'" + p + "' is not a body of this model");
    return {n, {}};
  };
  const auto resolve = [&](const std::string& p, const std::string& joint,
                           const std::string& where) -> Frame {
    if (!joint.empty() && joint_frames[joint].count(p)) return joint_frames[joint].at(p);
    if (p.rfind("/jointset/", 0) == 0) {
      const std::string rest = p.substr(10);
      const auto k = rest.find('/');
      if (k != std::string::npos && joint_frames.count(rest.substr(0, k)) &&
          joint_frames[rest.substr(0, k)].count(rest.substr(k + 1)))
        return joint_frames[rest.substr(0, k)].at(rest.substr(k + 1));
      r.fail(where, "'" + p + "' is not a frame of this model");
    }
    return body_frame(p, where);
  };

  // Joints, their frames and coordinates.
  std::set<std::string> coordinate_names;
  std::vector<OsimModel::Impl::Joint> unordered;
  if (const XMLElement* set = model->FirstChildElement("JointSet"))
    if (const XMLElement* objects = set->FirstChildElement("objects"))
      for (const XMLElement* e = objects->FirstChildElement(); e; e = e->NextSiblingElement()) {
        const std::string w = below("JointSet", e), type = e->Name();
        using Kind = OsimModel::Impl::Joint::Kind;
        OsimModel::Impl::Joint j;
        if (type == "CustomJoint")
          j.kind = Kind::Custom;
        else if (type == "PinJoint")
          j.kind = Kind::Pin;
        else if (type == "SliderJoint")
          j.kind = Kind::Slider;
        else if (type == "WeldJoint")
          j.kind = Kind::Weld;
        else
          r.fail(w, "joint type " + type +
                        " is not supported (supported: CustomJoint, PinJoint, SliderJoint, "
                        "WeldJoint)");
        OsimJoint info{name_of(e), type, "", "", {}};
        if (const XMLElement* frames = e->FirstChildElement("frames"))
          for (const XMLElement* f = frames->FirstChildElement("PhysicalOffsetFrame"); f;
               f = f->NextSiblingElement("PhysicalOffsetFrame")) {
            const std::string fw = below(w + "/frames", f);
            Frame fr = body_frame(r.text(r.need(f, "socket_parent", fw)), fw + "/socket_parent");
            fr.in_body.translation = r.vec3(f, "translation", fw);
            fr.in_body.rotation = xyz_body_fixed(r.vec3(f, "orientation", fw));
            joint_frames[info.name][name_of(f)] = fr;
          }
        const Frame parent = resolve(r.text(r.need(e, "socket_parent_frame", w)), info.name,
                                     w + "/socket_parent_frame");
        const Frame child = resolve(r.text(r.need(e, "socket_child_frame", w)), info.name,
                                    w + "/socket_child_frame");
        info.parent = j.parent = parent.body;
        info.child = j.child = child.body;
        j.parent_offset = parent.in_body;
        j.child_offset = child.in_body;
        std::vector<OsimCoordinate> coords;
        if (const XMLElement* cs = e->FirstChildElement("coordinates"))
          for (const XMLElement* c = cs->FirstChildElement("Coordinate"); c;
               c = c->NextSiblingElement("Coordinate")) {
            const std::string cw = below(w + "/coordinates", c);
            OsimCoordinate co;
            co.name = name_of(c);
            co.joint = info.name;
            co.default_value = r.number_or(c, "default_value", cw, 0.0);
            if (c->FirstChildElement("range")) {
              const auto range = r.numbers(c->FirstChildElement("range"), cw + "/range", 2);
              co.range = {range[0], range[1]};
            }
            if (const XMLElement* l = c->FirstChildElement("locked"))
              co.locked = r.text(l) == "true";
            if (!coordinate_names.insert(co.name).second)
              r.fail(cw, "a second coordinate named " + co.name);
            info.coordinates.push_back(co.name);
            coords.push_back(co);
          }
        const auto count = [&](std::size_t n) {
          if (coords.size() != n)
            r.fail(w, type + " needs " + std::to_string(n) + " coordinate(s), it has " +
                          std::to_string(coords.size()));
        };
        if (j.kind == Kind::Pin || j.kind == Kind::Slider) {
          count(1);
          j.coordinate = coords[0].name;
          coords[0].rotational = j.kind == Kind::Pin;
        } else if (j.kind == Kind::Weld) {
          count(0);
        } else {
          const std::string sw = w + "/SpatialTransform";
          const XMLElement* st = r.need(e, "SpatialTransform", w);
          const char* names[6] = {"rotation1",    "rotation2",    "rotation3",
                                  "translation1", "translation2", "translation3"};
          for (int i = 0; i < 6; ++i) {
            const XMLElement* ta = st->FirstChildElement("TransformAxis");
            while (ta && name_of(ta) != names[i]) ta = ta->NextSiblingElement("TransformAxis");
            if (!ta) r.fail(sw, std::string("expected a TransformAxis named ") + names[i]);
            const std::string aw = below(sw, ta);
            auto& axis = j.axes[i];
            axis.axis = r.vec3(ta, "axis", aw);
            const double len = glm::length(axis.axis);
            if (!(len > 0)) r.fail(aw + "/axis", "the axis is zero");
            axis.axis /= len;
            std::istringstream names_in(ta->FirstChildElement("coordinates")
                                            ? r.text(ta->FirstChildElement("coordinates"))
                                            : std::string());
            std::vector<std::string> driving;
            for (std::string s; names_in >> s;) driving.push_back(s);
            if (driving.size() > 1)
              r.fail(aw + "/coordinates",
                     "a function of several coordinates is not supported (found " +
                         std::to_string(driving.size()) + ")");
            axis.f = function_in(r, ta, aw);
            if (driving.empty()) {
              if (axis.f.kind != Function::Kind::Constant)
                r.fail(aw, "an axis without a coordinate must have a Constant function");
            } else {
              axis.coordinate = driving[0];
              const auto it = std::find_if(coords.begin(), coords.end(),
                                           [&](const auto& c) { return c.name == driving[0]; });
              if (it == coords.end())
                r.fail(aw + "/coordinates",
                       "'" + driving[0] + "' is not a coordinate of joint " + info.name);
              if (i < 3) it->rotational = true;
            }
          }
        }
        for (auto& c : coords) impl->coordinates.push_back(c);
        impl->joints.push_back(info);
        unordered.push_back(j);
      }

  // Joints in an order where each parent is placed before its child: one tree from the ground.
  std::set<std::string> placed = {impl->bodies[0].name}, children;
  for (std::size_t i = 0; i < unordered.size(); ++i)
    if (!children.insert(unordered[i].child).second)
      r.fail("JointSet",
             "body " + unordered[i].child + " is the child of two joints (a closed loop)");
  std::vector<bool> done(unordered.size(), false);
  for (bool progress = true; progress;) {
    progress = false;
    for (std::size_t i = 0; i < unordered.size(); ++i)
      if (!done[i] && placed.count(unordered[i].parent)) {
        impl->kinematics.push_back(unordered[i]);
        placed.insert(unordered[i].child);
        done[i] = progress = true;
      }
  }
  for (std::size_t i = 0; i < unordered.size(); ++i)
    if (!done[i])
      r.fail("JointSet", "joint " + impl->joints[i].name + " is not connected to the ground");
  for (const auto& b : impl->bodies)
    if (!placed.count(b.name)) r.fail("BodySet", "body " + b.name + " has no joint to the ground");

  // Muscles: every force with a GeometryPath.
  const auto coordinate_of = [&](const XMLElement* e, const char* socket, const std::string& w) {
    const std::string n = last_component(r.text(r.need(e, socket, w)));
    if (!coordinate_names.count(n))
      r.fail(w + "/" + socket, "'" + n + "' is not a coordinate of this model");
    return n;
  };
  if (const XMLElement* set = model->FirstChildElement("ForceSet"))
    if (const XMLElement* objects = set->FirstChildElement("objects"))
      for (const XMLElement* e = objects->FirstChildElement(); e; e = e->NextSiblingElement()) {
        const XMLElement* gp = e->FirstChildElement("GeometryPath");
        if (!gp) continue;
        const std::string w = below("ForceSet", e), gw = w + "/GeometryPath";
        OsimMuscle m;
        m.name = name_of(e);
        m.type = e->Name();
        m.max_isometric_force = r.number_or(e, "max_isometric_force", w, kNaN);
        m.optimal_fiber_length = r.number_or(e, "optimal_fiber_length", w, kNaN);
        m.tendon_slack_length = r.number_or(e, "tendon_slack_length", w, kNaN);
        m.pennation_angle_at_optimal = r.number_or(e, "pennation_angle_at_optimal", w, kNaN);
        m.max_contraction_velocity = r.number_or(e, "max_contraction_velocity", w, kNaN);
        if (const XMLElement* rigid = e->FirstChildElement("ignore_tendon_compliance"))
          m.ignore_tendon_compliance = r.text(rigid) == "true";
        std::vector<OsimModel::Impl::PointKinematics> kin;
        const XMLElement* pps = r.need(gp, "PathPointSet", gw);
        if (const XMLElement* objs = pps->FirstChildElement("objects"))
          for (const XMLElement* p = objs->FirstChildElement(); p; p = p->NextSiblingElement()) {
            const std::string pw = below(gw + "/PathPointSet", p);
            OsimPathPoint pt;
            pt.name = name_of(p);
            pt.type = p->Name();
            if (pt.type != "PathPoint" && pt.type != "ConditionalPathPoint" &&
                pt.type != "MovingPathPoint")
              r.fail(pw, "path point type " + pt.type +
                             " is not supported (supported: PathPoint, ConditionalPathPoint, "
                             "MovingPathPoint)");
            const Frame f = resolve(r.text(r.need(p, "socket_parent_frame", pw)), "",
                                    pw + "/socket_parent_frame");
            pt.body = f.body;
            OsimModel::Impl::PointKinematics k{f.in_body, {}};
            if (pt.type == "MovingPathPoint") {
              const char* sockets[3] = {"socket_x_coordinate", "socket_y_coordinate",
                                        "socket_z_coordinate"};
              const char* locations[3] = {"x_location", "y_location", "z_location"};
              for (int d = 0; d < 3; ++d) {
                pt.moving[d] = coordinate_of(p, sockets[d], pw);
                k.location[d] =
                    function_in(r, r.need(p, locations[d], pw), pw + "/" + locations[d]);
              }
            } else {
              pt.location = f.in_body.apply(r.vec3(p, "location", pw));
            }
            if (pt.type == "ConditionalPathPoint") {
              pt.coordinate = coordinate_of(p, "socket_coordinate", pw);
              const auto range = r.numbers(r.need(p, "range", pw), pw + "/range", 2);
              pt.range = {range[0], range[1]};
            }
            m.path.push_back(pt);
            kin.push_back(k);
          }
        if (m.path.size() < 2) r.fail(gw + "/PathPointSet", "a path needs at least two points");
        if (const XMLElement* wraps = gp->FirstChildElement("PathWrapSet"))
          if (const XMLElement* objs = wraps->FirstChildElement("objects"))
            for (const XMLElement* x = objs->FirstChildElement(); x; x = x->NextSiblingElement())
              ++m.wrap_objects;
        impl->muscles.push_back(m);
        impl->points.push_back(kin);
      }

  // A moving point's `location` is its place at the default coordinates.
  OsimCoordinates q;
  for (const auto& c : impl->coordinates) q[c.name] = c.default_value;
  for (std::size_t m = 0; m < impl->muscles.size(); ++m)
    for (std::size_t i = 0; i < impl->muscles[m].path.size(); ++i) {
      auto& p = impl->muscles[m].path[i];
      const auto& k = impl->points[m][i];
      if (p.type == "MovingPathPoint")
        p.location =
            k.frame.apply({k.location[0](q.at(p.moving[0])), k.location[1](q.at(p.moving[1])),
                           k.location[2](q.at(p.moving[2]))});
    }

  OsimModel out;
  out.impl_ = impl;
  return out;
}

}  // namespace bsolid::io
