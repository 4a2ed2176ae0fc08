#include "dqm/render/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "dqm/geometry/quaternion.hpp"

namespace dqm::render {
namespace {
// Heckbert's nicenum: the nice number (1, 2, 5 x 10^k) near x, rounded or ceiled.
double niceNum(double x, bool round) {
  const double e = std::floor(std::log10(x));
  const double f = x / std::pow(10.0, e);
  double nf;
  if (round)
    nf = f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10;
  else
    nf = f <= 1 ? 1 : f <= 2 ? 2 : f <= 5 ? 5 : 10;
  return nf * std::pow(10.0, e);
}

std::string tickLabel(double v, double step) {
  char buf[64];
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  if (std::abs(v) < step * 1e-6) v = 0;
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}
}  // namespace

std::vector<double> niceTicks(double lo, double hi, int target) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return {};
  if (hi < lo) std::swap(lo, hi);
  if (hi == lo) {
    const double pad = lo == 0 ? 1 : std::abs(lo) * 0.1;
    lo -= pad;
    hi += pad;
  }
  const double range = niceNum(hi - lo, false);
  const double step = niceNum(range / std::max(1, target - 1), true);
  const double first = std::floor(lo / step) * step, last = std::ceil(hi / step) * step;
  std::vector<double> ticks;
  for (double v = first; v <= last + step * 0.5; v += step) ticks.push_back(v);
  return ticks;
}

namespace {
std::vector<LegendEntry> legendEntries(const Plot& plot) {
  std::vector<LegendEntry> e;
  for (const auto& s : plot.series) e.push_back({s.label, s.color, s.dashed});
  return e;
}
Rgb foreground(const Plot& plot) { return plot.white_background ? colors::kBlack : colors::kWhite; }
Rgb background(const Plot& plot) { return plot.white_background ? colors::kWhite : colors::kBlack; }
}  // namespace

std::array<int, 4> plotArea(const Plot& plot) {
  // Margins: left for tick labels + y label, bottom for ticks + x label, top for the title,
  // right for the legend panel (every series listed, in as many columns as the height needs).
  const int top = 44, bottom = plot.height - 56;
  int right = 24;
  if (plot.legend && !plot.series.empty())
    right = legendPanel(legendEntries(plot), bottom - top, foreground(plot), background(plot)).width + 8;
  return {84, top, std::max(84 + 60, plot.width - right), bottom};
}

Image stackImages(const std::vector<Image>& images) {
  Image out;
  for (const auto& im : images) out.width = std::max(out.width, im.width);
  for (const auto& im : images) out.height += im.height;
  out.rgba.assign(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height) * 4, 255);
  int y0 = 0;
  for (const auto& im : images) {
    for (int y = 0; y < im.height; ++y)
      std::copy_n(im.rgba.begin() + static_cast<std::ptrdiff_t>(y) * im.width * 4, im.width * 4,
                  out.rgba.begin() + (static_cast<std::ptrdiff_t>(y0 + y) * out.width) * 4);
    y0 += im.height;
  }
  return out;
}

