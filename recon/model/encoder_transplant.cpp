// The street student's eyes: ESPNetv2's pretrained encoder copied in from the authors' checkpoint.
#include "recon/error.h"
#include "recon/model/net.h"
#include "recon/model/safetensors.h"

namespace lfg::net {

void transplant_street_encoder(Pi3Net& net, const std::filesystem::path& teacher) {
  if (net->street_encoder.is_empty())
    throw Error("the student has no ESPNetv2 encoder to take " + teacher.string() + "'s weights");
  const SafetensorsFile file = SafetensorsFile::open(teacher);
  torch::NoGradGuard no_grad;
  auto copy = [&](const std::string& name, Tensor& target) {
    const std::string key = "base_net." + name;  // the authors' key of the encoder's tensor
    const TensorEntry* e = file.find(key);
    if (!e) throw file_error(file.path(), "has no encoder tensor '" + key + "'");
    if (Shape(target.sizes().begin(), target.sizes().end()) != e->shape)
      throw file_error(file.path(), "encoder tensor '" + key + "' is " + shape_string(e->shape) + ", the student's " +
                                        shape_string(Shape(target.sizes().begin(), target.sizes().end())));
    Tensor value = torch::empty(target.sizes(), torch::kFloat);
    file.read_float(*e, value.data_ptr<float>());
    if (!torch::isfinite(value).all().item<bool>())
      throw file_error(file.path(), "tensor '" + key + "' holds NaN or infinite values");
    target.copy_(value.to(target.device()));
  };
  for (auto& item : net->street_encoder->named_parameters()) copy(item.key(), item.value());
  for (auto& item : net->street_encoder->named_buffers()) copy(item.key(), item.value());
}

}  // namespace lfg::net
