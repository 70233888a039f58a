// The map images map_server reads (PGM P2/P5, PPM P3/P6, PNG of any colour type), decoded to one
// 8-bit level per cell as map_server sees it: the mean of the colour channels, alpha left out.
#include <png.h>

#include <algorithm>
#include <cctype>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <new>
#include <string>
#include <wallfollow/error.hpp>
#include <wallfollow/io.hpp>
#include <wallfollow/map_loader.hpp>

namespace wallfollow {
namespace {

constexpr size_t kMaxImageCells = size_t{1} << 28;  // cells; a 16384 x 16384 map
// Bytes of samples a decoder holds at once besides the levels: a 16384 x 16384 8-bit gray
// raster. A 16-bit or colour one of as many pixels (512 MB to 1.5 GB, read whole) took the import
// past 1 GB; PNG rows are decoded one at a time, so only an interlaced PNG is held whole.
constexpr size_t kMaxRasterBytes = size_t{1} << 28;

// A sample above maxval is a malformed file, not a level to guess.
InputError SampleAboveMaxval(const std::string& path, const char* kind, long maxval, size_t i,
                             long width) {
  const auto w = static_cast<size_t>(width);
  return InputError(path, std::string(kind) + " sample of at most maxval " +
                              std::to_string(maxval) + " (pixel " + std::to_string(i % w) + ", " +
                              std::to_string(i / w) + ")");
}

// What a netpbm header declares must fit the limits and the file before a buffer is made.
struct NetpbmSize {
  long w, h, maxval;
};
void CheckNetpbmRaster(const std::string& path, const std::string& data, const char* kind,
                       NetpbmSize size, size_t channels, bool binary, size_t pos) {
  const long w = size.w, h = size.h, maxval = size.maxval;
  const size_t n = static_cast<size_t>(w) * static_cast<size_t>(h);
  if (n > kMaxImageCells) {
    throw InputError(path, "an image of at most " + std::to_string(kMaxImageCells) + " cells");
  }
  const size_t sample_bytes = maxval > 255 ? 2 : 1;
  if (n * channels * sample_bytes > kMaxRasterBytes) {
    throw InputError(path, std::string(kind) + " raster of at most " +
                               std::to_string(kMaxRasterBytes) + " bytes, but " +
                               std::to_string(w) + " x " + std::to_string(h) + " pixels of " +
                               std::to_string(channels * sample_bytes) + " bytes take " +
                               std::to_string(n * channels * sample_bytes) + " bytes");
  }
  // The raster must fit in what is left of the file before a buffer of its size is made (a
  // 30-byte header declaring 16000 x 16000 pixels would allocate 256 MB): binary samples take 1 or
  // 2 bytes each, text samples at least a digit and a separator.
  const size_t left = data.size() - std::min(data.size(), pos + 1);
  if (binary ? left < n * channels * (maxval > 255 ? 2 : 1) : left + 2 < 2 * n * channels) {
    throw InputError(path, std::string(kind) + " raster of " + std::to_string(w) + " x " +
                               std::to_string(h) + " pixels (the file is truncated)");
  }
  if (binary && !std::isspace(static_cast<unsigned char>(data[pos]))) {
    // "255.0", or "255" glued to the raster, was read as a maxval of 255 with the raster starting
    // a byte or two late: every row shifted.
    char got[8];
    std::snprintf(got, sizeof got, "\\x%02x", static_cast<unsigned char>(data[pos]));
    throw InputError(path, std::string(kind) + " maxval followed by one whitespace byte, got " +
                               got + " after " + std::to_string(maxval));
  }
}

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
  const size_t channels = colour ? 3 : 1;
  CheckNetpbmRaster(path, data, kind, {w, h, maxval}, channels, binary, pos);
  // The mean of the samples of one pixel, scaled to 0..255 and rounded.
  auto level = [&](long sum) {
    const long den = maxval * static_cast<long>(channels);
    return static_cast<std::uint8_t>((sum * 255 + den / 2) / den);
  };
  gray.resize(n);
  if (binary) {
    ++pos;  // exactly one whitespace byte separates the header from the raster
    const size_t bytes = maxval > 255 ? 2 : 1;
    const auto* raster = reinterpret_cast<const unsigned char*>(data.data() + pos);
    for (size_t i = 0; i < n; ++i) {
      long sum = 0;
      for (size_t c = 0; c < channels; ++c) {
        const unsigned char* s = raster + (i * channels + c) * bytes;
        const long v = bytes == 2 ? (long{s[0]} << 8) | s[1] : long{s[0]};
        if (v > maxval) throw SampleAboveMaxval(path, kind, maxval, i, w);
        sum += v;
      }
      gray[i] = level(sum);
    }
  } else {
    const std::string what = std::string("a P") + data[1] + " raster of width*height pixels";
    for (size_t i = 0; i < n; ++i) {
      long sum = 0;
      for (size_t c = 0; c < channels; ++c) {
        const long v = next_token(what);
        if (v > maxval) throw SampleAboveMaxval(path, kind, maxval, i, w);
        sum += v;
      }
      gray[i] = level(sum);
    }
  }
}

// A PNG's raw samples as map_server reads them (SDL_image): no colour management, so a gAMA
// chunk or 16-bit samples do not move a cell across the thresholds (libpng's simplified API
// treats 16-bit files as linear light and converts them to sRGB: a 30 % gray read as 58 %).
struct PngSource {
  const unsigned char* data;
  size_t size;
  size_t pos;
  char message[160];
};

void PngReadBytes(png_structp png, png_bytep out, size_t n) {
  auto* src = static_cast<PngSource*>(png_get_io_ptr(png));
  if (n > src->size - src->pos) png_error(png, "the file ends early");
  std::memcpy(out, src->data + src->pos, n);
  src->pos += n;
}

void PngOnError(png_structp png, png_const_charp message) {
  auto* src = static_cast<PngSource*>(png_get_error_ptr(png));
  std::snprintf(src->message, sizeof src->message, "%s", message);
  png_longjmp(png, 1);
}

void PngOnWarning(png_structp, png_const_charp) {}

// The header, with the transforms to 8-bit gray, gray+alpha, RGB or RGBA samples set. Only
// trivially destructible locals here: libpng's errors longjmp out of this frame.
bool PngReadHeader(png_structp png, png_infop info, png_uint_32& width, png_uint_32& height,
                   size_t& raw_bytes, int& passes) {
  if (setjmp(png_jmpbuf(png)) != 0) return false;
  png_read_info(png, info);
  width = png_get_image_width(png, info);
  height = png_get_image_height(png, info);
  raw_bytes = (png_get_rowbytes(png, info) + 1) * static_cast<size_t>(height);
  png_set_scale_16(png);
  png_set_palette_to_rgb(png);
  png_set_expand_gray_1_2_4_to_8(png);
  passes = png_set_interlace_handling(png);
  png_read_update_info(png, info);
  return true;
}

bool PngReadRows(png_structp png, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png)) != 0) return false;
  png_read_image(png, rows);
  return true;
}

