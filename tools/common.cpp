#include "common.hpp"

#include <bsolid/errors.hpp>
#include <bsolid/io/atomic_write.hpp>

#include <CLI/CLI.hpp>

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <new>
#include <sstream>
#include <stdexcept>

namespace bsolid::tools {

std::array<int, 3> parse_triple(const std::string& text, const std::string& what) {
  std::array<int, 3> out{};
  std::stringstream ss(text);
  std::string part;
  int n = 0;
  while (std::getline(ss, part, ',')) {
    if (n == 3)
      throw std::invalid_argument(what + " takes three numbers a,b,c, got \"" + text + "\"");
    std::size_t used = 0;
    int v = 0;
    try {
      v = std::stoi(part, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != part.size() || part.empty() || v < 1)
      throw std::invalid_argument(what + ": \"" + part + "\" is not a positive whole number");
    out[n++] = v;
  }
  // getline drops a trailing empty part: "4,8,4," is refused as parse_numbers refuses it.
  if (n != 3 || text.back() == ',')
    throw std::invalid_argument(what + " takes three numbers a,b,c, got \"" + text + "\"");
  return out;
}

bsolid::Vector parse_direction(const std::string& text, const std::string& what) {
  double x[3];
  char tail = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf%c", &x[0], &x[1], &x[2], &tail) != 3)
    throw std::invalid_argument(what + " takes a direction X,Y,Z, got \"" + text + "\"");
  const bsolid::Vector d(x[0], x[1], x[2]);
  if (!(glm::length(d) > 0) || !std::isfinite(glm::length(d)))
    throw std::invalid_argument(what + ": \"" + text + "\" is not a non-zero direction");
  return d;
}

namespace {

// "" when text is one finite number at least (above) zero, else the complaint.
std::string check_number(const std::string& text, bool zero_allowed) {
  char* end = nullptr;
  const double x = std::strtod(text.c_str(), &end);
  const bool ok =
      !text.empty() && *end == '\0' && std::isfinite(x) && (zero_allowed ? x >= 0 : x > 0);
  if (ok) return "";
  return std::string(zero_allowed ? "expected a number >= 0" : "expected a number > 0") +
         ", got \"" + text + "\"";
}

}  // namespace

std::string check_positive(const std::string& text) {
  return check_number(text, false);
}
std::string check_non_negative(const std::string& text) {
  return check_number(text, true);
}

std::function<std::string(const std::string&)> check_positive_at_most(double most) {
  return [most](const std::string& text) {
    std::string why = check_number(text, false);
    if (why.empty() && std::strtod(text.c_str(), nullptr) <= most) return why;
    char range[64];
    std::snprintf(range, sizeof range, "expected a number > 0 and at most %g", most);
    return std::string(range) + ", got \"" + text + "\"";
  };
}

std::string check_whole_non_negative(const std::string& text) {
  const bool ok = !text.empty() && text.size() <= 20 &&
                  text.find_first_not_of("0123456789") == std::string::npos &&
                  (text.size() < 20 || text <= "18446744073709551615");
  return ok ? "" : "expected a whole number >= 0, got \"" + text + "\"";
}

std::vector<double> parse_numbers(const std::string& text, std::size_t n, const std::string& what,
                                  const std::string& form) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string part;
  while (std::getline(ss, part, ',')) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(part, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != part.size() || part.empty() || !std::isfinite(v)) out.clear(), n = SIZE_MAX;
    if (n == SIZE_MAX) break;
    out.push_back(v);
  }
  if (out.size() != n || text.empty() || text.back() == ',')
    throw std::invalid_argument(what + " takes " + form + ", got \"" + text + "\"");
  return out;
}

std::vector<std::string> split_names(const std::string& text) {
  std::vector<std::string> names;
  for (std::size_t from = 0; from < text.size();) {
    const std::size_t comma = std::min(text.find(',', from), text.size());
    if (comma > from) names.push_back(text.substr(from, comma - from));
    from = comma + 1;
  }
  return names;
}

std::string join(const std::vector<std::string>& items, const std::string& separator) {
  std::string s;
  for (std::size_t i = 0; i < items.size(); ++i) s += (i ? separator : "") + items[i];
  return s;
}

std::array<int, 2> parse_size(const std::string& text) {
  const std::vector<double> wh = parse_numbers(text, 2, "--size", "W,H in pixels");
  for (double x : wh)
    if (x != std::floor(x) || x < 16 || x > 8192)
      throw std::invalid_argument("--size: \"" + text +
                                  "\" is not two whole numbers of pixels in 16..8192");
  return {static_cast<int>(wh[0]), static_cast<int>(wh[1])};
}

namespace {
bool g_quiet = false;  // -q given: no progress line
}  // namespace

std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv, const char* tool) {
  const std::string footer = app.get_footer();  // the rule, last in every tool's --help
  app.footer(footer.empty() ? std::string(kExitCodesHelp) : footer + "\n" + kExitCodesHelp);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);  // the help text, on stdout, exit 0
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // CLI11's own codes (105, 106, 109...) differ by kind; scripts need one code for "usage".
    std::fprintf(stderr, "%s: usage error: %s (see %s --help)\n", tool, e.what(), tool);
    return kExitUsage;
  }
  // -q silences the progress line too, in every tool that has it.
  if (const CLI::Option* q = app.get_option_no_throw("--quiet"); q && q->count() > 0)
    g_quiet = true;
  return std::nullopt;
}

int run_tool(const char* tool, const std::function<int()>& body) {
  // Past a file size limit (ulimit -f) the kernel's default for SIGXFSZ kills the process in the
  // middle of a write; ignored, the write fails with EFBIG and the staged write cleans up.
  std::signal(SIGXFSZ, SIG_IGN);
  // Interrupted (Ctrl-C, kill, a closed terminal), the tool leaves no temporary behind.
  io::remove_temporaries_on_signals(tool);
  const auto usage = [tool](const char* what) {
    progress_done();
    std::fprintf(stderr, "%s: usage error: %s (see %s --help)\n", tool, what, tool);
    return kExitUsage;
  };
  try {
    return body();
  } catch (const std::invalid_argument& e) {
    return usage(e.what());
  } catch (const OptionError& e) {  // before DataError's catch below (an Error, an exception)
    return usage(e.what());
  } catch (const std::bad_alloc&) {
    progress_done();
    std::fprintf(stderr,
                 "%s: error: out of memory: the input asks for more than this machine can hold "
                 "(lower the counts it asks for; README.md lists the limits)\n",
                 tool);
    return kExitData;
  } catch (const std::exception& e) {
    progress_done();
    std::fprintf(stderr, "%s: error: %s\n", tool, e.what());
    return kExitData;
  }
}

bool stderr_is_terminal() {
  return isatty(fileno(stderr)) != 0;
}

void progress(const std::string& message) {
  if (g_quiet || !stderr_is_terminal()) return;
  std::fprintf(stderr, "\r\033[K%s", message.c_str());
  std::fflush(stderr);
}

void progress_done() {
  if (g_quiet || !stderr_is_terminal()) return;
  std::fprintf(stderr, "\r\033[K");
  std::fflush(stderr);
}

}  // namespace bsolid::tools
