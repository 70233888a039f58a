// The LiDAR's caster kernels: one scan's view of a Lidar's tables and the pose, with every step
// of the cast (tree walk, list preparation, the eight-beam edge and circle kernels) written to be
// inlined into the driver's entry points in lidar.cpp. Private to src/core and included only by
// lidar.cpp: the kernels must stay in the driver's translation unit to inline.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numbers>
#include <wallfollow/lidar.hpp>

#include "beam_math.hpp"

namespace wallfollow {

// One scan's view of a Lidar's tables and the pose, with every step of the cast inlined into
// the two entry points in lidar.cpp, which are compiled twice (AVX2 and baseline) and picked at
// load time.
struct LidarCaster {
  const float* cs;  // beam directions, robot frame, whole groups
  const float* sn;
  float* out;  // ranges, whole groups
  int n;       // beams
  double angle_min, inv_increment, period;
  double pad;        // beams of padding around a computed window
  double range_max;  // meters
  float rmin, rmax;  // meters
  const WallIndex::Edge* edges;
  const WallIndex::FloatEdge* float_edges;  // null: surfaces in double precision
  const Circle* circles;
  const WallIndex::Node* nodes;
  const std::int32_t* items;
  Lidar::Pending* stack;
  Lidar::Work* work;
  // The scratch table of the two-pass casts, one row per edge.
  struct Rows {
    float *ax, *ay, *ex, *ey, *cross;  // kernel inputs, robot frame
    std::int32_t *first, *last;        // the padded window's beams; first -1: use f and g
    float *f, *g;                      // the window in beam coordinates
  } rows;
  Vec2 p;
  double c, s;  // cos and sin of the yaw
  // With float_edges: the sensor relative to WallIndex::float_origin(), and the yaw's cos and sin.
  float fpx, fpy, fc, fs;

  // A vector (x, y) turned into the robot frame: one formula for every path and precision.
  template <typename V, typename S>
  [[gnu::always_inline]] static void ToRobot(S cosine, S sine, const V& x, const V& y, V& rx,
                                             V& ry) {
    rx = cosine * x + sine * y;
    ry = -sine * x + cosine * y;
  }

  // Calls fn(g0, g1) for the groups [g0, g1) holding the beams whose angle lies in [lo, hi]
  // (radians, robot frame, lo <= hi < lo + pi), padded by a fraction of a beam.
  template <typename Fn>
  [[gnu::always_inline]] void ForGroups(double lo, double hi, Fn&& fn) const {
    // Beam coordinates of the interval, with lo shifted into [0, period).
    double f = (lo - angle_min) * inv_increment;
    while (f < 0.0) f += period;
    while (f >= period) f -= period;
    ForGroupsAt(f, f + (hi - lo) * inv_increment, fn);
  }

  // Calls fn(i0, i1) for the runs of beams [i0, i1] whose coordinates lie in [f, g] (beam
  // coordinates, f in [0, period)), padded by a fraction of a beam.
  template <typename Fn>
  [[gnu::always_inline]] void ForBeams(double f, double g, Fn&& fn) const {
    int i0 = CeilInt(f - pad);
    const int i1 = std::min(FloorInt(g + pad), n - 1);
    if (i0 < 0) {
      // The padding reaches below beam 0: those beams sit one period up.
      const int w0 = CeilInt(f - pad + period);
      if (w0 < n) fn(w0, n - 1);
      i0 = 0;
    }
    if (i0 <= i1) fn(i0, i1);
    if (g + pad >= period) {
      // Past angle_min + 2 pi the interval continues at beam 0.
      const int w1 = std::min(FloorInt(g + pad - period), n - 1);
      if (w1 >= 0) fn(0, w1);
    }
  }

  // The groups of the beams in [f, g] (beam coordinates, f in [0, period)), padded.
  template <typename Fn>
  [[gnu::always_inline]] void ForGroupsAt(double f, double g, Fn&& fn) const {
    ForBeams(f, g, [&](int i0, int i1) { fn(i0 / kLanes, i1 / kLanes + 1); });
  }

