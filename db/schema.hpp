// The store's schema as SQL migrations: entry v takes a file from
// PRAGMA user_version v to v + 1. db/SCHEMA.md documents the tables.
#pragma once

#include <vector>

namespace dca::db {

const std::vector<const char*>& schema_migrations();

}  // namespace dca::db
