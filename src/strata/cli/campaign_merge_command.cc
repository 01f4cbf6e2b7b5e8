// `strata campaign-merge`: the JSONs of the shards of one campaign
// (`strata campaign --shard I/N --json`) merged into exactly the JSON of the
// unsharded campaign (wall times, which are measured, summed).

#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "strata/cli/commands.h"
#include "strata/core/error.h"
#include "strata/experiment/campaign_json.h"

namespace strata::cli {
namespace {

int run_merge(const std::vector<std::string>& files) {
  std::vector<nlohmann::json> shards;
  for (const std::string& f : files) {
    std::ifstream in(f, std::ios::binary);
    if (!in) throw InputError({f, 0, 0}, "shard", "cannot read file");
    std::stringstream text;
    text << in.rdbuf();
    nlohmann::json j = nlohmann::json::parse(text.str(), nullptr, false);
    if (j.is_discarded()) throw InputError({f, 0, 0}, "shard", "not valid JSON");
    shards.push_back(std::move(j));
  }
  std::cout << merge_campaigns(shards, files).dump(2) << "\n";
  return 0;
}

}  // namespace

void add_campaign_merge_command(CLI::App& app, int& exit_code) {
  auto files = std::make_shared<std::vector<std::string>>();
  CLI::App* cmd = app.add_subcommand(
      "campaign-merge",
      "Merge the --json outputs of all shards of one campaign (`campaign --shard I/N`, any\n"
      "order) into the JSON the unsharded campaign prints; the wall times are summed.");
  cmd->add_option("FILE", *files, "shard JSON files")->required();
  cmd->callback([files, &exit_code] { exit_code = run_merge(*files); });
}

}  // namespace strata::cli