  // Beams [i0, i1] (i0 <= i1) against one edge in the robot frame: it starts at (ax, ay) and
  // runs along (ex, ey); cross = ax * ey - ay * ex > 0 (an edge that cannot hit gets a cross < 0).
  // Eight beams at a time from i0, branch-free over the eight: the test is exact on any beam, so
  // beams outside the edge's window, and past i1, just miss (the arrays hold a spare group of
  // beams that never hit). `near` and `far` hold rmin and rmax in every lane. Returns the runs of
  // eight it tested.
  [[gnu::always_inline]] int EdgeBeams(int i0, int i1, float ax, float ay, float ex, float ey,
                                       float cross, const Float8& near, const Float8& far) const {
    const Float8 none = Float8{} + kNoReturn;
    const float* const bc = cs;
    const float* const bs = sn;
    float* const bo = out;
    int i = i0, runs = 0;
    do {
      Float8 cv, sv, o;
      Load8(bc + i, cv);
      Load8(bs + i, sv);
      Load8(bo + i, o);
      const Float8 denom = cv * ey - sv * ex;
      const Float8 u = ax * sv - ay * cv;  // the hit's edge parameter times denom
      const Float8 t = cross / denom;
      // 0 <= u <= denom implies denom >= 0, and denom = 0 gives t = +-infinity, outside the
      // finite [near, far]: no separate test that the beam meets the edge's front.
      const auto hit = (u >= 0.0f) & (u <= denom) & (t >= near) & (t <= far);
      const Float8 r = hit ? t : none;
      o = r < o ? r : o;
      Store8(bo + i, o);
      ++runs;
      i += kLanes;
    } while (i <= i1);
    return runs;
  }

  // Groups [g0, g1): each beam's range becomes the smaller of it and what candidate(cos, sin,
  // result) returns for the group's directions (+infinity for no hit).
  template <typename Candidate>
  [[gnu::always_inline]] void Groups(int g0, int g1, Candidate&& candidate) const {
    for (int g = g0; g < g1; ++g) {
      Float8 cv, sv, o, t;
      Load8(cs + g * kLanes, cv);
      Load8(sn + g * kLanes, sv);
      Load8(out + g * kLanes, o);
      candidate(cv, sv, t);
      o = t < o ? t : o;
      Store8(out + g * kLanes, o);
    }
  }

  // Groups [g0, g1) (g0 < g1) against one edge, as EdgeBeams.
  [[gnu::always_inline]] void EdgeGroups(int g0, int g1, float ax, float ay, float ex, float ey,
                                         float cross) const {
    const Float8 near = Float8{} + rmin, far = Float8{} + rmax;
    work->groups += EdgeBeams(g0 * kLanes, g1 * kLanes - 1, ax, ay, ex, ey, cross, near, far);
  }

  // Groups [g0, g1) against a circle centred at (cx, cy) with d2 - r2 = |c|^2 - r^2 > 0.
  [[gnu::always_inline]] void CircleGroups(int g0, int g1, float cx, float cy,
                                           float d2_minus_r2) const {
    const Float8 none = Float8{} + kNoReturn;
    Groups(g0, g1, [&](const Float8& cv, const Float8& sv, Float8& result) {
      const Float8 proj = cv * cx + sv * cy;
      const Float8 disc = proj * proj - d2_minus_r2;
      Float8 root = disc > 0.0f ? disc : Float8{};
      for (int j = 0; j < kLanes; ++j) root[j] = std::sqrt(root[j]);
      const Float8 t = proj - root;
      const auto hit = (disc >= 0.0f) & (proj > 0.0f) & (t >= rmin) & (t <= rmax);
      result = hit ? t : none;
    });
  }

  // Whether some beam of groups [g0, g1) has a range beyond `distance`.
  [[gnu::always_inline]] bool AnyBeyond(int g0, int g1, float distance) const {
    Float8 most;
    Load8(out + g0 * kLanes, most);
    for (int g = g0 + 1; g < g1; ++g) {
      Float8 o;
      Load8(out + g * kLanes, o);
      most = most > o ? most : o;
    }
    return Max8(most) > distance;
  }

  // Whether an edge faces the sensor (cross = r x e > 0, r from the sensor to its start) and its
  // line lies within range_max (cross / |e|, with ee = |e|^2): one formula for every path, on a
  // scalar, four double lanes or eight float lanes (the mask goes out by reference, as a returned
  // vector would depend on the target's vector ABI).
  template <typename V, typename Mask>
  [[gnu::always_inline]] void FacesWithinRange(const V& cross, const V& ee, Mask& live) const {
    using E = typename VectorElement<V>::type;
    const auto range2 = static_cast<E>(range_max * range_max);
    live = (cross > E{0}) & (cross * cross <= range2 * ee);
  }

