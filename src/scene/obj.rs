//! OBJ + MTL meshes to objects and materials (INTERFACE.md "MTL mapping"). (Stub.)
