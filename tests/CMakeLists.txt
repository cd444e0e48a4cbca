# Project-level tests: headers compile alone, the installed tree builds an outside program.
add_subdirectory(headers)
add_subdirectory(install)
