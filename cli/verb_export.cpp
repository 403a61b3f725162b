// dca export: a table of the store as CSV or JSON.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/verbs.hpp"
#include "db/store.hpp"

using nlohmann::json;

namespace dca::cli {
namespace {

struct ExportArgs {
  std::string db, table = "samples", format = "csv", study, out;
};

int cmd_export(const std::string& db_path, const std::string& table, const std::string& format,
               const std::string& study, const std::string& out, const Common&) {
  if (!std::filesystem::exists(db_path))
    throw std::invalid_argument("--db: '" + db_path + "' does not exist");
  if (format != "csv" && format != "json")
    throw std::invalid_argument("--format: '" + format + "' is not a format; allowed csv, json");
  db::Store store = db::Store::read_only(db_path);
  std::optional<std::int64_t> study_id;
  if (!study.empty()) {
    const auto s = store.study(study);
    if (!s) throw std::invalid_argument("--study: no study named '" + study + "' in " + db_path);
    study_id = s->id;
  }
  const db::Table t = store.table(table, study_id);
  std::ofstream file;
  if (!out.empty()) {
    const auto parent = std::filesystem::path(out).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent);
    file.open(out);
    if (!file) throw std::runtime_error("--out: cannot write '" + out + "'");
  }
  std::ostream& os = out.empty() ? std::cout : file;
  auto cell_json = [](const db::Value& v) -> json {
    switch (v.kind) {
      case db::Value::Kind::integer:
        return v.i;
      case db::Value::Kind::real:
        return v.d;
      case db::Value::Kind::text:
        return v.s;
      default:
        return nullptr;
    }
  };
  if (format == "json") {
    json rows = json::array();
    for (const auto& row : t.rows) {
      json r = json::object();
      for (std::size_t c = 0; c < t.columns.size(); ++c) r[t.columns[c]] = cell_json(row[c]);
      rows.push_back(r);
    }
    os << rows.dump(1) << "\n";
    return 0;
  }
  // CSV (RFC 4180): text fields quoted when they hold a comma, quote or newline.
  auto csv = [](const db::Value& v) -> std::string {
    char buf[40];
    switch (v.kind) {
      case db::Value::Kind::integer:
        return std::to_string(v.i);
      case db::Value::Kind::real:
        std::snprintf(buf, sizeof buf, "%.17g", v.d);
        return buf;
      case db::Value::Kind::text: {
        if (v.s.find_first_of(",\"\n\r") == std::string::npos) return v.s;
        std::string q = "\"";
        for (char ch : v.s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
        return q + "\"";
      }
      default:
        return "";
    }
  };
  for (std::size_t c = 0; c < t.columns.size(); ++c) os << (c ? "," : "") << t.columns[c];
  os << "\n";
  for (const auto& row : t.rows) {
    for (std::size_t c = 0; c < row.size(); ++c) os << (c ? "," : "") << csv(row[c]);
    os << "\n";
  }
  return 0;
}

}  // namespace

Verb add_export(CLI::App& app, Common& c) {
  auto a = std::make_shared<ExportArgs>();
  auto* exp = app.add_subcommand("export", "write a table of the store as CSV or JSON");
  exp->add_option("--db", a->db, "SQLite store")->required();
  exp->add_option("--table", a->table, "studies, runs, study_runs, samples, calibrations or fits")
      ->capture_default_str();
  exp->add_option("--format", a->format, "csv or json")->capture_default_str();
  exp->add_option("--study", a->study, "only the rows of this study (by name)");
  exp->add_option("--out", a->out, "write to this file instead of stdout");
  add_common(exp, c);
  return {exp, [a, &c] { return cmd_export(a->db, a->table, a->format, a->study, a->out, c); }};
}

}  // namespace dca::cli
