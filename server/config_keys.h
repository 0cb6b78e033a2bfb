// Every setting of handeyed in one table (issue 19 item 3): its config-file key, flag, environment
// variable, help and the ServerConfig field it sets. The flags, the environment and the file are
// all read through this table, so a setting cannot exist in one and be missing from another.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "server/config.h"

namespace handeye {

struct ConfigKey {
  std::string file_key;  // in the JSON config file, e.g. "max_pairs_per_session"
  std::string flag;      // e.g. "--max-pairs-per-session"; "" for a setting of the file only
  std::string env;       // e.g. "HANDEYE_MAX_PAIRS_PER_SESSION"; "" for none
  std::string help;
  // Registers the flag (and its environment variable) on `app`, bound to the field of `config`.
  std::function<CLI::Option*(CLI::App& app, ServerConfig& config, const ConfigKey& key)> add;
  // Sets the field from the file's value; throws nlohmann::json::exception on a wrong type and
  // std::runtime_error on a bad value.
  std::function<void(const nlohmann::json& value, ServerConfig& config)> from_file;
};

// The table, in the order `handeyed --help` lists the flags. `listen` is kept as text in
// `*listen` (parsed into host and port after all sources are read), which must outlive the table.
std::vector<ConfigKey> ConfigKeys(std::string* listen);

// "listen, db, ...": the file keys, for the --config help.
std::string ConfigFileKeyList();

}  // namespace handeye
