int mesh_placeholder_sample_messages();
