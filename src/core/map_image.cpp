// The map images map_server reads (PGM P2/P5, PPM P3/P6, PNG of any colour type), decoded to one
// 8-bit level per cell as map_server sees it: the mean of the colour channels, alpha left out.
#include <png.h>

#include <algorithm>
#include <cctype>
#include <string>
#include <wallfollow/error.hpp>
#include <wallfollow/io.hpp>
#include <wallfollow/map_loader.hpp>

namespace wallfollow {
namespace {

constexpr size_t kMaxImageCells = size_t{1} << 28;  // cells; a 16384 x 16384 map

// A netpbm image: P2/P5 (gray) or P3/P6 (RGB), text or binary, 8 or 16 bits per sample.
void ReadNetpbm(const std::string& path, const std::string& data, int& width, int& height,
                std::vector<std::uint8_t>& gray) {
  size_t pos = 2;
  const bool colour = data[1] == '3' || data[1] == '6';
  const char* kind = colour ? "a PPM" : "a PGM";
  auto next_token = [&](const std::string& what) -> long {
    while (pos < data.size()) {
      if (data[pos] == '#') {
        while (pos < data.size() && data[pos] != '\n') ++pos;
      } else if (std::isspace(static_cast<unsigned char>(data[pos]))) {
        ++pos;
      } else {
        break;
      }
    }
    size_t start = pos;
    while (pos < data.size() && std::isdigit(static_cast<unsigned char>(data[pos]))) ++pos;
    if (start == pos) {
      throw InputError(path,
                       what + (pos >= data.size() ? " (the file ends early)" : " (a number)"));
    }
    if (pos - start > 9) throw InputError(path, what + " of at most 9 digits");
    return std::stol(data.substr(start, pos - start));
  };
  const bool binary = data[1] == '5' || data[1] == '6';
  const std::string header = std::string(kind) + " header of width, height and maxval";
  const long w = next_token(header), h = next_token(header), maxval = next_token(header);
  if (w <= 0 || h <= 0 || w > 100000 || h > 100000 || maxval <= 0 || maxval > 65535) {
    throw InputError(path,
                     std::string(kind) + " with positive width/height and maxval in 1..65535");
  }
  width = static_cast<int>(w);
  height = static_cast<int>(h);
  const size_t n = static_cast<size_t>(w) * static_cast<size_t>(h);
  if (n > kMaxImageCells) {
    throw InputError(path, "an image of at most " + std::to_string(kMaxImageCells) + " cells");
  }
  const size_t channels = colour ? 3 : 1;
  // The mean of the samples of one pixel, scaled to 0..255 and rounded.
  auto level = [&](long sum) {
    const long den = maxval * static_cast<long>(channels);
    return static_cast<std::uint8_t>((sum * 255 + den / 2) / den);
  };
  gray.resize(n);
  if (binary) {
    ++pos;  // exactly one whitespace byte separates the header from the raster
    const size_t bytes = maxval > 255 ? 2 : 1;
    if (data.size() < pos + n * channels * bytes) {
      throw InputError(path,
                       std::string(kind) + " raster of width*height pixels (file is truncated)");
    }
    const auto* raster = reinterpret_cast<const unsigned char*>(data.data() + pos);
    for (size_t i = 0; i < n; ++i) {
      long sum = 0;
      for (size_t c = 0; c < channels; ++c) {
        const unsigned char* s = raster + (i * channels + c) * bytes;
        const long v = bytes == 2 ? (long{s[0]} << 8) | s[1] : long{s[0]};
        sum += std::min(v, maxval);
      }
      gray[i] = level(sum);
    }
  } else {
    const std::string what = std::string("a P") + data[1] + " raster of width*height pixels";
    for (size_t i = 0; i < n; ++i) {
      long sum = 0;
      for (size_t c = 0; c < channels; ++c) sum += std::min(next_token(what), maxval);
      gray[i] = level(sum);
    }
  }
}

// A PNG of any colour type (gray, RGB, palette, with or without alpha, 1 to 16 bits), decoded by
// libpng to 8-bit RGBA.
void ReadMapPng(const std::string& path, const std::string& data, int& width, int& height,
                std::vector<std::uint8_t>& gray) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&image, data.data(), data.size())) {
    throw InputError(path, std::string("a readable PNG image (") + image.message + ")");
  }
  if (static_cast<size_t>(image.width) * image.height > kMaxImageCells) {
    png_image_free(&image);
    throw InputError(path, "an image of at most " + std::to_string(kMaxImageCells) + " pixels");
  }
  image.format = PNG_FORMAT_RGBA;
  std::vector<std::uint8_t> rgba(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, rgba.data(), 0, nullptr)) {
    png_image_free(&image);
    throw InputError(path, std::string("a readable PNG image (") + image.message + ")");
  }
  width = static_cast<int>(image.width);
  height = static_cast<int>(image.height);
  gray.resize(static_cast<size_t>(width) * height);
  for (size_t i = 0; i < gray.size(); ++i) {
    const int sum = rgba[4 * i] + rgba[4 * i + 1] + rgba[4 * i + 2];
    gray[i] = static_cast<std::uint8_t>((sum + 1) / 3);
  }
}

}  // namespace

void ReadGrayImage(const std::string& path, int& width, int& height,
                   std::vector<std::uint8_t>& gray) {
  // Read as a file first: ReadFile refuses what is not a regular file (a FIFO would block).
  const std::string data = ReadFile(path);
  if (data.size() >= 3 && data[0] == 'P' &&
      std::string("2356").find(data[1]) != std::string::npos &&
      std::isspace(static_cast<unsigned char>(data[2]))) {
    return ReadNetpbm(path, data, width, height, gray);
  }
  if (data.size() >= 8 && png_sig_cmp(reinterpret_cast<png_const_bytep>(data.data()), 0, 8) == 0) {
    return ReadMapPng(path, data, width, height, gray);
  }
  throw InputError(path, "a PGM (P2/P5), PPM (P3/P6) or PNG image");
}

}  // namespace wallfollow
