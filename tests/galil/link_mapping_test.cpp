// The link's mapping (galil/link_mapping.hpp): a record's sensors by the configuration's
// wiring and scales against a hand calculation, the readings the host's plant model decodes
// back to them, the sample counter unwrapped and stale records refused, motor setpoints to
// contour increments with the rounding's remainder carried over 10 000 ticks, and the servo
// settings sent at connect, tied to the plant's position loop.
#include "galil/link_mapping.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "galil/number_format.hpp"
#include "plant/plant_config.hpp"
#include "plant/plant_model.hpp"
#include "plant/sensors.hpp"

namespace kurmet::galil {
namespace {

constexpr double kPi = std::numbers::pi;

GalilConfig ShippedGalilConfig(const std::vector<std::string>& overrides = {}) {
  return LoadGalilConfig(DefaultGalilConfigPath(), overrides);
}

/// Every axis, encoder and input moved from where the shipped file has it.
GalilConfig RewiredConfig() {
  return ShippedGalilConfig({
      "motors.axis.right_thigh=D",
      "motors.axis.right_shank=C",
      "motors.axis.left_thigh=B",
      "motors.axis.left_shank=A",
      "auxiliary_encoders.boom_yaw.axis=C",
      "auxiliary_encoders.boom_pitch.axis=D",
      "auxiliary_encoders.torso.axis=A",
      "potentiometers.right_hip.analog_input=4",
      "potentiometers.right_knee.analog_input=3",
      "potentiometers.left_hip.analog_input=2",
      "potentiometers.left_knee.analog_input=1",
      "potentiometers.right_hip.v_per_rad=2.0",
      "potentiometers.right_hip.offset_v=1.0",
      "foot_switches.right.digital_input=5",
      "foot_switches.right.active_high=false",
      "foot_switches.left.digital_input=8",
  });
}

/// The record the hand calculation below is made for.
DataRecord HandRecord() {
  DataRecord r;
  r.axes[0].motor_counts = 100;
  r.axes[0].aux_counts = 2500;
  r.axes[0].analog_raw = 3277;
  r.axes[1].motor_counts = -1000;
  r.axes[1].analog_raw = -6554;
  r.axes[2].motor_counts = 500;
  r.axes[2].aux_counts = -2500;
  r.axes[2].analog_raw = 0;
  r.axes[3].motor_counts = 2000;
  r.axes[3].aux_counts = 0;
  r.axes[3].analog_raw = 16384;
  r.input_banks[0] = 0x80;  // @IN[8] high, @IN[5] low
  return r;
}

TEST(LinkMapping, RecordSensorsByHand) {
  const RecordSensors s = DecodeRecordSensors(HandRecord(), RewiredConfig());
  // Motors, 2000 counts a revolution: D 2000, C 500, B -1000, A 100.
  EXPECT_DOUBLE_EQ(s.motor_angle_rad[0], 2 * kPi);
  EXPECT_DOUBLE_EQ(s.motor_angle_rad[1], kPi / 2);
  EXPECT_DOUBLE_EQ(s.motor_angle_rad[2], -kPi);
  EXPECT_DOUBLE_EQ(s.motor_angle_rad[3], 0.1 * kPi);
  // Aux encoders, 10000 counts a revolution: yaw C -2500, pitch D 0 (+ pi/2), torso A 2500.
  EXPECT_DOUBLE_EQ(s.boom_yaw_rad, -kPi / 2);
  EXPECT_DOUBLE_EQ(s.boom_pitch_rad, kPi / 2);
  EXPECT_DOUBLE_EQ(s.torso_pitch_rad, kPi / 2);
  // Potentiometers, raw / 3276.8 V: right hip @AN[4] 5 V -> (5 - 1) / 2; right knee @AN[3]
  // 0 V; left hip @AN[2] -6554 raw; left knee @AN[1] 3277 raw.
  EXPECT_DOUBLE_EQ(s.joint_angle_rad[0], 2.0);
  EXPECT_DOUBLE_EQ(s.joint_angle_rad[1], 0.0);
  EXPECT_DOUBLE_EQ(s.joint_angle_rad[2], -6554 / 3276.8);
  EXPECT_DOUBLE_EQ(s.joint_angle_rad[3], 3277 / 3276.8);
  // Right foot on @IN[5], active low (reads 0: contact); left on @IN[8], active high.
  EXPECT_TRUE(s.foot_contact[0]);
  EXPECT_TRUE(s.foot_contact[1]);
  DataRecord other = HandRecord();
  other.input_banks[0] = 0x10;  // @IN[5] high, @IN[8] low
  const RecordSensors o = DecodeRecordSensors(other, RewiredConfig());
  EXPECT_FALSE(o.foot_contact[0]);
  EXPECT_FALSE(o.foot_contact[1]);
}

TEST(LinkMapping, ReadingsAreWhatTheHostModelDecodes) {
  const plant::PlantModel model =
      plant::BuildPlantModel(plant::LoadPlantParameters(plant::DefaultPlantConfigPath()));
  const plant::SensorParameters& host = model.parameters.sensors;
  const GalilConfig config = RewiredConfig();
  const plant::SensorReadings r = ToSensorReadings(HandRecord(), config, host, 1.25);
  // The host's encoders have the Galil's resolutions: counts by hand.
  EXPECT_EQ(r.t_s, 1.25);
  EXPECT_EQ(r.motor_counts, (std::array<std::int64_t, 4>{2000, 500, -1000, 100}));
  EXPECT_EQ(r.boom_yaw_counts, -2500);
  EXPECT_EQ(r.boom_pitch_counts, 2500);  // level: pi/2, as the simulated robot reads it
  EXPECT_EQ(r.torso_counts, 2500);
  // The host's 12-bit ADC over ±10 V at 1 V/rad: code = round((v + 10) / 20 * 4095).
  EXPECT_EQ(r.joint_potentiometer_adc[0], 2457);  // 2 V
  EXPECT_EQ(r.joint_potentiometer_adc[1], 2048);  // 0 V: 2047.5 rounds up
  EXPECT_EQ(r.joint_potentiometer_adc[2], 1638);  // -2.000122 V: 1637.975
  EXPECT_EQ(r.joint_potentiometer_adc[3], 2252);  // 1.000061 V: 2252.26
  EXPECT_EQ(r.foot_contact, (std::array<bool, 2>{true, true}));

  // plant::DecodeSensors gives back the record's angles within its quantisation.
  const RecordSensors s = DecodeRecordSensors(HandRecord(), config);
  const plant::DecodedSensors d = plant::DecodeSensors(model, r);
  const double motor_count = 2 * kPi / host.motor_encoder_counts_per_rev;
  const double boom_count = 2 * kPi / host.boom_encoder_counts_per_rev;
  const double adc_step =
      (host.adc_max_v - host.adc_min_v) / (std::ldexp(1.0, host.adc_bits) - 1.0);
  for (int m = 0; m < 4; ++m) {
    EXPECT_NEAR(d.motor_angle_rad[m], s.motor_angle_rad[m], 0.5 * motor_count + 1e-12);
    EXPECT_NEAR(d.joint_angle_rad[m], s.joint_angle_rad[m],
                0.5 * adc_step / host.potentiometer_v_per_rad + 1e-12);
  }
  EXPECT_NEAR(d.boom_yaw_rad, s.boom_yaw_rad, 0.5 * boom_count);
  EXPECT_NEAR(d.boom_pitch_rad, s.boom_pitch_rad, 0.5 * boom_count);
  EXPECT_EQ(d.foot_contact, s.foot_contact);

  // A host model with finer encoders sees more counts for the same angles.
  plant::SensorParameters finer = host;
  finer.motor_encoder_counts_per_rev = 4000;
  finer.boom_encoder_counts_per_rev = 20000;
  const plant::SensorReadings f = ToSensorReadings(HandRecord(), config, finer, 0.0);
  EXPECT_EQ(f.motor_counts, (std::array<std::int64_t, 4>{4000, 1000, -2000, 200}));
  EXPECT_EQ(f.boom_pitch_counts, 5000);
}

TEST(LinkMapping, SampleCounterUnwraps) {
  EXPECT_EQ(UnwrapSampleNumber(0, 2).value(), 2);
  EXPECT_EQ(UnwrapSampleNumber(65534, 0).value(), 65536);
  EXPECT_EQ(UnwrapSampleNumber(65535, 1).value(), 65537);
  EXPECT_EQ(UnwrapSampleNumber(131072 + 10, 12).value(), 131072 + 12);
  // The longest step forward: 32767 samples (16 s at TM 500).
  EXPECT_EQ(UnwrapSampleNumber(65536 + 100, 100 + 32767).value(), 65536 + 100 + 32767);
  EXPECT_EQ(UnwrapSampleNumber(-3, 65535).value(), -1);
  std::int64_t samples = 0;
  for (std::int64_t k = 1; k <= 100000; ++k) {
    const auto next = UnwrapSampleNumber(samples, static_cast<std::uint16_t>((2 * k) % 65536));
    ASSERT_TRUE(next.ok()) << next.problem();
    samples = next.value();
    ASSERT_EQ(samples, 2 * k);
  }
}

// A UDP record that comes late, out of order or twice does not move robot time: its step
// from the previous record is <= 0 (mod 65536, in [-32768, 32767]), a problem, and the
// caller keeps its count.
TEST(LinkMapping, StaleOrDuplicateSampleNumbersAreProblems) {
  const auto behind = UnwrapSampleNumber(1002, 1000);
  ASSERT_FALSE(behind.ok()) << behind.value();
  EXPECT_EQ(behind.problem(),
            "record with sample number 1000 is 2 samples behind the previous record's 1002 (a "
            "stale or reordered record)");
  const auto repeated = UnwrapSampleNumber(1002, 1002);
  ASSERT_FALSE(repeated.ok()) << repeated.value();
  EXPECT_EQ(repeated.problem(),
            "record with sample number 1002 repeats the previous record's (a duplicate)");
  // Behind across the wrap: 65535 just before the counter's 2 (3 * 65536 + 2 samples).
  const auto across = UnwrapSampleNumber(3 * 65536 + 2, 65535);
  ASSERT_FALSE(across.ok()) << across.value();
  EXPECT_NE(across.problem().find("3 samples behind the previous record's 2"), std::string::npos)
      << across.problem();
  // 32768 samples either way reads as behind.
  EXPECT_FALSE(UnwrapSampleNumber(100, 100 + 32768).ok());

  // A stream with a reordered and a duplicated record: dropping them keeps robot time on the
  // records in order.
  std::int64_t samples = 65530;
  std::vector<std::int64_t> kept;
  for (const int n : {65532, 0, 65534, 2, 2, 4}) {
    const auto next = UnwrapSampleNumber(samples, static_cast<std::uint16_t>(n));
    if (!next.ok()) continue;
    samples = next.value();
    kept.push_back(samples);
  }
  EXPECT_EQ(kept, (std::vector<std::int64_t>{65532, 65536, 65538, 65540}));
}

TEST(LinkMapping, ContourIncrementsByHand) {
  DataRecord record;
  record.axes[0].reference_counts = 100;
  record.axes[1].reference_counts = -50;
  record.axes[3].reference_counts = 7;
  const GalilConfig shipped = ShippedGalilConfig();
  ContourFeed feed = StartContourFeed(record);
  EXPECT_EQ(feed.commanded_counts, (std::array<std::int64_t, 4>{100, -50, 0, 7}));
  // 2000 counts a revolution: pi/2 -> 500; 1 rad -> 318.31 -> 318; -1 rad -> -318; 0.
  plant::MotorCommand command;
  command.motor_setpoint_rad = {kPi / 2, 1.0, -1.0, 0.0};
  const auto step = NextContourSegment(command, shipped, &feed);
  ASSERT_TRUE(step.ok()) << step.problem();
  EXPECT_EQ(step.value(), (AxisCounts{400, 368, -318, -7}));
  EXPECT_EQ(feed.commanded_counts, (std::array<std::int64_t, 4>{500, 318, -318, 0}));
  // The same setpoints again: nothing to move.
  EXPECT_EQ(NextContourSegment(command, shipped, &feed).value(), (AxisCounts{0, 0, 0, 0}));

  // Rewired: right thigh on D, right shank on C, left thigh on B, left shank on A.
  ContourFeed rewired_feed;
  const auto rewired = NextContourSegment(command, RewiredConfig(), &rewired_feed);
  ASSERT_TRUE(rewired.ok()) << rewired.problem();
  EXPECT_EQ(rewired.value(), (AxisCounts{0, -318, 318, 500}));
  EXPECT_DOUBLE_EQ(MotorRadToCounts(1.0, shipped), 1000.0 / kPi);
}

// The increments add up to the rounded setpoint at every tick, so no count is lost however
// small each tick's motion: a ramp of 0.37 counts a tick moves 3700 counts in 10 000 ticks,
// where rounding each tick's own motion would move none.
TEST(LinkMapping, RemainderCarriedOver10000Ticks) {
  const GalilConfig config = ShippedGalilConfig();
  const double rad_per_count = 2 * kPi / config.motor_counts_per_rev;
  auto target_counts = [](int motor, int tick) {
    switch (motor) {
      case 0:
        return 0.37 * tick;
      case 1:
        return -0.123 * tick + 3.5;
      case 2:
        return 1000.0 * std::sin(2 * kPi * tick / 997.0);
      default:
        return 0.49;
    }
  };
  ContourFeed feed;
  std::array<std::int64_t, 4> sum{};
  std::int64_t naive_ramp_sum = 0;
  for (int tick = 1; tick <= 10000; ++tick) {
    plant::MotorCommand command;
    for (int m = 0; m < 4; ++m)
      command.motor_setpoint_rad[m] = target_counts(m, tick) * rad_per_count;
    const auto step = NextContourSegment(command, config, &feed);
    ASSERT_TRUE(step.ok()) << step.problem();
    for (int m = 0; m < 4; ++m) {
      sum[m] += step.value()[m];
      // Where the contour is commanded to is the setpoint within half a count.
      ASSERT_LE(std::abs(static_cast<double>(feed.commanded_counts[m]) - target_counts(m, tick)),
                0.5 + 1e-9)
          << "motor " << m << " tick " << tick;
      ASSERT_EQ(sum[m], feed.commanded_counts[m]);
    }
    ASSERT_TRUE(step.value()[0] == 0 || step.value()[0] == 1) << step.value()[0];
    naive_ramp_sum += std::llround(target_counts(0, tick) - target_counts(0, tick - 1));
  }
  EXPECT_EQ(sum[0], 3700);
  EXPECT_EQ(sum[1], std::llround(-0.123 * 10000 + 3.5));  // -1226.5 rounds away from zero
  EXPECT_EQ(sum[3], 0);
  EXPECT_EQ(naive_ramp_sum, 0);
}

TEST(LinkMapping, BadSetpointsAreProblemsAndLeaveTheFeed) {
  const GalilConfig config = ShippedGalilConfig();
  ContourFeed feed;
  feed.commanded_counts = {1, 2, 3, 4};
  const ContourFeed before = feed;
  plant::MotorCommand command;
  command.motor_setpoint_rad = {0, 0, std::numeric_limits<double>::quiet_NaN(), 0};
  const auto nan = NextContourSegment(command, config, &feed);
  ASSERT_FALSE(nan.ok());
  EXPECT_NE(nan.problem().find("motor left_thigh"), std::string::npos) << nan.problem();
  EXPECT_EQ(feed.commanded_counts, before.commanded_counts);

  command.motor_setpoint_rad = {0, 1e12, 0, 0};
  const auto far = NextContourSegment(command, config, &feed);
  ASSERT_FALSE(far.ok());
  EXPECT_NE(far.problem().find("motor right_shank"), std::string::npos) << far.problem();
  EXPECT_EQ(feed.commanded_counts, before.commanded_counts);

  // The message shows the setpoint in at most 6 significant digits, however large it is.
  command.motor_setpoint_rad = {1e300, 0, 0, 0};
  const auto huge = NextContourSegment(command, config, &feed);
  ASSERT_FALSE(huge.ok());
  EXPECT_EQ(huge.problem(),
            "motor right_thigh: setpoint 1e+300 rad is beyond the controller's position range "
            "(+-2147483647 counts)");
  EXPECT_EQ(feed.commanded_counts, before.commanded_counts);

  // 40 000 counts in one segment is beyond CD's ±32767.
  command.motor_setpoint_rad = {0, 0, 0, 20.0 * 2 * kPi};
  const auto jump = NextContourSegment(command, config, &feed);
  ASSERT_FALSE(jump.ok());
  EXPECT_EQ(jump.problem(),
            "motor left_shank (axis D): a contour increment of 39996 counts is outside the "
            "allowed range [-32767, 32767]");
  EXPECT_EQ(feed.commanded_counts, before.commanded_counts);
}

TEST(LinkMapping, CommandLines) {
  EXPECT_EQ(FormatContourSegment({10, 20, -30, 40}).value(), "CD 10,20,-30,40");
  EXPECT_EQ(FormatContourSegment({0, 32767, -32767, 0}).value(), "CD 0,32767,-32767,0");
  EXPECT_EQ(FormatContourSegment({0, 0, 40000, 0}).problem(),
            "CD axis C: 40000 is outside the allowed range [-32767, 32767]");
  const auto setup = ServoSetupCommands(ShippedGalilConfig());
  ASSERT_TRUE(setup.ok()) << setup.problem();
  // ER turns a motor off only with OE 1; the potentiometers' inputs read ±10 V (AQ n,2), the
  // range AnalogInputVolts decodes.
  EXPECT_EQ(setup.value(),
            (std::vector<std::string>{"TM 500", "KP 61.75,61.75,61.75,61.75",
                                      "KD 843.5,843.5,843.5,843.5", "KI 0,0,0,0", "TL 6,6,6,6",
                                      "TK 9.99,9.99,9.99,9.99", "ER 16384,16384,16384,16384",
                                      "OE 1,1,1,1", "AQ 1,2", "AQ 2,2", "AQ 3,2", "AQ 4,2"}));
  for (const std::string& line : setup.value()) EXPECT_LE(line.size(), 80u);  // galil.md §1.2
  // AQ follows the wiring: the rewired potentiometers are on inputs 4, 3, 2, 1.
  const auto rewired = ServoSetupCommands(RewiredConfig());
  ASSERT_TRUE(rewired.ok()) << rewired.problem();
  EXPECT_EQ(std::vector<std::string>(rewired.value().end() - 4, rewired.value().end()),
            (std::vector<std::string>{"AQ 4,2", "AQ 3,2", "AQ 2,2", "AQ 1,2"}));
}

// configs/galil.yaml's servo settings are the plant's position loop and amplifier limits
// (configs/plant/kurmet.yaml) in the Galil's units, for the amplifier gain the file assumes:
// 2 A/V, the AZBDC20A8's 20 A peak at a 10 V command. The filter's output is 9.998 V for
// 32767 units (galil.md §2.3), its error in motor counts; KD multiplies one sample's error
// difference, so the plant's derivative gain is divided by the Galil's sample time.
TEST(LinkMapping, ServoSettingsAreThePlantsLoop) {
  const plant::PlantParameters params = plant::LoadPlantParameters(plant::DefaultPlantConfigPath());
  const GalilConfig config = ShippedGalilConfig();
  const double amplifier_a_per_v = params.amplifier.peak_current_a / 10.0;
  ASSERT_EQ(amplifier_a_per_v, 2.0);
  const double volts_per_unit = 9.998 / 32767.0;
  const double rad_per_count = 2 * kPi / config.motor_counts_per_rev;
  // Filter units per A/rad of the plant's gain.
  const double units_per_a_rad = rad_per_count / amplifier_a_per_v / volts_per_unit;
  const double kp = params.position_loop.proportional_gain_a_rad * units_per_a_rad;
  const double kd =
      params.position_loop.derivative_gain_a_s_rad / SampleTimeSeconds(config) * units_per_a_rad;
  // Within half of the Galil's 1/8 step: the nearest gain the controller keeps.
  constexpr double kGainStep = 0.125;
  EXPECT_NEAR(config.servo.kp, kp, kGainStep / 2) << "KP for the plant's loop: " << kp;
  EXPECT_NEAR(config.servo.kd, kd, kGainStep / 2) << "KD for the plant's loop: " << kd;
  EXPECT_EQ(std::fmod(config.servo.kp, kGainStep), 0.0);
  EXPECT_EQ(std::fmod(config.servo.kd, kGainStep), 0.0);
  EXPECT_EQ(config.servo.ki, 0.0);  // the plant's loop has no integral term
  // TL is the continuous current, TK the peak within TK's range (0-9.99 V).
  EXPECT_DOUBLE_EQ(config.servo.torque_limit_v * amplifier_a_per_v,
                   params.amplifier.continuous_current_a);
  EXPECT_LE(config.servo.peak_torque_limit_v * amplifier_a_per_v, params.amplifier.peak_current_a);
  EXPECT_EQ(config.servo.peak_torque_limit_v, kPeakTorqueLimitArg.range.max);
}

}  // namespace
}  // namespace kurmet::galil
