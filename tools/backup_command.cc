#include "tools/backup_command.h"

#include <ostream>

#include "storage/database_files.h"
#include "storage/open_store.h"
#include "storage/store.h"

namespace handeye {

int RunBackupCommand(const std::string& db, const std::string& out, std::ostream& err) {
  if (storage::IsPostgresUri(db)) {  // PostgreSQL has its own consistent, online dump
    err << "handeye backup: " << storage::DisplayDbName(db)
        << " is a PostgreSQL database: back it up with pg_dump, e.g.\n"
           "  pg_dump --format=custom --file=handeye.dump '<the URI>'\n"
           "(consistent while daemons write; pg_restore --dbname=... handeye.dump reads it "
           "back)\n";
    return 2;
  }
  // Checked before opening: even a read-only open may create the -wal and -shm.
  if (storage::Status target = storage::CheckBackupTarget(db, out); !target.ok()) {
    err << "handeye backup: " << target.message() << "\n";
    return 2;
  }
  storage::StoreOptions options;
  options.create_if_missing = false;
  options.read_only = true;
  options.reader_connections = 1;
  storage::StoreResult<std::unique_ptr<storage::Store>> store =
      storage::OpenSqliteStore(db, options);
  if (!store.ok()) {
    err << "handeye backup: cannot open " << db << ": " << store.status().ToString() << "\n";
    return 1;
  }
  if (storage::Status status = (*store)->BackupTo(out); !status.ok()) {
    err << "handeye backup: " << status.ToString() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace handeye
