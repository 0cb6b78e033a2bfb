#include "storage/database_files.h"

#include <sys/stat.h>

#include <array>
#include <filesystem>
#include <system_error>

namespace handeye::storage {
namespace {

namespace fs = std::filesystem;

std::string Resolved(const std::string& path) {
  std::error_code error;
  const fs::path resolved = fs::weakly_canonical(fs::absolute(path, error), error);
  return error ? fs::absolute(path).lexically_normal().string() : resolved.string();
}

}  // namespace

bool SameFile(const std::string& a, const std::string& b) {
  if (Resolved(a) == Resolved(b)) return true;
  struct stat sa {};
  struct stat sb {};
  return stat(a.c_str(), &sa) == 0 && stat(b.c_str(), &sb) == 0 && sa.st_dev == sb.st_dev &&
         sa.st_ino == sb.st_ino;
}

Status BackupOverwritesDatabase(const std::string& db, const std::string& out,
                                const std::string& written, const std::string& file) {
  return Status::Invalid("refusing to back up " + db + " to " + out + ": " + written + " is " +
                         file + " itself (the copy would destroy the database)");
}

Status CheckBackupTarget(const std::string& db, const std::string& out) {
  // SQLite names the -wal and -shm after the database path with its symlinks resolved; both
  // spellings are checked.
  const std::string real_db = Resolved(db);
  const std::array<std::string, 6> protected_files = {db,      db + "-wal",      db + "-shm",
                                                      real_db, real_db + "-wal", real_db + "-shm"};
  for (const std::string& written : {out, out + ".partial"}) {
    for (const std::string& file : protected_files) {
      if (SameFile(written, file)) {
        return BackupOverwritesDatabase(db, out, written, file);
      }
    }
  }
  return Status::Ok();
}

Status CheckWalBesideDatabase(const std::string& db) {
  if (!HasWal(db)) return Status::Ok();
  std::error_code error;
  const bool exists = fs::exists(db, error);
  const std::uintmax_t size = exists ? fs::file_size(db, error) : 0;
  if (exists && !error && size > 0) return Status::Ok();
  return Status::Corrupt(db + "-wal is beside " + (exists ? "an empty " : "a missing ") + db +
                         ": the database file was lost or truncated and its log would be "
                         "discarded; restore " +
                         db + " from a backup (or move " + db + "-wal away to start afresh)");
}

bool HasWal(const std::string& db) {
  std::error_code error;
  return fs::exists(db + "-wal", error);
}

}  // namespace handeye::storage
