// The Galil data record decoder (galil/data_record.hpp) on any bytes: it never reads past
// them, and a record it accepts encodes to bytes that decode to the same record.
#include <cstdint>
#include <cstdlib>
#include <span>

#include "galil/data_record.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kurmet::galil;
  const auto decoded = DecodeDataRecord(std::span<const std::uint8_t>(data, size));
  if (!decoded.ok()) {
    if (decoded.problem().empty()) std::abort();  // a refusal says why
    return 0;
  }
  if (size != kRecordBytes) std::abort();
  const auto bytes = EncodeDataRecord(decoded.value());
  const auto again = DecodeDataRecord(bytes);
  if (!again.ok() || !(again.value() == decoded.value())) std::abort();
  return 0;
}
