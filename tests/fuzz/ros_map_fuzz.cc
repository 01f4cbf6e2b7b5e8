// A ROS map_server map: the YAML and the image bytes in one input, split at a
// line "--8<-- image". The image bytes are written as map.pgm beside the YAML,
// the name the seed corpus's YAML files give, so the loader opens a real pair.

#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_input.h"
#include "strata/core/error.h"
#include "strata/world/ros_map.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto parts = strata::fuzz::split_input(data, size, "\n--8<-- image\n");
  const std::string image = parts.size() > 1 ? parts[1] : std::string();
  strata::fuzz::write_scratch("map.pgm", image);
  const std::string yaml_path = strata::fuzz::write_scratch("map.yaml", parts[0]);
  try {
    const strata::RosMap map = strata::load_ros_map(yaml_path);
    (void)map.grid;
  } catch (const strata::InputError&) {
  }
  return 0;
}
