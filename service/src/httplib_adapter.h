#pragma once
// cpp-httplib's request handling without its connection handling. In
// cpp-httplib 0.11 a connection holds one pool thread from accept to close
// (slow or idle clients take the server down with a few sockets), each
// request's read buffer is dropped with its stream (pipelined requests are
// lost) and a request without a length is read until the connection closes.
// vsplan-server therefore reads requests itself (http_front.h) and gives
// cpp-httplib only complete, normalized requests from memory: its parser,
// router, handlers, error handler, logger and response writer run unchanged,
// on a lane thread, and the response comes back as bytes for the front to
// send.

#include <httplib.h>

#include <string>

#include "connection_peer.h"

namespace vsplan::service {

class HttplibAdapter : public httplib::Server {
 public:
  // Runs one complete request (RequestFramer::NormalizedRequest) through the
  // routes and handlers registered on this server and returns the whole
  // response: status line, fields and body. With `close_connection` the
  // response says Connection: close. Thread-safe, as cpp-httplib's own pool
  // threads call the same code concurrently.
  std::string Respond(const std::string& request, bool close_connection, const ConnectionPeer& peer);
};

}  // namespace vsplan::service
