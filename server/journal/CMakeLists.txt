# The journal of accepted inputs (crash recovery): the interface and its two backends, the
# embedded SQLite journal and the shared PostgreSQL one (libpq).
find_package(SQLite3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBPQ REQUIRED IMPORTED_TARGET GLOBAL libpq)
sextant_library(sextant_server_journal
  SOURCES journal.cc sqlite_journal.cc postgres_journal.cc
  DEPS SQLite::SQLite3 PkgConfig::LIBPQ absl::status absl::statusor absl::strings)
