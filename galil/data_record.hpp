// The DMC-4040's data record (galil.md §3): what QR returns (followed by ':') and DR sends
// as one UDP datagram, 226 bytes for four axes, little-endian. DecodeDataRecord reads it
// field by field at its offset; EncodeDataRecord writes the same bytes back (the emulator's
// record), so that encoding a record and decoding it gives the record again.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "galil/result.hpp"

namespace kurmet::galil {

inline constexpr int kNumAxes = 4;  // A-D on a DMC-4040

// The record's blocks as QZ reports them ("4, 52, 26, 36", galil.md §2.1).
inline constexpr std::size_t kRecordHeaderBytes = 4;
inline constexpr std::size_t kGeneralBlockBytes = 52;
inline constexpr std::size_t kCoordinatedBlockBytes = 26;
inline constexpr std::size_t kAxisBlockBytes = 36;
inline constexpr std::size_t kRecordBytes =
    kRecordHeaderBytes + kGeneralBlockBytes + kCoordinatedBlockBytes + kNumAxes * kAxisBlockBytes;
static_assert(kRecordBytes == 226);
/// The largest record of the DMC-40x0 family (eight axes): the most a reply may announce.
inline constexpr std::size_t kMaxRecordBytes =
    kRecordHeaderBytes + kGeneralBlockBytes + kCoordinatedBlockBytes + 8 * kAxisBlockBytes;

/// Header byte 0: bit 7 always set, bit 2 I block, bit 1 T plane, bit 0 S plane present.
inline constexpr std::uint8_t kRecordHeader0 = 0x87;
/// Header byte 1: one bit per axis block present, A-D.
inline constexpr std::uint8_t kRecordHeader1 = 0x0F;

// Axis status word bits (galil.md §3.2).
inline constexpr std::uint16_t kStatusMotorOff = 1u << 0;
inline constexpr std::uint16_t kStatusContour = 1u << 6;
inline constexpr std::uint16_t kStatusMoving = 1u << 15;
// Stop codes (galil.md §2.9).
inline constexpr std::uint8_t kStopContourRunning = 50;
inline constexpr std::uint8_t kStopContourStopped = 51;
/// The contour buffer's segments; _CM (free segments) reads this when it is empty.
inline constexpr std::uint16_t kContourBufferSegments = 511;

/// A coordinated-motion plane (S or T) of the general block.
struct PlaneRecord {
  std::uint16_t segment_count = 0;
  std::uint16_t move_status = 0;
  std::int32_t distance_counts = 0;  // distance travelled
  std::uint16_t buffer_free = 0;     // buffer space remaining

  bool operator==(const PlaneRecord&) const = default;
};

/// One axis block (36 bytes).
struct AxisRecord {
  std::uint16_t status = 0;           // kStatus* bits
  std::uint8_t switches = 0;          // bit 1 home, 2 reverse limit, 3 forward limit, 6-7 latch
  std::uint8_t stop_code = 0;         // SC
  std::int32_t reference_counts = 0;  // RP: commanded position
  std::int32_t motor_counts = 0;      // TP: main encoder
  std::int32_t position_error_counts = 0;  // TE
  std::int32_t aux_counts = 0;             // TD: auxiliary encoder
  std::int32_t velocity_raw = 0;           // 64 x TV: VelocityCountsPerSecond()
  std::int32_t torque_raw = 0;             // DAC counts: TorqueVolts()
  std::int16_t analog_raw = 0;             // @AN[axis + 1]: AnalogInputVolts()
  std::uint8_t hall = 0;                   // hall input status
  std::int32_t user_variable = 0;          // ZA

  bool operator==(const AxisRecord&) const = default;
};

/// The record's fields (the reserved bytes are not kept: they encode as zero).
struct DataRecord {
  std::uint16_t sample_number = 0;              // servo samples, wraps at 65536
  std::array<std::uint8_t, 10> input_banks{};   // bank 0 = @IN[1..8], bit 0 = @IN[1]
  std::array<std::uint8_t, 10> output_banks{};  // bank 0 = outputs 1-8
  std::array<std::uint8_t, 8> handle_status{};  // Ethernet handles A-H
  std::uint8_t error_code = 0;                  // latched TC code, 0 = none
  std::uint8_t thread_status = 0;               // bit n: thread n running
  std::uint32_t amplifier_status = 0;
  std::uint32_t contour_segment_count = 0;
  std::uint16_t contour_buffer_free = 0;  // _CM: kContourBufferSegments when empty
  PlaneRecord s_plane;
  PlaneRecord t_plane;
  std::array<AxisRecord, kNumAxes> axes{};

  bool operator==(const DataRecord&) const = default;
};

/// A record of exactly kRecordBytes: header 0x87 0x0F, its size field equal to kRecordBytes,
/// then every field at its offset. Anything else (a short or long buffer, another header, a
/// size field that disagrees) is a problem; nothing is read outside bytes.
Result<DataRecord> DecodeDataRecord(std::span<const std::uint8_t> bytes);

/// The kRecordBytes of the record, header included, reserved bytes zero.
std::array<std::uint8_t, kRecordBytes> EncodeDataRecord(const DataRecord& record);

/// The record size a QZ reply's four numbers (axes, general, coordinated and axis-block
/// bytes) announce, which must be this layout's ("4, 52, 26, 36"): the link checks it at
/// connect.
Result<std::size_t> RecordBytesFromQz(std::span<const double> qz);

/// Digital input n (1-80, @IN[n]) as the record's input banks hold it; false outside 1-80.
bool DigitalInput(const DataRecord& record, int input);

/// The analog field in volts at the default AQ 2 (±10 V, signed): raw / 3276.8.
double AnalogInputVolts(std::int16_t raw);
/// The analog field for volts (rounded, clamped to ±10 V): the emulator's inverse.
std::int16_t AnalogInputRaw(double volts);
/// The velocity field in counts/s at TM 1000: raw / 64 (galil.md §3.2, UNVERIFIED at other TM).
double VelocityCountsPerSecond(std::int32_t raw);
/// The torque field in volts: ±32767 DAC counts is ±9.998 V.
double TorqueVolts(std::int32_t raw);

}  // namespace kurmet::galil
