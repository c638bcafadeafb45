int mesh_placeholder_mesh_dds_test();
