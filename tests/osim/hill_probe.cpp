// Prints what bsolid's Hill model uses, for tests/osim_hill.py to compare with OpenSim's
// Thelen2003Muscle: with no argument the default HillParameters as JSON; with a file of lines
//   fl L | fpe L | fv V A
// (L = fibre length / optimal length, V = lengthening velocity in optimal lengths per second,
// A = activation) one line "value slope" per input line, at full precision.
#include <bsolid/hill.hpp>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

int main(int argc, char** argv) {
  const bsolid::HillParameters p;
  if (argc == 1) {
    std::printf(
        "{\"gamma\": %.17g, \"k_pe\": %.17g, \"e0\": %.17g, \"a_f\": %.17g, \"f_len\": %.17g, "
        "\"v_max\": %.17g, \"tau_act\": %.17g, \"tau_deact\": %.17g}\n",
        p.gamma, p.k_pe, p.e0, p.a_f, p.f_len, p.v_max, p.tau_act, p.tau_deact);
    return 0;
  }
  std::ifstream in(argv[1]);
  if (!in) {
    std::fprintf(stderr, "%s: cannot open\n", argv[1]);
    return 2;
  }
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    std::istringstream s(line);
    std::string kind;
    double x = 0, a = 0;
    s >> kind >> x;
    if (kind == "fv") s >> a;
    if (!s) {
      std::fprintf(stderr, "%s:%d: expected 'fl L', 'fpe L' or 'fv V A'\n", argv[1], n);
      return 2;
    }
    if (kind == "fl")
      std::printf("%.17g %.17g\n", bsolid::active_force_length(x, p),
                  bsolid::active_force_length_slope(x, p));
    else if (kind == "fpe")
      std::printf("%.17g %.17g\n", bsolid::passive_force_length(x, p),
                  bsolid::passive_force_length_slope(x, p));
    else if (kind == "fv")
      std::printf("%.17g %.17g\n", bsolid::force_velocity(x, a, p),
                  bsolid::force_velocity_slope(x, a, p));
    else {
      std::fprintf(stderr, "%s:%d: unknown curve '%s'\n", argv[1], n, kind.c_str());
      return 2;
    }
  }
  return 0;
}
