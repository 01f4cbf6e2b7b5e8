#include "strata/executive/trajectory_csv.h"

#include <fmt/format.h>

namespace strata {

TrajectoryCsvWriter::TrajectoryCsvWriter(std::ostream& out, const WorldSimulator& sim) : out_(out) {
  std::string header = "t,robot_x,robot_y,robot_phi,robot_yaw,robot_location";
  for (const PersonAutomaton& p : sim.persons()) {
    const std::string& n = p.params().name;
    header += fmt::format(",{0}_x,{0}_y,{0}_location", n);
  }
  out_ << header << '\n';
}

void TrajectoryCsvWriter::write_row(const WorldSimulator& sim) {
  const Pose2 pose = sim.robot_pose();
  std::string row =
      fmt::format("{:.3f},{:.6f},{:.6f},{:.6f},{:.6f},{}", sim.time_s(), pose.x, pose.y, pose.phi,
                  yaw_from_phi(pose.phi), to_string(sim.robot_location()));
  for (const PersonAutomaton& p : sim.persons()) {
    if (!p.present()) {
      row += fmt::format(",,,{}", to_string(p.location()));
      continue;
    }
    const Vec2 q = p.position();
    row += fmt::format(",{:.6f},{:.6f},{}", q.x(), q.y(), to_string(p.location()));
  }
  out_ << row << '\n';
}

}  // namespace strata
