// The answers to pairs the store refuses as a whole batch (issue 11): a client id already taken by
// a pair of different content (409 `conflict`) and a session at max_pairs_per_session (409
// `session-full`, written by WriteStorageError).
#pragma once

#include <nlohmann/json.hpp>

#include "server/httplib_include.h"
#include "storage/records.h"

namespace handeye::server {

// Where a pair of the batch came from, for the client: {"path": "/pairs/3"} (its JSON pointer in
// the body) and, for NDJSON, {"line": 12}.
using PairLocation = nlohmann::json;

// 409 problem+json `conflict`: names the pair by its position in the batch (`batch_index`), its
// `id`, where it is in the body (`errors[0].path` = its /id), and what it collides with
// (`stored_index`, or `earlier_batch_index` for an earlier pair of the same batch).
void WritePairConflict(httplib::Response& res, const storage::PairConflict& conflict,
                       const PairLocation& where, const PairLocation& earlier);

}  // namespace handeye::server
