#include "splat/webp_image.h"

#include <webp/decode.h>
#include <webp/encode.h>

#include "recon/error.h"

namespace lfg::splat {

std::string encode_webp_lossless(const RgbaImage& image, const std::string& what) {
  WebPConfig config;
  if (!WebPConfigInit(&config)) throw Error(what + ": libwebp's version does not match its headers");
  config.lossless = 1;
  config.exact = 1;  // keep the RGB of alpha-0 texels: they are data, not colour
  // Effort 4 of 6 ("method"): about what splat-transform's files take; 6 is 3x slower for ~3 % less.
  config.method = 4;
  config.quality = 75;
  WebPPicture picture;
  if (!WebPPictureInit(&picture)) throw Error(what + ": libwebp's version does not match its headers");
  picture.use_argb = 1;
  picture.width = image.width;
  picture.height = image.height;
  WebPMemoryWriter writer;
  WebPMemoryWriterInit(&writer);
  picture.writer = WebPMemoryWrite;
  picture.custom_ptr = &writer;
  const bool ok = WebPPictureImportRGBA(&picture, image.rgba.data(), image.width * 4) && WebPEncode(&config, &picture);
  const int error = picture.error_code;
  WebPPictureFree(&picture);
  std::string out(reinterpret_cast<const char*>(writer.mem), writer.size);
  WebPMemoryWriterClear(&writer);
  if (!ok) throw Error(what + ": cannot encode a " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                       " lossless WebP (libwebp error " + std::to_string(error) + ")");
  return out;
}

RgbaImage decode_webp(const uint8_t* data, size_t size, const std::string& what) {
  RgbaImage image;
  uint8_t* pixels = WebPDecodeRGBA(data, size, &image.width, &image.height);
  if (!pixels) throw Error(what + ": not a WebP image");
  image.rgba.assign(pixels, pixels + static_cast<size_t>(image.width) * image.height * 4);
  WebPFree(pixels);
  return image;
}

}  // namespace lfg::splat
