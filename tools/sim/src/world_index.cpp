#include "cfear/sim/world_index.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cfear::sim {

bool intersect(const Primitive& p, Vec2 o, Vec2 d, double half_width, RayHit& hit) noexcept {
  constexpr double kEps = 1e-6;
  const auto finish = [&](double t, Vec2 n, double coverage) {
    hit.t = t;
    hit.normal = n;
    hit.cos_incidence = std::abs(dot(n, d));
    hit.material = &p.material;
    hit.coverage = coverage;
    hit.transmission = 1.0 - coverage * (1.0 - static_cast<double>(p.material.transmission));
    hit.centre = 0.5 * (p.a + p.b);
    return true;
  };
  if (p.shape == Primitive::Shape::Segment) {
    Vec2 a = p.a;
    Vec2 b = p.b;
    const double len = norm(b - a);
    if (len < 1e-9) return false;
    const Vec2 along = (1.0 / len) * (b - a);
    // Widen a segment that is short compared with the wedge at its distance.
    const double ext = std::min(kMaxWidening, norm(0.5 * (a + b) - o) * half_width);
    double coverage = 1.0;
    if (ext > 0.1 * len) {
      a = a - ext * along;
      b = b + ext * along;
      coverage = len / (len + 2.0 * ext);
    }
    const Vec2 e = b - a;
    const double denom = cross(d, e);
    if (std::abs(denom) < 1e-12) return false;
    const Vec2 w = a - o;
    const double t = cross(w, e) / denom;
    const double u = cross(w, d) / denom;
    if (t <= kEps || u < 0.0 || u > 1.0) return false;
    Vec2 n = perp(along);
    if (dot(n, d) > 0.0) n = -1.0 * n;
    return finish(t, n, coverage);
  }
  const Vec2 oc = o - p.a;
  const double dist2 = dot(oc, oc);
  if (dist2 <= p.radius * p.radius) return false;  // inside (e.g. under a canopy): no return
  const double dist = std::sqrt(dist2);
  const double radius = std::max(p.radius, std::min(kMaxWidening, dist * half_width));
  const double b = dot(oc, d);
  const double miss2 = dist2 - b * b;  // squared distance of the centre from the ray's line
  if (b >= 0.0 || miss2 > radius * radius) return false;
  if (radius == p.radius) {  // wide enough to be sampled by sub-rays: exact intersection
    const double t = -b - std::sqrt(p.radius * p.radius - miss2);
    if (t <= kEps) return false;
    return finish(t, (1.0 / p.radius) * (o + t * d - p.a), 1.0);
  }
  // Narrower than the wedge: a point-like target, its return from the point facing the sensor.
  return finish(dist - p.radius, (1.0 / dist) * oc, p.radius / radius);
}

namespace {
struct Box {
  Vec2 lo;
  Vec2 hi;
};
Box bounds(const Primitive& p) {
  const double m = (p.shape == Primitive::Shape::Circle ? p.radius : 0.0) + kMaxWidening;
  return {{std::min(p.a.x, p.b.x) - m, std::min(p.a.y, p.b.y) - m}, {std::max(p.a.x, p.b.x) + m, std::max(p.a.y, p.b.y) + m}};
}
}  // namespace

WorldIndex::WorldIndex(const std::vector<Primitive>& primitives, double cell_m)
    : prims_(&primitives), cell_(cell_m) {
  Vec2 lo{0.0, 0.0};
  Vec2 hi{cell_m, cell_m};
  if (!primitives.empty()) {
    lo = {std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
    hi = {std::numeric_limits<double>::lowest(), std::numeric_limits<double>::lowest()};
    for (const auto& p : primitives) {
      const Box b = bounds(p);
      lo = {std::min(lo.x, b.lo.x), std::min(lo.y, b.lo.y)};
      hi = {std::max(hi.x, b.hi.x), std::max(hi.y, b.hi.y)};
    }
  }
  lo_ = {lo.x - cell_m, lo.y - cell_m};
  nx_ = static_cast<std::int64_t>(std::ceil((hi.x - lo_.x) / cell_m)) + 1;
  ny_ = static_cast<std::int64_t>(std::ceil((hi.y - lo_.y) / cell_m)) + 1;
  const auto cells = static_cast<std::size_t>(nx_ * ny_);
  // Two passes (count, fill) into compressed rows.
  std::vector<std::uint32_t> count(cells + 1, 0U);
  const auto for_cells = [&](const Primitive& p, auto&& fn) {
    const Box b = bounds(p);
    const auto x0 = static_cast<std::int64_t>((b.lo.x - lo_.x) / cell_);
    const auto x1 = static_cast<std::int64_t>((b.hi.x - lo_.x) / cell_);
    const auto y0 = static_cast<std::int64_t>((b.lo.y - lo_.y) / cell_);
    const auto y1 = static_cast<std::int64_t>((b.hi.y - lo_.y) / cell_);
    for (std::int64_t y = y0; y <= y1; ++y) {
      for (std::int64_t x = x0; x <= x1; ++x) fn(static_cast<std::size_t>(y * nx_ + x));
    }
  };
  for (const auto& p : primitives) for_cells(p, [&](std::size_t c) { ++count[c + 1]; });
  for (std::size_t c = 0; c < cells; ++c) count[c + 1] += count[c];
  start_ = count;
  items_.resize(start_.back());
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < primitives.size(); ++i) {
    for_cells(primitives[i], [&](std::size_t c) { items_[fill[c]++] = static_cast<std::uint32_t>(i); });
  }
}

