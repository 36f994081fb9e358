// Training config JSON (`lfg4d train --config`): every key, range and the model section.
#include <string>

#include "recon/error.h"
#include "recon/train/train_config.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const auto c = lfg::train::parse_train_config(std::string(reinterpret_cast<const char*>(data), size), "fuzz.json");
    lfg::train::parse_train_config(c.to_json(), "fuzz-again.json");  // what it stores reads back
  } catch (const lfg::Error&) {
  }
  return 0;
}
