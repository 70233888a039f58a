// The only user of OpenGL: OSMesa renders into a client-side buffer, with no X server or GPU.
// libOSMesa (and the LLVM it pulls in, ~90 MB resident) is loaded with dlopen on the first figure,
// so training that draws nothing never maps it, and a missing library is a warning, not a crash.
#include <GL/gl.h>
#include <GL/osmesa.h>
#include <dlfcn.h>
#include <stb/stb_easy_font.h>

#include <cstdlib>
#include <stdexcept>
#include <string>

#include "canvas.hpp"

namespace wallfollow::render {
namespace {

constexpr const char* kLibraries[] = {"libOSMesa.so.8", "libOSMesa.so"};

// The OSMesa and GL entry points we use, resolved from the library at run time.
struct Gl {
  decltype(&OSMesaCreateContextExt) CreateContextExt = nullptr;
  decltype(&OSMesaMakeCurrent) MakeCurrent = nullptr;
  decltype(&OSMesaPixelStore) PixelStore = nullptr;
  decltype(&OSMesaDestroyContext) DestroyContext = nullptr;
  decltype(&glViewport) Viewport = nullptr;
  decltype(&glMatrixMode) MatrixMode = nullptr;
  decltype(&glLoadIdentity) LoadIdentity = nullptr;
  decltype(&glOrtho) Ortho = nullptr;
  decltype(&glDisable) Disable = nullptr;
  decltype(&glEnable) Enable = nullptr;
  decltype(&glBlendFunc) BlendFunc = nullptr;
  decltype(&glClearColor) ClearColor = nullptr;
  decltype(&glClear) Clear = nullptr;
  decltype(&glColor3ub) Color3ub = nullptr;
  decltype(&glBegin) Begin = nullptr;
  decltype(&glEnd) End = nullptr;
  decltype(&glVertex2f) Vertex2f = nullptr;
  decltype(&glLineWidth) LineWidth = nullptr;
  decltype(&glPointSize) PointSize = nullptr;
  decltype(&glPushMatrix) PushMatrix = nullptr;
  decltype(&glPopMatrix) PopMatrix = nullptr;
  decltype(&glTranslatef) Translatef = nullptr;
  decltype(&glScalef) Scalef = nullptr;
  decltype(&glEnableClientState) EnableClientState = nullptr;
  decltype(&glDisableClientState) DisableClientState = nullptr;
  decltype(&glVertexPointer) VertexPointer = nullptr;
  decltype(&glDrawArrays) DrawArrays = nullptr;
  decltype(&glFinish) Finish = nullptr;
  std::string error;  // why loading failed, if it did
};

template <typename F>
void Resolve(void* lib, const char* name, F& fn, std::string& error) {
  fn = reinterpret_cast<F>(dlsym(lib, name));
  if (fn == nullptr && error.empty()) error = std::string("libOSMesa lacks ") + name;
}

const Gl& LoadGl() {
  static const Gl gl = [] {
    Gl g;
    // OSMesa renders in software only: another Gallium driver (zink, swrast, a typo) makes it
    // crash when the context is made (Mesa 22), so it is refused here with its name.
    if (const char* driver = std::getenv("GALLIUM_DRIVER"); driver != nullptr && *driver) {
      const std::string d = driver;
      if (d != "llvmpipe" && d != "softpipe") {
        g.error = "GALLIUM_DRIVER=" + d.substr(0, 64) +
                  ": OSMesa renders with llvmpipe or softpipe only (unset it)";
        return g;
      }
    }
    void* lib = nullptr;
    // WALLFOLLOW_OSMESA names another OSMesa build to load instead.
    if (const char* chosen = std::getenv("WALLFOLLOW_OSMESA"); chosen != nullptr && *chosen) {
      lib = dlopen(chosen, RTLD_NOW | RTLD_LOCAL);
    } else {
      for (const char* name : kLibraries) {
        if ((lib = dlopen(name, RTLD_NOW | RTLD_LOCAL)) != nullptr) break;
      }
    }
    if (lib == nullptr) {
      g.error = std::string("cannot load libOSMesa (") + dlerror() + "); install libosmesa6";
      return g;
    }
    std::string& e = g.error;
    Resolve(lib, "OSMesaCreateContextExt", g.CreateContextExt, e);
    Resolve(lib, "OSMesaMakeCurrent", g.MakeCurrent, e);
    Resolve(lib, "OSMesaPixelStore", g.PixelStore, e);
    Resolve(lib, "OSMesaDestroyContext", g.DestroyContext, e);
    Resolve(lib, "glViewport", g.Viewport, e);
    Resolve(lib, "glMatrixMode", g.MatrixMode, e);
    Resolve(lib, "glLoadIdentity", g.LoadIdentity, e);
    Resolve(lib, "glOrtho", g.Ortho, e);
    Resolve(lib, "glDisable", g.Disable, e);
    Resolve(lib, "glEnable", g.Enable, e);
    Resolve(lib, "glBlendFunc", g.BlendFunc, e);
    Resolve(lib, "glClearColor", g.ClearColor, e);
    Resolve(lib, "glClear", g.Clear, e);
    Resolve(lib, "glColor3ub", g.Color3ub, e);
    Resolve(lib, "glBegin", g.Begin, e);
    Resolve(lib, "glEnd", g.End, e);
    Resolve(lib, "glVertex2f", g.Vertex2f, e);
    Resolve(lib, "glLineWidth", g.LineWidth, e);
    Resolve(lib, "glPointSize", g.PointSize, e);
    Resolve(lib, "glPushMatrix", g.PushMatrix, e);
    Resolve(lib, "glPopMatrix", g.PopMatrix, e);
    Resolve(lib, "glTranslatef", g.Translatef, e);
    Resolve(lib, "glScalef", g.Scalef, e);
    Resolve(lib, "glEnableClientState", g.EnableClientState, e);
    Resolve(lib, "glDisableClientState", g.DisableClientState, e);
    Resolve(lib, "glVertexPointer", g.VertexPointer, e);
    Resolve(lib, "glDrawArrays", g.DrawArrays, e);
    Resolve(lib, "glFinish", g.Finish, e);
    return g;
  }();
  return gl;
}

class OsMesaCanvas : public Canvas {
 public:
  OsMesaCanvas(const Gl& gl, int width, int height)
      : gl_(gl), width_(width), height_(height), buffer_(static_cast<size_t>(width) * height * 4) {
    context_ = gl_.CreateContextExt(OSMESA_RGBA, 0, 0, 0, nullptr);
    if (context_ == nullptr) throw std::runtime_error("OSMesa could not create a context");
    if (!gl_.MakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, width, height)) {
      gl_.DestroyContext(context_);
      throw std::runtime_error("OSMesa could not bind a " + std::to_string(width) + "x" +
                               std::to_string(height) + " buffer");
    }
    gl_.PixelStore(OSMESA_Y_UP, 0);
    gl_.Viewport(0, 0, width, height);
    gl_.MatrixMode(GL_PROJECTION);
    gl_.LoadIdentity();
    gl_.Ortho(0, width, height, 0, -1, 1);
    gl_.MatrixMode(GL_MODELVIEW);
    gl_.LoadIdentity();
    gl_.Disable(GL_DEPTH_TEST);
    gl_.Enable(GL_BLEND);
    gl_.BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  }
  ~OsMesaCanvas() override {
    gl_.MakeCurrent(nullptr, nullptr, 0, 0, 0);
    gl_.DestroyContext(context_);
  }

