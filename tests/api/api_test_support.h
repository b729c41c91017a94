#pragma once
// Helpers shared by the tests of vsplan_api and the vsplan CLI: test data
// paths and whole-file reads.

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace vsplan::api::test_support {

inline std::filesystem::path ScenarioDirectory() { return std::filesystem::path(VSPLAN_TEST_DATA_DIR) / "scenarios"; }

inline std::filesystem::path ScenarioPath(const std::string& name) { return ScenarioDirectory() / (name + ".json"); }

// Every *.json file in the scenario directory, sorted.
inline std::vector<std::filesystem::path> AllScenarioPaths() {
  std::vector<std::filesystem::path> paths;
  for (const auto& entry : std::filesystem::directory_iterator(ScenarioDirectory())) {
    if (entry.path().extension() == ".json") paths.push_back(entry.path());
  }
  std::sort(paths.begin(), paths.end());
  return paths;
}

// The file's contents; empty when it cannot be read (the caller's
// expectations then fail).
inline std::string ReadTextFile(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

}  // namespace vsplan::api::test_support
