// The store's tables as typed rows, for dca export (CSV/JSON) and tests.
#include <sqlite3.h>

#include <algorithm>

#include "db/store.hpp"

namespace dca::db {

const std::vector<std::string>& Store::exportable_tables() {
  static const std::vector<std::string> t{"studies", "runs",         "study_runs",
                                          "samples", "calibrations", "fits"};
  return t;
}

Table Store::table(const std::string& name, std::optional<std::int64_t> study_id) {
  const auto& allowed = exportable_tables();
  if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
    std::string list;
    for (const auto& t : allowed) list += (list.empty() ? "" : ", ") + t;
    throw DbError("--table: '" + name + "' is not a table; allowed " + list);
  }
  std::string sql = "SELECT * FROM " + name;
  if (study_id) {
    if (name == "studies")
      sql += " WHERE id = ?1";
    else if (name == "runs")
      sql += " WHERE id IN (SELECT run_id FROM study_runs WHERE study_id = ?1)";
    else if (name == "samples")
      sql += " WHERE run_id IN (SELECT run_id FROM study_runs WHERE study_id = ?1)";
    else
      sql += " WHERE study_id = ?1";
  }
  sql += name == "samples"      ? " ORDER BY run_id, seq"
         : name == "study_runs" ? " ORDER BY study_id, run_id"
                                : " ORDER BY id";
  Statement st(db_, sql);
  if (study_id) st.bind(1, *study_id);
  Table t;
  bool first = true;
  while (st.step()) {
    auto* h = st.raw();
    const int n = sqlite3_column_count(h);
    if (first) {
      for (int c = 0; c < n; ++c) t.columns.emplace_back(sqlite3_column_name(h, c));
      first = false;
    }
    std::vector<Value> row(n);
    for (int c = 0; c < n; ++c) {
      switch (sqlite3_column_type(h, c)) {
        case SQLITE_INTEGER:
          row[c].kind = Value::Kind::integer;
          row[c].i = sqlite3_column_int64(h, c);
          break;
        case SQLITE_FLOAT:
          row[c].kind = Value::Kind::real;
          row[c].d = sqlite3_column_double(h, c);
          break;
        case SQLITE_NULL:
          break;
        default:
          row[c].kind = Value::Kind::text;
          row[c].s = st.column_text(c);
      }
    }
    t.rows.push_back(std::move(row));
  }
  if (first) {
    auto* h = st.raw();
    for (int c = 0; c < sqlite3_column_count(h); ++c)
      t.columns.emplace_back(sqlite3_column_name(h, c));
  }
  return t;
}

}  // namespace dca::db