Drawing plotDrawing(const Plot& plot) {
  if (plot.width < 320 || plot.height < 200)
    throw std::invalid_argument("renderPlot: picture smaller than 320x200");
  double tmin = std::numeric_limits<double>::infinity(), tmax = -tmin, vmin = tmin, vmax = -tmin;
  for (const auto& s : plot.series) {
    if (s.t.size() != s.v.size())
      throw std::invalid_argument("renderPlot: series '" + s.label + "' has " +
                                  std::to_string(s.t.size()) + " times and " +
                                  std::to_string(s.v.size()) + " values");
    for (std::size_t i = 0; i < s.t.size(); ++i) {
      if (!std::isfinite(s.t[i]) || !std::isfinite(s.v[i])) continue;
      tmin = std::min(tmin, s.t[i]);
      tmax = std::max(tmax, s.t[i]);
      vmin = std::min(vmin, s.v[i]);
      vmax = std::max(vmax, s.v[i]);
    }
  }
  if (!std::isfinite(tmin)) {
    tmin = 0;
    tmax = 1;
    vmin = 0;
    vmax = 1;
  }
  const auto xt = niceTicks(tmin, tmax), yt = niceTicks(vmin, vmax);
  const double x0v = xt.front(), x1v = xt.back(), y0v = yt.front(), y1v = yt.back();
  const auto [ax0, ay0, ax1, ay1] = plotArea(plot);
  const Rgb fg = foreground(plot);
  const Rgb grid = plot.white_background ? Rgb{225, 225, 225} : Rgb{60, 60, 60};
  Drawing d;
  d.width = plot.width;
  d.height = plot.height;
  d.background = background(plot);
  auto px = [&](double t) { return ax0 + (t - x0v) / (x1v - x0v) * (ax1 - ax0); };
  auto py = [&](double v) { return ay1 - (v - y0v) / (y1v - y0v) * (ay1 - ay0); };
  const double step_x = xt.size() > 1 ? xt[1] - xt[0] : 1, step_y = yt.size() > 1 ? yt[1] - yt[0] : 1;
  constexpr double kTick = 10, kLabel = 12, kTitle = 14;
  for (double t : xt) {
    const double x = px(t);
    d.line({x, double(ay0)}, {x, double(ay1)}, grid);
    d.line({x, double(ay1)}, {x, ay1 + 6.0}, fg);
    d.text({x, ay1 + 21.0}, tickLabel(t, step_x), kTick, fg, Anchor::kMiddle);
  }
  for (double v : yt) {
    const double y = py(v);
    d.line({double(ax0), y}, {double(ax1), y}, grid);
    d.line({ax0 - 6.0, y}, {double(ax0), y}, fg);
    d.text({ax0 - 10.0, y + kTick / 2}, tickLabel(v, step_y), kTick, fg, Anchor::kEnd);
  }
  d.rect({double(ax0), double(ay0)}, {double(ax1), double(ay1)}, fg, false);
  d.text({(ax0 + ax1) / 2.0, plot.height - 14.0}, plot.xlabel, kLabel, fg, Anchor::kMiddle);
  d.text({(ax0 + ax1) / 2.0, 30.0}, plot.title, kTitle, fg, Anchor::kMiddle, true);
  if (!plot.ylabel.empty()) {
    // Rotated along the data area; smaller (down to 8 px) where the area is shorter than the label.
    const double room = (ay1 - ay0) + 30.0, wide = textWidth(plot.ylabel, kLabel);
    const double size = wide > room ? std::max(8.0, kLabel * room / wide) : kLabel;
    d.text({22.0, (ay0 + ay1) / 2.0}, plot.ylabel, size, fg, Anchor::kMiddle, false, true);
  }
  // Series: captured data dashed, designed motions solid; sparse data (key positions) marked.
  for (const auto& s : plot.series) {
    std::vector<Point2d> run;
    auto flush = [&] {
      if (run.size() >= 2) d.polyline(run, s.color, 2, s.dashed);
      if (run.size() < 60)
        for (const auto& q : run) d.circle(q, 3, s.color);
      run.clear();
    };
    for (std::size_t i = 0; i < s.t.size(); ++i) {
      if (!std::isfinite(s.t[i]) || !std::isfinite(s.v[i])) {
        flush();
        continue;
      }
      run.push_back({px(s.t[i]), py(s.v[i])});
    }
    flush();
  }
  if (plot.legend && !plot.series.empty())
    d.place(legendPanel(legendEntries(plot), ay1 - ay0, fg, d.background), ax1 + 8.0, ay0);
  return d;
}

Image renderPlot(const Plot& plot) { return rasterize(plotDrawing(plot)); }

std::vector<Series> poseSeries(const std::vector<RigidTransform>& poses,
                               const std::vector<double>& t, const std::string& prefix,
                               bool withAngle) {
  if (poses.size() != t.size())
    throw std::invalid_argument("poseSeries: " + std::to_string(poses.size()) + " poses, " +
                                std::to_string(t.size()) + " times");
  std::vector<Series> out(withAngle ? 4 : 3);
  const char* axes[3] = {" x", " y", " z"};
  const Rgb cols[4] = {{220, 0, 0}, {0, 160, 0}, {0, 0, 230}, {160, 0, 160}};
  for (int k = 0; k < static_cast<int>(out.size()); ++k) {
    out[static_cast<std::size_t>(k)].label = prefix + (k < 3 ? axes[k] : " angle (deg)");
    out[static_cast<std::size_t>(k)].color = cols[k];
    out[static_cast<std::size_t>(k)].t = t;
  }
  for (const auto& p : poses) {
    for (int k = 0; k < 3; ++k) out[static_cast<std::size_t>(k)].v.push_back(p.d[k]);
    if (withAngle) {
      // Rotation angle from the trace: cos(theta) = (tr R - 1) / 2.
      const double c = std::clamp((p.R.trace() - 1) / 2, -1.0, 1.0);
      out[3].v.push_back(std::acos(c) * 180.0 / 3.14159265358979323846);
    }
  }
  return out;
}

}  // namespace dqm::render
