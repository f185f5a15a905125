# The SQLite journal of accepted inputs (crash recovery).
find_package(SQLite3 REQUIRED)
sextant_library(sextant_server_journal
  SOURCES journal.cc
  DEPS SQLite::SQLite3 absl::status absl::statusor absl::strings)
