#include "galil/data_record.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace kurmet::galil {
namespace {

// Offsets of galil.md §3.1 (general block) and §3.2 (relative to an axis block).
constexpr std::size_t kSizeOffset = 2;
constexpr std::size_t kSampleNumberOffset = 4;
constexpr std::size_t kInputBanksOffset = 6;
constexpr std::size_t kOutputBanksOffset = 16;
constexpr std::size_t kHandleStatusOffset = 42;
constexpr std::size_t kErrorCodeOffset = 50;
constexpr std::size_t kThreadStatusOffset = 51;
constexpr std::size_t kAmplifierStatusOffset = 52;
constexpr std::size_t kContourSegmentCountOffset = 56;
constexpr std::size_t kContourBufferFreeOffset = 60;
constexpr std::size_t kSPlaneOffset = 62;
constexpr std::size_t kTPlaneOffset = 72;
constexpr std::size_t kFirstAxisOffset =
    kRecordHeaderBytes + kGeneralBlockBytes + kCoordinatedBlockBytes;
static_assert(kFirstAxisOffset == 82);

// Relative offsets in a plane (S at 62, T at 72).
constexpr std::size_t kPlaneSegmentCount = 0;
constexpr std::size_t kPlaneMoveStatus = 2;
constexpr std::size_t kPlaneDistance = 4;
constexpr std::size_t kPlaneBufferFree = 8;

// Relative offsets in an axis block.
constexpr std::size_t kAxisStatus = 0;
constexpr std::size_t kAxisSwitches = 2;
constexpr std::size_t kAxisStopCode = 3;
constexpr std::size_t kAxisReference = 4;
constexpr std::size_t kAxisMotor = 8;
constexpr std::size_t kAxisPositionError = 12;
constexpr std::size_t kAxisAux = 16;
constexpr std::size_t kAxisVelocity = 20;
constexpr std::size_t kAxisTorque = 24;
constexpr std::size_t kAxisAnalog = 28;
constexpr std::size_t kAxisHall = 30;
constexpr std::size_t kAxisUserVariable = 32;

constexpr double kAnalogRawPerVolt = 3276.8;  // ±10 V over a signed 16-bit field
constexpr double kVelocityRawPerCountPerSecond = 64.0;
constexpr double kTorqueFullScaleV = 9.998;
constexpr double kTorqueFullScaleRaw = 32767.0;

/// Little-endian reads from a buffer the caller has checked to hold kRecordBytes.
class RecordReader {
 public:
  explicit RecordReader(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}
  std::uint8_t U8(std::size_t at) const { return bytes_[at]; }
  std::uint16_t U16(std::size_t at) const {
    return static_cast<std::uint16_t>(bytes_[at] | bytes_[at + 1] << 8);
  }
  std::uint32_t U32(std::size_t at) const {
    return static_cast<std::uint32_t>(bytes_[at]) |
           static_cast<std::uint32_t>(bytes_[at + 1]) << 8 |
           static_cast<std::uint32_t>(bytes_[at + 2]) << 16 |
           static_cast<std::uint32_t>(bytes_[at + 3]) << 24;
  }
  std::int16_t S16(std::size_t at) const { return static_cast<std::int16_t>(U16(at)); }
  std::int32_t S32(std::size_t at) const { return static_cast<std::int32_t>(U32(at)); }

 private:
  std::span<const std::uint8_t> bytes_;
};

/// Little-endian writes into the record's buffer.
class RecordWriter {
 public:
  explicit RecordWriter(std::array<std::uint8_t, kRecordBytes>& bytes) : bytes_(bytes) {}
  void U8(std::size_t at, std::uint8_t v) { bytes_.at(at) = v; }
  void U16(std::size_t at, std::uint16_t v) {
    U8(at, static_cast<std::uint8_t>(v & 0xFF));
    U8(at + 1, static_cast<std::uint8_t>(v >> 8));
  }
  void U32(std::size_t at, std::uint32_t v) {
    for (std::size_t b = 0; b < 4; ++b) U8(at + b, static_cast<std::uint8_t>(v >> (8 * b)));
  }
  void S16(std::size_t at, std::int16_t v) { U16(at, static_cast<std::uint16_t>(v)); }
  void S32(std::size_t at, std::int32_t v) { U32(at, static_cast<std::uint32_t>(v)); }

