#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace wallfollow {

// An 8-bit RGB raster, row 0 at the top.
struct RgbImage {
  int width = 0;                  // pixels
  int height = 0;                 // pixels
  std::vector<std::uint8_t> rgb;  // width * height * 3 bytes, row-major

  RgbImage() = default;
  RgbImage(int w, int h, std::uint8_t fill = 255)
      : width(w), height(h), rgb(static_cast<size_t>(w) * h * 3, fill) {}
  std::uint8_t* at(int x, int y) { return &rgb[(static_cast<size_t>(y) * width + x) * 3]; }
  const std::uint8_t* at(int x, int y) const {
    return &rgb[(static_cast<size_t>(y) * width + x) * 3];
  }
};

// Encodes with libpng and writes atomically. Throws InputError if the file cannot be written.
void WritePng(const std::string& path, const RgbImage& image);
// Writes an 8-bit grayscale PNG (row 0 at the top) atomically.
void WriteGrayPng(const std::string& path, int width, int height,
                  const std::vector<std::uint8_t>& gray);
// Decodes a PNG to RGB. Throws InputError if it is not a readable PNG.
RgbImage ReadPng(const std::string& path);
// Decodes a PNG (colour converted to gray by libpng) of at most `max_pixels` pixels, refused
// before decoding. Throws InputError.
void ReadGrayPng(const std::string& path, size_t max_pixels, int& width, int& height,
                 std::vector<std::uint8_t>& gray);

}  // namespace wallfollow
