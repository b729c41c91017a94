#include "httplib_adapter.h"

#include <algorithm>
#include <cstring>

namespace vsplan::service {

namespace {

// A cpp-httplib stream over one request in memory that collects what the
// server writes. socket() is no socket: cpp-httplib compares it with
// FD_SETSIZE (it uses select() on real sockets), which -1 passes.
class MemoryStream : public httplib::Stream {
 public:
  MemoryStream(const std::string& input, const ConnectionPeer& peer) : input_(input), peer_(peer) {}

  bool is_readable() const override { return true; }
  bool is_writable() const override { return true; }
  ssize_t read(char* data, size_t size) override {
    const size_t count = std::min(size, input_.size() - read_);
    std::memcpy(data, input_.data() + read_, count);
    read_ += count;
    return static_cast<ssize_t>(count);
  }
  ssize_t write(const char* data, size_t size) override {
    output_.append(data, size);
    return static_cast<ssize_t>(size);
  }
  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    ip = peer_.remote_ip;
    port = peer_.remote_port;
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    ip = peer_.local_ip;
    port = peer_.local_port;
  }
  socket_t socket() const override { return INVALID_SOCKET; }

  std::string TakeOutput() { return std::move(output_); }

 private:
  const std::string& input_;
  size_t read_ = 0;
  const ConnectionPeer& peer_;
  std::string output_;
};

}  // namespace

std::string HttplibAdapter::Respond(const std::string& request, bool close_connection, const ConnectionPeer& peer) {
  MemoryStream stream(request, peer);
  bool connection_closed = false;
  process_request(stream, close_connection, connection_closed, nullptr);
  return stream.TakeOutput();
}

}  // namespace vsplan::service
