# db: the SQLite store. Links SQLite only.
add_library(dca_db sqlite_db.cpp schema.cpp store.cpp store_table.cpp)
target_include_directories(dca_db PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dca_db PUBLIC SQLite::SQLite3)
