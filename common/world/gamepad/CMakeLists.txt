orcamesh_library(gamepad SOURCES src/gamepad.cpp DEPS orcamesh::world PRIVATE_DEPS SDL2::SDL2)
