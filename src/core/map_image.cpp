// The map images map_server reads, decoded to 8-bit gray.
#include <png.h>

#include <algorithm>
#include <cctype>
#include <string>
#include <wallfollow/error.hpp>
#include <wallfollow/image.hpp>
#include <wallfollow/io.hpp>
#include <wallfollow/map_loader.hpp>

namespace wallfollow {
namespace {

constexpr size_t kMaxImageCells = size_t{1} << 28;  // cells; a 16384 x 16384 map

bool HasSuffix(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         std::equal(suffix.rbegin(), suffix.rend(), s.rbegin(),
                    [](char a, char b) { return std::tolower(a) == std::tolower(b); });
}

void ReadPgm(const std::string& path, const std::string& data, int& width, int& height,
             std::vector<std::uint8_t>& gray) {
  size_t pos = 2;
  auto next_token = [&](const char* what) -> long {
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
      throw InputError(path, std::string(what) +
                                 (pos >= data.size() ? " (the file ends early)" : " (a number)"));
    }
    if (pos - start > 9) throw InputError(path, std::string(what) + " of at most 9 digits");
    return std::stol(data.substr(start, pos - start));
  };
  const bool binary = data[1] == '5';
  const char* header = "a PGM header of width, height and maxval";
  const long w = next_token(header), h = next_token(header), maxval = next_token(header);
  if (w <= 0 || h <= 0 || w > 100000 || h > 100000 || maxval <= 0 || maxval > 65535) {
    throw InputError(path, "a PGM with positive width/height and maxval in 1..65535");
  }
  width = static_cast<int>(w);
  height = static_cast<int>(h);
  const size_t n = static_cast<size_t>(w) * static_cast<size_t>(h);
  if (n > kMaxImageCells) {
    throw InputError(path, "an image of at most " + std::to_string(kMaxImageCells) + " cells");
  }
  auto scale = [&](long v) { return static_cast<std::uint8_t>((v * 255 + maxval / 2) / maxval); };
  if (binary) {
    ++pos;  // exactly one whitespace byte separates the header from the raster
    const size_t bytes = maxval > 255 ? 2 : 1;
    if (data.size() < pos + n * bytes) {
      throw InputError(path, "a PGM raster of width*height samples (file is truncated)");
    }
    gray.resize(n);
    for (size_t i = 0; i < n; ++i) {
      long v = static_cast<unsigned char>(data[pos + i * bytes]);
      if (bytes == 2) v = (v << 8) | static_cast<unsigned char>(data[pos + i * 2 + 1]);
      gray[i] = scale(std::min(v, maxval));
    }
  } else {
    gray.resize(n);
    for (size_t i = 0; i < n; ++i) {
      gray[i] = scale(std::min(next_token("a P2 raster of width*height samples"), maxval));
    }
  }
}

}  // namespace

void ReadGrayImage(const std::string& path, int& width, int& height,
                   std::vector<std::uint8_t>& gray) {
  if (HasSuffix(path, ".png")) return ReadGrayPng(path, kMaxImageCells, width, height, gray);
  const std::string data = ReadFile(path);
  if (data.size() >= 2 && data[0] == 'P' && (data[1] == '5' || data[1] == '2')) {
    return ReadPgm(path, data, width, height, gray);
  }
  if (data.size() >= 8 && png_sig_cmp(reinterpret_cast<png_const_bytep>(data.data()), 0, 8) == 0) {
    return ReadGrayPng(path, kMaxImageCells, width, height, gray);
  }
  throw InputError(path, "a PGM (P2/P5) or PNG image");
}

}  // namespace wallfollow
