#include "recon/train/listen_address.h"

#include <arpa/inet.h>
#include <netdb.h>
#include <sys/socket.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <mutex>

#include "recon/error.h"

namespace lfg::train {
namespace {

// The address to bind instead of the wildcard, per family; port 0 when no ScopedListenAddress lives.
struct Redirect {
  std::mutex mutex;
  int port = 0;
  bool has_v4 = false, has_v6 = false;
  in_addr v4{};
  in6_addr v6{};
};

Redirect& redirect() {
  static Redirect r;
  return r;
}

int system_bind(int fd, const sockaddr* address, socklen_t length) {
  return static_cast<int>(::syscall(SYS_bind, fd, address, length));
}

}  // namespace

ScopedListenAddress::ScopedListenAddress(const std::string& host, int port) {
  addrinfo hints{};
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  if (::getaddrinfo(host.c_str(), nullptr, &hints, &found) != 0 || !found)
    throw Error("MASTER_ADDR " + host + " resolves to no address for rank 0's store to listen on");
  Redirect& r = redirect();
  const std::lock_guard<std::mutex> lock(r.mutex);
  r.has_v4 = r.has_v6 = false;
  for (const addrinfo* a = found; a; a = a->ai_next) {
    if (a->ai_family == AF_INET && !r.has_v4) {
      r.v4 = reinterpret_cast<const sockaddr_in*>(a->ai_addr)->sin_addr;
      r.has_v4 = true;
    } else if (a->ai_family == AF_INET6 && !r.has_v6) {
      r.v6 = reinterpret_cast<const sockaddr_in6*>(a->ai_addr)->sin6_addr;
      r.has_v6 = true;
    }
  }
  ::freeaddrinfo(found);
  r.port = port;
}

ScopedListenAddress::~ScopedListenAddress() {
  const std::lock_guard<std::mutex> lock(redirect().mutex);
  redirect().port = 0;
}

}  // namespace lfg::train

// The C library's bind() with one exception, see listen_address.h. An IPv6 socket asked for [::]
// gets MASTER_ADDR's IPv6 address, or its IPv4 one as ::ffff:a.b.c.d (c10d's sockets are dual-stack);
// an IPv4 socket asked for 0.0.0.0 gets the IPv4 address. A family MASTER_ADDR has no address in
// fails with EADDRNOTAVAIL, and c10d goes on to the next family.
extern "C" int bind(int fd, const sockaddr* address, socklen_t length) {
  using lfg::train::redirect;
  auto& r = redirect();
  const std::lock_guard<std::mutex> lock(r.mutex);
  if (r.port == 0 || !address) return lfg::train::system_bind(fd, address, length);
  if (address->sa_family == AF_INET && length >= sizeof(sockaddr_in)) {
    sockaddr_in in = *reinterpret_cast<const sockaddr_in*>(address);
    if (ntohs(in.sin_port) != r.port || in.sin_addr.s_addr != htonl(INADDR_ANY))
      return lfg::train::system_bind(fd, address, length);
    if (!r.has_v4) return errno = EADDRNOTAVAIL, -1;
    in.sin_addr = r.v4;
    return lfg::train::system_bind(fd, reinterpret_cast<const sockaddr*>(&in), sizeof in);
  }
  if (address->sa_family == AF_INET6 && length >= sizeof(sockaddr_in6)) {
    sockaddr_in6 in6 = *reinterpret_cast<const sockaddr_in6*>(address);
    if (ntohs(in6.sin6_port) != r.port || std::memcmp(&in6.sin6_addr, &in6addr_any, sizeof in6addr_any) != 0)
      return lfg::train::system_bind(fd, address, length);
    if (r.has_v6) {
      in6.sin6_addr = r.v6;
    } else if (r.has_v4) {  // ::ffff:a.b.c.d
      std::memset(&in6.sin6_addr, 0, sizeof in6.sin6_addr);
      in6.sin6_addr.s6_addr[10] = in6.sin6_addr.s6_addr[11] = 0xff;
      std::memcpy(&in6.sin6_addr.s6_addr[12], &r.v4, 4);
    }
    return lfg::train::system_bind(fd, reinterpret_cast<const sockaddr*>(&in6), sizeof in6);
  }
  return lfg::train::system_bind(fd, address, length);
}
