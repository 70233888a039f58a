#include <algorithm>
#include <cmath>
#include <numbers>
#include <wallfollow/error.hpp>
#include <wallfollow/io.hpp>
#include <wallfollow/map_loader.hpp>
#include <wallfollow/rng.hpp>
#include <wallfollow/scenes.hpp>

namespace wallfollow {
namespace {

constexpr double kPi = std::numbers::pi;

// A 20 m x 20 m perfect maze of 2 m cells whose walls are drawn as 0.5 m pieces, as a map drawn
// segment by segment would be: 1,936 surfaces as drawn, about 100 once the index merges them.
std::string MazeYaml() {
  constexpr int kCells = 10;
  constexpr double kCell = 2.0, kPiece = 0.5;
  Rng rng(2024);
  // Walls: right[x][y] between (x, y) and (x + 1, y); up[x][y] between (x, y) and (x, y + 1).
  std::vector<int> right(kCells * kCells, 1), up(kCells * kCells, 1), seen(kCells * kCells, 0);
  std::vector<int> stack = {0};
  seen[0] = 1;
  while (!stack.empty()) {
    const int c = stack.back(), x = c % kCells, y = c / kCells;
    int options[4], n = 0;
    if (x + 1 < kCells && !seen[c + 1]) options[n++] = 0;
    if (x > 0 && !seen[c - 1]) options[n++] = 1;
    if (y + 1 < kCells && !seen[c + kCells]) options[n++] = 2;
    if (y > 0 && !seen[c - kCells]) options[n++] = 3;
    if (n == 0) {
      stack.pop_back();
      continue;
    }
    const int d = options[rng.Below(static_cast<std::uint32_t>(n))];
    const int next = d == 0 ? c + 1 : d == 1 ? c - 1 : d == 2 ? c + kCells : c - kCells;
    if (d == 0) right[c] = 0;
    if (d == 1) right[c - 1] = 0;
    if (d == 2) up[c] = 0;
    if (d == 3) up[c - kCells] = 0;
    seen[next] = 1;
    stack.push_back(next);
  }
  std::string yaml = "name: maze1000\nwalls:\n";
  auto wall = [&](double x0, double y0, double x1, double y1) {
    const int pieces = static_cast<int>(std::lround(std::hypot(x1 - x0, y1 - y0) / kPiece));
    for (int k = 0; k < pieces; ++k) {
      const double a = static_cast<double>(k) / pieces, b = static_cast<double>(k + 1) / pieces;
      yaml += "  - points: [[" + FormatDouble(x0 + a * (x1 - x0)) + ", " +
              FormatDouble(y0 + a * (y1 - y0)) + "], [" + FormatDouble(x0 + b * (x1 - x0)) + ", " +
              FormatDouble(y0 + b * (y1 - y0)) + "]]\n";
    }
  };
  const double size = kCells * kCell;
  wall(0, 0, size, 0);
  wall(size, 0, size, size);
  wall(size, size, 0, size);
  wall(0, size, 0, 0);
  for (int y = 0; y < kCells; ++y) {
    for (int x = 0; x < kCells; ++x) {
      if (x + 1 < kCells && right[y * kCells + x]) {
        wall((x + 1) * kCell, y * kCell, (x + 1) * kCell, (y + 1) * kCell);
      }
      if (y + 1 < kCells && up[y * kCells + x]) {
        wall(x * kCell, (y + 1) * kCell, (x + 1) * kCell, (y + 1) * kCell);
      }
    }
  }
  return yaml;
}

// A 20 m x 20 m room with 260 free-standing 0.8 m walls at random positions and angles, none
// touching another: 1,040 wall surfaces that no merging can reduce.
std::string ScatterYaml() {
  Rng rng(77);
  std::string yaml =
      "name: scatter1000\nwalls:\n  - points: [[0, 0], [20, 0], [20, 20], [0, 20], [0, 0]]\n";
  std::vector<Vec2> centers;
  while (centers.size() < 260) {
    const Vec2 c{rng.Uniform(1.0, 19.0), rng.Uniform(1.0, 19.0)};
    const bool clear = std::none_of(centers.begin(), centers.end(), [&](const Vec2& o) {
      return std::hypot(o.x - c.x, o.y - c.y) < 0.9;
    });
    if (!clear) continue;
    centers.push_back(c);
    yaml += "  - {center: [" + FormatDouble(c.x) + ", " + FormatDouble(c.y) +
            "], length: 0.8, angle: " + FormatDouble(rng.Uniform(0.0, kPi)) + "}\n";
  }
  return yaml;
}

// A 400 x 400 map_server floor plan (0.05 m cells: 20 m x 20 m) with rooms, doorways and pillars,
// loaded through the ROS importer.
Map RosGrid() {
  constexpr int kSize = 400;
  std::vector<std::uint8_t> gray;
  for (int row = 0; row < kSize; ++row) {
    for (int x = 0; x < kSize; ++x) {
      const int y = kSize - 1 - row;
      const bool border = x < 3 || y < 3 || x >= kSize - 3 || y >= kSize - 3;
      const bool wall = (x % 100 < 3 && (y % 100 < 35 || y % 100 > 65)) ||
                        (y % 100 < 3 && (x % 100 < 35 || x % 100 > 65));
      const bool pillar = x % 50 >= 23 && x % 50 < 27 && y % 50 >= 23 && y % 50 < 27;
      const bool unknown = x > 300 && y > 300 && (x + y) % 97 == 0;
      gray.push_back(border || wall || pillar ? 0 : unknown ? 205 : 254);
    }
  }
  return ParseRosMap(
      "name: rosgrid\nimage: rosgrid.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
      "occupied_thresh: 0.65\nfree_thresh: 0.196\n",
      "rosgrid.yaml", kSize, kSize, gray);
}

// A y-up gray canvas in map_server values, drawn in meters.
class Canvas {
 public:
  // Shapes are drawn turned by `rotation` (radians) about the canvas centre.
  Canvas(int w, int h, double res, std::uint8_t fill, double rotation = 0.0)
      : w_(w),
        h_(h),
        res_(res),
        cos_(std::cos(rotation)),
        sin_(std::sin(rotation)),
        px_(w * h, fill) {}
  int width() const { return w_; }
  int height() const { return h_; }
  std::uint8_t& at(int x, int y) { return px_[static_cast<size_t>(y) * w_ + x]; }
  bool inside(int x, int y) const { return x >= 0 && y >= 0 && x < w_ && y < h_; }
  // Fills the rectangle [x0, x1) x [y0, y1), meters, rotated by `angle` about its centre.
  void Rect(double x0, double y0, double x1, double y1, std::uint8_t v, double angle = 0.0) {
    const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
    const double hx = 0.5 * (x1 - x0), hy = 0.5 * (y1 - y0), r = std::hypot(hx, hy);
    const double c = std::cos(angle), s = std::sin(angle);
    const Turned o = Turn(cx, cy);
    for (int y = Cell(o.y - r); y <= Cell(o.y + r); ++y) {
      for (int x = Cell(o.x - r); x <= Cell(o.x + r); ++x) {
        if (!inside(x, y)) continue;
        const Turned q = Unturn((x + 0.5) * res_, (y + 0.5) * res_);
        const double dx = q.x - cx, dy = q.y - cy;
        if (std::abs(c * dx + s * dy) < hx && std::abs(-s * dx + c * dy) < hy) at(x, y) = v;
      }
    }
  }
  void Disc(double cx, double cy, double radius, std::uint8_t v) {
    const Turned o = Turn(cx, cy);
    for (int y = Cell(o.y - radius); y <= Cell(o.y + radius); ++y) {
      for (int x = Cell(o.x - radius); x <= Cell(o.x + radius); ++x) {
        if (inside(x, y) && std::hypot((x + 0.5) * res_ - o.x, (y + 0.5) * res_ - o.y) < radius) {
          at(x, y) = v;
        }
      }
    }
  }
  // Rows top first, as map_server images are stored.
  std::vector<std::uint8_t> TopDown() const {
    std::vector<std::uint8_t> out;
    out.reserve(px_.size());
    for (int y = h_ - 1; y >= 0; --y) {
      out.insert(out.end(), px_.begin() + static_cast<std::ptrdiff_t>(y) * w_,
                 px_.begin() + static_cast<std::ptrdiff_t>(y + 1) * w_);
    }
    return out;
  }

