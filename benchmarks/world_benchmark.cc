// World model costs: loading a ROS map, building a grid from shapes, the
// distance field, the reachability flood fill, and drawing the map picture.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "strata/report/map_image.h"
#include "strata/world/connectivity.h"
#include "strata/world/distance_field.h"
#include "strata/world/ros_map.h"
#include "strata/world/shapes.h"

namespace strata {
namespace {

// A side x side P5 map of rooms: walls every 100 cells with doors, so the
// loader, the distance field and the flood fill all see realistic structure;
// sparse unknown cells stand for sensor holes.
std::string write_rooms_map(int side) {
  const auto dir = std::filesystem::temp_directory_path() / "strata_world_benchmark";
  std::filesystem::create_directories(dir);
  std::string pgm =
      "P5\n# benchmark rooms\n" + std::to_string(side) + " " + std::to_string(side) + "\n255\n";
  for (int y = 0; y < side; ++y) {
    for (int x = 0; x < side; ++x) {
      const bool wall = (x % 100 < 2 && y % 100 > 30) || (y % 100 < 2 && x % 100 > 30);
      pgm.push_back(static_cast<char>(wall ? 0 : (x * 31 + y * 17) % 1009 == 0 ? 205 : 254));
    }
  }
  const std::string stem = "rooms" + std::to_string(side);
  std::ofstream(dir / (stem + ".pgm"), std::ios::binary) << pgm;
  std::ofstream(dir / (stem + ".yaml"))
      << "image: " << stem << ".pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
      << "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
  return (dir / (stem + ".yaml")).string();
}

void BM_LoadRosMap(benchmark::State& state) {
  const std::string path = write_rooms_map(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(load_ros_map(path));
  state.SetItemsProcessed(state.iterations() * state.range(0) * state.range(0));
}
BENCHMARK(BM_LoadRosMap)->Arg(500)->Arg(2000)->Unit(benchmark::kMillisecond);

void BM_GridFromShapesKitchen(benchmark::State& state) {
  std::vector<Shape> shapes = {
      Rectangle{.center = {4.0, 0.05}, .size = {8.0, 0.1}},
      Rectangle{.center = {4.0, 5.95}, .size = {8.0, 0.1}},
      Rectangle{.center = {0.05, 3.0}, .size = {0.1, 6.0}},
      Rectangle{.center = {7.95, 3.0}, .size = {0.1, 6.0}},
      Rectangle{.center = {1.5, 5.5}, .size = {2.5, 0.6}},
      Rectangle{.center = {4.5, 3.0}, .size = {1.6, 0.9}, .yaw = std::numbers::pi / 8},
      Circle{.center = {6.5, 1.2}, .radius = 0.4},
      Polygon{{{0.2, 0.2}, {1.2, 0.2}, {1.2, 1.0}, {0.7, 1.4}, {0.2, 1.0}}},
  };
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        grid_from_shapes({.size_m = {8.0, 6.0}, .resolution_m = 0.05, .origin = {}}, shapes));
  }
}
BENCHMARK(BM_GridFromShapesKitchen)->Unit(benchmark::kMicrosecond);

void BM_DistanceField(benchmark::State& state) {
  const RosMap map = load_ros_map(write_rooms_map(static_cast<int>(state.range(0))));
  for (auto _ : state) benchmark::DoNotOptimize(DistanceField(map.grid));
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(map.grid.size()));
}
BENCHMARK(BM_DistanceField)->Arg(500)->Arg(2000)->Unit(benchmark::kMillisecond);

void BM_ReachableCells(benchmark::State& state) {
  const RosMap map = load_ros_map(write_rooms_map(static_cast<int>(state.range(0))));
  const DistanceField df(map.grid);
  std::size_t reached = 0;
  for (auto _ : state) {
    const ReachableSet r = reachable_cells(df, {2.5, 2.5}, 0.2);
    reached = r.count();
    benchmark::DoNotOptimize(reached);
  }
  state.counters["reached"] = static_cast<double>(reached);
}
BENCHMARK(BM_ReachableCells)->Arg(500)->Arg(2000)->Unit(benchmark::kMillisecond);

void BM_MapImagePng(benchmark::State& state) {
  const RosMap map = load_ros_map(write_rooms_map(500));
  for (auto _ : state) benchmark::DoNotOptimize(MapImage(map.grid).encode_png());
}
BENCHMARK(BM_MapImagePng)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace strata
