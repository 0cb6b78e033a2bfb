// `handeye backup DB OUT`: an online, consistent copy of the daemon's database (SQLite's backup
// API), safe while the daemon runs. The copy appears at OUT atomically; an existing OUT is
// replaced.
#pragma once

#include <iosfwd>
#include <string>

namespace handeye {

// Copies the database at `db` to `out`. Returns 0 on success, 2 (nothing opened or written) when
// `out` resolves to the database or its -wal or -shm (path, ./path, symlink, hard link), 1 on
// failure with a message on `err` naming the storage error category ("corrupt", "full", ...). A
// missing `db` is an error: it is never created. The source is opened read-only, so it is neither
// migrated nor otherwise written.
int RunBackupCommand(const std::string& db, const std::string& out, std::ostream& err);

}  // namespace handeye
