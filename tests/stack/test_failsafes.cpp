// One failure injection per failsafe on cast_arena, each ending in its stated safe state.
// Faults come through the simulator and the endpoints: the simulated autopilot goes mute or
// stops acknowledging, the serial line to the MCU is cut, a joint jams, the battery starts low,
// the localization stops or jumps.
#include <gtest/gtest.h>

#include "mission_worlds.hpp"
#include "stack/sim_runner.hpp"

using namespace morphnav;

namespace {

using morphnav::testing::castArena;

stack::RunResult runWith(const std::string& faults, mission::ExecutiveParams ep = {}) {
  stack::RunOptions opt;
  opt.faults = stack::parseFaultSpec(faults);
  opt.executive = ep;
  return stack::runSimMission(castArena(), opt);
}

bool loggedReason(const stack::RunResult& r, const std::string& text) {
  for (const auto& t : r.transitions)
    if (t.reason.find(text) != std::string::npos) return true;
  return false;
}

void expectOnTheGroundDisarmed(const stack::RunResult& r) {
  EXPECT_TRUE(r.final_landed);
  EXPECT_FALSE(r.final_armed);
  EXPECT_LT(r.final_speed, 0.05);
  EXPECT_LT(r.final_position.z(), 0.05);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_TRUE(r.sim_failures.empty());  // no hard landing, no fall
}

}  // namespace

TEST(Failsafes, FlightControllerLinkLostInTheAirLandsAtThePlannedLandingPoint) {
  const auto r = runWith("fc_mute@air+3");
  EXPECT_EQ(r.outcome, "aborted:fc_link_lost");
  EXPECT_TRUE(loggedReason(r, "flight-controller link lost in the air"));
  // The autopilot is silent but still listens (the fault mutes its side): LAND goes out even
  // without a heartbeat, the vehicle lands, and the executive confirms the touchdown from
  // localization.
  EXPECT_TRUE(loggedReason(r, "landed (confirmed by localization; no autopilot link)"));
  EXPECT_TRUE(r.final_landed);
  EXPECT_LT(r.final_speed, 0.05);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_TRUE(r.sim_failures.empty());
}

TEST(Failsafes, McuLinkLostStops) {
  const auto r = runWith("mcu_cut@5");
  EXPECT_EQ(r.outcome, "aborted:mcu_link_lost");
  EXPECT_LT(r.final_speed, 0.01);  // the firmware's watchdog stopped the wheels
  EXPECT_EQ(r.goals[0].report.reached, false);
}

TEST(Failsafes, BatteryBelowReserveRefusesTakeOff) {
  const auto r = runWith("battery=0.19");
  EXPECT_EQ(r.outcome, "aborted:battery_reserve");
  EXPECT_TRUE(loggedReason(r, "take-off refused: battery 19 % below the reserve 20 %"));
  EXPECT_TRUE(r.goals[0].report.reached);  // driving was allowed
  expectOnTheGroundDisarmed(r);
  EXPECT_LT(r.final_position.head<2>().norm(), 5.0);
  EXPECT_LT(r.measured_air_j, 100.0);  // never flew
}

TEST(Failsafes, BatteryFallingBelowReserveInTheAirLandsAtOnce) {
  const auto r = runWith("battery=0.205");
  EXPECT_EQ(r.outcome, "aborted:battery_reserve");
  EXPECT_TRUE(loggedReason(r, "below the reserve 20 %: landing now"));
  EXPECT_FALSE(r.goals[1].report.reached);
  expectOnTheGroundDisarmed(r);
}

TEST(Failsafes, MorphFailureRetriesOnceThenAborts) {
  const auto r = runWith("jam_joint=0");
  EXPECT_EQ(r.outcome, "aborted:morph_failed");
  EXPECT_TRUE(loggedReason(r, "retrying once"));
  EXPECT_TRUE(loggedReason(r, "failed twice"));
  EXPECT_EQ(r.morphs, 0);
  EXPECT_LT(r.final_speed, 0.01);
  EXPECT_FALSE(r.final_armed);
}

TEST(Failsafes, LocalizationLostOnTheGroundStops) {
  const auto r = runWith("loc_drop@5");
  EXPECT_EQ(r.outcome, "aborted:localization_lost");
  EXPECT_TRUE(loggedReason(r, "stopped"));
  EXPECT_LT(r.final_speed, 0.01);
}

TEST(Failsafes, SmallLocalizationResetIsAcceptedAndThePathRechecked) {
  // A loop closure's few-centimetre correction is not a failure: the mission goes on.
  const auto r = runWith("loc_reset@5");
  EXPECT_EQ(r.outcome, "success");
  EXPECT_EQ(r.collisions, 0);
  EXPECT_TRUE(loggedReason(r, "localization reset"));
  EXPECT_FALSE(loggedReason(r, "localization jumped"));
}

TEST(Failsafes, LocalizationJumpOnTheGroundStops) {
  const auto r = runWith("loc_jump@5");
  EXPECT_EQ(r.outcome, "aborted:localization_jump");
  EXPECT_TRUE(loggedReason(r, "localization jumped"));
  EXPECT_LT(r.final_speed, 0.01);
}

TEST(Failsafes, LocalizationLostInTheAirHoldsThenLands) {
  const auto r = runWith("loc_drop@air+3");
  EXPECT_EQ(r.outcome, "aborted:localization_lost");
  EXPECT_TRUE(loggedReason(r, "holding, then landing"));
  EXPECT_TRUE(loggedReason(r, "without localization: landing"));
  expectOnTheGroundDisarmed(r);
}

TEST(Failsafes, UnacknowledgedCommandsEndArmingWithoutFlying) {
  const auto r = runWith("fc_drop_acks@14");
  EXPECT_EQ(r.outcome, "aborted:arming_failed");
  expectOnTheGroundDisarmed(r);
}

TEST(Failsafes, StateTimeoutInTheAirLands) {
  mission::ExecutiveParams ep;
  ep.takeoff_timeout_s = 1.5;  // the climb to 1.8 m takes longer
  const auto r = runWith("", ep);
  EXPECT_EQ(r.outcome, "aborted:timeout_taking_off");
  EXPECT_TRUE(loggedReason(r, "taking_off exceeded its timeout"));
  expectOnTheGroundDisarmed(r);
}

TEST(Failsafes, StateTimeoutOnTheGroundStops) {
  mission::ExecutiveParams ep;
  ep.motion_timeout_factor = 0.5;  // half the time the drive to waypoint 1 needs
  ep.motion_timeout_margin_s = 0.0;
  const auto r = runWith("", ep);
  EXPECT_EQ(r.outcome, "aborted:timeout_driving");
  EXPECT_TRUE(loggedReason(r, "driving exceeded its timeout"));
  EXPECT_LT(r.final_speed, 0.01);
}
