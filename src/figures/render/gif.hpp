// Animated GIF output for the figures (giflib). Private to src/.
#pragma once

#include <cstdint>
#include <string>
#include <vector>
#include <wallfollow/image.hpp>
#include <wallfollow/io.hpp>

namespace wallfollow::render {

// A looping GIF written one frame at a time (so a long animation holds one image, not all of
// them), into a temporary file beside `path` that Commit() renames; without Commit() the
// temporary file is removed. Colours are mapped to a fixed 256-colour palette. Throws
// OutputError if the file cannot be written.
class GifWriter {
 public:
  GifWriter(const std::string& path, int width, int height);
  ~GifWriter();
  GifWriter(const GifWriter&) = delete;
  GifWriter& operator=(const GifWriter&) = delete;
  // Appends `frame` (width x height), shown `delay_cs` hundredths of a second.
  void Add(const RgbImage& frame, int delay_cs);
  void Commit();

 private:
  void Discard();
  std::string path_, tmp_;
  PendingFile pending_;  // tmp_, removed if a signal ends the program while it is written
  int width_, height_;
  void* gif_ = nullptr;      // GifFileType*, open until Commit() or Discard()
  void* palette_ = nullptr;  // ColorMapObject*
  std::vector<std::uint8_t> row_;
};

}  // namespace wallfollow::render
