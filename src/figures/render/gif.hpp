// Animated GIF output for the figures (giflib). Private to src/.
#pragma once

#include <string>
#include <vector>
#include <wallfollow/image.hpp>

namespace wallfollow::render {

// Writes `frames` (all the same size) as a looping GIF, `delay_cs` hundredths of a second each
// (the last one `last_delay_cs` if that is positive, to hold it), through a temporary file and a
// rename. Colours are mapped to a fixed 256-colour palette. Throws OutputError if the file cannot
// be written.
void WriteGif(const std::string& path, const std::vector<RgbImage>& frames, int delay_cs,
              int last_delay_cs = 0);

}  // namespace wallfollow::render
