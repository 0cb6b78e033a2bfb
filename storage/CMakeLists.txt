# Durable sessions, pose pairs and solves (storage/store.h). Depends on solver/ for the pose types;
# SQLite stays private: nothing in store.h, records.h or status.h includes it.
find_package(SQLite3 REQUIRED GLOBAL)  # tests and the benchmark use raw sqlite3 too
find_package(SQLiteCpp REQUIRED)

add_library(handeye_storage
  connection.cc
  database_files.cc
  records.cc
  rows.cc
  schema.cc
  sqlite_error.cc
  session_rows.cc
  sqlite_pairs.cc
  sqlite_streams.cc
  sqlite_store.cc
)
target_include_directories(handeye_storage PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(handeye_storage PUBLIC handeye_solver
                      PRIVATE SQLiteCpp SQLite::SQLite3 handeye_warnings)