  // One edge against the beams of `window` (radians, robot frame) when given (it holds the
  // edge's own), else of the edge's own window.
  [[gnu::always_inline]] void Edge(std::int32_t id, const double* window) const {
    if (float_edges != nullptr) {
      const WallIndex::FloatEdge& g = float_edges[id];
      EdgeIn<float>(g.ax - fpx, g.ay - fpy, g.ex, g.ey, fc, fs, window);
    } else {
      const WallIndex::Edge& g = edges[id];
      EdgeIn<double>(g.a.x - p.x, g.a.y - p.y, g.e.x, g.e.y, c, s, window);
    }
  }

  // Edge() for an edge from (rx, ry) relative to the sensor along (gx, gy), world frame, in
  // precision T.
  template <typename T>
  [[gnu::always_inline]] void EdgeIn(T rx, T ry, T gx, T gy, T cosine, T sine,
                                     const double* window) const {
    // Back faces and surfaces beyond range are skipped; cross / |e| is the perpendicular distance.
    const T cross = rx * gy - ry * gx;
    bool live;
    FacesWithinRange(cross, gx * gx + gy * gy, live);
    if (!live) return;
    // The start point and the edge in the robot frame.
    T ax, ay, ex, ey;
    ToRobot(cosine, sine, rx, ry, ax, ay);
    ToRobot(cosine, sine, gx, gy, ex, ey);
    double lo, hi;
    if (window != nullptr) {
      lo = window[0], hi = window[1];
    } else {
      lo = TableAngle(ay, ax);
      hi = TableAngle(static_cast<double>(ay + ey), static_cast<double>(ax + ex));
      if (hi < lo) hi += kTwoPi;
    }
    ForGroups(lo, hi, [&](int g0, int g1) {
      EdgeGroups(g0, g1, static_cast<float>(ax), static_cast<float>(ay), static_cast<float>(ex),
                 static_cast<float>(ey), static_cast<float>(cross));
    });
  }

  [[gnu::always_inline]] void Round(std::int32_t id) const {
    const Circle& k = circles[id];
    const double rx = k.center.x - p.x, ry = k.center.y - p.y;
    const double d2 = rx * rx + ry * ry, r2 = k.radius * k.radius;
    if (d2 <= r2) return;
    const double d = std::sqrt(d2);
    if (d - k.radius > range_max) return;
    const double cx = c * rx + s * ry, cy = -s * rx + c * ry;
    const double mid = TableAngle(cy, cx);
    const double half = std::asin(k.radius / d);
    ForGroups(mid - half, mid + half, [&](int g0, int g1) {
      CircleGroups(g0, g1, static_cast<float>(cx), static_cast<float>(cy),
                   static_cast<float>(d2 - r2));
    });
  }

  [[gnu::always_inline]] void Item(std::int32_t id, const double* window) const {
    ++work->items;
    if (id >= 0) {
      Edge(id, window);
    } else {
      Round(~id);
    }
  }

  // Whether some beam of the window [lo, hi] may still meet something at `distance` meters:
  // whole groups by their largest range, the partial groups at the ends beam by beam.
  [[gnu::always_inline]] bool WindowOpen(double lo, double hi, float distance) const {
    bool open = false;
    ForGroups(lo, hi, [&](int g0, int g1) { open = open || AnyBeyond(g0, g1, distance); });
    return open;
  }

