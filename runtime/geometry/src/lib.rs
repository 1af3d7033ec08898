//! Triangle meshes, CSG and mass properties; knows nothing of IRL
