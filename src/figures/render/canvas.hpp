// A small 2D drawing surface in pixel coordinates (origin top-left, y down). Private to src/:
// the figures are drawn through it, and only osmesa_canvas.cpp knows it is OpenGL.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>
#include <wallfollow/image.hpp>

namespace wallfollow::render {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
};

struct Point {
  float x = 0, y = 0;  // pixels
};

class Canvas {
 public:
  virtual ~Canvas() = default;
  virtual int width() const = 0;
  virtual int height() const = 0;
  virtual void Clear(Rgb color) = 0;
  virtual void Rect(float x0, float y0, float x1, float y1, Rgb color) = 0;
  // A convex polygon, filled.
  virtual void Polygon(const std::vector<Point>& points, Rgb color) = 0;
  // A polyline, `width` pixels wide; one colour per point when `colors` is not empty.
  virtual void Lines(const std::vector<Point>& points, float width, Rgb color,
                     const std::vector<Rgb>& colors = {}) = 0;
  // Text with its top-left corner at (x, y); `scale` 1 is the 7-pixel bitmap font.
  virtual void Text(float x, float y, const std::string& text, float scale, Rgb color) = 0;
  virtual RgbImage Read() = 0;
};

// An off-screen OSMesa canvas. Throws std::runtime_error if no OSMesa context can be made.
std::unique_ptr<Canvas> MakeCanvas(int width, int height);

// Width in pixels of `text` at `scale`.
float TextWidth(const std::string& text, float scale);

}  // namespace wallfollow::render