  // Whether the node's box, `distance` meters away, may hold a nearer return for some beam;
  // sets `window` to the box's beam window.
  [[gnu::always_inline]] bool NodeOpen(const WallIndex::Node& nd, float distance,
                                       double* window) const {
    // The two corners that bound the box's silhouette, clockwise end first, by where the
    // sensor lies around the box (column: left, over, right; row: below, beside, above).
    const int col = p.x < nd.lo_x ? 0 : p.x > nd.hi_x ? 2 : 1;
    const int row = p.y < nd.lo_y ? 0 : p.y > nd.hi_y ? 2 : 1;
    // Corners as (x is hi, y is hi) bits: 0 = (lo, lo), 1 = (hi, lo), 2 = (lo, hi), 3 = (hi, hi).
    static constexpr int kCorners[3][3][2] = {
        {{1, 2}, {1, 0}, {3, 0}}, {{0, 2}, {0, 0}, {3, 1}}, {{0, 3}, {2, 3}, {2, 1}}};
    const int k0 = kCorners[row][col][0], k1 = kCorners[row][col][1];
    const double x0 = (k0 & 1) ? nd.hi_x : nd.lo_x, y0 = (k0 & 2) ? nd.hi_y : nd.lo_y;
    const double x1 = (k1 & 1) ? nd.hi_x : nd.lo_x, y1 = (k1 & 2) ? nd.hi_y : nd.lo_y;
    const double rx0 = x0 - p.x, ry0 = y0 - p.y, rx1 = x1 - p.x, ry1 = y1 - p.y;
    window[0] = TableAngle(-s * rx0 + c * ry0, c * rx0 + s * ry0);
    window[1] = TableAngle(-s * rx1 + c * ry1, c * rx1 + s * ry1);
    if (window[1] < window[0]) window[1] += kTwoPi;
    return WindowOpen(window[0], window[1], distance);
  }

  // Distance from the sensor to a node's box, shortened by a margin that covers the rounding of
  // the ranges the kernels compute, so that a skipped node can never hold a nearer return.
  [[gnu::always_inline]] float BoxDistance(const WallIndex::Node& nd) const {
    const double dx = std::max({nd.lo_x - p.x, p.x - nd.hi_x, 0.0});
    const double dy = std::max({nd.lo_y - p.y, p.y - nd.hi_y, 0.0});
    const double d = std::sqrt(dx * dx + dy * dy);
    return static_cast<float>(d * (1.0 - 1e-5) - 1e-5);
  }

  // The tree, nearer child first; a node is skipped when its box is out of range or every beam
  // of its window already has a nearer return. A leaf's items reuse its window.
  [[gnu::always_inline]] void Tree() const {
    const auto range = static_cast<float>(range_max);
    int top = 0;
    stack[top++] = {0, BoxDistance(nodes[0])};
    while (top > 0) {
      const Lidar::Pending at = stack[--top];
      const WallIndex::Node& nd = nodes[at.node];
      if (at.distance > range) continue;
      double window[2];
      const bool outside = at.distance > 0.0f;
      if (outside) {
        ++work->nodes;
        if (!NodeOpen(nd, at.distance, window)) continue;
      }
      if (nd.count > 0) {
        for (std::int32_t k = nd.first; k < nd.first + nd.count; ++k) {
          Item(items[k], outside ? window : nullptr);
        }
        continue;
      }
      const float da = BoxDistance(nodes[nd.first]), db = BoxDistance(nodes[nd.first + 1]);
      if (da <= db) {
        stack[top++] = {nd.first + 1, db};
        stack[top++] = {nd.first, da};
      } else {
        stack[top++] = {nd.first, da};
        stack[top++] = {nd.first + 1, db};
      }
    }
  }