 private:
  struct Turned {
    double x, y;  // meters
  };
  // A drawing point on the canvas (turned about the centre), and back.
  Turned Turn(double x, double y) const {
    if (sin_ == 0.0 && cos_ == 1.0) return {x, y};  // exactly as drawn, bit for bit
    const double mx = 0.5 * w_ * res_, my = 0.5 * h_ * res_, dx = x - mx, dy = y - my;
    return {mx + cos_ * dx - sin_ * dy, my + sin_ * dx + cos_ * dy};
  }
  Turned Unturn(double x, double y) const {
    if (sin_ == 0.0 && cos_ == 1.0) return {x, y};
    const double mx = 0.5 * w_ * res_, my = 0.5 * h_ * res_, dx = x - mx, dy = y - my;
    return {mx + cos_ * dx + sin_ * dy, my - sin_ * dx + cos_ * dy};
  }
  int Cell(double m) const { return static_cast<int>(std::floor(m / res_)); }
  int w_, h_;
  double res_, cos_, sin_;
  std::vector<std::uint8_t> px_;
};

constexpr std::uint8_t kFree = 254, kWall = 0, kUnknown = 205;
constexpr std::uint32_t kSpeckleEvery = 2000;  // cells per speckle
constexpr std::uint32_t kBumpEvery = 60;       // wall-face cells per bump

// One block of rooms between y0 and y1 (meters), doors on the side facing `door_y`.
void DrawRooms(Canvas& img, Rng& rng, double x0, double x1, double y0, double y1, double door_y) {
  constexpr double kWallThick = 0.15, kDoor = 0.9;
  double x = x0;
  while (x < x1 - 3.0) {
    const double w = std::min(rng.Uniform(3.5, 8.0), x1 - x);
    const double right = x1 - (x + w) < 3.0 ? x1 : x + w;
    img.Rect(right - kWallThick / 2, y0, right + kWallThick / 2, y1, kWall);
    // The door, in the wall on the corridor side.
    const double d = rng.Uniform(x + 0.5, right - kDoor - 0.5);
    img.Rect(d, door_y - 0.2, d + kDoor, door_y + 0.2, kFree);
    // Furniture: desks and shelves, some turned; a round table.
    const int pieces = 1 + static_cast<int>(rng.Below(4));
    for (int k = 0; k < pieces; ++k) {
      const double fw = rng.Uniform(0.4, 1.6), fh = rng.Uniform(0.3, 0.8);
      const double fx = rng.Uniform(x + 0.6, right - 0.6 - fw);
      const double fy = rng.Uniform(std::min(y0, y1) + 0.8, std::max(y0, y1) - 0.8 - fh);
      const double angle = rng.Below(3) == 0 ? rng.Uniform(-0.6, 0.6) : 0.0;
      img.Rect(fx, fy, fx + fw, fy + fh, kWall, angle);
    }
    if (rng.Below(3) == 0) {
      img.Disc(rng.Uniform(x + 1.2, right - 1.2),
               rng.Uniform(std::min(y0, y1) + 1.2, std::max(y0, y1) - 1.2), 0.35, kWall);
    }
    // An unknown patch: a corner the mapping run never saw.
    if (rng.Below(4) == 0) {
      const double ux = rng.Uniform(x + 0.3, right - 1.0),
                   uy = rng.Uniform(std::min(y0, y1) + 0.3, std::max(y0, y1) - 1.0);
      img.Rect(ux, uy, ux + rng.Uniform(0.3, 0.8), uy + rng.Uniform(0.3, 0.8), kUnknown);
    }
    x = right;
  }
}

}  // namespace

std::vector<std::uint8_t> GenerateSlamImage(int width, int height, double resolution,
                                            std::uint64_t seed, double rotation) {
  Rng rng(seed);
  Canvas img(width, height, resolution, kUnknown, rotation);
  const double W = width * resolution, H = height * resolution;
  constexpr double kMargin = 1.5, kOuter = 0.25, kCorridor = 2.4, kBlock = 13.0;
  // The building: free inside, an outer wall, unexplored (unknown) outside.
  img.Rect(kMargin, kMargin, W - kMargin, H - kMargin, kWall);
  img.Rect(kMargin + kOuter, kMargin + kOuter, W - kMargin - kOuter, H - kMargin - kOuter, kFree);
  const double x0 = kMargin + kOuter, x1 = W - kMargin - kOuter;
  const double y0 = kMargin + kOuter, y1 = H - kMargin - kOuter;
  // Horizontal corridors every kBlock meters with a row of rooms on each side, pillars in them.
  for (double cy = y0 + kBlock / 2; cy + kCorridor / 2 < y1; cy += kBlock) {
    const double lo = cy - kCorridor / 2, hi = cy + kCorridor / 2;
    img.Rect(x0, lo - 0.075, x1, lo + 0.075, kWall);
    img.Rect(x0, hi - 0.075, x1, hi + 0.075, kWall);
    DrawRooms(img, rng, x0, x1, std::max(y0, lo - kBlock / 2), lo, lo);
    DrawRooms(img, rng, x0, x1, hi, std::min(y1, hi + kBlock / 2), hi);
    for (double px = x0 + 4.0; px < x1 - 2.0; px += rng.Uniform(6.0, 12.0)) {
      img.Rect(px, cy - 0.15, px + 0.3, cy + 0.15, kWall);
    }
  }
  // A vertical corridor through every block, and a lobby with a wall at 30 degrees.
  img.Rect(W / 2 - kCorridor / 2, y0, W / 2 + kCorridor / 2, y1, kFree);
  img.Rect(W / 2 - 4.0, H / 2 - 4.0, W / 2 + 4.0, H / 2 + 4.0, kFree);
  img.Rect(W / 2 - 2.5, H / 2 - 0.1, W / 2 + 2.5, H / 2 + 0.1, kWall, kPi / 6);
  // Sensor noise: speckle (mostly single cells, some pairs and triples) and rough wall faces.
  const auto cells = static_cast<std::uint32_t>(width * height);
  for (std::uint32_t k = 0; k < cells / kSpeckleEvery; ++k) {
    const int x = static_cast<int>(rng.Below(static_cast<std::uint32_t>(width)));
    const int y = static_cast<int>(rng.Below(static_cast<std::uint32_t>(height)));
    if (img.at(x, y) != kFree) continue;
    const int n = 1 + static_cast<int>(rng.Below(3));
    for (int j = 0; j < n; ++j) {
      const int xx = x + (j == 1), yy = y + (j == 2);
      if (img.inside(xx, yy) && img.at(xx, yy) == kFree) img.at(xx, yy) = kWall;
    }
  }
  for (int y = 1; y + 1 < height; ++y) {
    for (int x = 1; x + 1 < width; ++x) {
      const bool edge =
          img.at(x, y) == kFree && (img.at(x - 1, y) == kWall || img.at(x + 1, y) == kWall ||
                                    img.at(x, y - 1) == kWall || img.at(x, y + 1) == kWall);
      if (edge && rng.Below(kBumpEvery) == 0) img.at(x, y) = 1;  // a bump, marked, made solid below
    }
  }
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      if (img.at(x, y) == 1) img.at(x, y) = kWall;
  return img.TopDown();
}

namespace {

struct Segment {
  double ax, ay, bx, by;  // meters
  double length() const { return std::hypot(bx - ax, by - ay); }
};

// A wall piece along s, `t` meters thick.
void WallPiece(Canvas& img, const Segment& s, double t) {
  const double len = s.length(), mx = 0.5 * (s.ax + s.bx), my = 0.5 * (s.ay + s.by);
  img.Rect(mx - 0.5 * len, my - 0.5 * t, mx + 0.5 * len, my + 0.5 * t, kWall,
           std::atan2(s.by - s.ay, s.bx - s.ax));
}

// Side rooms off the four outer walls (counter-clockwise, the inside on their left) through
// 0.7-1.2 m doors, as rooms open off a corridor.
void DrawSideRooms(Canvas& img, Rng& rng, const std::vector<Segment>& outer) {
  // The rectangle [u0, u1] x [v0, v1] along outer wall k: u along it, v outwards from its face.
  const auto rect = [&](int k, double u0, double v0, double u1, double v1, std::uint8_t v) {
    const Segment& w = outer[k];
    const double ux = (w.bx - w.ax) / w.length(), uy = (w.by - w.ay) / w.length();
    const double xa = w.ax + u0 * ux + v0 * uy, ya = w.ay + u0 * uy - v0 * ux;
    const double xb = w.ax + u1 * ux + v1 * uy, yb = w.ay + u1 * uy - v1 * ux;
    img.Rect(std::min(xa, xb), std::min(ya, yb), std::max(xa, xb), std::max(ya, yb), v);
  };
  for (int k = 0; k < 4; ++k) {
    if (rng.Below(5) < 2) continue;
    const double l = outer[k].length(), door = rng.Uniform(0.7, 1.2);
    const double width = door + rng.Uniform(0.6, 2.5), depth = rng.Uniform(1.0, 1.4);
    const double u0 = rng.Uniform(0.3, std::max(0.3, l - width - 0.3));
    const double u1 = std::min(l, u0 + width);
    const double d0 = rng.Uniform(u0, std::max(u0, u1 - door));
    rect(k, u0 - 0.15, 0.15, u1 + 0.15, depth + 0.3, kWall);
    rect(k, u0, 0.15, u1, depth + 0.15, kFree);
    rect(k, d0, -0.01, std::min(u1, d0 + door), 0.16, kFree);
  }
}

// An inner room about (cx, cy): a star-shaped polygon whose corners range from acute to reflex,
// its walls broken by doorways and gaps. Adds its walls to `walls`.
void DrawInnerRoom(Canvas& img, Rng& rng, double cx, double cy, double most,
                   std::vector<Segment>& walls) {
  const int n = 4 + static_cast<int>(rng.Below(4));
  const double ox = rng.Uniform(-0.5, 0.5), oy = rng.Uniform(-0.5, 0.5);
  std::vector<double> px(n), py(n);
  for (int k = 0; k < n; ++k) {
    const double a = 2 * kPi * (k + rng.Uniform(-0.3, 0.3)) / n;
    const double r = rng.Uniform(1.5, most);
    px[k] = cx + ox + r * std::cos(a);
    py[k] = cy + oy + r * std::sin(a);
  }
  const double t = rng.Uniform(0.1, 0.2);
  for (int k = 0; k < n; ++k) {
    const Segment w{px[k], py[k], px[(k + 1) % n], py[(k + 1) % n]};
    const double len = w.length(), dx = w.bx - w.ax, dy = w.by - w.ay;
    walls.push_back(w);
    const double gap = rng.Uniform(0.6, 1.5);
    if (rng.Below(2) == 0 && len > gap + 1.0) {
      const double s = rng.Uniform(0.5, len - gap - 0.5) / len, e = s + gap / len;
      WallPiece(img, {w.ax, w.ay, w.ax + s * dx, w.ay + s * dy}, t);
      WallPiece(img, {w.ax + e * dx, w.ay + e * dy, w.bx, w.by}, t);
    } else {
      WallPiece(img, w, t);
    }
    img.Disc(w.ax, w.ay, 0.5 * t, kWall);  // a closed corner
  }
}

// Furniture against walls (desks, shelves, some turned) and pillars 0.6-1.2 m from them: inside
// the first four (outer) walls, on either side of the others.
void DrawFurniture(Canvas& img, Rng& rng, const std::vector<Segment>& walls) {
  const int items = 3 + static_cast<int>(rng.Below(5));
  for (int k = 0; k < items; ++k) {
    const std::uint32_t which = rng.Below(static_cast<std::uint32_t>(walls.size()));
    const Segment& w = walls[which];
    const double l = w.length(), s = rng.Uniform(0.15, 0.85);
    const double nx = -(w.by - w.ay) / l, ny = (w.bx - w.ax) / l;
    const double side = which < 4 || rng.Below(2) == 0 ? 1.0 : -1.0;
    const double x = w.ax + s * (w.bx - w.ax), y = w.ay + s * (w.by - w.ay);
    if (rng.Below(3) == 0) {
      const double radius = rng.Uniform(0.1, 0.3), off = rng.Uniform(0.6, 1.2) + radius;
      img.Disc(x + side * off * nx, y + side * off * ny, radius, kWall);
    } else {
      const double fw = rng.Uniform(0.3, 1.2), fh = rng.Uniform(0.2, 0.6);
      const double off = rng.Uniform(0.0, 0.3) + 0.5 * fh + 0.1;
      const double fx = x + side * off * nx, fy = y + side * off * ny;
      img.Rect(fx - 0.5 * fw, fy - 0.5 * fh, fx + 0.5 * fw, fy + 0.5 * fh, kWall,
               std::atan2(w.by - w.ay, w.bx - w.ax) + rng.Uniform(-0.3, 0.3));
    }
  }
}

// Sensor noise as GenerateSlamImage draws it (single-cell speckle here): speckle and rough faces.
void AddScanNoise(Canvas& img, Rng& rng) {
  const int w = img.width(), h = img.height();
  for (std::uint32_t k = 0; k < static_cast<std::uint32_t>(w * h) / kSpeckleEvery; ++k) {
    const int x = static_cast<int>(rng.Below(static_cast<std::uint32_t>(w)));
    const int y = static_cast<int>(rng.Below(static_cast<std::uint32_t>(h)));
    if (img.at(x, y) == kFree) img.at(x, y) = kWall;
  }
  for (int y = 1; y + 1 < h; ++y) {
    for (int x = 1; x + 1 < w; ++x) {
      const bool edge =
          img.at(x, y) == kFree && (img.at(x - 1, y) == kWall || img.at(x + 1, y) == kWall ||
                                    img.at(x, y - 1) == kWall || img.at(x, y + 1) == kWall);
      if (edge && rng.Below(kBumpEvery) == 0) img.at(x, y) = 1;  // a bump, made solid below
    }
  }
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (img.at(x, y) == 1) img.at(x, y) = kWall;
}

}  // namespace

std::vector<std::uint8_t> GenerateSlamRoomImage(int cells, double resolution, std::uint64_t seed) {
  Rng rng(seed);
  Canvas img(cells, cells, resolution, kUnknown, rng.Uniform(0.0, kPi / 2));
  const double c = 0.5 * cells * resolution;  // meters, the canvas centre
  // The outer walls: a rectangle that, with its side rooms, still fits the canvas when turned.
  const double most = std::min(5.0, c / std::numbers::sqrt2 - 1.8);
  const double hx = rng.Uniform(3.5, most), hy = rng.Uniform(3.5, most);
  img.Rect(c - hx - 0.15, c - hy - 0.15, c + hx + 0.15, c + hy + 0.15, kWall);
  img.Rect(c - hx, c - hy, c + hx, c + hy, kFree);
  std::vector<Segment> walls = {{c - hx, c - hy, c + hx, c - hy},
                                {c + hx, c - hy, c + hx, c + hy},
                                {c + hx, c + hy, c - hx, c + hy},
                                {c - hx, c + hy, c - hx, c - hy}};
  DrawSideRooms(img, rng, walls);
  DrawInnerRoom(img, rng, c, c, std::min(hx, hy) - 1.2, walls);
  // Stub walls from the outer walls into the corridor: free wall ends and nooks.
  const int stubs = static_cast<int>(rng.Below(3));
  for (int k = 0; k < stubs; ++k) {
    const Segment& w = walls[rng.Below(4)];
    const double s = rng.Uniform(0.2, 0.8), len = rng.Uniform(0.6, 1.6), l = w.length();
    const double x = w.ax + s * (w.bx - w.ax), y = w.ay + s * (w.by - w.ay);
    WallPiece(img, {x, y, x - len * (w.by - w.ay) / l, y + len * (w.bx - w.ax) / l}, 0.1);
  }
  DrawFurniture(img, rng, walls);
  AddScanNoise(img, rng);
  return img.TopDown();
}

namespace {

// The 60 m x 60 m SLAM-like building at 5 cm, through the ROS importer.
Map SlamGrid() {
  constexpr int kSize = 1200;
  return ParseRosMap(
      "name: slam60\nimage: slam60.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
      "occupied_thresh: 0.65\nfree_thresh: 0.196\n",
      "slam60.yaml", kSize, kSize, GenerateSlamImage(kSize, kSize, 0.05, 60));
}

}  // namespace

std::string WriteSlamBuilding(const std::string& dir, const std::string& name, int cells,
                              std::uint64_t seed, double resolution, double rotation) {
  const std::vector<std::uint8_t> gray =
      GenerateSlamImage(cells, cells, resolution, seed, rotation);
  std::string pgm = "P5\n" + std::to_string(cells) + " " + std::to_string(cells) + "\n255\n";
  pgm.append(gray.begin(), gray.end());
  WriteFileAtomic(dir + "/" + name + ".pgm", pgm);
  const std::string yaml = dir + "/" + name + ".yaml";
  WriteFileAtomic(yaml, "image: " + name + ".pgm\nresolution: " + FormatDouble(resolution) +
                            "\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
                            "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  return yaml;
}

std::vector<std::string> BenchSceneNames() {
  return {"largemaze", "maze1000", "scatter1000", "rosgrid", "slam60"};
}

Map GenerateBenchScene(const std::string& name) {
  if (name == "maze1000") return ParseMap(MazeYaml(), "maze1000");
  if (name == "scatter1000") return ParseMap(ScatterYaml(), "scatter1000");
  if (name == "rosgrid") return RosGrid();
  if (name == "slam60") return SlamGrid();
  throw InputError("--scene", "maze1000, scatter1000, rosgrid or slam60, got '" + name + "'");
}

}  // namespace wallfollow
