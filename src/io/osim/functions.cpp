// OpenSim's one-argument functions: reading, SimmSpline's fit, evaluation.
#include "io/osim/functions.hpp"

#include <algorithm>
#include <set>

namespace bsolid::io::osim {

double Function::slope(double q) const {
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

double Function::operator()(double q) const {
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

namespace {

const std::set<std::string> kFunctionTypes = {"Constant",           "LinearFunction",
                                              "PolynomialFunction", "PiecewiseLinearFunction",
                                              "SimmSpline",         "MultiplierFunction"};

// SimmSpline and PiecewiseLinearFunction: the knots x (increasing, at least two) and values y.
void read_knots(const Reader& r, const XMLElement* e, const std::string& where, Function& f) {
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
}

// A PiecewiseLinearFunction's pieces: each its slope, the last repeated for beyond the end.
void fit_piecewise_linear(Function& f) {
  const std::size_t n = f.x.size();
  f.b.assign(n, 0);
  f.c.assign(n, 0);
  f.d.assign(n, 0);
  for (std::size_t i = 0; i + 1 < n; ++i) f.b[i] = (f.y[i + 1] - f.y[i]) / (f.x[i + 1] - f.x[i]);
  f.b[n - 1] = f.b[n - 2];
}

}  // namespace

bool looks_like_function(const XMLElement* e) {
  const std::string n = e->Name();
  auto ends = [&](const std::string& s) {
    return n.size() >= s.size() && n.compare(n.size() - s.size(), s.size(), s) == 0;
  };
  return kFunctionTypes.count(n) || ends("Function") || ends("Spline") || name_of(e) == "function";
}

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
    read_knots(r, e, where, f);
    if (type == "SimmSpline") {
      f.kind = Function::Kind::Spline;
      fit_fmm_spline(f);
    } else {
      f.kind = Function::Kind::PiecewiseLinear;
      fit_piecewise_linear(f);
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

}  // namespace bsolid::io::osim
