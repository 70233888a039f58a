#include <png.h>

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

RgbImage ReadPng(const std::string& path) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, path.c_str())) {
    throw InputError(path, std::string("a readable PNG image (") + image.message + ")");
  }
  image.format = PNG_FORMAT_RGB;
  RgbImage out(static_cast<int>(image.width), static_cast<int>(image.height));
  if (!png_image_finish_read(&image, nullptr, out.rgb.data(), 0, nullptr)) {
    png_image_free(&image);
    throw InputError(path, std::string("a readable PNG image (") + image.message + ")");
  }
  return out;
}

}  // namespace wallfollow
