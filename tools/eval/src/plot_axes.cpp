#include "cfear/eval/plot_axes.hpp"

#include <cmath>
#include <cstdio>

namespace cfear::eval {
namespace {

double nice_step(Interval range, int target) {
  const double span = range.span() > 0 ? range.span() : 1.0;
  const double raw = span / static_cast<double>(target > 0 ? target : 1);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double fraction = raw / magnitude;
  const double nice = fraction < 1.5 ? 1.0 : fraction < 3.5 ? 2.0 : fraction < 7.5 ? 5.0 : 10.0;
  return nice * magnitude;
}

std::string tick_label(double value, double step) {
  char buffer[32];
  const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step)));
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, std::abs(value) < step * 1e-9 ? 0.0 : value);
  return buffer;
}

}  // namespace

std::vector<double> nice_ticks(Interval range, int target) {
  const double step = nice_step(range, target);
  std::vector<double> ticks;
  for (double t = std::ceil(range.lo / step - 1e-9) * step; t <= range.hi + step * 1e-9; t += step)
    ticks.push_back(t);
  return ticks;
}

Interval nice_interval(Interval range, int target) {
  if (!(range.span() > 0)) range = {range.lo - 1.0, range.hi + 1.0};
  const double step = nice_step(range, target);
  return {std::floor(range.lo / step) * step, std::ceil(range.hi / step) * step};
}

PlotPanel::PlotPanel(double left, double top, double width, double height, Interval x, Interval y)
    : left_(left), top_(top), width_(width), height_(height), x_(x), y_(y) {
  if (!(x_.span() > 0)) x_ = {x_.lo - 1.0, x_.hi + 1.0};
  if (!(y_.span() > 0)) y_ = {y_.lo - 1.0, y_.hi + 1.0};
}

void PlotPanel::make_equal_aspect() {
  const double sx = width_ / x_.span();
  const double sy = height_ / y_.span();
  if (sx > sy) {
    const double grow = (width_ / sy - x_.span()) / 2.0;
    x_ = {x_.lo - grow, x_.hi + grow};
  } else {
    const double grow = (height_ / sx - y_.span()) / 2.0;
    y_ = {y_.lo - grow, y_.hi + grow};
  }
}

double PlotPanel::px(double x) const noexcept { return left_ + (x - x_.lo) / x_.span() * width_; }
double PlotPanel::py(double y) const noexcept { return top_ + height_ - (y - y_.lo) / y_.span() * height_; }

void PlotPanel::draw_frame(SvgDocument& svg, const std::string& x_label, const std::string& y_label) const {
  using Anchor = SvgDocument::Anchor;
  const auto xt = nice_ticks(x_);
  const auto yt = nice_ticks(y_);
  const double xstep = xt.size() > 1 ? xt[1] - xt[0] : 1.0;
  const double ystep = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
  for (const double t : xt) {
    svg.line(px(t), top_, px(t), top_ + height_, "#e4e4e4", 1.0);
    svg.line(px(t), top_ + height_, px(t), top_ + height_ + 5, "#444", 1.0);
    svg.text(px(t), top_ + height_ + 18, tick_label(t, xstep), 12, Anchor::Middle);
  }
  for (const double t : yt) {
    svg.line(left_, py(t), left_ + width_, py(t), "#e4e4e4", 1.0);
    svg.line(left_ - 5, py(t), left_, py(t), "#444", 1.0);
    svg.text(left_ - 8, py(t) + 4, tick_label(t, ystep), 12, Anchor::End);
  }
  svg.rect(left_, top_, width_, height_, "none", "#444");
  svg.text(left_ + width_ / 2, top_ + height_ + 38, x_label, 13, Anchor::Middle);
  svg.text(left_ - 52, top_ + height_ / 2, y_label, 13, Anchor::Middle, "#222", -90.0);
}

}  // namespace cfear::eval
