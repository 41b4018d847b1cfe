// The study's plots, drawn by PLplot through its cairo drivers (pngcairo, svgcairo):
// error against frame time with the Pareto front, and the convergence of the clip-surface
// models as dx -> 0. Both on log-log axes. Files are written to a temporary name and
// renamed, so a failed plot leaves no partial file.
#include <plplot.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/study/study.h"

namespace incise::study {

namespace {

// PLplot's plexit() ends the process; check the device exists before starting a stream.
void requireDevice(const std::string& device) {
  static std::vector<std::string> devices;
  if (devices.empty()) {
    const char* menus[128];
    const char* names[128];
    const char** pm = menus;
    const char** pn = names;
    PLINT n = 128;
    plgDevs(&pm, &pn, &n);
    for (int i = 0; i < n; ++i) devices.emplace_back(names[i]);
  }
  if (std::find(devices.begin(), devices.end(), device) == devices.end())
    throw std::runtime_error("plot: PLplot has no '" + device + "' device (install plplot-driver-cairo)");
}

// One PLplot stream writing `file` with `device`, white background.
class Plot {
 public:
  Plot(const std::filesystem::path& file, const std::string& device) : file_(file) {
    requireDevice(device);
    tmp_ = file;
    tmp_ += ".tmp";
    plmkstrm(&stream_);
    plsdev(device.c_str());
    plsfnam(tmp_.string().c_str());
    plsetopt("geometry", "960x700");
    plscolbg(255, 255, 255);
    plinit();
    plscol0(1, 0, 0, 0);        // axes, text
    plscol0(2, 31, 90, 200);    // ray caster
    plscol0(3, 205, 45, 40);    // slice renderer
    plscol0(4, 20, 150, 60);    // Pareto front
    plscol0(5, 160, 160, 160);  // other looks
    plscol0(6, 230, 140, 0);
    plscol0(7, 120, 60, 170);
    plcol0(1);
    plfontld(1);
  }
  ~Plot() {
    if (!closed_) {
      plend1();
      std::filesystem::remove(tmp_);
    }
  }
  void close() {
    plend1();
    closed_ = true;
    std::filesystem::rename(tmp_, file_);
  }

