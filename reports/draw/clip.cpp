// Pixel-space clipping and triangulation for the figures (see clip.hpp).
#include "reports/draw/clip.hpp"

#include <algorithm>
#include <cstddef>

namespace forcebot::reports::detail {

// Cohen-Sutherland clip of segment a-b to rect (pixel space). false: fully outside.
bool ClipSegment(Pt& a, Pt& b, const Rect& r) {
  auto code = [&](const Pt& p) {
    int c = 0;
    if (p.x < r.l) c |= 1;
    if (p.x > r.r) c |= 2;
    if (p.y < r.t) c |= 4;
    if (p.y > r.b) c |= 8;
    return c;
  };
  int ca = code(a), cb = code(b);
  for (int iter = 0; iter < 8; ++iter) {
    if ((ca | cb) == 0) return true;
    if ((ca & cb) != 0) return false;
    const int c = ca ? ca : cb;
    Pt p{};
    if (c & 8) {
      p = {a.x + (b.x - a.x) * (r.b - a.y) / (b.y - a.y), r.b};
    } else if (c & 4) {
      p = {a.x + (b.x - a.x) * (r.t - a.y) / (b.y - a.y), r.t};
    } else if (c & 2) {
      p = {r.r, a.y + (b.y - a.y) * (r.r - a.x) / (b.x - a.x)};
    } else {
      p = {r.l, a.y + (b.y - a.y) * (r.l - a.x) / (b.x - a.x)};
    }
    if (c == ca) {
      a = p;
      ca = code(a);
    } else {
      b = p;
      cb = code(b);
    }
  }
  return false;
}

// Sutherland-Hodgman clip of a polygon to rect.
std::vector<Pt> ClipPolygon(std::vector<Pt> poly, const Rect& r) {
  auto clip_edge = [](const std::vector<Pt>& in, auto inside, auto intersect) {
    std::vector<Pt> out;
    for (std::size_t i = 0; i < in.size(); ++i) {
      const Pt& cur = in[i];
      const Pt& prev = in[(i + in.size() - 1) % in.size()];
      const bool ci = inside(cur), pi = inside(prev);
      if (ci) {
        if (!pi) out.push_back(intersect(prev, cur));
        out.push_back(cur);
      } else if (pi) {
        out.push_back(intersect(prev, cur));
      }
    }
    return out;
  };
  auto at_x = [](double x) {
    return [x](const Pt& a, const Pt& b) { return Pt{x, a.y + (b.y - a.y) * (x - a.x) / (b.x - a.x)}; };
  };
  auto at_y = [](double y) {
    return [y](const Pt& a, const Pt& b) { return Pt{a.x + (b.x - a.x) * (y - a.y) / (b.y - a.y), y}; };
  };
  if (poly.size() < 3) return {};
  poly = clip_edge(poly, [&](const Pt& p) { return p.x >= r.l; }, at_x(r.l));
  if (poly.size() < 3) return {};
  poly = clip_edge(poly, [&](const Pt& p) { return p.x <= r.r; }, at_x(r.r));
  if (poly.size() < 3) return {};
  poly = clip_edge(poly, [&](const Pt& p) { return p.y >= r.t; }, at_y(r.t));
  if (poly.size() < 3) return {};
  poly = clip_edge(poly, [&](const Pt& p) { return p.y <= r.b; }, at_y(r.b));
  return poly.size() < 3 ? std::vector<Pt>{} : poly;
}

// Ear-clipping triangulation of a simple polygon (either winding).
std::vector<std::array<Pt, 3>> Triangulate(std::vector<Pt> p) {
  std::vector<std::array<Pt, 3>> tris;
  double area = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Pt& a = p[i];
    const Pt& b = p[(i + 1) % p.size()];
    area += a.x * b.y - b.x * a.y;
  }
  if (area < 0) std::reverse(p.begin(), p.end());
  auto cross = [](const Pt& o, const Pt& a, const Pt& b) {
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
  };
  std::size_t guard = 0;
  while (p.size() > 3 && guard++ < 10000) {
    bool clipped = false;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Pt& a = p[(i + p.size() - 1) % p.size()];
      const Pt& b = p[i];
      const Pt& c = p[(i + 1) % p.size()];
      if (cross(a, b, c) <= 1e-12) continue;  // reflex or degenerate
      bool contains = false;
      for (std::size_t j = 0; j < p.size() && !contains; ++j) {
        const Pt& q = p[j];
        if (&q == &a || &q == &b || &q == &c) continue;
        contains = cross(a, b, q) > 0 && cross(b, c, q) > 0 && cross(c, a, q) > 0;
      }
      if (contains) continue;
      tris.push_back({a, b, c});
      p.erase(p.begin() + static_cast<std::ptrdiff_t>(i));
      clipped = true;
      break;
    }
    if (!clipped) break;  // not simple: stop rather than loop
  }
  if (p.size() == 3) tris.push_back({p[0], p[1], p[2]});
  return tris;
}

}  // namespace forcebot::reports::detail
