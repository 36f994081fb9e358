#include "render/shader_sources.h"

#include <map>
#include <mutex>

#include "recon/error.h"

namespace lfg::render {
namespace {

struct Overrides {
  std::mutex mutex;
  std::map<std::string, std::string, std::less<>> sources;
};

Overrides& overrides() {
  static Overrides o;
  return o;
}

}  // namespace

std::string_view shader_source(std::string_view name) {
  Overrides& o = overrides();
  {
    std::lock_guard<std::mutex> lock(o.mutex);
    if (const auto it = o.sources.find(name); it != o.sources.end()) return it->second;
  }
  return detail::embedded_shader_source(name);
}

ShaderSourceOverride::ShaderSourceOverride(std::string name, std::string source) : name_(std::move(name)) {
  detail::embedded_shader_source(name_);  // an unknown name throws: an override of a typo would prove nothing
  Overrides& o = overrides();
  std::lock_guard<std::mutex> lock(o.mutex);
  if (!o.sources.emplace(name_, std::move(source)).second) throw Error("shaders/" + name_ + " is overridden already");
}

ShaderSourceOverride::~ShaderSourceOverride() {
  Overrides& o = overrides();
  std::lock_guard<std::mutex> lock(o.mutex);
  o.sources.erase(name_);
}

}  // namespace lfg::render
