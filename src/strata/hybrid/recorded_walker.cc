// The `recorded` person model: replays PersonParams::recording (a crowd:
// block's track, in the run's time), blind to walls, persons and the robot
// as the recorded person was to a robot that was not there.

#include "strata/hybrid/person.h"
#include "strata/hybrid/person_model.h"

namespace strata {
namespace {

class RecordedWalker final : public PersonModel {
 public:
  explicit RecordedWalker(RecordedPath path) : path_(std::move(path)) {}

  std::string_view name() const override { return kRecordedPersonModel; }

  WalkStep walk(const WalkState& s, const PersonSurroundings&, double dt_s) const override {
    const double t = s.time_s + dt_s;
    return {.position = path_.position_at(t), .velocity = path_.velocity_at(t), .arrived = false};
  }

  // The velocity is the recording's, never a drawn pace.
  bool keeps_velocity() const override { return true; }

  bool present(double time_s) const override { return path_.covers(time_s); }

 private:
  RecordedPath path_;
};

}  // namespace

std::unique_ptr<PersonModel> make_recorded_walker(const PersonParams& params) {
  check_recorded_path(params.recording, "person '" + params.name + "': ");
  return std::make_unique<RecordedWalker>(params.recording);
}

}  // namespace strata
