# db: the SQLite store. Links SQLite only.
add_library(dca_db sqlite_db.cpp schema.cpp store.cpp store_table.cpp)
target_include_directories(dca_db PUBLIC ${DCA_INCLUDE_DIRS})
target_link_libraries(dca_db PUBLIC SQLite::SQLite3)