 private:
  std::filesystem::path file_, tmp_;
  PLINT stream_ = 0;
  bool closed_ = false;
};

double lg(double v, double floor) { return std::log10(std::max(v, floor)); }

// Log-axis limits around [lo, hi] (decades, padded).
void limits(double lo, double hi, double& a, double& b) {
  a = std::floor(std::log10(lo) * 4.0 - 0.5) / 4.0;
  b = std::ceil(std::log10(hi) * 4.0 + 0.5) / 4.0;
  if (b - a < 0.5) {
    a -= 0.25;
    b += 0.25;
  }
}

}  // namespace

void plotErrorVsTime(const StudyResult& r, const std::filesystem::path& file, const std::string& device) {
  constexpr double kFloor = 1e-7;
  double tLo = 1e300, tHi = 0, eLo = 1e300, eHi = 0;
  for (const Row& w : r.rows) {
    if (!w.drawn) continue;
    tLo = std::min(tLo, std::max(w.medianMs, 1e-3));
    tHi = std::max(tHi, std::max(w.medianMs, 1e-3));
    eLo = std::min(eLo, std::max(w.total.rmse, kFloor));
    eHi = std::max(eHi, std::max(w.total.rmse, kFloor));
  }
  Plot plot(file, device);
  if (tHi <= 0) {  // nothing drawn: an empty frame that says so
    plenv(0, 1, 0, 1, 0, -2);
    plmtex("t", -3.0, 0.5, 0.5, "no combination could be drawn");
    plot.close();
    return;
  }
  double x0, x1, y0, y1;
  limits(tLo, tHi, x0, x1);
  limits(eLo, eHi, y0, y1);
  plschr(0, 0.8);
  plenv(x0, x1, y0, y1, 0, 30);  // log x, log y
  pllab("frame time (ms, median)", "total RMSE against the exact geometry", "");
  plmtex("t", 2.2, 0.5, 0.5, ("incise study: " + r.sceneName).c_str());
  plschr(0, 0.6);
  plmtex("t", 0.8, 0.5, 0.5,
         "blue: ray caster, red: slice renderer, grey: other clip-surface model; green: Pareto front");
  plschr(0, 0.8);
  // Points, labelled with their row number in study.csv / study.md.
  for (size_t i = 0; i < r.rows.size(); ++i) {
    const Row& w = r.rows[i];
    if (!w.drawn) continue;
    PLFLT x = lg(w.medianMs, 1e-3), y = lg(w.total.rmse, kFloor);
    plcol0(!w.sceneLook ? 5 : w.setting.renderer == RendererChoice::Slice ? 3 : 2);
    plssym(0, 0.9);
    plpoin(1, &x, &y, w.sceneLook ? 17 : 4);
    plschr(0, 0.5);
    plptex(x + 0.012 * (x1 - x0), y, 1, 0, 0, std::to_string(i).c_str());
    plschr(0, 0.8);
  }
  // The front as a staircase: each point dominates everything to its upper right.
  if (!r.front.empty()) {
    std::vector<PLFLT> xs, ys;
    for (size_t k = 0; k < r.front.size(); ++k) {
      const Row& w = r.rows[r.front[k]];
      const double x = lg(w.medianMs, 1e-3), y = lg(w.total.rmse, kFloor);
      if (k > 0) {
        xs.push_back(x);
        ys.push_back(ys.back());
      }
      xs.push_back(x);
      ys.push_back(y);
    }
    xs.push_back(x1);
    ys.push_back(ys.back());
    plcol0(4);
    plwidth(2.0);
    plline(PLINT(xs.size()), xs.data(), ys.data());
    plwidth(1.0);
  }
  plcol0(1);
  plot.close();
}

void plotConvergence(const std::vector<ConvergencePoint>& points, const std::string& sceneName,
                     const std::filesystem::path& file, const std::string& device) {
  constexpr double kFloor = 1e-7;
  std::vector<std::string> models;
  double dLo = 1e300, dHi = 0, eLo = 1e300, eHi = 0;
  for (const auto& p : points) {
    if (std::find(models.begin(), models.end(), p.model) == models.end()) models.push_back(p.model);
    dLo = std::min(dLo, p.dx);
    dHi = std::max(dHi, p.dx);
    for (double e : {p.glRmse, p.referenceRmse}) {
      eLo = std::min(eLo, std::max(e, kFloor));
      eHi = std::max(eHi, std::max(e, kFloor));
    }
  }
  if (points.empty()) throw std::invalid_argument("plot: no convergence points");
  Plot plot(file, device);
  double x0, x1, y0, y1;
  limits(dLo, dHi, x0, x1);
  limits(eLo, eHi, y0, y1);
  plschr(0, 0.8);
  plenv(x0, x1, y0, y1, 0, 30);
  pllab("dx (mm)", "RMSE against the reference at the finest dx / 4", "");
  plmtex("t", 2.2, 0.5, 0.5, ("clip-surface models as dx -> 0: " + sceneName).c_str());
  plschr(0, 0.6);
  plmtex("t", 0.8, 0.5, 0.5, "solid: GL ray caster, dashed: CPU reference at the same dx");
  plschr(0, 0.8);
  const int colours[] = {2, 3, 4, 6, 7};
  for (size_t m = 0; m < models.size(); ++m) {
    std::vector<PLFLT> xs, gl, cpu;
    for (const auto& p : points)
      if (p.model == models[m]) {
        xs.push_back(lg(p.dx, 1e-6));
        gl.push_back(lg(p.glRmse, kFloor));
        cpu.push_back(lg(p.referenceRmse, kFloor));
      }
    plcol0(colours[m % 5]);
    plwidth(2.0);
    pllsty(1);
    plline(PLINT(xs.size()), xs.data(), gl.data());
    plssym(0, 0.9);
    plpoin(PLINT(xs.size()), xs.data(), gl.data(), 17);
    pllsty(2);
    plline(PLINT(xs.size()), xs.data(), cpu.data());
    pllsty(1);
    plwidth(1.0);
    // The model's name at its coarsest point.
    plschr(0, 0.7);
    plptex(xs.front() + 0.01 * (x1 - x0), gl.front(), 1, 0, 0, models[m].c_str());
    plschr(0, 0.8);
  }
  plcol0(1);
  plot.close();
}

}  // namespace incise::study