  int width() const override { return width_; }
  int height() const override { return height_; }

  void Clear(Rgb c) override {
    gl_.ClearColor(c.r / 255.0f, c.g / 255.0f, c.b / 255.0f, 1.0f);
    gl_.Clear(GL_COLOR_BUFFER_BIT);
  }

  void Rect(float x0, float y0, float x1, float y1, Rgb c) override {
    gl_.Color3ub(c.r, c.g, c.b);
    gl_.Begin(GL_QUADS);
    gl_.Vertex2f(x0, y0);
    gl_.Vertex2f(x1, y0);
    gl_.Vertex2f(x1, y1);
    gl_.Vertex2f(x0, y1);
    gl_.End();
  }

  void Polygon(const std::vector<Point>& pts, Rgb c) override {
    gl_.Color3ub(c.r, c.g, c.b);
    gl_.Begin(GL_POLYGON);
    for (const Point& p : pts) gl_.Vertex2f(p.x, p.y);
    gl_.End();
  }

  void Lines(const std::vector<Point>& pts, float width, Rgb c,
             const std::vector<Rgb>& colors) override {
    gl_.LineWidth(width);
    gl_.Color3ub(c.r, c.g, c.b);
    gl_.Begin(GL_LINE_STRIP);
    for (size_t k = 0; k < pts.size(); ++k) {
      if (!colors.empty()) gl_.Color3ub(colors[k].r, colors[k].g, colors[k].b);
      gl_.Vertex2f(pts[k].x, pts[k].y);
    }
    gl_.End();
    // Round joints for wide lines, so thick paths have no gaps.
    if (width > 2.0f) {
      gl_.PointSize(width);
      gl_.Begin(GL_POINTS);
      for (size_t k = 0; k < pts.size(); ++k) {
        if (!colors.empty()) gl_.Color3ub(colors[k].r, colors[k].g, colors[k].b);
        gl_.Vertex2f(pts[k].x, pts[k].y);
      }
      gl_.End();
    }
  }

  void Text(float x, float y, const std::string& text, float scale, Rgb c) override {
    static thread_local std::vector<char> quads(1 << 16);
    const int n = stb_easy_font_print(0, 0, const_cast<char*>(text.c_str()), nullptr, quads.data(),
                                      static_cast<int>(quads.size()));
    gl_.PushMatrix();
    gl_.Translatef(x, y, 0);
    gl_.Scalef(scale, scale, 1);
    gl_.Color3ub(c.r, c.g, c.b);
    gl_.EnableClientState(GL_VERTEX_ARRAY);
    gl_.VertexPointer(2, GL_FLOAT, 16, quads.data());
    gl_.DrawArrays(GL_QUADS, 0, n * 4);
    gl_.DisableClientState(GL_VERTEX_ARRAY);
    gl_.PopMatrix();
  }

  RgbImage Read() override {
    gl_.Finish();
    RgbImage img(width_, height_);
    for (size_t i = 0; i < static_cast<size_t>(width_) * height_; ++i) {
      img.rgb[3 * i] = buffer_[4 * i];
      img.rgb[3 * i + 1] = buffer_[4 * i + 1];
      img.rgb[3 * i + 2] = buffer_[4 * i + 2];
    }
    return img;
  }

 private:
  const Gl& gl_;
  int width_, height_;
  std::vector<std::uint8_t> buffer_;
  OSMesaContext context_ = nullptr;
};

}  // namespace

std::unique_ptr<Canvas> MakeCanvas(int width, int height) {
  const Gl& gl = LoadGl();
  if (!gl.error.empty()) throw std::runtime_error(gl.error);
  return std::make_unique<OsMesaCanvas>(gl, width, height);
}

float TextWidth(const std::string& text, float scale) {
  return static_cast<float>(stb_easy_font_width(const_cast<char*>(text.c_str()))) * scale;
}

}  // namespace wallfollow::render
