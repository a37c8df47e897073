#include "tuner/evaluation_wire.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace kurmet::tuner::wire {
namespace {

constexpr std::uint32_t kMaxFrame = 64u << 20;

class Writer {
 public:
  template <class T>
  void Put(const T& v) {
    const auto* p = reinterpret_cast<const char*>(&v);
    bytes_.append(p, sizeof v);
  }
  void Put(const std::string& s) {
    Put(static_cast<std::uint32_t>(s.size()));
    bytes_.append(s);
  }
  void Put(const std::vector<double>& v) {
    Put(static_cast<std::uint32_t>(v.size()));
    bytes_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(double));
  }
  std::string Take() { return std::move(bytes_); }

 private:
  std::string bytes_;
};

class Reader {
 public:
  explicit Reader(const std::string& bytes) : bytes_(bytes) {}
  template <class T>
  T Get() {
    T v;
    Need(sizeof v);
    std::memcpy(&v, bytes_.data() + at_, sizeof v);
    at_ += sizeof v;
    return v;
  }
  std::string String() {
    const auto n = Get<std::uint32_t>();
    Need(n);
    std::string s = bytes_.substr(at_, n);
    at_ += n;
    return s;
  }
  std::vector<double> Doubles() {
    const auto n = Get<std::uint32_t>();
    Need(static_cast<std::size_t>(n) * sizeof(double));
    std::vector<double> v(n);
    if (n > 0) std::memcpy(v.data(), bytes_.data() + at_, n * sizeof(double));
    at_ += n * sizeof(double);
    return v;
  }

 private:
  void Need(std::size_t n) const {
    if (at_ + n > bytes_.size()) throw std::runtime_error("tuner wire: a truncated message");
  }
  const std::string& bytes_;
  std::size_t at_ = 0;
};

void WriteAll(int fd, const char* p, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) throw std::runtime_error(std::string("tuner wire: write: ") + std::strerror(errno));
    p += w;
    n -= static_cast<std::size_t>(w);
  }
}

// Reads n bytes; returns how many it got before end of file.
std::size_t ReadAll(int fd, char* p, std::size_t n) {
  std::size_t got = 0;
  while (got < n) {
    const ssize_t r = ::read(fd, p + got, n - got);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) throw std::runtime_error(std::string("tuner wire: read: ") + std::strerror(errno));
    if (r == 0) break;
    got += static_cast<std::size_t>(r);
  }
  return got;
}

}  // namespace

std::string EncodeRequest(const EvaluationRecord& r) {
  Writer w;
  w.Put(static_cast<std::int32_t>(r.index));
  w.Put(r.seed);
  w.Put(r.x);
  return w.Take();
}

EvaluationRecord DecodeRequest(const std::string& bytes) {
  Reader rd(bytes);
  EvaluationRecord r;
  r.index = rd.Get<std::int32_t>();
  r.seed = rd.Get<std::uint64_t>();
  r.x = rd.Doubles();
  return r;
}

std::string EncodeResult(const EvaluationRecord& r) {
  Writer w;
  w.Put(static_cast<std::int32_t>(r.index));
  w.Put(static_cast<std::uint8_t>(r.evaluation.ok ? 1 : 0));
  w.Put(r.evaluation.failure);
  w.Put(r.evaluation.objective);
  w.Put(r.evaluation.constraints);
  w.Put(static_cast<std::uint32_t>(r.evaluation.metrics.size()));
  for (const auto& [name, value] : r.evaluation.metrics) {
    w.Put(name);
    w.Put(value);
  }
  w.Put(r.duration_s);
  w.Put(r.evaluation.residuals);
  return w.Take();
}

EvaluationRecord DecodeResult(const std::string& bytes) {
  Reader rd(bytes);
  EvaluationRecord r;
  r.index = rd.Get<std::int32_t>();
  r.evaluation.ok = rd.Get<std::uint8_t>() != 0;
  r.evaluation.failure = rd.String();
  r.evaluation.objective = rd.Get<double>();
  r.evaluation.constraints = rd.Doubles();
  const auto metrics = rd.Get<std::uint32_t>();
  for (std::uint32_t i = 0; i < metrics; ++i) {
    std::string name = rd.String();
    const double value = rd.Get<double>();
    r.evaluation.metrics.emplace_back(std::move(name), value);
  }
  r.duration_s = rd.Get<double>();
  r.evaluation.residuals = rd.Doubles();
  return r;
}

void WriteFrame(int fd, const std::string& bytes) {
  const auto n = static_cast<std::uint32_t>(bytes.size());
  WriteAll(fd, reinterpret_cast<const char*>(&n), sizeof n);
  WriteAll(fd, bytes.data(), bytes.size());
}

bool ReadFrame(int fd, std::string& bytes) {
  std::uint32_t n = 0;
  const std::size_t got = ReadAll(fd, reinterpret_cast<char*>(&n), sizeof n);
  if (got == 0) return false;
  if (got < sizeof n || n > kMaxFrame) throw std::runtime_error("tuner wire: a broken frame");
  bytes.resize(n);
  if (ReadAll(fd, bytes.data(), n) < n) throw std::runtime_error("tuner wire: a short frame");
  return true;
}

}  // namespace kurmet::tuner::wire
