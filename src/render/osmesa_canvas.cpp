// The only user of OpenGL: OSMesa renders into a client-side buffer, with no X server or GPU.
#include <GL/gl.h>
#include <GL/osmesa.h>
#include <stb/stb_easy_font.h>

#include <stdexcept>

#include "canvas.hpp"

namespace wallfollow::render {
namespace {

class OsMesaCanvas : public Canvas {
 public:
  OsMesaCanvas(int width, int height)
      : width_(width), height_(height), buffer_(static_cast<size_t>(width) * height * 4) {
    context_ = OSMesaCreateContextExt(OSMESA_RGBA, 0, 0, 0, nullptr);
    if (context_ == nullptr) throw std::runtime_error("OSMesa could not create a context");
    if (!OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, width, height)) {
      OSMesaDestroyContext(context_);
      throw std::runtime_error("OSMesa could not bind a " + std::to_string(width) + "x" +
                               std::to_string(height) + " buffer");
    }
    OSMesaPixelStore(OSMESA_Y_UP, 0);
    glViewport(0, 0, width, height);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glOrtho(0, width, height, 0, -1, 1);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glDisable(GL_DEPTH_TEST);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  }
  ~OsMesaCanvas() override { OSMesaDestroyContext(context_); }

  int width() const override { return width_; }
  int height() const override { return height_; }

  void Clear(Rgb c) override {
    glClearColor(c.r / 255.0f, c.g / 255.0f, c.b / 255.0f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
  }

  void Rect(float x0, float y0, float x1, float y1, Rgb c) override {
    glColor3ub(c.r, c.g, c.b);
    glBegin(GL_QUADS);
    glVertex2f(x0, y0);
    glVertex2f(x1, y0);
    glVertex2f(x1, y1);
    glVertex2f(x0, y1);
    glEnd();
  }

  void Polygon(const std::vector<Point>& pts, Rgb c) override {
    glColor3ub(c.r, c.g, c.b);
    glBegin(GL_POLYGON);
    for (const Point& p : pts) glVertex2f(p.x, p.y);
    glEnd();
  }

  void Lines(const std::vector<Point>& pts, float width, Rgb c,
             const std::vector<Rgb>& colors) override {
    glLineWidth(width);
    glColor3ub(c.r, c.g, c.b);
    glBegin(GL_LINE_STRIP);
    for (size_t k = 0; k < pts.size(); ++k) {
      if (!colors.empty()) glColor3ub(colors[k].r, colors[k].g, colors[k].b);
      glVertex2f(pts[k].x, pts[k].y);
    }
    glEnd();
    // Round joints for wide lines, so thick paths have no gaps.
    if (width > 2.0f) {
      glPointSize(width);
      glBegin(GL_POINTS);
      for (size_t k = 0; k < pts.size(); ++k) {
        if (!colors.empty()) glColor3ub(colors[k].r, colors[k].g, colors[k].b);
        glVertex2f(pts[k].x, pts[k].y);
      }
      glEnd();
    }
  }

  void Text(float x, float y, const std::string& text, float scale, Rgb c) override {
    static thread_local std::vector<char> quads(1 << 16);
    const int n = stb_easy_font_print(0, 0, const_cast<char*>(text.c_str()), nullptr, quads.data(),
                                      static_cast<int>(quads.size()));
    glPushMatrix();
    glTranslatef(x, y, 0);
    glScalef(scale, scale, 1);
    glColor3ub(c.r, c.g, c.b);
    glEnableClientState(GL_VERTEX_ARRAY);
    glVertexPointer(2, GL_FLOAT, 16, quads.data());
    glDrawArrays(GL_QUADS, 0, n * 4);
    glDisableClientState(GL_VERTEX_ARRAY);
    glPopMatrix();
  }

  RgbImage Read() override {
    glFinish();
    RgbImage img(width_, height_);
    for (size_t i = 0; i < static_cast<size_t>(width_) * height_; ++i) {
      img.rgb[3 * i] = buffer_[4 * i];
      img.rgb[3 * i + 1] = buffer_[4 * i + 1];
      img.rgb[3 * i + 2] = buffer_[4 * i + 2];
    }
    return img;
  }

 private:
  int width_, height_;
  std::vector<std::uint8_t> buffer_;
  OSMesaContext context_ = nullptr;
};

}  // namespace

std::unique_ptr<Canvas> MakeCanvas(int width, int height) {
  return std::make_unique<OsMesaCanvas>(width, height);
}

float TextWidth(const std::string& text, float scale) {
  return static_cast<float>(stb_easy_font_width(const_cast<char*>(text.c_str()))) * scale;
}

}  // namespace wallfollow::render