  // Four edges at once (lanes past `lanes` repeat the first edge and are not kept): back-face
  // and range tests, rotation, beam windows and the kernel inputs in vector registers (each
  // computed exactly as Edge() computes it), written to the scratch table at row `at`. An edge
  // that cannot hit gets an empty window and a cross that never hits, so that the second pass
  // runs every row the same way: cheaper than a branch that cannot be predicted.
  [[gnu::always_inline]] void Prepare4(const std::int32_t* ids, int lanes, int at) const {
    using Double4 = double __attribute__((vector_size(32)));
    using Float4 = float __attribute__((vector_size(16)));
    using Int4 = std::int32_t __attribute__((vector_size(16)));
    Double4 gax, gay, gex, gey;
    for (int j = 0; j < 4; ++j) {
      const WallIndex::Edge& g = edges[ids[j < lanes ? j : 0]];
      gax[j] = g.a.x, gay[j] = g.a.y, gex[j] = g.e.x, gey[j] = g.e.y;
    }
    const Double4 rx = gax - p.x, ry = gay - p.y;
    const Double4 cross = rx * gey - ry * gex;
    const Double4 ee = gex * gex + gey * gey;
    decltype(cross > 0.0) live;
    FacesWithinRange(cross, ee, live);
    Double4 ax, ay, ex, ey;
    ToRobot(c, s, rx, ry, ax, ay);
    ToRobot(c, s, gex, gey, ex, ey);
    const Float4 vax = __builtin_convertvector(ax, Float4),
                 vay = __builtin_convertvector(ay, Float4);
    const Float4 vex = __builtin_convertvector(ex, Float4),
                 vey = __builtin_convertvector(ey, Float4);
    const Float4 vc = __builtin_convertvector(live ? cross : Double4{} - 1.0, Float4);
    // Both ends' directions in one eight-lane arctangent (float: the window only picks beams, and
    // its padding dwarfs the rounding).
    const Float4 bx = __builtin_convertvector(ax + ex, Float4);
    const Float4 by = __builtin_convertvector(ay + ey, Float4);
    Float8 angle;
    FastAtan2Into(Float8(__builtin_shufflevector(vay, by, 0, 1, 2, 3, 4, 5, 6, 7)),
                  Float8(__builtin_shufflevector(vax, bx, 0, 1, 2, 3, 4, 5, 6, 7)), angle);
    const Float4 lo = __builtin_shufflevector(angle, angle, 0, 1, 2, 3);
    const Float4 hi = __builtin_shufflevector(angle, angle, 4, 5, 6, 7);
    StoreRows(vax, vay, vex, vey, vc, __builtin_convertvector(live, Int4) != 0, lo, hi, at);
  }

  // Stores rows [at, at + lanes of FV) of the scratch table: the kernel inputs, and the beam
  // windows from the robot-frame angles of each edge's ends, lo and end (radians, from
  // FastAtan2Into); `live` marks the edges that can hit (an edge that cannot gets one beam).
  template <typename FV, typename Mask>
  [[gnu::always_inline]] void StoreRows(const FV& ax, const FV& ay, const FV& ex, const FV& ey,
                                        const FV& cross, const Mask& live, const FV& lo,
                                        const FV& end, int at) const {
    using IV = Mask;
    static_assert(sizeof(IV) == sizeof(FV));
    const auto fperiod = static_cast<float>(period);
    const FV hi = end < lo ? end + static_cast<float>(kTwoPi) : end;
    // Beam coordinates, the start folded into [0, period).
    FV f = (lo - static_cast<float>(angle_min)) * static_cast<float>(inv_increment);
    for (int k = 0; k < 2; ++k) f = f < 0.0f ? f + fperiod : f;
    for (int k = 0; k < 2; ++k) f = f >= fperiod ? f - fperiod : f;
    const FV g = live ? f + (hi - lo) * static_cast<float>(inv_increment) : f;
    // The padded window's first and last beams (CeilInt and FloorInt, all lanes at once); a
    // window that reaches below beam 0 or past a full turn is marked (-1) for ForBeams.
    const FV a = f - static_cast<float>(pad), b = g + static_cast<float>(pad);
    const IV ta = __builtin_convertvector(a, IV), tb = __builtin_convertvector(b, IV);
    const IV i0 = ta + ((a > __builtin_convertvector(ta, FV)) & 1);
    const IV i1 = tb - ((b < __builtin_convertvector(tb, FV)) & 1);
    const IV wraps = (b >= fperiod) | (i0 < 0);
    const IV first = wraps ? IV{} - 1 : (i0 < n ? i0 : IV{} + n);
    const IV last = i1 < n - 1 ? i1 : IV{} + (n - 1);
    const Rows& t = rows;
    std::memcpy(t.ax + at, &ax, sizeof ax);
    std::memcpy(t.ay + at, &ay, sizeof ay);
    std::memcpy(t.ex + at, &ex, sizeof ex);
    std::memcpy(t.ey + at, &ey, sizeof ey);
    std::memcpy(t.cross + at, &cross, sizeof cross);
    std::memcpy(t.first + at, &first, sizeof first);
    std::memcpy(t.last + at, &last, sizeof last);
    std::memcpy(t.f + at, &f, sizeof f);
    std::memcpy(t.g + at, &g, sizeof g);
  }

