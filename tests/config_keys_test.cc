// handeyed's settings (issue 19 item 3): one table feeds the flags, the environment and the config
// file, so each setting can be given all three ways with the same effect; and the README's
// Configuration table lists every one of them.
#include "server/config_keys.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

#include "server/config.h"

namespace handeye {
namespace {

std::string ReadmeConfigurationSection() {
  std::ifstream in(HANDEYE_TEST_DATA_DIR "/../../README.md");
  std::stringstream text;
  text << in.rdbuf();
  const std::string readme = text.str();
  const std::size_t begin = readme.find("## Configuration");
  const std::size_t end = readme.find("\n## ", begin + 1);
  return readme.substr(begin, end - begin);
}

TEST(ConfigKeys, TheReadmeListsEveryFlagVariableAndFileKey) {
  const std::string section = ReadmeConfigurationSection();
  ASSERT_FALSE(section.empty());
  std::string listen;
  for (const ConfigKey& key : ConfigKeys(&listen)) {
    EXPECT_NE(section.find("`" + key.file_key), std::string::npos) << key.file_key;
    if (!key.flag.empty()) {
      EXPECT_NE(section.find("`" + key.flag), std::string::npos) << key.flag;
    }
    if (!key.env.empty()) {
      EXPECT_NE(section.find(key.env), std::string::npos) << key.env;
    }
  }
}

// The solver pool is sized to the machine unless the setting names a size (issue 18, item 5).
TEST(ConfigKeys, SolverWorkersDefaultToOnePerCore) {
  ServerConfig config;
  EXPECT_EQ(config.solver_threads, 0);
  EXPECT_EQ(SolverWorkers(config),
            std::max(1, static_cast<int>(std::thread::hardware_concurrency())));
  config.solver_threads = 3;
  EXPECT_EQ(SolverWorkers(config), 3);
  config.solver_threads = -1;
  const Result<ServerConfig> invalid = ValidateServerConfig(config);
  ASSERT_FALSE(invalid.ok());
  EXPECT_NE(invalid.error().message.find("solver_threads"), std::string::npos);
}

// The three sources of one setting set the same field: flag, environment, file.
TEST(ConfigKeys, FlagEnvironmentAndFileSetTheSameField) {
  std::string listen;
  const std::vector<ConfigKey> keys = ConfigKeys(&listen);
  const auto key = std::find_if(keys.begin(), keys.end(),
                                [](const ConfigKey& k) { return k.file_key == "solver_threads"; });
  ASSERT_NE(key, keys.end());

  ServerConfig from_file;
  key->from_file(nlohmann::json(3), from_file);
  EXPECT_EQ(from_file.solver_threads, 3);

  ServerConfig from_flag;
  CLI::App flag_app;
  key->add(flag_app, from_flag, *key);
  const char* argv[] = {"handeyed", "--solver-threads", "5"};
  flag_app.parse(3, const_cast<char**>(argv));
  EXPECT_EQ(from_flag.solver_threads, 5);

  ServerConfig from_env;
  CLI::App env_app;
  key->add(env_app, from_env, *key);
  setenv(key->env.c_str(), "7", 1);
  const char* none[] = {"handeyed"};
  env_app.parse(1, const_cast<char**>(none));
  unsetenv(key->env.c_str());
  EXPECT_EQ(from_env.solver_threads, 7);
}

TEST(ConfigKeys, AFileValueOutsideItsChoicesIsRefusedWithTheReason) {
  std::string listen;
  const std::vector<ConfigKey> keys = ConfigKeys(&listen);
  const auto durability = std::find_if(
      keys.begin(), keys.end(), [](const ConfigKey& k) { return k.file_key == "durability"; });
  ASSERT_NE(durability, keys.end());
  ServerConfig config;
  try {
    durability->from_file(nlohmann::json("sometimes"), config);
    FAIL() << "accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("full, normal"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace handeye
