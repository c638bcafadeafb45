# Message types, generated from the IDL at build time (see the mesh-layer issue).
