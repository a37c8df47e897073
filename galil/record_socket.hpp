// The data-record channel (galil.md §2.6, §4.3 step 2): a UDP socket of the host's to the
// controller's UDP port. The first datagram sent from it (WH) makes the controller give it
// a handle, which DR then names as the records' destination; each record then arrives as
// one datagram of exactly kRecordBytes. Not thread-safe: the link's control thread owns it.
#pragma once

#include <chrono>
#include <string>
#include <string_view>

#include "galil/data_record.hpp"
#include "galil/result.hpp"

namespace kurmet::galil {

class RecordSocket {
 public:
  RecordSocket() = default;
  ~RecordSocket();
  RecordSocket(const RecordSocket&) = delete;
  RecordSocket& operator=(const RecordSocket&) = delete;

  /// A socket connected to host:port (only that peer's datagrams are received).
  Result<bool> Open(const std::string& host, int port);
  void Close();
  bool open() const { return fd_ >= 0; }

  /// Sends WH and returns the handle the controller gave this socket (0 = A ... 7 = H),
  /// from its "IHx\r\n:" reply; other datagrams meanwhile (records of an earlier DR) are
  /// dropped.
  Result<int> AskHandle(double timeout_s);

  /// The next record datagram, decoded, waiting until deadline. A datagram that is not a
  /// record (DecodeDataRecord's problem) is a problem, as is none by the deadline.
  Result<DataRecord> Receive(std::chrono::steady_clock::time_point deadline);
  /// Sends one datagram without waiting for a reply (errors ignored: a handle's release on
  /// the way out).
  void SendBestEffort(std::string_view datagram);
  /// Drops the datagrams already queued (records older than the next one sent).
  void DropQueued();

 private:
  int fd_ = -1;
  std::string peer_;
};

}  // namespace kurmet::galil
