//! Names of the scene enums, shared by the scene file and the command line. (Stub.)
