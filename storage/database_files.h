// The files an SQLite database consists of on disk (the database, its -wal and its -shm), and the
// checks on them that must come before SQLite touches any: a backup must never write over one of
// them, and a -wal must never be beside a database that cannot be the one it belongs to.
#pragma once

#include <string>

#include "storage/status.h"

namespace handeye::storage {

// Whether `a` and `b` name the same file: the same path once resolved (realpath, symlinks
// followed; for a file that does not exist yet, its existing parent resolved), or, when both
// exist, the same device and inode (hard links).
bool SameFile(const std::string& a, const std::string& b);

// kInvalid, with the reason, when writing `out` (or its temporary `out.partial`) would write over
// the database `db` or its -wal or -shm (by path, ./path, symlink or hard link); else ok.
Status CheckBackupTarget(const std::string& db, const std::string& out);

// Before opening `db`: a -wal beside a database file that is missing or empty (0 bytes) means the
// database lost its main file; SQLite would start afresh and discard the log. kCorrupt, naming
// both files; else ok.
Status CheckWalBesideDatabase(const std::string& db);

// Whether `db` has a -wal file beside it (of any size).
bool HasWal(const std::string& db);

}  // namespace handeye::storage
