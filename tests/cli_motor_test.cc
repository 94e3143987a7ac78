// The command line's contract for a robot file's [motor] (CLI.md's last section): wip simulate runs
// the full equations with the motor and echoes it, the analyses that cannot carry it refuse it,
// and bad values are refused naming the key and line, exit status 2, nothing written.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_utilities/cli_files.h"
#include "test_utilities/run_cli.h"

namespace wip {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::HandRobotFile;
using testing::kSiTol;
using testing::Lines;
using testing::RunCli;
using testing::TempPath;

// tests/data/reference/motor_units.py: on si_test.cc's robot (U = 0.8 N m, T = 0.2 s, physical),
// the motor kt 0.05, R 2, ke 0.05, G 30, V_s 12 has stall torque 9 N m, no-load speed 8 rad/s,
// c_m = 7.03125 and h_s = 11.25. HandRobotFile's torque_limit (100 N m) is above the stall
// torque, so these files give none.
std::string MotorTable(const std::string& resistance = "2", const std::string& extra = "") {
  return "[motor]\ntorque_constant_N_m_per_A = 0.05\nresistance_ohm = " + resistance +
         "\nback_emf_V_s_per_rad = 0.05\ngear_ratio = 30\nsupply_voltage_V = 12\n" + extra;
}
fs::path MotorRobot(const std::string& name, const std::string& motor) {
  const fs::path toml = TempPath(name);
  std::ofstream f(toml);
  f << "[robot]\npendulum_mass = 5\nwheel_mass = 0.5\nwheel_radius = 0.08\npendulum_length = 0.4\n"
       "gravity = 10\n[controller]\nkp = 6.4\nkd = 0.32\n" << motor;
  return toml;
}

double Rel(double a, double b) { return std::fabs(a - b) / std::fabs(b); }

TEST(CliMotor, SimulateRunsTheFullEquationsWithTheMotorAndEchoesIt) {
  const fs::path toml = MotorRobot("motor.toml", MotorTable());
  const auto r = RunCli("simulate --params " + toml.string() + " --alpha0 0.1 --tau 2 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const nlohmann::json& m = j.at("model").at("motor");
  EXPECT_LT(Rel(m.at("c_m").get<double>(), 7.03125), kSiTol);
  EXPECT_LT(Rel(m.at("h_s").get<double>(), 11.25), kSiTol);
  EXPECT_FALSE(m.at("back_emf_compensation").get<bool>());
  const nlohmann::json& si = j.at("si").at("motor");
  EXPECT_EQ(si.at("gear_ratio").get<double>(), 30.0);
  EXPECT_LT(Rel(si.at("stall_torque_N_m").get<double>(), 9.0), kSiTol);
  EXPECT_LT(Rel(si.at("no_load_speed_rad_per_s").get<double>(), 8.0), kSiTol);
  for (const char* key : {"torque_constant_N_m_per_A", "resistance_ohm", "back_emf_V_s_per_rad",
                          "supply_voltage_V"}) {
    EXPECT_TRUE(si.contains(key)) << key;
  }
  // The motor changes the trajectory: the same robot without [motor] ends elsewhere.
  const fs::path ideal = MotorRobot("ideal.toml", "");
  const auto q = RunCli("simulate --params " + ideal.string() + " --alpha0 0.1 --tau 2 --json");
  ASSERT_EQ(q.status, 0) << q.err;
  const nlohmann::json k = nlohmann::json::parse(q.out);
  EXPECT_FALSE(k.at("model").contains("motor"));
  EXPECT_FALSE(k.at("si").contains("motor"));
  EXPECT_NE(j.at("final").dump(), k.at("final").dump());
}

TEST(CliMotor, TheTextOutputPrintsTheMotorInSi) {
  const fs::path toml = MotorRobot("motor_text.toml", MotorTable());
  const auto r = RunCli("simulate --params " + toml.string() + " --alpha0 0.1 --tau 1");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("SI motor:"));
  EXPECT_THAT(r.out, HasSubstr("stall torque 9 N·m"));
  EXPECT_THAT(r.out, HasSubstr("no-load speed 8 rad/s"));
}

TEST(CliMotor, TheExampleRobotWithItsMotorSimulates) {
  const auto r = RunCli(std::string("simulate --params ") + WIP_TEST_DATA_DIR +
                        "/../../examples/robot_motor.toml --alpha0 0.1 --tau 5 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  // motor_units.py: G 20, R 0.5 ohm: stall 24 N m, no-load 12 rad/s, c_m = 12.5, h_s = 30.
  EXPECT_LT(Rel(j.at("model").at("motor").at("h_s").get<double>(), 30.0), kSiTol);
  EXPECT_LT(Rel(j.at("model").at("motor").at("c_m").get<double>(), 12.5), kSiTol);
}

struct Refusal {
  std::string name, file_motor, args;
  std::vector<std::string> said;
};

class CliMotorRefusal : public ::testing::TestWithParam<Refusal> {};

TEST_P(CliMotorRefusal, ExitsWith2OnOneLineNamingItAndWritesNothing) {
  const Refusal& c = GetParam();
  const fs::path toml = MotorRobot("refused_" + c.name + ".toml", c.file_motor);
  const fs::path out = TempPath("never_" + c.name + ".csv");
  fs::remove(out);
  const auto r = RunCli(c.args + " --params " + toml.string() + " --out " + out.string());
  EXPECT_EQ(r.status, 2) << r.err << r.out;
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("wip: error:"));
  for (const std::string& s : c.said) EXPECT_THAT(r.err, HasSubstr(s)) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

INSTANTIATE_TEST_SUITE_P(
    Motor, CliMotorRefusal,
    ::testing::Values(
        Refusal{"negative_resistance", MotorTable("-2"), "simulate",
                {"motor.resistance_ohm = -2", ":12:", "allowed"}},
        Refusal{"nan_resistance", MotorTable("nan"), "simulate", {"motor.resistance_ohm"}},
        Refusal{"unknown_key", MotorTable("2", "brushes = 4\n"), "simulate",
                {"motor.brushes", "unknown key"}},
        Refusal{"gear_zero", MotorTable("2").replace(MotorTable("2").find("gear_ratio = 30"), 15,
                                                     "gear_ratio = 0"),
                "simulate", {"motor.gear_ratio", "[0.001, 10000]"}},
        Refusal{"reduced", MotorTable(), "simulate --equations reduced",
                {"motor", "allowed equations full"}},
        Refusal{"basin", MotorTable(), "basin --grid 4x4", {"motor", "basin", "allowed"}},
        Refusal{"paper", MotorTable(), "simulate --model paper", {"motor", "physical"}},
        Refusal{"soft", MotorTable(), "simulate --surface soft", {"motor", "soft"}}),
    [](const ::testing::TestParamInfo<Refusal>& info) { return info.param.name; });

// A torque limit above the stall torque (9 N m here) is one the motor never delivers: the two
// descriptions of the actuator contradict each other, and the file is refused in its own units.
TEST(CliMotor, ATorqueLimitAboveTheStallTorqueIsRefusedInSi) {
  const fs::path toml = TempPath("motor_limit.toml");
  {
    std::ofstream f(toml);
    f << "[robot]\npendulum_mass = 5\nwheel_mass = 0.5\nwheel_radius = 0.08\n"
         "pendulum_length = 0.4\ngravity = 10\ntorque_limit = 20\n" << MotorTable();
  }
  const auto r = RunCli("simulate --params " + toml.string());
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr(":8: robot.torque_limit = 20 N m exceeds"));
  EXPECT_THAT(r.err, HasSubstr("G kt V_s / R = 9 N m"));
}

TEST(CliMotor, AnalysesOnTheReducedFlowRefuseTheMotor) {
  const fs::path toml = MotorRobot("motor_rh.toml", MotorTable());
  for (const std::string cmd : {"rh", "equilibria", "separatrix", "digital"}) {
    const auto r = RunCli(cmd + " --params " + toml.string());
    EXPECT_EQ(r.status, 2) << cmd << ": " << r.err;
    EXPECT_EQ(Lines(r.err), 1) << cmd << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr("motor")) << cmd;
  }
}

}  // namespace
}  // namespace wip
