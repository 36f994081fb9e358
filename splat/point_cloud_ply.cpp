#include "splat/point_cloud_ply.h"

#include <cstring>

#include "recon/atomic_file.h"

namespace lfg::splat {
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "PLY data is written as in memory: little endian only");

namespace {
constexpr size_t kRecordBytes = 3 * 4 + 3 + 1 + 4 + 4 + 4 + 1;

template <class T>
uint8_t* put(uint8_t* at, T value) {
  std::memcpy(at, &value, sizeof(T));
  return at + sizeof(T);
}
}  // namespace

void write_point_cloud_ply(const std::filesystem::path& path, const std::vector<CloudPart>& parts,
                           const std::string& comment) {
  size_t count = 0;
  for (const CloudPart& part : parts) count += part.points->size();
  std::string header = "ply\nformat binary_little_endian 1.0\n";
  if (!comment.empty()) header += "comment " + comment + "\n";
  header += "element vertex " + std::to_string(count) +
            "\nproperty float x\nproperty float y\nproperty float z\n"
            "property uchar red\nproperty uchar green\nproperty uchar blue\n"
            "property uchar class\nproperty float confidence\nproperty int frame\nproperty int instance\n"
            "property uchar future\nend_header\n";
  AtomicFile file(path);
  file.stream().write(header.data(), static_cast<std::streamsize>(header.size()));
  constexpr size_t kChunk = 65536;
  std::vector<uint8_t> buffer(kChunk * kRecordBytes);
  for (const CloudPart& part : parts) {
    const PointCloud& cloud = *part.points;
    for (size_t begin = 0; begin < cloud.size(); begin += kChunk) {
      const size_t end = std::min(cloud.size(), begin + kChunk);
      uint8_t* at = buffer.data();
      for (size_t i = begin; i < end; ++i) {
        for (int a = 0; a < 3; ++a) at = put(at, cloud.position[i][a]);
        for (int c = 0; c < 3; ++c) at = put<uint8_t>(at, cloud.color.empty() ? 255 : cloud.color[i][c]);
        at = put<uint8_t>(at, cloud.label.empty() ? 6 : cloud.label[i]);
        at = put<float>(at, cloud.confidence.empty() ? 1.0f : cloud.confidence[i]);
        at = put<int32_t>(at, part.frame);
        at = put<int32_t>(at, part.instance && i < part.instance->size() ? (*part.instance)[i] : -1);
        at = put<uint8_t>(at, part.future ? 1 : 0);
      }
      file.stream().write(reinterpret_cast<const char*>(buffer.data()), at - buffer.data());
    }
  }
  file.commit();
}

}  // namespace lfg::splat
