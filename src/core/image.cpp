#include <png.h>

#include <cstdint>
#include <wallfollow/error.hpp>
#include <wallfollow/image.hpp>
#include <wallfollow/io.hpp>

namespace wallfollow {
namespace {

std::string Encode(const std::string& path, int width, int height, png_uint_32 format,
                   const void* pixels) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(width);
  image.height = static_cast<png_uint_32>(height);
  image.format = format;
  png_alloc_size_t size = 0;
  if (!png_image_write_to_memory(&image, nullptr, &size, 0, pixels, 0, nullptr)) {
    throw InputError(path, std::string("an encodable image (") + image.message + ")");
  }
  std::string out(size, '\0');
  if (!png_image_write_to_memory(&image, out.data(), &size, 0, pixels, 0, nullptr)) {
    throw InputError(path, std::string("an encodable image (") + image.message + ")");
  }
  out.resize(size);
  return out;
}

}  // namespace

void WritePng(const std::string& path, const RgbImage& image) {
  WriteFileAtomic(path, Encode(path, image.width, image.height, PNG_FORMAT_RGB, image.rgb.data()));
}

void WriteGrayPng(const std::string& path, int width, int height,
                  const std::vector<std::uint8_t>& gray) {
  WriteFileAtomic(path, Encode(path, width, height, PNG_FORMAT_GRAY, gray.data()));
}

namespace {

// Decodes a PNG file into `format` (PNG_FORMAT_RGB or PNG_FORMAT_GA), refusing images of more
// than `max_pixels` pixels before allocating them.
std::vector<std::uint8_t> Decode(const std::string& path, png_uint_32 format, size_t max_pixels,
                                 int& width, int& height) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, path.c_str())) {
    throw InputError(path, std::string("a readable PNG image (") + image.message + ")");
  }
  if (static_cast<size_t>(image.width) * image.height > max_pixels) {
    png_image_free(&image);
    throw InputError(path, "an image of at most " + std::to_string(max_pixels) + " pixels");
  }
  image.format = format;
  std::vector<std::uint8_t> pixels(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, pixels.data(), 0, nullptr)) {
    png_image_free(&image);
    throw InputError(path, std::string("a readable PNG image (") + image.message + ")");
  }
  width = static_cast<int>(image.width);
  height = static_cast<int>(image.height);
  return pixels;
}

}  // namespace

RgbImage ReadPng(const std::string& path) {
  RgbImage out;
  out.rgb = Decode(path, PNG_FORMAT_RGB, SIZE_MAX / 4, out.width, out.height);
  return out;
}

void ReadGrayPng(const std::string& path, size_t max_pixels, int& width, int& height,
                 std::vector<std::uint8_t>& gray) {
  const std::vector<std::uint8_t> ga = Decode(path, PNG_FORMAT_GA, max_pixels, width, height);
  gray.resize(static_cast<size_t>(width) * height);
  for (size_t i = 0; i < gray.size(); ++i) gray[i] = ga[2 * i];
}

}  // namespace wallfollow