  // Prepare4 on eight edges in single precision (float_edges; lanes past `lanes` repeat the
  // first edge), each computed exactly as Edge() computes it.
  [[gnu::always_inline]] void Prepare8(const std::int32_t* ids, int lanes, int at) const {
    using Float4 = float __attribute__((vector_size(16)));
    using Int8 = std::int32_t __attribute__((vector_size(32)));
    static_assert(sizeof(WallIndex::FloatEdge) == sizeof(Float4));
    // Eight (ax, ay, ex, ey) records, transposed into four vectors of eight.
    Float4 r[8];
    // A full group (all but a list's last) without the per-lane select, which cost more than
    // the loads.
    if (lanes == 8) [[likely]] {
      for (int j = 0; j < 8; ++j) std::memcpy(&r[j], float_edges + ids[j], sizeof r[j]);
    } else {
      for (int j = 0; j < 8; ++j)
        std::memcpy(&r[j], float_edges + ids[j < lanes ? j : 0], sizeof r[j]);
    }
    Float8 q[4];
    for (int j = 0; j < 4; ++j)
      q[j] = __builtin_shufflevector(r[j], r[j + 4], 0, 1, 2, 3, 4, 5, 6, 7);
    const Float8 t0 = __builtin_shufflevector(q[0], q[1], 0, 8, 1, 9, 4, 12, 5, 13);
    const Float8 t1 = __builtin_shufflevector(q[0], q[1], 2, 10, 3, 11, 6, 14, 7, 15);
    const Float8 t2 = __builtin_shufflevector(q[2], q[3], 0, 8, 1, 9, 4, 12, 5, 13);
    const Float8 t3 = __builtin_shufflevector(q[2], q[3], 2, 10, 3, 11, 6, 14, 7, 15);
    const Float8 gax = __builtin_shufflevector(t0, t2, 0, 1, 8, 9, 4, 5, 12, 13);
    const Float8 gay = __builtin_shufflevector(t0, t2, 2, 3, 10, 11, 6, 7, 14, 15);
    const Float8 gex = __builtin_shufflevector(t1, t3, 0, 1, 8, 9, 4, 5, 12, 13);
    const Float8 gey = __builtin_shufflevector(t1, t3, 2, 3, 10, 11, 6, 7, 14, 15);
    const Float8 rx = gax - fpx, ry = gay - fpy;
    const Float8 cross = rx * gey - ry * gex;
    Int8 live;
    FacesWithinRange(cross, gex * gex + gey * gey, live);
    Float8 ax, ay, ex, ey;
    ToRobot(fc, fs, rx, ry, ax, ay);
    ToRobot(fc, fs, gex, gey, ex, ey);
    Float8 lo, hi;
    FastAtan2Into(ay, ax, lo);
    FastAtan2Into(ay + ey, ax + ex, hi);
    StoreRows(ax, ay, ex, ey, live ? cross : Float8{} - 1.0f, live, lo, hi, at);
  }

  // The second pass: rows [0, count) of the scratch table, eight beams at a time from each
  // window's first beam.
  [[gnu::always_inline]] void CastPrepared(int count) const {
    const Rows t = rows;
    const Float8 near = Float8{} + rmin, far = Float8{} + rmax;
    int runs = 0;
    for (int k = 0; k < count; ++k) {
      const float ax = t.ax[k], ay = t.ay[k], ex = t.ex[k], ey = t.ey[k], cross = t.cross[k];
      if (t.first[k] >= 0) [[likely]] {
        runs += EdgeBeams(t.first[k], t.last[k], ax, ay, ex, ey, cross, near, far);
      } else {
        ForBeams(t.f[k], t.g[k], [&](int b0, int b1) {
          runs += EdgeBeams(b0, b1, ax, ay, ex, ey, cross, near, far);
        });
      }
    }
    work->items += count;
    work->groups += runs;
  }

  // Every item of a list: circles (negative ids, sorted first) one by one, then the edges, in
  // single precision when float_edges is set.
  [[gnu::always_inline]] void List(const std::int32_t* first, const std::int32_t* last) const {
    for (; first != last && *first < 0; ++first) Item(*first, nullptr);
    const auto count = static_cast<int>(last - first);
    if (float_edges != nullptr) {
      for (int k = 0; k < count; k += 8) Prepare8(first + k, std::min(8, count - k), k);
    } else {
      for (int k = 0; k < count; k += 4) Prepare4(first + k, std::min(4, count - k), k);
    }
    CastPrepared(count);
  }
};

}  // namespace wallfollow
