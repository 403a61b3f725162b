// SQLite store handle (db/sqlite_db.hpp): WAL mode, persistence, and errors on a
// file that is not a database (docs/design.md, "Store").
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "db/sqlite_db.hpp"
#include "tests/temp_path.hpp"

using dca::db::Database;
using dca::db::DbError;

using dca::test::TempPath;

TEST_CASE("Database: opens a new file in WAL mode", "[db]") {
  TempPath t;
  {
    Database db(t.str());
    CHECK(db.journal_mode() == "wal");
    CHECK(db.user_version() == 0);
    db.exec("CREATE TABLE runs (id INTEGER PRIMARY KEY, gamma REAL);");
    db.exec("INSERT INTO runs (gamma) VALUES (0.28);");
    db.exec("PRAGMA user_version = 3;");
  }
  REQUIRE(std::filesystem::exists(t.path));
  // Reopened: the data and the version persist, WAL is a property of the file.
  Database db(t.str());
  CHECK(db.user_version() == 3);
  CHECK(db.journal_mode() == "wal");
  db.exec("INSERT INTO runs (gamma) VALUES (0.27);");
}

TEST_CASE("Database: a file of junk bytes is a DbError", "[db]") {
  TempPath t;
  {
    std::ofstream f(t.path, std::ios::binary);
    std::mt19937 rng(7);
    for (int i = 0; i < 8192; ++i) f.put(static_cast<char>(rng() & 0xff));
  }
  CHECK_THROWS_AS(Database(t.str()), DbError);
  // Text is no database either.
  {
    std::ofstream f(t.path, std::ios::binary | std::ios::trunc);
    f << "this is a scene file, not a database\n";
  }
  CHECK_THROWS_AS(Database(t.str()), DbError);
}

TEST_CASE("Database: an unopenable path and bad SQL are DbErrors", "[db]") {
  CHECK_THROWS_AS(Database("/nonexistent_dir_dca_test/x/runs.sqlite"), DbError);
  TempPath t;
  Database db(t.str());
  CHECK_THROWS_AS(db.exec("SELEC nonsense;"), DbError);
  CHECK_THROWS_AS(db.exec("INSERT INTO missing_table VALUES (1);"), DbError);
  // The message names the file, so a user knows which store failed.
  try {
    db.exec("SELEC nonsense;");
  } catch (const DbError& e) {
    CHECK(std::string(e.what()).find(t.str()) != std::string::npos);
  }
}