 private:
  std::array<std::uint8_t, kRecordBytes>& bytes_;
};

PlaneRecord ReadPlane(const RecordReader& r, std::size_t at) {
  PlaneRecord p;
  p.segment_count = r.U16(at + kPlaneSegmentCount);
  p.move_status = r.U16(at + kPlaneMoveStatus);
  p.distance_counts = r.S32(at + kPlaneDistance);
  p.buffer_free = r.U16(at + kPlaneBufferFree);
  return p;
}

void WritePlane(RecordWriter& w, std::size_t at, const PlaneRecord& p) {
  w.U16(at + kPlaneSegmentCount, p.segment_count);
  w.U16(at + kPlaneMoveStatus, p.move_status);
  w.S32(at + kPlaneDistance, p.distance_counts);
  w.U16(at + kPlaneBufferFree, p.buffer_free);
}

AxisRecord ReadAxis(const RecordReader& r, std::size_t at) {
  AxisRecord a;
  a.status = r.U16(at + kAxisStatus);
  a.switches = r.U8(at + kAxisSwitches);
  a.stop_code = r.U8(at + kAxisStopCode);
  a.reference_counts = r.S32(at + kAxisReference);
  a.motor_counts = r.S32(at + kAxisMotor);
  a.position_error_counts = r.S32(at + kAxisPositionError);
  a.aux_counts = r.S32(at + kAxisAux);
  a.velocity_raw = r.S32(at + kAxisVelocity);
  a.torque_raw = r.S32(at + kAxisTorque);
  a.analog_raw = r.S16(at + kAxisAnalog);
  a.hall = r.U8(at + kAxisHall);
  a.user_variable = r.S32(at + kAxisUserVariable);
  return a;
}

void WriteAxis(RecordWriter& w, std::size_t at, const AxisRecord& a) {
  w.U16(at + kAxisStatus, a.status);
  w.U8(at + kAxisSwitches, a.switches);
  w.U8(at + kAxisStopCode, a.stop_code);
  w.S32(at + kAxisReference, a.reference_counts);
  w.S32(at + kAxisMotor, a.motor_counts);
  w.S32(at + kAxisPositionError, a.position_error_counts);
  w.S32(at + kAxisAux, a.aux_counts);
  w.S32(at + kAxisVelocity, a.velocity_raw);
  w.S32(at + kAxisTorque, a.torque_raw);
  w.S16(at + kAxisAnalog, a.analog_raw);
  w.U8(at + kAxisHall, a.hall);
  w.S32(at + kAxisUserVariable, a.user_variable);
}

std::string HexByte(std::uint8_t b) {
  static constexpr char kDigits[] = "0123456789ABCDEF";
  return std::string("0x") + kDigits[b >> 4] + kDigits[b & 0xF];
}

}  // namespace

Result<DataRecord> DecodeDataRecord(std::span<const std::uint8_t> bytes) {
  using R = Result<DataRecord>;
  if (bytes.size() != kRecordBytes) {
    return R::Problem("data record of " + std::to_string(bytes.size()) + " bytes, expected " +
                      std::to_string(kRecordBytes));
  }
  const RecordReader r(bytes);
  if (r.U8(0) != kRecordHeader0 || r.U8(1) != kRecordHeader1) {
    return R::Problem("data record header " + HexByte(r.U8(0)) + " " + HexByte(r.U8(1)) +
                      ", expected " + HexByte(kRecordHeader0) + " " + HexByte(kRecordHeader1) +
                      " (all blocks, axes A-D)");
  }
  if (r.U16(kSizeOffset) != kRecordBytes) {
    return R::Problem("data record header gives " + std::to_string(r.U16(kSizeOffset)) +
                      " bytes, expected " + std::to_string(kRecordBytes));
  }
  DataRecord d;
  d.sample_number = r.U16(kSampleNumberOffset);
  for (std::size_t i = 0; i < d.input_banks.size(); ++i) {
    d.input_banks[i] = r.U8(kInputBanksOffset + i);
    d.output_banks[i] = r.U8(kOutputBanksOffset + i);
  }
  for (std::size_t i = 0; i < d.handle_status.size(); ++i) {
    d.handle_status[i] = r.U8(kHandleStatusOffset + i);
  }
  d.error_code = r.U8(kErrorCodeOffset);
  d.thread_status = r.U8(kThreadStatusOffset);
  d.amplifier_status = r.U32(kAmplifierStatusOffset);
  d.contour_segment_count = r.U32(kContourSegmentCountOffset);
  d.contour_buffer_free = r.U16(kContourBufferFreeOffset);
  d.s_plane = ReadPlane(r, kSPlaneOffset);
  d.t_plane = ReadPlane(r, kTPlaneOffset);
  for (std::size_t a = 0; a < d.axes.size(); ++a) {
    d.axes[a] = ReadAxis(r, kFirstAxisOffset + a * kAxisBlockBytes);
  }
  return d;
}

