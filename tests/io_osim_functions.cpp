// OpenSim's functions alone (src/io/osim/functions.cpp), read from elements parsed here: each
// kind's values and slopes in closed form, SimmSpline's Forsythe-Malcolm-Moler fit exact for a
// cubic (and a straight line through two points), both piecewise kinds continuing along their end
// slope, the <function> wrapper older files write, and the errors naming the element.
#include "io/osim/functions.hpp"

#include <bsolid/errors.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

using namespace bsolid;
using namespace bsolid::io::osim;

namespace {

Function parse(const std::string& xml, const std::string& where = "F") {
  tinyxml2::XMLDocument doc;
  EXPECT_EQ(doc.Parse(xml.c_str()), tinyxml2::XML_SUCCESS);
  return read_function(Reader{"f.osim"}, doc.RootElement(), where);
}

std::string reason(const std::string& xml) {
  try {
    parse(xml);
  } catch (const DataError& e) {
    return e.json_path() + ": " + e.reason();
  }
  return "no error";
}

double cubic(double x) {
  return 0.3 * x * x * x - x * x + 0.5 * x + 2;
}
double cubic_slope(double x) {
  return 0.9 * x * x - 2 * x + 0.5;
}

TEST(IoOsimFunctions, ConstantLinearPolynomialMultiplier) {
  const Function c = parse("<Constant><value>1.5</value></Constant>");
  EXPECT_EQ(c.kind, Function::Kind::Constant);
  EXPECT_EQ(c(7), 1.5);
  EXPECT_EQ(c.slope(7), 0);
  const Function l = parse("<LinearFunction><coefficients>2 0.5</coefficients></LinearFunction>");
  EXPECT_EQ(l(3), 6.5);
  EXPECT_EQ(l.slope(3), 2);
  const Function p =
      parse("<PolynomialFunction><coefficients>1 0 -2</coefficients></PolynomialFunction>");
  EXPECT_EQ(p(3), 7);  // q^2 - 2, highest first
  EXPECT_EQ(p.slope(3), 6);
  const Function m = parse(
      "<MultiplierFunction><function><PolynomialFunction><coefficients>1 0 -2</coefficients>"
      "</PolynomialFunction></function><scale>3</scale></MultiplierFunction>");
  EXPECT_EQ(m(3), 21);
  EXPECT_EQ(m.slope(3), 18);
  const Function unscaled = parse(
      "<MultiplierFunction><LinearFunction><coefficients>2 0</coefficients></LinearFunction>"
      "</MultiplierFunction>");
  EXPECT_EQ(unscaled(1), 2);
}

TEST(IoOsimFunctions, SimmSplineIsExactForACubic) {
  std::string xs, ys;
  for (double x : {-1.0, -0.4, 0.1, 0.35, 1.2, 2.0}) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g ", x);
    xs += buf;
    std::snprintf(buf, sizeof buf, "%.17g ", cubic(x));
    ys += buf;
  }
  const Function f = parse("<SimmSpline><x>" + xs + "</x><y>" + ys + "</y></SimmSpline>");
  EXPECT_EQ(f.kind, Function::Kind::Spline);
  for (double x : {-1.0, -0.7, 0.0, 0.1, 0.3, 1.0, 1.9, 2.0}) {
    EXPECT_NEAR(f(x), cubic(x), 1e-12) << x;
    EXPECT_NEAR(f.slope(x), cubic_slope(x), 1e-11) << x;
  }
  // Beyond the knots: along the end slope.
  EXPECT_NEAR(f(3), cubic(2) + cubic_slope(2), 1e-11);
  EXPECT_NEAR(f.slope(-5), cubic_slope(-1), 1e-11);
  Function two;
  two.kind = Function::Kind::Spline;
  two.x = {0, 2};
  two.y = {1, 5};
  fit_fmm_spline(two);
  EXPECT_EQ(two(1), 3);
  EXPECT_EQ(two.slope(-1), 2);
}

TEST(IoOsimFunctions, PiecewiseLinear) {
  const Function f =
      parse("<PiecewiseLinearFunction><x>0 1 3</x><y>0 2 3</y></PiecewiseLinearFunction>");
  EXPECT_EQ(f.kind, Function::Kind::PiecewiseLinear);
  EXPECT_EQ(f(0.5), 1);
  EXPECT_EQ(f(2), 2.5);
  EXPECT_EQ(f.slope(0.5), 2);
  EXPECT_EQ(f.slope(2), 0.5);
  EXPECT_EQ(f(-1), -2);  // the first piece's slope
  EXPECT_EQ(f(5), 4);    // the last piece's slope
}

TEST(IoOsimFunctions, FunctionsHeldByAnElement) {
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse("<A><axis>1 0 0</axis><function><Constant><value>4</value></Constant>"
                      "</function></A>"),
            tinyxml2::XML_SUCCESS);
  EXPECT_EQ(function_in(Reader{"f.osim"}, doc.RootElement(), "A")(0), 4);
  ASSERT_EQ(doc.Parse("<B><x_location><SimmSpline name=\"function\"><x>0 1</x><y>0 1</y>"
                      "</SimmSpline></x_location></B>"),
            tinyxml2::XML_SUCCESS);
  const XMLElement* holder = doc.RootElement()->FirstChildElement("x_location");
  EXPECT_TRUE(looks_like_function(holder->FirstChildElement()));
  EXPECT_EQ(function_in(Reader{"f.osim"}, holder, "B/x_location")(0.25), 0.25);
  ASSERT_EQ(doc.Parse("<C><axis>1 0 0</axis></C>"), tinyxml2::XML_SUCCESS);
  try {
    function_in(Reader{"f.osim"}, doc.RootElement(), "C");
    ADD_FAILURE() << "no error";
  } catch (const DataError& e) {
    EXPECT_EQ(e.json_path(), "C");
    EXPECT_EQ(e.reason(), "expected a function (Constant, LinearFunction, SimmSpline, ...)");
  }
}

TEST(IoOsimFunctions, ErrorsNameTheElement) {
  EXPECT_EQ(reason("<StepFunction/>"),
            "F: function type StepFunction is not supported (supported: Constant, "
            "LinearFunction, PolynomialFunction, PiecewiseLinearFunction, SimmSpline, "
            "MultiplierFunction)");
  EXPECT_EQ(reason("<SimmSpline><x>0 1 1</x><y>0 1 2</y></SimmSpline>"),
            "F/x: x must increase (x[2] = 1.000000 after 1.000000)");
  EXPECT_EQ(reason("<SimmSpline><x>0 1</x><y>0</y></SimmSpline>"), "F: x has 2 values and y 1");
  EXPECT_EQ(reason("<PiecewiseLinearFunction><x>0</x><y>0</y></PiecewiseLinearFunction>"),
            "F/x: expected at least two points");
  EXPECT_EQ(reason("<PolynomialFunction><coefficients/></PolynomialFunction>"),
            "F/coefficients: expected at least one coefficient");
  EXPECT_EQ(reason("<LinearFunction><coefficients>1</coefficients></LinearFunction>"),
            "F/coefficients: expected 2 numbers, found 1");
  EXPECT_EQ(reason("<Constant/>"), "F: expected a <value> element");
}

}  // namespace
