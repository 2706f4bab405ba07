# The client library (isa::client) and the thin tools built on it.
add_subdirectory(lib)
add_subdirectory(isactl)
add_subdirectory(record)