std::array<std::uint8_t, kRecordBytes> EncodeDataRecord(const DataRecord& d) {
  std::array<std::uint8_t, kRecordBytes> bytes{};
  RecordWriter w(bytes);
  w.U8(0, kRecordHeader0);
  w.U8(1, kRecordHeader1);
  w.U16(kSizeOffset, static_cast<std::uint16_t>(kRecordBytes));
  w.U16(kSampleNumberOffset, d.sample_number);
  for (std::size_t i = 0; i < d.input_banks.size(); ++i) {
    w.U8(kInputBanksOffset + i, d.input_banks[i]);
    w.U8(kOutputBanksOffset + i, d.output_banks[i]);
  }
  for (std::size_t i = 0; i < d.handle_status.size(); ++i) {
    w.U8(kHandleStatusOffset + i, d.handle_status[i]);
  }
  w.U8(kErrorCodeOffset, d.error_code);
  w.U8(kThreadStatusOffset, d.thread_status);
  w.U32(kAmplifierStatusOffset, d.amplifier_status);
  w.U32(kContourSegmentCountOffset, d.contour_segment_count);
  w.U16(kContourBufferFreeOffset, d.contour_buffer_free);
  WritePlane(w, kSPlaneOffset, d.s_plane);
  WritePlane(w, kTPlaneOffset, d.t_plane);
  for (std::size_t a = 0; a < d.axes.size(); ++a) {
    WriteAxis(w, kFirstAxisOffset + a * kAxisBlockBytes, d.axes[a]);
  }
  return bytes;
}

Result<std::size_t> RecordBytesFromQz(std::span<const double> qz) {
  const std::array<double, 4> expected = {kNumAxes, kGeneralBlockBytes, kCoordinatedBlockBytes,
                                          kAxisBlockBytes};
  if (qz.size() != expected.size() || !std::equal(qz.begin(), qz.end(), expected.begin())) {
    std::string got;
    for (double v : qz) {
      const std::string shown = std::abs(v) < 1e9 ? std::to_string(std::lround(v)) : "?";
      if (!got.empty()) got += ", ";
      got += shown;
    }
    return Result<std::size_t>::Problem("QZ reports '" + got.substr(0, 60) +
                                        "', expected '4, 52, 26, 36' (a DMC-4040)");
  }
  return kRecordBytes;
}

bool DigitalInput(const DataRecord& record, int input) {
  if (input < 1 || input > 8 * static_cast<int>(record.input_banks.size())) return false;
  const int bit = input - 1;
  return (record.input_banks[static_cast<std::size_t>(bit / 8)] >> (bit % 8) & 1) != 0;
}

double AnalogInputVolts(std::int16_t raw) {
  return raw / kAnalogRawPerVolt;
}

std::int16_t AnalogInputRaw(double volts) {
  if (std::isnan(volts)) return 0;
  const double raw = std::clamp(std::round(volts * kAnalogRawPerVolt), -32768.0, 32767.0);
  return static_cast<std::int16_t>(raw);
}

double VelocityCountsPerSecond(std::int32_t raw) {
  return raw / kVelocityRawPerCountPerSecond;
}

double TorqueVolts(std::int32_t raw) {
  return raw * kTorqueFullScaleV / kTorqueFullScaleRaw;
}

}  // namespace kurmet::galil
