// `morphnav profile [ROBOT.yaml] [--json]`: the robot profile and its energy figures.

#include <iostream>

#include "cli_common.hpp"
#include "commands.hpp"
#include "robot/energy_model.hpp"
#include "robot/robot_profile.hpp"

namespace morphnav::cli {
namespace {

struct ProfileArgs {
  std::string file;
  bool json = false;
};

nlohmann::json boxJson(const robot::BoxSize& b) {
  return {b.length, b.width, b.height};
}

int runProfile(const ProfileArgs& args) {
  const robot::RobotProfile p =
      args.file.empty() ? robot::builtinM4Profile() : robot::loadRobotProfileFile(args.file);
  const robot::EnergyModel model(p);
  const double mg = p.weightN();
  const double f = model.airCostPerMetre();
  const double climb_per_m = f + mg;                   // vertical climb, J per metre
  const double descend_per_m = std::max(0.0, f - mg);  // vertical descent, clamped
  const auto& in = p.power_inputs;
  const double rolling_w =
      in.rolling_resistance * mg * p.ground.cruise_speed / in.drivetrain_efficiency;

  nlohmann::json doc = {
      {"name", p.name},
      {"source", args.file.empty() ? "builtin:m4" : args.file},
      {"mass_kg", p.mass},
      {"thrust_to_weight", p.thrustToWeight()},
      {"sizes_m", {{"ugv", boxJson(p.ugv)}, {"uas", boxJson(p.uas)}, {"mip", boxJson(p.mip)}}},
      {"speeds_mps",
       {{"ground_cruise", p.ground.cruise_speed}, {"air_cruise", p.air.cruise_speed}}},
      {"power_w", {{"hover", p.power.hover_power_w}, {"drive", p.power.drive_power_w}}},
      {"power_source",
       {{"hover", p.power.hover_source},
        {"drive", p.power.drive_source},
        {"to_uas", p.power.morph_to_uas_source},
        {"to_ugv", p.power.morph_to_ugv_source}}},
      {"derivation",
       {{"hover",
         {{"thrust_n", mg},
          {"rotor_disk_area_m2", p.rotorDiskArea()},
          {"ideal_power_w", p.idealHoverPowerW()},
          {"figure_of_merit", in.figure_of_merit},
          {"electrical_efficiency", in.electrical_efficiency}}},
        {"drive",
         {{"rolling_w", rolling_w},
          {"wheel_motor_losses_w", p.wheel_motors * in.wheel_motor_loss_w},
          {"joint_hold_w", p.joint_servos * in.joint_hold_power_w}}}}},
      {"energy_per_m_j",
       {{"drive", model.groundCostPerMetre()},
        {"fly_level", f},
        {"fly_climb", climb_per_m},
        {"fly_descend", descend_per_m}}},
      {"transition_j", {{"to_uas", p.power.morph_to_uas_j}, {"to_ugv", p.power.morph_to_ugv_j}}},
      {"battery",
       {{"nominal_voltage_v", p.battery.nominalVoltage()},
        {"capacity_j", p.battery.capacityJ()},
        {"usable_j", p.battery.usableJ()},
        {"reserve_fraction", p.battery.reserve_fraction}}},
      {"endurance",
       {{"hover_s", p.battery.usableJ() / p.power.hover_power_w},
        {"drive_m", p.battery.usableJ() / model.groundCostPerMetre()},
        {"fly_m", p.battery.usableJ() / f}}},
  };
  if (args.json) {
    printJson(doc);
    return kExitOk;
  }

  std::cout << "Robot profile '" << p.name << "' (" << doc["source"].get<std::string>() << ")\n"
            << "  mass " << fmt(p.mass, 2) << " kg, thrust/weight " << fmt(p.thrustToWeight(), 2)
            << ", UGV " << fmt(p.ugv.length) << "x" << fmt(p.ugv.width) << "x" << fmt(p.ugv.height)
            << " m, UAS " << fmt(p.uas.length) << "x" << fmt(p.uas.width) << "x"
            << fmt(p.uas.height) << " m\n"
            << "  battery " << p.battery.cells << "S " << fmt(p.battery.capacity_mah, 0)
            << " mAh: " << fmt(p.battery.capacityJ() / 1000.0, 1) << " kJ, usable "
            << fmt(p.battery.usableJ() / 1000.0, 1) << " kJ\n\n";
  Table power({"power", "value", "source", "derivation"});
  power.row({"hover P_f", fmt(p.power.hover_power_w, 1) + " W", p.power.hover_source,
             "ideal " + fmt(p.idealHoverPowerW(), 1) + " W / (FM " + fmt(in.figure_of_merit) +
                 " x eta " + fmt(in.electrical_efficiency) + ")"});
  power.row({"drive P_m", fmt(p.power.drive_power_w, 1) + " W", p.power.drive_source,
             "rolling " + fmt(rolling_w, 1) + " + motors " +
                 fmt(p.wheel_motors * in.wheel_motor_loss_w, 1) + " + joints " +
                 fmt(p.joint_servos * in.joint_hold_power_w, 1) + " W"});
  power.print(std::cout);
  std::cout << "\n";
  Table energy({"energy", "value"});
  energy.row({"drive, per metre", fmt(model.groundCostPerMetre(), 1) + " J/m"});
  energy.row({"fly level, per metre", fmt(f, 1) + " J/m"});
  energy.row({"fly climbing, per metre up", fmt(climb_per_m, 1) + " J/m"});
  energy.row({"fly descending, per metre down", fmt(descend_per_m, 1) + " J/m"});
  energy.row({"morph UGV -> UAS", fmt(p.power.morph_to_uas_j, 1) + " J"});
  energy.row({"morph UAS -> UGV", fmt(p.power.morph_to_ugv_j, 1) + " J"});
  energy.row(
      {"hover endurance (usable)", fmt(p.battery.usableJ() / p.power.hover_power_w, 0) + " s"});
  energy.row({"driving range (usable)",
              fmt(p.battery.usableJ() / model.groundCostPerMetre() / 1000.0, 2) + " km"});
  energy.print(std::cout);
  return kExitOk;
}

}  // namespace

void registerProfileCommand(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<ProfileArgs>();
  auto* cmd = app.add_subcommand("profile", "Robot profile and energy per metre / per transition");
  cmd->add_option("robot", args->file, "robot profile YAML (default: built-in M4)");
  cmd->add_flag("--json", args->json, "print one JSON document on stdout");
  cmd->callback([args, &exit_code] { exit_code = runGuarded([&] { return runProfile(*args); }); });
}

}  // namespace morphnav::cli
