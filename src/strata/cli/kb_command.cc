// `strata kb stats|clear|export FILE`: the knowledge base in the experience store.

#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "strata/cli/commands.h"
#include "strata/core/error.h"
#include "strata/knowledge/experience_store.h"
#include "strata/knowledge/knowledge_store.h"

namespace strata::cli {
namespace {

struct KbArgs {
  std::string store;
  std::string file;
  bool json = false;
};

std::string store_path(const KbArgs& a) {
  return a.store.empty() ? default_experience_path() : a.store;
}

// The subcommands only read or empty a store: opening a missing one would
// create it (and its folder), so a typo in --store would leave files behind
// and report an empty store instead of the mistake.
std::string existing_store_path(const KbArgs& a) {
  const std::string path = store_path(a);
  std::error_code ec;
  if (path != ":memory:" && !std::filesystem::exists(path, ec)) {
    throw InputError({path, 0, 0}, "",
                     "experience store missing (nothing was stored here; --store names the file)");
  }
  return path;
}

nlohmann::json situation_json(const Situation& s) {
  nlohmann::json j;
  j["id"] = s.id;
  j["robot"] = {s.robot[0], s.robot[1], s.robot[2]};
  j["persons"] = nlohmann::json::array();
  for (const auto& p : s.persons) {
    j["persons"].push_back({{"position", {p.position[0], p.position[1]}},
                            {"velocity", {p.velocity[0], p.velocity[1]}},
                            {"radius", p.radius_m}});
  }
  j["reference_relative"] = nlohmann::json::array();
  for (const auto& r : s.reference) j["reference_relative"].push_back({r[0], r[1], r[2]});
  j["goal"] = s.has_goal ? nlohmann::json{s.goal[0], s.goal[1]} : nlohmann::json(nullptr);
  j["inputs"] = nlohmann::json::array();
  for (const auto& u : s.inputs) j["inputs"].push_back({u[0], u[1]});
  j["cost"] = s.cost;
  return j;
}

}  // namespace

void add_kb_command(CLI::App& app, int& exit_code) {
  CLI::App* kb = app.add_subcommand("kb", "inspect the MPC knowledge base in the experience store");
  kb->require_subcommand(1);
  auto args = std::make_shared<KbArgs>();
  // --experience: the name `plan` uses for the same file. The option belongs
  // to `kb` and may also follow the subcommand (fallthrough).
  kb->add_option("--store,--experience", args->store,
                 "experience store (default: $STRATA_EXPERIENCE or .strata/experience.sqlite)");
  kb->fallthrough();

  CLI::App* stats = kb->add_subcommand("stats", "number of stored situations and their costs");
  stats->add_flag("--json", args->json, "print as JSON");
  stats->callback([args, &exit_code] {
    ExperienceStore store(existing_store_path(*args));
    KnowledgeStore ks(store);
    const auto all = ks.read_all();
    double cost_sum = 0.0;
    std::size_t persons = 0;
    for (const auto& s : all) {
      cost_sum += s.cost;
      persons += s.persons.size();
    }
    nlohmann::json j{
        {"store", store.path()},
        {"situations", all.size()},
        {"mean_cost", all.empty() ? 0.0 : cost_sum / static_cast<double>(all.size())},
        {"mean_persons",
         all.empty() ? 0.0 : static_cast<double>(persons) / static_cast<double>(all.size())},
        {"oldest_id", all.empty() ? 0 : all.front().id},
        {"newest_id", all.empty() ? 0 : all.back().id},
        // What missions keep (executive/mission_experience.h): one record
        // of situations and one delay map per scenario, Q-tables per goal.
        {"mission_scenarios", store.count_blobs("kb_scenario")},
        {"delay_maps", store.count_blobs("delay_map")},
        {"q_tables", store.count_blobs("q_table")}};
    if (args->json) {
      std::cout << j.dump(2) << "\n";
    } else {
      std::cout << "store: " << store.path() << "\nsituations: " << all.size()
                << "\nmean cost: " << j["mean_cost"].get<double>()
                << "\nscenarios with mission situations: " << j["mission_scenarios"].dump()
                << "\ndelay maps: " << j["delay_maps"].dump()
                << "\nQ-tables: " << j["q_tables"].dump() << "\n";
    }
    exit_code = 0;
  });

  CLI::App* clear = kb->add_subcommand("clear", "remove every stored situation");
  clear->callback([args, &exit_code] {
    ExperienceStore store(existing_store_path(*args));
    KnowledgeStore ks(store);
    const auto n = ks.count();
    ks.clear();
    std::cout << "removed " << n << " situations from " << store.path() << "\n";
    exit_code = 0;
  });

  CLI::App* exp = kb->add_subcommand("export", "write every stored situation to a JSON file");
  exp->add_option("FILE", args->file, "output JSON file")->required();
  exp->callback([args, &exit_code] {
    ExperienceStore store(existing_store_path(*args));
    KnowledgeStore ks(store);
    nlohmann::json j;
    j["store"] = store.path();
    j["situations"] = nlohmann::json::array();
    for (const auto& s : ks.read_all()) j["situations"].push_back(situation_json(s));
    std::ofstream out(args->file);
    if (!out) throw InputError({args->file, 0, 0}, "FILE", "cannot write the export file");
    out << j.dump(1) << "\n";
    out.close();  // a full disk shows only when the buffer is written
    if (!out) throw InputError({args->file, 0, 0}, "FILE", "write failed");
    std::cout << "exported " << j["situations"].size() << " situations to " << args->file << "\n";
    exit_code = 0;
  });
}

}  // namespace strata::cli