// One row of samples to levels: a colour pixel's is the mean of its R, G and B.
void PngRowToGray(const std::uint8_t* row, size_t width, size_t channels, std::uint8_t* gray) {
  const size_t colours = channels >= 3 ? 3 : 1;  // alpha left out, as map_server does
  for (size_t i = 0; i < width; ++i) {
    const std::uint8_t* px = row + i * channels;
    int sum = 0;
    for (size_t c = 0; c < colours; ++c) sum += px[c];
    gray[i] = static_cast<std::uint8_t>(colours == 3 ? (sum + 1) / 3 : sum);
  }
}

// A non-interlaced image row by row into `gray`, through the one-row buffer `row`.
bool PngReadGrayRows(png_structp png, size_t width, size_t height, size_t channels,
                     std::uint8_t* row, std::uint8_t* gray) {
  if (setjmp(png_jmpbuf(png)) != 0) return false;
  for (size_t j = 0; j < height; ++j) {
    png_read_row(png, row, nullptr);
    PngRowToGray(row, width, channels, gray + j * width);
  }
  return true;
}

// deflate expands at most about 1032:1: a file declaring more pixels than its bytes can hold is
// refused before a buffer of its declared size is made.
constexpr size_t kMaxDeflateRatio = 1100;

void ReadMapPng(const std::string& path, const std::string& data, int& width, int& height,
                std::vector<std::uint8_t>& gray) {
  PngSource src{reinterpret_cast<const unsigned char*>(data.data()), data.size(), 0, ""};
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &src, PngOnError, PngOnWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (info == nullptr) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    throw std::bad_alloc();
  }
  png_set_read_fn(png, &src, PngReadBytes);
  // The image's own limits are ours: libpng refuses what exceeds them before allocating.
  png_set_user_limits(png, 1u << 20, 1u << 20);
  const auto fail = [&](const std::string& what) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw InputError(path, what);
  };
  png_uint_32 w = 0, h = 0;
  size_t raw_bytes = 0;
  int passes = 1;
  if (!PngReadHeader(png, info, w, h, raw_bytes, passes)) {
    fail(std::string("a readable PNG image (") + src.message + ")");
  }
  if (static_cast<size_t>(w) * h > kMaxImageCells) {
    fail("an image of at most " + std::to_string(kMaxImageCells) + " pixels");
  }
  if (raw_bytes / kMaxDeflateRatio > data.size()) {
    fail("a PNG whose " + std::to_string(data.size()) + " bytes can hold the " + std::to_string(w) +
         " x " + std::to_string(h) + " pixels it declares (the file is truncated or corrupt)");
  }
  const size_t channels = png_get_channels(png, info);
  const size_t row_bytes = png_get_rowbytes(png, info);
  if (passes > 1 && row_bytes * h > kMaxRasterBytes) {
    fail("an interlaced PNG of at most " + std::to_string(kMaxRasterBytes) +
         " bytes of samples, but " + std::to_string(w) + " x " + std::to_string(h) + " take " +
         std::to_string(row_bytes * h) + " bytes (save it without interlacing)");
  }
  gray.assign(static_cast<size_t>(w) * h, 0);
  bool read = false;
  if (passes > 1) {
    std::vector<std::uint8_t> pixels(row_bytes * h);
    std::vector<png_bytep> rows(h);
    for (png_uint_32 j = 0; j < h; ++j) rows[j] = pixels.data() + j * row_bytes;
    read = PngReadRows(png, rows.data());
    for (png_uint_32 j = 0; read && j < h; ++j) {
      PngRowToGray(rows[j], w, channels, gray.data() + static_cast<size_t>(j) * w);
    }
  } else {
    std::vector<std::uint8_t> row(row_bytes);
    read = PngReadGrayRows(png, w, h, channels, row.data(), gray.data());
  }
  if (!read) {
    gray.clear();
    fail(std::string("a readable PNG image (") + src.message + ")");
  }
  png_destroy_read_struct(&png, &info, nullptr);
  width = static_cast<int>(w);
  height = static_cast<int>(h);
}

}  // namespace

void ReadGrayImage(const std::string& path, int& width, int& height,
                   std::vector<std::uint8_t>& gray) {
  // Read as a file first: ReadFile refuses what is not a regular file (a FIFO would block).
  const std::string data = ReadFile(path, kMaxBinaryFileBytes);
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
