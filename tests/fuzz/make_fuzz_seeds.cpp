// Writes a seed corpus for every fuzz target with the project's own writers (plus hand-built
// deflated and lying ZIP members that the writer never makes): make_fuzz_seeds OUT_DIR, then
// OUT_DIR/<target>/ holds that target's seeds. run.sh calls it; nothing binary is committed.
#include <fstream>
#include <iostream>

#include "recon/fusion/fuse.h"
#include "recon/fusion/scene_io.h"
#include "recon/model/random_weights.h"
#include "recon/model/safetensors.h"
#include "recon/npz.h"
#include "recon/prediction_io.h"
#include "recon/synth/world.h"
#include "recon/train/train_config.h"
#include "splat/ply_3dgs.h"
#include "splat/splat_file.h"
#include "splat/tum_export.h"
#include "tests/common/zip_builder.h"

namespace fs = std::filesystem;
using namespace lfg;

namespace {

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void write_bytes(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// A 3-frame ground-truth clip of the synthetic world at 16x8: every prediction array filled.
Prediction small_clip() {
  SynthOptions o;
  o.seed = 5;
  o.frames = 3;
  o.width = 16;
  o.height = 8;
  o.threads = 1;
  const SynthWorld world(o);
  Prediction p;
  p.kind = Prediction::Kind::GroundTruth;
  p.width = o.width;
  p.height = o.height;
  p.observed = 3;
  for (int i = 0; i < o.frames; ++i) p.frames.push_back(world.render_frame(i));
  return p;
}

std::vector<splat::Gaussian> some_gaussians() {
  std::vector<splat::Gaussian> g(3);
  for (size_t i = 0; i < g.size(); ++i) {
    g[i].position = {float(i), 1.0f, -2.0f};
    g[i].scale = {0.1f, 0.2f, 0.3f};
    g[i].opacity = 0.5f;
  }
  return g;
}

// The smallest model the architecture allows (widths 8, patch 2), so a seed is a few kB.
ModelConfig small_model(bool lfg) {
  ModelConfig c;
  c.patch = 2;
  c.pos_grid = 2;
  c.encoder = {8, 1, 2, 16};
  c.encoder_registers = 1;
  c.decoder = {8, 2, 2, 16};
  c.registers = 1;
  c.head_decoder = {8, 1, 2, 16};
  c.point_out = 8;
  c.camera_out = 8;
  if (lfg) {
    c.ar = {16, 1, 2, 16};
    c.ar_max_frames = 4;
    c.ar_spatial_rows = 4;
    c.future_frames = 2;
    c.segmentation_classes = 7;
    c.motion_channels = 1;
  }
  return c;
}

void write_seeds(const fs::path& out) {
  for (const char* t :
       {"npz", "npy", "prediction", "ply", "splat", "scene", "safetensors", "train_config", "trajectory", "manifest"})
    fs::create_directories(out / t);

  const Prediction clip = small_clip();
  save_prediction(clip, out / "prediction" / "gt.npz");
  NpzWriter npz;
  npz.add<float>("f", {2, 3}, std::vector<float>{1, 2, 3, 4, 5, 6});
  npz.add<uint8_t>("u", {4}, std::vector<uint8_t>{1, 2, 3, 255});
  npz.add<int64_t>("i", {}, std::vector<int64_t>{-7});
  npz.add_string("s", "{\"json\": true}");
  npz.write(out / "npz" / "stored.npz");
  npz.write(out / "npz" / "zip64.npz", NpzWriter::Zip64::Always);
  const std::string body = npy_bytes(NpyArray{"<f2", {2}, {0x00, 0x3c, 0x00, 0xc1}});
  write_bytes(out / "npy" / "half.npy", body);
  write_bytes(out / "npy" / "float.npy", npy_bytes(npz_require(read_npz(out / "npz" / "stored.npz"), "f", "seed")));
  test::zip::ZipMember deflated;
  deflated.data = test::zip::deflate_raw(body);
  deflated.method = 8;
  deflated.crc = test::zip::crc_of(body);
  deflated.usize = body.size();
  write_bytes(out / "npz" / "deflated.npz", test::zip::zip_archive(deflated));

  const auto g = some_gaussians();
  splat::write_3dgs_ply(out / "ply" / "degree0.ply", g, 0);
  std::vector<float> rest(g.size() * 9, 0.25f);
  splat::write_3dgs_ply(out / "ply" / "degree1.ply", g, 1, &rest);
  splat::write_splat_file(out / "splat" / "three.splat", g);

  const fs::path scene_dir = out / "scene_folder";
  fusion::FuseOptions fo;
  fusion::save_scene(fusion::fuse_prediction(clip, fo), scene_dir);
  const Scene4D fused = fusion::load_scene(scene_dir);
  splat::write_tum_trajectory(out / "trajectory" / "tum.txt", fused, false);
  std::string kitti;  // KITTI poses.txt: the 3x4 rows of each camera-to-world pose (lfg4d writes none)
  for (const auto& f : clip.frames) {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) kitti += std::to_string(f.cam_to_world(r, c)) + (r == 2 && c == 3 ? "\n" : " ");
  }
  write_bytes(out / "trajectory" / "poses.txt", kitti);
  fs::copy_file(out / "prediction" / "gt.npz", out / "trajectory" / "gt.npz");
  const std::string json = read_bytes(scene_dir / "scene.json");
  std::string packed;
  test::zip::put(packed, json.size(), 4);
  write_bytes(out / "scene" / "fused.bin", packed + json + read_bytes(scene_dir / "scene.npz"));
  fs::remove_all(scene_dir);

  write_random_weights(out / "safetensors" / "pi3.safetensors", small_model(false), 1);
  write_random_weights(out / "safetensors" / "lfg_f16.safetensors", small_model(true), 2, TensorDtype::F16);
  for (const char* name : {"pi3.safetensors", "lfg_f16.safetensors"}) {  // a seed must get past the checks
    const SafetensorsFile f = SafetensorsFile::open(out / "safetensors" / name);
    check_tensor_set(f, expected_tensors(infer_model_config(f)));
  }

  write_bytes(out / "train_config" / "defaults.json", train::TrainConfig{}.to_json());

  // Paths of the clips fuzz_manifest puts beside its input (tests/fuzz/fuzz_manifest.cpp).
  write_bytes(out / "manifest" / "clips.txt", "# a fleet\nbare.mp4\n  frames  \nsynth\r\nkitti/image_l\n");
  write_bytes(out / "manifest" / "outputs.txt", "synth/clip.mp4\nout\nout/frames\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: make_fuzz_seeds OUT_DIR\n";
    return 2;
  }
  try {
    write_seeds(argv[1]);
  } catch (const Error& e) {
    std::cerr << "make_fuzz_seeds: error: " << e.what() << "\n";
    return 1;
  }
  std::cout << "seeds written under " << argv[1] << "\n";
  return 0;
}
