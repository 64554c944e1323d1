#include "lib/svg_plot.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "lib/error.h"
#include "lib/private_folder.h"

extern char** environ;

namespace lyapkit {
namespace {

namespace fs = std::filesystem;

// `text` as a gnuplot double-quoted string (noenhanced: only \ and " are special).
std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '\\' || c == '"') out += '\\';
    out += (c == '\n' || c == '\r' || c == '\t') ? ' ' : c;
  }
  return out + "\"";
}

void write_text(const fs::path& path, const std::string& text, const std::string& figure) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out.flush())
    throw Error(fmt::format("{}: cannot write {} for gnuplot", figure, path.string()));
}

// Checks that every series has as many x as y values, at least one, all finite.
void check_series(const PlotPanel& panel, const std::string& figure) {
  for (const PlotSeries& s : panel.series) {
    if (s.x.empty() || s.x.size() != s.y.size())
      throw Error(
          fmt::format("{}: series '{}' of panel '{}' needs as many x as y values and at "
                      "least one, got {} and {}",
                      figure, s.label, panel.y_label, s.x.size(), s.y.size()));
    for (size_t i = 0; i < s.x.size(); ++i)
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]))
        throw Error(fmt::format("{}: series '{}' of panel '{}' has a non-finite point ({}, {})",
                                figure, s.label, panel.y_label, s.x[i], s.y[i]));
  }
}

// A panel's data file: one block per series, separated by two blank lines (gnuplot `index`).
// A point within half a pixel (on the panel's data range, which the axes contain) of the last
// one written is left out: it adds nothing visible and a 5 s trace at 1 ms would triple the
// file.
std::string panel_data(const PlotPanel& panel, int width, int height) {
  double x_lo = INFINITY, x_hi = -INFINITY, y_lo = INFINITY, y_hi = -INFINITY;
  for (const PlotSeries& s : panel.series) {
    x_lo = std::min(x_lo, *std::min_element(s.x.begin(), s.x.end()));
    x_hi = std::max(x_hi, *std::max_element(s.x.begin(), s.x.end()));
    y_lo = std::min(y_lo, *std::min_element(s.y.begin(), s.y.end()));
    y_hi = std::max(y_hi, *std::max_element(s.y.begin(), s.y.end()));
  }
  const double half_x = (x_hi - x_lo) / (2.0 * width), half_y = (y_hi - y_lo) / (2.0 * height);
  std::string data;
  for (const PlotSeries& s : panel.series) {
    size_t last = 0;  // the point last written
    for (size_t i = 0; i < s.x.size(); ++i) {
      const bool near = i > 0 && i + 1 < s.x.size() && std::abs(s.x[i] - s.x[last]) < half_x &&
                        std::abs(s.y[i] - s.y[last]) < half_y;
      if (near) continue;
      data += fmt::format("{:.9g} {:.9g}\n", s.x[i], s.y[i]);
      last = i;
    }
    data += "\n\n";
  }
  return data;
}

std::string script(const SvgPlot& plot) {
  std::string gp = fmt::format(
      "set encoding utf8\n"
      "set terminal svg size {},{} noenhanced font 'sans,11' background rgb 'white'\n"
      "set output 'figure.svg'\n"
      "set grid\nset key top right horizontal\n"
      "set lmargin 12\nset rmargin 4\n"
      "set multiplot layout {},1 title {}\n",
      plot.width, plot.panel_height * plot.panels.size() + 40, plot.panels.size(),
      quoted(plot.title));
  for (size_t k = 0; k < plot.panels.size(); ++k) {
    const PlotPanel& panel = plot.panels[k];
    if (k == 1) gp += "unset key\n";
    gp += fmt::format("set ylabel {}\n", quoted(panel.y_label));
    gp += k + 1 == plot.panels.size() ? fmt::format("set xlabel {}\n", quoted(plot.x_label))
                                      : "unset xlabel\n";
    gp += "plot ";
    for (size_t i = 0; i < panel.series.size(); ++i)
      gp += fmt::format("{}'panel{}.dat' index {} with lines linetype {} linewidth 1.2 title {}",
                        i == 0 ? "" : ", ", k, i, i + 1, quoted(panel.series[i].label));
    gp += "\n";
  }
  return gp + "unset multiplot\n";
}

// The first line of gnuplot's error output, or a placeholder.
std::string first_line(const fs::path& log) {
  std::ifstream in(log);
  std::string line;
  while (std::getline(in, line))
    if (line.find_first_not_of(" \t^") != std::string::npos) return line;
  return "no message";
}

// Runs `gnuplot plot.gp` in `folder` (stdin and stdout /dev/null, stderr to gnuplot.log)
// without a shell; throws unless it exits with status 0 within kGnuplotTimeout.
void run_gnuplot(const fs::path& folder, const std::string& figure) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addchdir_np(&actions, folder.c_str());
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "gnuplot.log", O_WRONLY | O_CREAT | O_TRUNC, 0600);
  char program[] = "gnuplot", script_name[] = "plot.gp";
  char* argv[] = {program, script_name, nullptr};
  pid_t pid = 0;
  const int spawned = ::posix_spawnp(&pid, program, &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned == ENOENT)
    throw Error(fmt::format(
        "{}: gnuplot is not installed (no gnuplot on PATH; Debian package gnuplot-nox)", figure));
  if (spawned != 0)
    throw Error(fmt::format("{}: cannot run gnuplot: {}", figure, std::strerror(spawned)));
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(kGnuplotTimeout);
  int status = 0;
  while (true) {
    const pid_t done = ::waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (done < 0 && errno != EINTR)
      throw Error(fmt::format("{}: lost the gnuplot process: {}", figure, std::strerror(errno)));
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      throw Error(fmt::format("{}: gnuplot did not finish within {:g} s", figure, kGnuplotTimeout));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw Error(fmt::format("{}: gnuplot failed ({} {}): {}", figure,
                            WIFEXITED(status) ? "exit status" : "signal",
                            WIFEXITED(status) ? WEXITSTATUS(status) : WTERMSIG(status),
                            first_line(folder / "gnuplot.log")));
}

}  // namespace

std::string render_svg_plot(const SvgPlot& plot, const std::string& figure) {
  if (plot.panels.empty()) throw Error(fmt::format("{}: the plot has no panel", figure));
  if (plot.width < 100 || plot.panel_height < 50)
    throw Error(
        fmt::format("{}: the plot must be at least 100 px wide and 50 px per panel, "
                    "got {} and {}",
                    figure, plot.width, plot.panel_height));
  const PrivateFolder folder("lyapkit-plot", figure);
  for (size_t k = 0; k < plot.panels.size(); ++k) {
    if (plot.panels[k].series.empty())
      throw Error(fmt::format("{}: panel '{}' has no series", figure, plot.panels[k].y_label));
    check_series(plot.panels[k], figure);
    write_text(folder.path() / fmt::format("panel{}.dat", k),
               panel_data(plot.panels[k], plot.width, plot.panel_height), figure);
  }
  write_text(folder.path() / "plot.gp", script(plot), figure);
  run_gnuplot(folder.path(), figure);
  std::ifstream in(folder.path() / "figure.svg", std::ios::binary);
  std::ostringstream svg;
  svg << in.rdbuf();
  if (svg.str().find("</svg>") == std::string::npos)
    throw Error(fmt::format("{}: gnuplot wrote no complete SVG", figure));
  return svg.str();
}

}  // namespace lyapkit
