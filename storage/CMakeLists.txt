# Durable sessions, pose pairs and solves (storage/store.h). Depends on solver/ for the pose types;
# SQLite, libpqxx and zlib stay private: nothing in store.h, records.h, status.h or open_store.h
# includes them.
find_package(SQLite3 REQUIRED GLOBAL)  # tests and the benchmark use raw sqlite3 too
find_package(SQLiteCpp REQUIRED)
# PostgreSQL (issue 17: several daemons on one database): Debian's libpqxx-dev 6.4 over libpq.
pkg_check_modules(PQXX REQUIRED IMPORTED_TARGET libpqxx)
pkg_check_modules(PQ REQUIRED IMPORTED_TARGET libpq)
# Stored `received` texts are deflated (storage/received_codec.h): Debian's zlib1g-dev.
find_package(ZLIB REQUIRED)

add_library(handeye_storage
  connection.cc
  content_compare.cc
  database_files.cc
  digit_runs.cc
  open_store.cc
  pg_connections.cc
  pg_error.cc
  pg_pairs.cc
  pg_rows.cc
  pg_schema.cc
  pg_statements.cc
  pg_store.cc
  pg_streams.cc
  received_codec.cc
  records.cc
  rows.cc
  schema.cc
  store.cc
  sqlite_error.cc
  session_rows.cc
  sqlite_claims.cc
  sqlite_pairs.cc
  sqlite_streams.cc
  sqlite_store.cc
)
target_include_directories(handeye_storage PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(handeye_storage PUBLIC handeye_solver
                      PRIVATE SQLiteCpp SQLite::SQLite3 PkgConfig::PQXX PkgConfig::PQ
                              ZLIB::ZLIB nlohmann_json::nlohmann_json handeye_warnings)
