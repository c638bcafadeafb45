int mesh_placeholder_mesh_unit_test();
