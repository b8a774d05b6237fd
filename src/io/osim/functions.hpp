#pragma once
// The one-argument functions of OpenSim's Common library that joints and path points use:
// Constant, LinearFunction, PolynomialFunction, PiecewiseLinearFunction, SimmSpline and
// MultiplierFunction, read from their elements and evaluated with their slopes.
#include "io/osim/xml.hpp"

#include <memory>
#include <string>
#include <vector>

namespace bsolid::io::osim {

struct Function {
  enum class Kind { Constant, Linear, Polynomial, PiecewiseLinear, Spline, Multiplier };
  Kind kind = Kind::Constant;
  std::vector<double> coef;  // constant {v}; linear {slope, intercept}; polynomial highest first
  std::vector<double> x, y, b, c, d;  // knots, values and the cubic pieces' coefficients
  double scale = 1;
  std::shared_ptr<const Function> inner;

  /// d f / dq (one-sided at a knot, where the spline's pieces agree to rounding).
  double slope(double q) const;
  /// f(q); outside its knots a piecewise function continues along its end slope.
  double operator()(double q) const;
};

/// SimmSpline's coefficients b, c, d for the knots f.x and values f.y (at least two knots).
void fit_fmm_spline(Function& f);

/// Whether the element names a function (a known type, or one ending in Function or Spline, or
/// named "function").
bool looks_like_function(const XMLElement* e);

/// The function held by `parent` (directly, or in a <function> wrapper as older files write it).
Function function_in(const Reader& r, const XMLElement* parent, const std::string& where);

/// The function element `e` (its type its tag); fails for a type it does not evaluate.
Function read_function(const Reader& r, const XMLElement* e, const std::string& where);

}  // namespace bsolid::io::osim
