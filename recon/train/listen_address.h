#pragma once
// INTERNAL: where rank 0's c10d TCPStore listens. LibTorch 1.13's TCPStore has no option for it and
// binds its port on every interface ([::] and 0.0.0.0), so a run with MASTER_ADDR=127.0.0.1 was
// reachable from the whole network. While a ScopedListenAddress lives, this process's bind() of a
// wildcard address to `port` binds MASTER_ADDR's address instead (recon/train/listen_address.cpp
// defines bind(), which the dynamic linker puts before the C library's); every other bind is the
// C library's own.
#include <string>

namespace lfg::train {

class ScopedListenAddress {
 public:
  // Throws lfg::Error naming HOST when it resolves to no IPv4 or IPv6 address.
  ScopedListenAddress(const std::string& host, int port);
  ~ScopedListenAddress();
  ScopedListenAddress(const ScopedListenAddress&) = delete;
  ScopedListenAddress& operator=(const ScopedListenAddress&) = delete;
};

}  // namespace lfg::train
