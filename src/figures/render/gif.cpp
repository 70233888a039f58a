#include "gif.hpp"

#include <gif_lib.h>
#include <unistd.h>

#include <array>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <wallfollow/error.hpp>

namespace wallfollow::render {
namespace {

// A 6 x 7 x 6 colour cube and four exact greys of the figures (axis, wall, wall on heatmaps, grid).
constexpr int kGreens = 7;
constexpr std::array<std::uint8_t, 4> kGreys = {40, 60, 150, 225};

ColorMapObject* Palette() {
  std::array<GifColorType, 256> colors{};
  int k = 0;
  for (int r = 0; r < 6; ++r) {
    for (int g = 0; g < kGreens; ++g) {
      for (int b = 0; b < 6; ++b) {
        colors[k++] = {static_cast<GifByteType>(r * 51),
                       static_cast<GifByteType>(std::lround(g * 255.0 / (kGreens - 1))),
                       static_cast<GifByteType>(b * 51)};
      }
    }
  }
  for (std::uint8_t v : kGreys) colors[k++] = {v, v, v};
  return GifMakeMapObject(256, colors.data());
}

GifByteType Index(const std::uint8_t* p) {
  if (p[0] == p[1] && p[1] == p[2]) {
    for (size_t k = 0; k < kGreys.size(); ++k) {
      if (p[0] == kGreys[k]) return static_cast<GifByteType>(6 * kGreens * 6 + k);
    }
  }
  const int r = (p[0] + 25) / 51, b = (p[2] + 25) / 51;
  const int g = static_cast<int>(std::lround(p[1] * (kGreens - 1) / 255.0));
  return static_cast<GifByteType>((r * kGreens + g) * 6 + b);
}

void Check(int status, GifFileType* gif, const std::string& path) {
  if (status == GIF_OK) return;
  const char* why = GifErrorString(gif->Error);
  throw OutputError(path, why ? why : "giflib error");
}

}  // namespace

GifWriter::GifWriter(const std::string& path, int width, int height)
    : path_(path),
      tmp_(path + ".tmp." + std::to_string(::getpid())),
      pending_(tmp_),
      width_(width),
      height_(height),
      row_(static_cast<size_t>(width)) {
  int error = 0;
  GifFileType* gif = EGifOpenFileName(tmp_.c_str(), false, &error);
  if (gif == nullptr) throw OutputError(path, GifErrorString(error));
  gif_ = gif;
  palette_ = Palette();
  try {
    EGifSetGifVersion(gif, true);
    Check(EGifPutScreenDesc(gif, width, height, 8, 0, static_cast<ColorMapObject*>(palette_)), gif,
          path);
    // Loop forever (the Netscape application extension).
    Check(EGifPutExtensionLeader(gif, APPLICATION_EXT_FUNC_CODE), gif, path);
    Check(EGifPutExtensionBlock(gif, 11, "NETSCAPE2.0"), gif, path);
    const GifByteType loop[3] = {1, 0, 0};
    Check(EGifPutExtensionBlock(gif, 3, loop), gif, path);
    Check(EGifPutExtensionTrailer(gif), gif, path);
  } catch (...) {
    Discard();
    throw;
  }
}

GifWriter::~GifWriter() { Discard(); }

void GifWriter::Discard() {
  if (gif_ != nullptr) {
    int error = 0;
    EGifCloseFile(static_cast<GifFileType*>(gif_), &error);
    gif_ = nullptr;
    std::remove(tmp_.c_str());
  }
  if (palette_ != nullptr) GifFreeMapObject(static_cast<ColorMapObject*>(palette_));
  palette_ = nullptr;
}

void GifWriter::Add(const RgbImage& f, int delay_cs) {
  auto* gif = static_cast<GifFileType*>(gif_);
  assert(gif != nullptr && f.width == width_ && f.height == height_);
  try {
    GraphicsControlBlock gcb{DISPOSE_DO_NOT, false, delay_cs, NO_TRANSPARENT_COLOR};
    GifByteType ext[4];
    const size_t n = EGifGCBToExtension(&gcb, ext);
    Check(EGifPutExtension(gif, GRAPHICS_EXT_FUNC_CODE, static_cast<int>(n), ext), gif, path_);
    Check(EGifPutImageDesc(gif, 0, 0, width_, height_, false, nullptr), gif, path_);
    for (int y = 0; y < height_; ++y) {
      for (int x = 0; x < width_; ++x) row_[x] = Index(f.at(x, y));
      Check(EGifPutLine(gif, row_.data(), width_), gif, path_);
    }
  } catch (...) {
    Discard();
    throw;
  }
}

void GifWriter::Commit() {
  int error = 0;
  const int status = EGifCloseFile(static_cast<GifFileType*>(gif_), &error);
  gif_ = nullptr;
  if (status != GIF_OK) {
    std::remove(tmp_.c_str());
    throw OutputError(path_, GifErrorString(error));
  }
  // giflib creates the file readable by its owner only; a figure is for everyone.
  std::error_code ec;
  std::filesystem::permissions(
      tmp_,
      std::filesystem::perms::owner_read | std::filesystem::perms::owner_write |
          std::filesystem::perms::group_read | std::filesystem::perms::others_read,
      ec);
  std::filesystem::rename(tmp_, path_, ec);
  if (ec) {
    std::remove(tmp_.c_str());
    throw OutputError(path_, ec.message());
  }
}

}  // namespace wallfollow::render
