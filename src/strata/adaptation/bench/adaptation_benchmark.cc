// Cost of the adaptation layer per control tick (Δt = 0.1 s): message
// passing through a kitchen-shaped system, evaluating δ, and a mode switch.
// The components only send messages of realistic size, so what is measured
// is the layer's own overhead.

#include <benchmark/benchmark.h>

#include <string>

#include "strata/adaptation/component_registry.h"
#include "strata/adaptation/mode_controller.h"
#include "strata/adaptation/mode_switch_diagram.h"

namespace strata {
namespace {

class Sender final : public Component {
 public:
  Sender(PortSpecs ports, double* signal) : Component(std::move(ports)), signal_(signal) {}

 private:
  void do_step(ComponentContext& ctx) override {
    for (const PortSpec& p : ports().outputs) {
      switch (p.type) {
        case PortType::kPose:
          ctx.send(p.name, Pose2{ctx.time_s(), 1.0, 0.0});
          break;
        case PortType::kPersonTracks:
          ctx.send(p.name, PersonTracks(2));
          break;
        case PortType::kPlan:
          ctx.send(p.name, PlanMessage{.feasible = true, .actions = std::vector<int>(20, 1)});
          break;
        case PortType::kReferenceTrajectory:
          ctx.send(p.name, ReferenceTrajectory{.poses = std::vector<Pose2>(10)});
          break;
        case PortType::kMpcResult:
          ctx.send(p.name, MpcResultMessage{.feasible = true});
          break;
        case PortType::kFlag:
          ctx.send(p.name, *signal_ > 0.0);
          break;
        case PortType::kNumber:
          ctx.send(p.name, *signal_);
          break;
        case PortType::kPersonForecasts:
          ctx.send(p.name, PersonForecasts(2));
          break;
        case PortType::kVelocity:
          ctx.send(p.name, RobotVelocity{.speed_m_s = *signal_});
          break;
      }
    }
  }
  double* signal_;
};

PortSpec in(const char* name, PortType type, bool required = true) {
  return {.name = name, .type = type, .required = required};
}
PortSpec out(const char* name, PortType type) {
  return {.name = name, .type = type};
}

struct Fixture {
  double signal = 5.0;
  ComponentRegistry registry;
  std::optional<ModeSwitchDiagram> diagram;
  std::optional<System> system;

  Fixture() {
    auto add = [&](const char* type, PortSpecs ports, std::vector<std::string> algorithms = {}) {
      registry.add({.type = type,
                    .description = type,
                    .ports = ports,
                    .algorithms = std::move(algorithms),
                    .factory = [this, ports](const ComponentDecl&) {
                      return std::make_unique<Sender>(ports, &signal);
                    }});
    };
    const PortType pose = PortType::kPose, tracks = PortType::kPersonTracks;
    add("pose_sensor", {.outputs = {out("pose", pose)}});
    add("person_tracker",
        {.inputs = {in("pose", pose)},
         .outputs = {out("tracks", tracks), out("min_person_distance", PortType::kNumber),
                     out("way_clear", PortType::kFlag)}});
    add("rl_planner",
        {.inputs = {in("pose", pose), in("tracks", tracks, false),
                    in("mpc", PortType::kMpcResult, false)},
         .outputs = {out("plan", PortType::kPlan),
                     out("reference", PortType::kReferenceTrajectory)}},
        {"sarsa", "q_learning", "value_iteration"});
    add("task_list",
        {.outputs = {out("goal_reached", PortType::kFlag), out("tasks_left", PortType::kNumber)}});
    add("mpc",
        {.inputs = {in("pose", pose), in("reference", PortType::kReferenceTrajectory),
                    in("tracks", tracks, false)},
         .outputs = {out("result", PortType::kMpcResult)}},
        {"native", "mppi", "ipopt"});
    add("hold_position",
        {.inputs = {in("pose", pose)}, .outputs = {out("holding", PortType::kFlag)}});
    add("knowledge_base", {.outputs = {out("kb_size", PortType::kNumber)}});
    diagram.emplace(load_mode_switch_diagram(
        std::string(STRATA_SOURCE_DIR) + "/tests/data/adaptation/kitchen_modes.yaml", registry));
    system.emplace(build_system(diagram->system_spec(), registry));
  }
};

void BM_SystemStep(benchmark::State& state) {
  Fixture f;
  f.system->configure(f.diagram->configuration("drive"));
  double t = 0.0;
  for (auto _ : state) {
    f.system->step(t += 0.1);
  }
  state.SetLabel("6 components, 7 channels");
}
BENCHMARK(BM_SystemStep);

void BM_NextModeNoSwitch(benchmark::State& state) {
  Fixture f;
  f.system->configure(f.diagram->configuration("drive"));
  f.system->step(0.1);
  VariableMap inputs = f.system->variables();
  inputs["time_s"] = 0.1;
  inputs["time_in_mode_s"] = 0.1;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.diagram->next_mode("drive", inputs));
  }
}
BENCHMARK(BM_NextModeNoSwitch);

void BM_TickWithController(benchmark::State& state) {
  Fixture f;
  ModeController controller(*f.diagram, *f.system);
  double t = 0.0;
  for (auto _ : state) {
    f.system->step(t += 0.1);
    benchmark::DoNotOptimize(controller.update(t));
  }
}
BENCHMARK(BM_TickWithController);

void BM_SwitchDriveWait(benchmark::State& state) {
  Fixture f;
  const Configuration& drive = f.diagram->configuration("drive");
  const Configuration& wait = f.diagram->configuration("wait");
  bool toggle = false;
  for (auto _ : state) {
    f.system->configure((toggle = !toggle) ? wait : drive);
  }
}
BENCHMARK(BM_SwitchDriveWait);

void BM_ParseKitchenDiagram(benchmark::State& state) {
  Fixture f;
  const std::string path =
      std::string(STRATA_SOURCE_DIR) + "/tests/data/adaptation/kitchen_modes.yaml";
  for (auto _ : state) {
    benchmark::DoNotOptimize(load_mode_switch_diagram(path, f.registry));
  }
}
BENCHMARK(BM_ParseKitchenDiagram);

}  // namespace
}  // namespace strata