void WorldIndex::cast(Vec2 o, Vec2 d, double max_range, double half_width, RayScratch& scratch) const {
  auto& hits = scratch.hits;
  hits.clear();
  if (++scratch.ray_id == 0) {  // wrapped: forget every mark
    std::fill(scratch.mailbox.begin(), scratch.mailbox.end(), 0U);
    scratch.ray_id = 1;
  }
  // Clip the ray to the grid.
  double t0 = 0.0;
  double t1 = max_range;
  const double gx1 = lo_.x + cell_ * static_cast<double>(nx_);
  const double gy1 = lo_.y + cell_ * static_cast<double>(ny_);
  const auto slab = [&](double o_c, double d_c, double lo, double hi) {
    if (std::abs(d_c) < 1e-15) return o_c >= lo && o_c <= hi;
    double a = (lo - o_c) / d_c;
    double b = (hi - o_c) / d_c;
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    return t0 <= t1;
  };
  if (!slab(o.x, d.x, lo_.x, gx1) || !slab(o.y, d.y, lo_.y, gy1)) return;
  const Vec2 p{o.x + (t0 + 1e-9) * d.x, o.y + (t0 + 1e-9) * d.y};
  auto cx = std::clamp(static_cast<std::int64_t>((p.x - lo_.x) / cell_), std::int64_t{0}, nx_ - 1);
  auto cy = std::clamp(static_cast<std::int64_t>((p.y - lo_.y) / cell_), std::int64_t{0}, ny_ - 1);
  const std::int64_t sx = d.x > 0.0 ? 1 : -1;
  const std::int64_t sy = d.y > 0.0 ? 1 : -1;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double dtx = std::abs(d.x) > 1e-15 ? cell_ / std::abs(d.x) : kInf;
  const double dty = std::abs(d.y) > 1e-15 ? cell_ / std::abs(d.y) : kInf;
  const double bx = lo_.x + cell_ * static_cast<double>(cx + (sx > 0 ? 1 : 0));
  const double by = lo_.y + cell_ * static_cast<double>(cy + (sy > 0 ? 1 : 0));
  double tx = std::abs(d.x) > 1e-15 ? (bx - o.x) / d.x : kInf;
  double ty = std::abs(d.y) > 1e-15 ? (by - o.y) / d.y : kInf;
  double nearest_opaque = kInf;
  const auto& prims = *prims_;
  while (true) {
    const auto c = static_cast<std::size_t>(cy * nx_ + cx);
    for (std::uint32_t k = start_[c]; k < start_[c + 1]; ++k) {
      const std::uint32_t idx = items_[k];
      if (scratch.mailbox[idx] == scratch.ray_id) continue;
      scratch.mailbox[idx] = scratch.ray_id;
      RayHit h;
      if (!intersect(prims[idx], o, d, half_width, h) || h.t > max_range) continue;
      hits.push_back(h);
      if (h.transmission <= 0.0) nearest_opaque = std::min(nearest_opaque, h.t);
    }
    const double t_exit = std::min(tx, ty);
    if (nearest_opaque <= t_exit || t_exit > t1) break;
    // Enough partly transmissive surfaces (rows of cars, hedges) block the ray as well as a
    // wall: stop once less than kMinTransmission of the power gets through.
    double through = 1.0;
    for (const RayHit& h : hits) {
      if (h.t <= t_exit) through *= h.transmission;
    }
    if (through < kMinTransmission) break;
    if (tx < ty) {
      cx += sx;
      tx += dtx;
      if (cx < 0 || cx >= nx_) break;
    } else {
      cy += sy;
      ty += dty;
      if (cy < 0 || cy >= ny_) break;
    }
  }
  std::sort(hits.begin(), hits.end(), [](const RayHit& a, const RayHit& b) { return a.t < b.t; });
  double through = 1.0;
  for (std::size_t i = 0; i < hits.size(); ++i) {
    through *= hits[i].transmission;
    if (through < kMinTransmission) {
      hits.resize(i + 1);
      break;
    }
  }
}

}  // namespace cfear::sim
