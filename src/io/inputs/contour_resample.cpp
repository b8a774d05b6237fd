#include "io/inputs/contour_resample.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace bsolid::io::detail {

namespace {

double perimeter(const std::vector<Point>& c) {
  double L = 0;
  for (std::size_t j = 0; j < c.size(); ++j) L += glm::length(c[(j + 1) % c.size()] - c[j]);
  return L;
}

std::string number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

}  // namespace

double median_contour_edge(const std::vector<std::vector<Point>>& contours) {
  std::vector<double> medians;
  for (const auto& c : contours) {
    if (c.empty()) continue;
    std::vector<double> edges(c.size());
    for (std::size_t j = 0; j < c.size(); ++j) edges[j] = glm::length(c[(j + 1) % c.size()] - c[j]);
    std::nth_element(edges.begin(), edges.begin() + edges.size() / 2, edges.end());
    medians.push_back(edges[edges.size() / 2]);
  }
  if (medians.empty()) return 0;
  std::nth_element(medians.begin(), medians.begin() + medians.size() / 2, medians.end());
  return medians[medians.size() / 2];
}

std::vector<Point> resample_closed(const std::vector<Point>& c, std::size_t m) {
  const std::size_t n = c.size();
  const double L = perimeter(c);
  std::vector<Point> out;
  out.reserve(m);
  std::size_t j = 0;  // the edge c[j] -> c[j + 1] holding arclength s
  double at = 0;      // arclength at c[j]
  for (std::size_t k = 0; k < m; ++k) {
    const double s = L * static_cast<double>(k) / static_cast<double>(m);
    double edge = glm::length(c[(j + 1) % n] - c[j]);
    while (at + edge < s && j + 1 < n) {
      at += edge;
      ++j;
      edge = glm::length(c[(j + 1) % n] - c[j]);
    }
    const double f = edge > 0 ? std::clamp((s - at) / edge, 0.0, 1.0) : 0.0;
    out.push_back(c[j] + f * (c[(j + 1) % n] - c[j]));
  }
  return out;
}

DenseResampling resample_dense_contours(std::vector<std::vector<Point>>& contours,
                                        double tolerance) {
  DenseResampling r;
  if (!(tolerance > 0) || !std::isfinite(tolerance)) return r;
  r.spacing = tolerance / 2;
  for (std::size_t i = 0; i < contours.size(); ++i) {
    auto& c = contours[i];
    if (c.size() < 16) continue;
    const double L = perimeter(c);
    if (!(L / static_cast<double>(c.size()) < tolerance / 4)) continue;
    const auto m = static_cast<std::size_t>(std::max(8.0, std::ceil(L / r.spacing)));
    if (m >= c.size()) continue;
    r.contours.push_back(static_cast<int>(i));
    r.before.push_back(c.size());
    r.after.push_back(m);
    c = resample_closed(c, m);
  }
  return r;
}

std::string DenseResampling::note(double tolerance, const std::string& tolerance_what,
                                  const std::string& units) const {
  if (contours.empty()) return "";
  std::string which;
  for (std::size_t k = 0; k < contours.size() && k < 10; ++k)
    which += std::string(k ? ", " : "") + std::to_string(contours[k]) + " (" +
             std::to_string(before[k]) + " -> " + std::to_string(after[k]) + " points)";
  if (contours.size() > 10) which += ", ...";
  return "resampled " + std::to_string(contours.size()) + " contour" +
         (contours.size() > 1 ? "s" : "") + " far denser than the tolerance of " +
         number(tolerance) + " " + units + " needs (" + tolerance_what +
         "; more than 4 points per tolerance of outline) by arclength to " + number(spacing) + " " +
         units + " apart: contour " + which;
}

}  // namespace bsolid::io::detail
