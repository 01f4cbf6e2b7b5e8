#pragma once
// Small components for the adaptation tests: a component whose step is a
// lambda, and which writes its activations into a shared log.

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "strata/adaptation/component.h"

namespace strata::testing {

class LambdaComponent : public Component {
 public:
  using StepFn = std::function<void(ComponentContext&)>;
  LambdaComponent(PortSpecs ports, StepFn step, std::vector<std::string>* log = nullptr)
      : Component(std::move(ports)), step_(std::move(step)), log_(log) {}

 private:
  void do_step(ComponentContext& context) override {
    if (log_ != nullptr) log_->push_back("step " + context.component_name());
    if (step_) step_(context);
  }
  void do_activate(std::string_view algorithm) override {
    if (log_ != nullptr) log_->push_back("activate " + std::string(algorithm));
  }
  void do_deactivate() override {
    if (log_ != nullptr) log_->push_back("deactivate");
  }
  StepFn step_;
  std::vector<std::string>* log_;
};

inline PortSpec in(std::string name, PortType type, bool required = true) {
  return {.name = std::move(name), .type = type, .required = required};
}
inline PortSpec out(std::string name, PortType type) {
  return {.name = std::move(name), .type = type};
}

inline std::unique_ptr<LambdaComponent> make(PortSpecs ports, LambdaComponent::StepFn step = {},
                                             std::vector<std::string>* log = nullptr) {
  return std::make_unique<LambdaComponent>(std::move(ports), std::move(step), log);
}

}  // namespace strata::testing
