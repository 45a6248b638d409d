//! gmsh import
