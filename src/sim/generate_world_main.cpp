// Command-line world generator (run through scripts/generate_world):
//   generate_world --settings config/worlds/dense.yaml --seed 3 --out DIR [--preview top.png]
// writes DIR/world.yaml (description) and DIR/world.bt (OctoMap), optionally a top-view PNG.

#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <iostream>
#include <map>
#include <string>

#include "active_hpe/sim/world_description.h"
#include "active_hpe/sim/world_octomap.h"
#include "active_hpe/sim/world_preview.h"
#include "active_hpe/sim/world_settings.h"

namespace {

constexpr const char* kUsage =
    "usage: generate_world --settings FILE --seed N --out DIR [--preview PNG] [--no-octomap]\n";

}  // namespace

int main(int argc, char** argv) {
  std::map<std::string, std::string> options;
  bool write_octomap = true;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--no-octomap") {
      write_octomap = false;
    } else if ((arg == "--settings" || arg == "--seed" || arg == "--out" || arg == "--preview") && i + 1 < argc) {
      options[arg] = argv[++i];
    } else {
      std::cerr << "generate_world: unknown or incomplete argument '" << arg << "'\n" << kUsage;
      return 2;
    }
  }
  if (!options.count("--settings") || !options.count("--seed") || !options.count("--out")) {
    std::cerr << kUsage;
    return 2;
  }
  try {
    namespace sim = active_hpe::sim;
    const unsigned long seed = std::stoul(options["--seed"]);
    const sim::WorldSettings settings = sim::loadWorldSettings(options["--settings"]);
    const sim::WorldDescription world = sim::generateWorld(settings, static_cast<uint32_t>(seed));
    const std::filesystem::path out = options["--out"];
    std::filesystem::create_directories(out);
    sim::writeWorldDescription(world, (out / "world.yaml").string());
    if (write_octomap) {
      const auto tree = sim::buildOctree(world.forest(), world.octomap_resolution);
      if (!tree->writeBinary((out / world.octomap_file).string())) {
        throw std::runtime_error("cannot write " + (out / world.octomap_file).string());
      }
    }
    if (options.count("--preview") && !cv::imwrite(options["--preview"], sim::renderTopView(world))) {
      throw std::runtime_error("cannot write " + options["--preview"]);
    }
    std::cout << "generate_world: " << settings.name << " seed " << seed << ": " << world.trunks.size() << " trunks, "
              << world.canopies.size() << " canopies -> " << (out / "world.yaml").string() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "generate_world: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
