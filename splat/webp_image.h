#pragma once
// Lossless WebP images of RGBA8 texels, the containers of SOG's quantised splat attributes
// (splat/sog_file.h). Every byte must come back exactly, alpha 0 included: the simple libwebp
// encoder may change the colour of fully transparent texels, so this one sets `exact`.
#include <cstdint>
#include <string>
#include <vector>

namespace lfg::splat {

struct RgbaImage {
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;  // width * height * 4, rows top to bottom
};

// The image as a lossless WebP file's bytes. WHAT names the image in an error (e.g. the file it is for).
std::string encode_webp_lossless(const RgbaImage& image, const std::string& what);
// Decodes a WebP file's bytes; throws lfg::Error naming WHAT when they are not a WebP image.
RgbaImage decode_webp(const uint8_t* data, size_t size, const std::string& what);

}  // namespace lfg::splat
