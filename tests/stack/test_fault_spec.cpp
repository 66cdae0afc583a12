#include <gtest/gtest.h>

#include "stack/sim_runner.hpp"

using namespace morphnav::stack;

TEST(FaultSpec, ParsesEveryFault) {
  const auto f = parseFaultSpec(
      "fc_mute@air+5,mcu_cut@20,loc_drop@10,loc_drop@air+3,"
      "loc_jump@12,battery=0.19,jam_joint=3,fc_drop_acks@30");
  EXPECT_EQ(f.fc_mute_after_takeoff, 5.0);
  EXPECT_EQ(f.mcu_cut_at, 20.0);
  EXPECT_EQ(f.loc_drop_at, 10.0);
  EXPECT_EQ(f.loc_drop_after_takeoff, 3.0);
  EXPECT_EQ(f.loc_jump_at, 12.0);
  EXPECT_EQ(f.battery_soc, 0.19);
  EXPECT_EQ(f.jam_joint, 3);
  EXPECT_EQ(f.fc_drop_acks_at, 30.0);
  EXPECT_TRUE(parseFaultSpec("").empty());
}

TEST(FaultSpec, RejectsBadItemsByName) {
  for (const char* bad :
       {"nope@3", "mcu_cut@x", "battery=2", "jam_joint=8", "fc_mute", "loc_jump@-1"}) {
    try {
      parseFaultSpec(bad);
      ADD_FAILURE() << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(std::string(bad).substr(0, 3)), std::string::npos)
          << e.what();
    }
  }
}
