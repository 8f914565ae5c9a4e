#pragma once
// Data-to-pixel mapping of one plot panel, with "nice" ticks, grid, frame and axis labels.
#include <string>
#include <vector>

#include "cfear/eval/svg.hpp"

namespace cfear::eval {

struct Interval {
  double lo = 0.0;
  double hi = 1.0;
  double span() const noexcept { return hi - lo; }
};

// Round tick positions (1, 2, 5 × 10^k steps), about `target` of them, inside [lo, hi].
std::vector<double> nice_ticks(Interval range, int target = 6);

// The smallest enclosing interval whose ends are multiples of the nice tick step.
Interval nice_interval(Interval range, int target = 6);

class PlotPanel {
 public:
  // Pixel box (left, top, width, height) showing the data ranges x and y.
  PlotPanel(double left, double top, double width, double height, Interval x, Interval y);

  // Widens x or y so one metre is the same number of pixels on both axes (top views).
  void make_equal_aspect();

  double px(double x) const noexcept;
  double py(double y) const noexcept;
  Eigen::Vector2d map(const Eigen::Vector2d& p) const noexcept { return {px(p.x()), py(p.y())}; }

  void draw_frame(SvgDocument& svg, const std::string& x_label, const std::string& y_label) const;

  double left() const noexcept { return left_; }
  double top() const noexcept { return top_; }
  double width() const noexcept { return width_; }
  double height() const noexcept { return height_; }

 private:
  double left_, top_, width_, height_;
  Interval x_, y_;
};

}  // namespace cfear::eval
