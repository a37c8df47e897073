// The DMC-4040 data record (galil/data_record.hpp, galil.md §3): a record written here byte
// by byte from the brief's table decodes to the values put in it (with the conformance
// cases about the record, §6 cases 12-17, 21, 27), encoding and decoding are inverse, and
// a short or inconsistent record is refused.
#include "galil/data_record.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <initializer_list>
#include <limits>
#include <random>
#include <vector>

namespace kurmet::galil {
namespace {

/// Writes bytes at offset (the test's own little-endian, spelled out byte by byte).
void Put(std::vector<std::uint8_t>& record, std::size_t offset,
         std::initializer_list<std::uint8_t> bytes) {
  for (std::uint8_t b : bytes) record.at(offset++) = b;
}

/// A record of galil.md §3's layout, byte by byte.
std::vector<std::uint8_t> HandWrittenRecord() {
  std::vector<std::uint8_t> r(226, 0);
  Put(r, 0, {0x87, 0x0F, 0xE2, 0x00});   // header: all blocks, axes A-D, 226 bytes
  Put(r, 4, {0x34, 0x12});               // sample number 0x1234
  Put(r, 6, {0x02, 0x80});               // inputs: @IN[2] (bank 0 bit 1), @IN[16]
  Put(r, 16, {0x81});                    // outputs 1 and 8
  Put(r, 42, {0x11});                    // handle A status
  Put(r, 49, {0x22});                    // handle H status
  Put(r, 50, {0x01});                    // error code 1 latched
  Put(r, 51, {0x03});                    // threads 0 and 1 running
  Put(r, 52, {0x04, 0x03, 0x02, 0x01});  // amplifier status 0x01020304
  Put(r, 56, {0x70, 0x11, 0x01, 0x00});  // contour segment count 70000
  Put(r, 60, {0xFF, 0x01});              // _CM = 511: contour buffer empty
  // S plane: segments 3, move status 0x8000, distance -1, buffer 511.
  Put(r, 62, {0x03, 0x00, 0x00, 0x80, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x01});
  // T plane: segments 0x0102, move status 0, distance 256, buffer 100.
  Put(r, 72, {0x02, 0x01, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x64, 0x00});
  // Axis A at 82.
  Put(r, 82, {0x41, 0x80});               // status: motor off, contour, moving
  Put(r, 84, {0x0C, 0x32});               // switches 0x0C, stop code 50
  Put(r, 86, {0xE8, 0x03, 0x00, 0x00});   // reference 1000
  Put(r, 90, {0xE8, 0x03, 0x00, 0x00});   // motor position 1000
  Put(r, 94, {0xFD, 0xFF, 0xFF, 0xFF});   // position error -3
  Put(r, 98, {0x40, 0xE2, 0x01, 0x00});   // aux position 123456
  Put(r, 102, {0x00, 0x19, 0x00, 0x00});  // velocity 6400 (100 counts/s)
  Put(r, 106, {0x00, 0xC0, 0xFF, 0xFF});  // torque -16384
  Put(r, 110, {0x00, 0x20});              // analog 8192 (2.5 V)
  Put(r, 112, {0x05});                    // hall
  Put(r, 114, {0x07, 0x00, 0x00, 0x00});  // ZAA 7
  // Axis B at 118.
  Put(r, 118, {0x01, 0x00});              // motor off
  Put(r, 120, {0x08, 0x01});              // switches 0x08, stop code 1
  Put(r, 122, {0x30, 0xF8, 0xFF, 0xFF});  // reference -2000
  Put(r, 126, {0x30, 0xF8, 0xFF, 0xFF});  // motor position -2000
  Put(r, 134, {0xFF, 0xFF, 0xFF, 0xFF});  // aux position -1
  Put(r, 146, {0x00, 0xE0});              // analog -8192 (-2.5 V)
  // Axis C at 154.
  Put(r, 154, {0x01, 0x00});
  Put(r, 162, {0xFF, 0xFF, 0xFF, 0x7F});  // motor position 2147483647
  Put(r, 182, {0xFF, 0x7F});              // analog 32767
  // Axis D at 190.
  Put(r, 190, {0x01, 0x00});
  Put(r, 198, {0x00, 0x00, 0x00, 0x80});  // motor position -2147483648
  Put(r, 222, {0xFB, 0xFF, 0xFF, 0xFF});  // ZAD -5, the record's last bytes
  return r;
}

TEST(DataRecord, HandWrittenRecordDecodes) {
  const std::vector<std::uint8_t> bytes = HandWrittenRecord();
  const Result<DataRecord> decoded = DecodeDataRecord(bytes);
  ASSERT_TRUE(decoded.ok()) << decoded.problem();
  const DataRecord& d = decoded.value();
  EXPECT_EQ(d.sample_number, 0x1234);
  EXPECT_EQ(d.input_banks[0], 0x02);
  EXPECT_EQ(d.input_banks[1], 0x80);
  EXPECT_EQ(d.output_banks[0], 0x81);
  EXPECT_EQ(d.handle_status[0], 0x11);
  EXPECT_EQ(d.handle_status[7], 0x22);
  EXPECT_EQ(d.error_code, 1);  // §6 case 27
  EXPECT_EQ(d.thread_status, 0x03);
  EXPECT_EQ(d.amplifier_status, 0x01020304u);
  EXPECT_EQ(d.contour_segment_count, 70000u);
  EXPECT_EQ(d.contour_buffer_free, kContourBufferSegments);  // §6 case 21
  EXPECT_EQ(d.s_plane, (PlaneRecord{3, 0x8000, -1, 511}));
  EXPECT_EQ(d.t_plane, (PlaneRecord{0x0102, 0, 256, 100}));

  const AxisRecord& a = d.axes[0];
  EXPECT_EQ(a.status, kStatusMotorOff | kStatusContour | kStatusMoving);
  EXPECT_EQ(a.switches, 0x0C);
  EXPECT_EQ(a.stop_code, kStopContourRunning);
  EXPECT_EQ(a.reference_counts, 1000);
  EXPECT_EQ(a.motor_counts, 1000);  // §6 case 14
  EXPECT_EQ(a.position_error_counts, -3);
  EXPECT_EQ(a.aux_counts, 123456);  // §6 case 15
  EXPECT_EQ(a.velocity_raw, 6400);
  EXPECT_EQ(VelocityCountsPerSecond(a.velocity_raw), 100.0);
  EXPECT_EQ(a.torque_raw, -16384);
  EXPECT_NEAR(TorqueVolts(a.torque_raw), -4.999, 1e-3);
  EXPECT_EQ(a.analog_raw, 8192);
  EXPECT_DOUBLE_EQ(AnalogInputVolts(a.analog_raw), 2.5);  // §6 case 16
  EXPECT_EQ(a.hall, 0x05);
  EXPECT_EQ(a.user_variable, 7);

  const AxisRecord& b = d.axes[1];
  EXPECT_EQ(b.status, kStatusMotorOff);
  EXPECT_EQ(b.switches, 0x08);
  EXPECT_EQ(b.stop_code, 1);
  EXPECT_EQ(b.reference_counts, -2000);
  EXPECT_EQ(b.motor_counts, -2000);  // §6 case 14
  EXPECT_EQ(b.aux_counts, -1);
  EXPECT_DOUBLE_EQ(AnalogInputVolts(b.analog_raw), -2.5);
  EXPECT_EQ(d.axes[2].motor_counts, std::numeric_limits<std::int32_t>::max());
  EXPECT_EQ(d.axes[2].analog_raw, 32767);
  EXPECT_EQ(d.axes[3].motor_counts, std::numeric_limits<std::int32_t>::min());
  EXPECT_EQ(d.axes[3].user_variable, -5);
  // §6 case 13: after MO, bit 0 of every axis status word.
  for (const AxisRecord& axis : d.axes) EXPECT_NE(axis.status & kStatusMotorOff, 0);

  // §6 case 17: @IN[2] high is bank 0 bit 1.
  EXPECT_FALSE(DigitalInput(d, 1));
  EXPECT_TRUE(DigitalInput(d, 2));
  EXPECT_TRUE(DigitalInput(d, 16));
  EXPECT_FALSE(DigitalInput(d, 15));
  EXPECT_FALSE(DigitalInput(d, 0));
  EXPECT_FALSE(DigitalInput(d, 81));

  // The record encodes back to the same bytes (its reserved bytes are zero).
  const auto encoded = EncodeDataRecord(d);
  EXPECT_EQ(std::vector<std::uint8_t>(encoded.begin(), encoded.end()), bytes);
}

/// A record with every field drawn from the generator.
DataRecord RandomRecord(std::mt19937& gen) {
  auto draw = [&gen]<class T>(T& field) {
    std::uniform_int_distribution<std::int64_t> d(std::numeric_limits<T>::min(),
                                                  std::numeric_limits<T>::max());
    field = static_cast<T>(d(gen));
  };
  DataRecord r;
  draw(r.sample_number);
  for (auto& b : r.input_banks) draw(b);
  for (auto& b : r.output_banks) draw(b);
  for (auto& b : r.handle_status) draw(b);
  draw(r.error_code);
  draw(r.thread_status);
  draw(r.amplifier_status);
  draw(r.contour_segment_count);
  draw(r.contour_buffer_free);
  for (PlaneRecord* p : {&r.s_plane, &r.t_plane}) {
    draw(p->segment_count);
    draw(p->move_status);
    draw(p->distance_counts);
    draw(p->buffer_free);
  }
  for (AxisRecord& a : r.axes) {
    draw(a.status);
    draw(a.switches);
    draw(a.stop_code);
    draw(a.reference_counts);
    draw(a.motor_counts);
    draw(a.position_error_counts);
    draw(a.aux_counts);
    draw(a.velocity_raw);
    draw(a.torque_raw);
    draw(a.analog_raw);
    draw(a.hall);
    draw(a.user_variable);
  }
  return r;
}

TEST(DataRecord, EncodeThenDecodeIsTheIdentity) {
  std::mt19937 gen(20240612);
  std::vector<DataRecord> records = {DataRecord{}};
  for (int i = 0; i < 200; ++i) records.push_back(RandomRecord(gen));
  for (const DataRecord& r : records) {
    const auto bytes = EncodeDataRecord(r);
    EXPECT_EQ(bytes.size(), 226u);
    EXPECT_EQ(bytes[0], 0x87);
    EXPECT_EQ(bytes[1], 0x0F);
    EXPECT_EQ(bytes[2], 0xE2);
    EXPECT_EQ(bytes[3], 0x00);
    const Result<DataRecord> decoded = DecodeDataRecord(bytes);
    ASSERT_TRUE(decoded.ok()) << decoded.problem();
    EXPECT_EQ(decoded.value(), r);
  }
}

TEST(DataRecord, DecodeThenEncodeKeepsEveryByteButTheReserved) {
  std::mt19937 gen(7);
  std::uniform_int_distribution<int> byte(0, 255);
  for (int i = 0; i < 200; ++i) {
    std::vector<std::uint8_t> bytes(226);
    for (auto& b : bytes) b = static_cast<std::uint8_t>(byte(gen));
    Put(bytes, 0, {0x87, 0x0F, 0xE2, 0x00});
    for (std::size_t at = 26; at < 42; ++at) bytes[at] = 0;                       // reserved
    for (std::size_t axis = 0; axis < 4; ++axis) bytes[82 + 36 * axis + 31] = 0;  // reserved
    const Result<DataRecord> decoded = DecodeDataRecord(bytes);
    ASSERT_TRUE(decoded.ok()) << decoded.problem();
    const auto encoded = EncodeDataRecord(decoded.value());
    ASSERT_EQ(std::vector<std::uint8_t>(encoded.begin(), encoded.end()), bytes);
  }
}

TEST(DataRecord, ShortOrInconsistentRecordsAreRefused) {
  const std::vector<std::uint8_t> good = HandWrittenRecord();
  // Every length but 226: a prefix of a good record, or one byte more.
  for (std::size_t n = 0; n < good.size(); ++n) {
    const std::vector<std::uint8_t> prefix(good.begin(), good.begin() + static_cast<long>(n));
    const Result<DataRecord> r = DecodeDataRecord(prefix);
    ASSERT_FALSE(r.ok()) << n;
    EXPECT_EQ(r.problem(), "data record of " + std::to_string(n) + " bytes, expected 226");
  }
  std::vector<std::uint8_t> longer = good;
  longer.push_back(':');  // a QR reply with its ':' still on
  EXPECT_FALSE(DecodeDataRecord(longer).ok());
  std::vector<std::uint8_t> eight_axes(370, 0);
  Put(eight_axes, 0, {0x87, 0xFF, 0x72, 0x01});
  EXPECT_FALSE(DecodeDataRecord(eight_axes).ok());

  auto with = [&good](std::size_t offset, std::uint8_t value) {
    std::vector<std::uint8_t> bad = good;
    bad[offset] = value;
    return DecodeDataRecord(bad);
  };
  EXPECT_NE(with(0, 0x83).problem().find("header 0x83 0x0F"), std::string::npos);  // no I block
  EXPECT_NE(with(1, 0x07).problem().find("header 0x87 0x07"), std::string::npos);  // A-C only
  EXPECT_EQ(with(2, 0xE1).problem(), "data record header gives 225 bytes, expected 226");
  EXPECT_EQ(with(3, 0x01).problem(), "data record header gives 482 bytes, expected 226");
}

TEST(DataRecord, QzAndScales) {
  const std::vector<double> qz = {4, 52, 26, 36};
  EXPECT_EQ(RecordBytesFromQz(qz).value(), kRecordBytes);
  EXPECT_EQ(kMaxRecordBytes, 370u);
  EXPECT_EQ(AnalogInputRaw(2.5), 8192);
  EXPECT_EQ(AnalogInputRaw(-2.5), -8192);
  EXPECT_EQ(AnalogInputRaw(10.0), 32767);  // clamped
  EXPECT_EQ(AnalogInputRaw(-11.0), -32768);
  EXPECT_EQ(AnalogInputRaw(std::numeric_limits<double>::quiet_NaN()), 0);
  for (int raw = -32768; raw <= 32767; raw += 97) {
    EXPECT_EQ(AnalogInputRaw(AnalogInputVolts(static_cast<std::int16_t>(raw))), raw);
  }
  EXPECT_NEAR(TorqueVolts(32767), 9.998, 1e-12);
  EXPECT_EQ(VelocityCountsPerSecond(-64), -1.0);
}

}  // namespace
}  // namespace kurmet::galil
