// Files the command-line tests write: a per-process temporary directory, and the robot file of
// si_test.cc worked by hand.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace wip::testing {

// NAME in this process's own temporary directory (created).
inline std::filesystem::path TempPath(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("wip_cli_files_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir / name;
}

// Issue 16 item 1: SI out wherever SI came in. The robot of si_test.cc, worked by hand:
// m = 5 kg, M = 0.5 kg, r = 0.08 m, l = 0.4 m, g = 10 m/s^2 (zeta = 10, rho = 0.2), so
// T = sqrt(l/g) = 0.2 s, U = 2 M r g = 0.8 N m (paper, physical) or 2 M l g = 4 N m (physical-l).
inline std::filesystem::path HandRobotFile(const std::string& name, const std::string& controller) {
  const std::filesystem::path toml = TempPath(name);
  std::ofstream f(toml);
  f << "[robot]\npendulum_mass = 5\nwheel_mass = 0.5\nwheel_radius = 0.08\npendulum_length = 0.4\n"
       "gravity = 10\ntorque_limit = 100\nwheel_speed_limit = 400\n" << controller;
  return toml;
}

// The relative tolerance of a value the CLI gives in SI against its hand-worked value.
inline constexpr double kSiTol = 1e-9;

// The number of lines of an output.
inline int Lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

}  // namespace wip::testing
